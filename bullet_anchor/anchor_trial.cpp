// The Bullet anchor: scene, fixed stepping, motor drive, contact events, energy and outcome.
// Decisions and measured settings are in docs/anchor.md.
#include "anchor_trial.h"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "model/actuation.h"
#include "model/frames.h"

namespace selfright::anchor {

namespace {

constexpr int kGroundGroup = 1, kRobotGroup = 2;
enum Part { kBody = 0, kLeftWing = 1, kRightWing = 2, kLeg = 3, kParts = 4 };

/// Rotation about +y of a body (clockwise as drawn, frames.h), from its basis.
double AngleOf(const btRigidBody& b) {
  const btVector3 x = b.getWorldTransform().getBasis().getColumn(0);
  return std::atan2(-x.z(), x.x());
}

/// Continuous (unwrapped) angle from a wrapped reading and the previous unwrapped value.
double Unwrap(double wrapped, double previous) {
  return previous + model::WrapToPi(wrapped - previous);
}

/// One robot in one world. Everything lives here so a trial owns a fresh world.
class Scene {
 public:
  Scene(const AnchorTrialSpec& spec, double wing_angle, double leg_angle, double lift, const btVector3& gravity)
      : spec_(spec),
        dispatcher_(&config_),
        world_(&dispatcher_, &broadphase_, &solver_, &config_) {
    const auto& bs = spec.bullet;
    world_.setGravity(gravity);
    btContactSolverInfo& info = world_.getSolverInfo();
    info.m_numIterations = bs.solver_iterations;
    info.m_erp = bs.erp;
    info.m_erp2 = bs.erp;
    info.m_globalCfm = bs.cfm;
    info.m_splitImpulse = 1;
    info.m_splitImpulsePenetrationThreshold = bs.split_penetration_threshold;
    info.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_SIMD;
    info.m_restitution = 0;

    // Ground: a static plane z = 0, friction 1, restitution 0 (Bullet multiplies the two values).
    ground_shape_ = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0);
    ground_shape_->setMargin(bs.ground_margin);
    ground_ = std::make_unique<btRigidBody>(btRigidBody::btRigidBodyConstructionInfo(0, nullptr, ground_shape_.get()));
    ground_->setFriction(1.0);
    ground_->setRestitution(0.0);
    world_.addRigidBody(ground_.get(), kGroundGroup, kRobotGroup);

    // Parts. Body and leg: spheres of radius a carrying the point masses M and m. Wings: thin
    // uniform rods of mass m_w from B to a sphere of radius a at the tip, the body frame at the
    // rod's middle (x along B -> tip for the right wing, tip -> B for the left), I = m_w R^2 / 12.
    // A wing whose mass sat in its tip sphere would have an inertia ~1e-9 kg m^2: its effective
    // mass at the hinge (I / R^2) would be 1e-7 of the body's and the solver could not lift the
    // body through it (the hinges stretch by millimetres and the ERP correction then adds energy).
    const double a = bs.tip_radius, R = spec.robot.wing_length, r = spec.robot.leg_length;
    sphere_ = std::make_unique<btSphereShape>(a);
    for (int w = 0; w < 2; ++w) {
      wing_shape_[static_cast<std::size_t>(w)] = std::make_unique<btCompoundShape>();
      btTransform child = btTransform::getIdentity();
      child.setOrigin(btVector3(w == 0 ? -0.5 * R : 0.5 * R, 0, 0));  // left frame points tip -> B
      wing_shape_[static_cast<std::size_t>(w)]->addChildShape(child, sphere_.get());
    }
    const double z_B = a + R * std::sin(wing_angle) + lift;
    const btVector3 pB(0, 0, z_B);
    masses_ = {spec.robot.body_mass, bs.wing_mass, bs.wing_mass, spec.robot.leg_mass};
    // Frames (frames.h): right wing rotated by +theta_W, left by -theta_W, leg by theta_L.
    const std::array<double, kParts> angle{0.0, -wing_angle, wing_angle, leg_angle};
    const std::array<btVector3, kParts> pos{
        pB, pB + btVector3(-0.5 * R * std::cos(wing_angle), 0, -0.5 * R * std::sin(wing_angle)),
        pB + btVector3(0.5 * R * std::cos(wing_angle), 0, -0.5 * R * std::sin(wing_angle)),
        pB + btVector3(r * std::sin(leg_angle), 0, r * std::cos(leg_angle))};
    for (int i = 0; i < kParts; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      btVector3 inertia(0, 0, 0);
      btCollisionShape* shape = sphere_.get();
      if (i == kLeftWing || i == kRightWing) {
        const double I = masses_[ui] * R * R / 12.0;
        inertia = btVector3(I, I, I);
        shape = wing_shape_[i == kLeftWing ? 0 : 1].get();
      } else {
        sphere_->calculateLocalInertia(masses_[ui], inertia);
      }
      btTransform tr(btQuaternion(btVector3(0, 1, 0), angle[ui]), pos[ui]);
      motion_[ui] = std::make_unique<btDefaultMotionState>(tr);
      auto body = std::make_unique<btRigidBody>(
          btRigidBody::btRigidBodyConstructionInfo(masses_[ui], motion_[ui].get(), shape, inertia));
      body->setFriction(spec.robot.friction);
      body->setRestitution(0.0);
      body->setRollingFriction(0.0);
      body->setDamping(0.0, 0.0);
      body->setSleepingThresholds(0.0, 0.0);
      body->setActivationState(DISABLE_DEACTIVATION);
      body->setLinearFactor(btVector3(1, 0, 1));   // planar: x-z
      body->setAngularFactor(btVector3(0, 1, 0));  // rotation about y only
      world_.addRigidBody(body.get(), kRobotGroup, kGroundGroup);
      parts_[static_cast<std::size_t>(i)] = std::move(body);
    }
    // Hinges at B, axis y; pivots in each part's frame.
    const std::array<btVector3, kParts> pivot{btVector3(0, 0, 0), btVector3(0.5 * R, 0, 0), btVector3(-0.5 * R, 0, 0),
                                              btVector3(0, 0, -r)};
    btVector3 axis(0, 1, 0);
    for (int j = 1; j < kParts; ++j) {
      auto h = std::make_unique<btHingeConstraint>(*parts_[kBody], *parts_[static_cast<std::size_t>(j)], btVector3(0, 0, 0),
                                                   pivot[static_cast<std::size_t>(j)], axis, axis);
      h->setJointFeedback(&feedback_[static_cast<std::size_t>(j)]);
      world_.addConstraint(h.get(), true);
      hinges_[static_cast<std::size_t>(j)] = std::move(h);
    }
    for (int i = 0; i < kParts; ++i) unwrapped_[static_cast<std::size_t>(i)] = angle[static_cast<std::size_t>(i)];
  }

  ~Scene() {
    for (int j = 1; j < kParts; ++j) world_.removeConstraint(hinges_[static_cast<std::size_t>(j)].get());
    for (int i = 0; i < kParts; ++i) world_.removeRigidBody(parts_[static_cast<std::size_t>(i)].get());
    world_.removeRigidBody(ground_.get());
  }

  btRigidBody& part(int i) { return *parts_[static_cast<std::size_t>(i)]; }
  double mass(int i) const { return masses_[static_cast<std::size_t>(i)]; }
  double BodyRoll() const { return unwrapped_[kBody]; }
  /// Centre of the contact sphere of part i (wing tips at the rod's far end).
  btVector3 ContactCentre(int i) const {
    const btRigidBody& b = *parts_[static_cast<std::size_t>(i)];
    if (i != kLeftWing && i != kRightWing) return b.getCenterOfMassPosition();
    const double half = 0.5 * spec_.robot.wing_length * (i == kLeftWing ? -1.0 : 1.0);
    return b.getWorldTransform() * btVector3(half, 0, 0);
  }

  /// Joint angles in the template's convention: wing angle of each wing and leg angle.
  double JointAngle(int j) const {
    const double b = unwrapped_[kBody], p = unwrapped_[static_cast<std::size_t>(j)];
    return j == kLeftWing ? b - p : p - b;
  }
  /// Sign that turns a template joint rate into the hinge's relative rate (part minus body).
  static double RelSign(int j) { return j == kLeftWing ? -1.0 : 1.0; }

  /// Sets each motor to the reference rate plus a correction of `motor_position_gain` of the
  /// position error per step (gain 1: the joint reaches its reference at the end of the step).
  void DriveMotors(const std::array<double, kParts>& q_next, const std::array<double, kParts>& rate, double dt) {
    const double cap = spec_.bullet.motor_torque_cap * dt, gain = spec_.bullet.motor_position_gain;
    for (int j = 1; j < kParts; ++j) {
      const auto uj = static_cast<std::size_t>(j);
      // Error against the reference at the end of the step, less what the reference rate covers.
      const double err = q_next[uj] - (JointAngle(j) + rate[uj] * dt);
      const double rel_rate = RelSign(j) * (rate[uj] + gain * err / dt);
      // btHingeConstraint drives (omega_A - omega_B) . axis to the target: the opposite sign of
      // our part-minus-body rate (checked by the tracking test).
      hinges_[static_cast<std::size_t>(j)]->enableAngularMotor(true, -rel_rate, cap);
    }
  }

  void Step(double dt) {
    world_.stepSimulation(dt, 0, dt);
    for (int i = 0; i < kParts; ++i) {
      unwrapped_[static_cast<std::size_t>(i)] = Unwrap(AngleOf(*parts_[static_cast<std::size_t>(i)]), unwrapped_[static_cast<std::size_t>(i)]);
    }
  }

  double Kinetic() const {
    double k = 0;
    for (int i = 0; i < kParts; ++i) {
      const btRigidBody& b = *parts_[static_cast<std::size_t>(i)];
      const double w = b.getAngularVelocity().y();
      const double I = 1.0 / std::max(b.getInvInertiaDiagLocal().y(), 1e-300);
      k += 0.5 * masses_[static_cast<std::size_t>(i)] * b.getLinearVelocity().length2() + 0.5 * I * w * w;
    }
    return k;
  }
  double Potential() const {
    double v = 0;
    const double g = -world_.getGravity().z();
    const double gx = -world_.getGravity().x();
    for (int i = 0; i < kParts; ++i) {
      const btVector3 p = parts_[static_cast<std::size_t>(i)]->getCenterOfMassPosition();
      v += masses_[static_cast<std::size_t>(i)] * (g * p.z() + gx * p.x());
    }
    return v;
  }
  btVector3 CoM() const { return MassWeighted([](const btRigidBody& b) { return b.getCenterOfMassPosition(); }); }
  btVector3 CoMVelocity() const { return MassWeighted([](const btRigidBody& b) { return b.getLinearVelocity(); }); }
  template <typename Fn>
  btVector3 MassWeighted(const Fn& f) const {
    btVector3 c(0, 0, 0);
    double mt = 0;
    for (int i = 0; i < kParts; ++i) {
      c += masses_[static_cast<std::size_t>(i)] * f(*parts_[static_cast<std::size_t>(i)]);
      mt += masses_[static_cast<std::size_t>(i)];
    }
    return c / mt;
  }
  /// Power of joint j over the last step: sum of F.v + T.w on both bodies (mean velocities).
  double JointPower(int j, const std::array<btVector3, kParts>& v0, const std::array<btVector3, kParts>& w0) const {
    const btJointFeedback& f = feedback_[static_cast<std::size_t>(j)];
    const btRigidBody& A = *parts_[kBody];
    const btRigidBody& B = *parts_[static_cast<std::size_t>(j)];
    const btVector3 vA = 0.5 * (v0[kBody] + A.getLinearVelocity()), wA = 0.5 * (w0[kBody] + A.getAngularVelocity());
    const btVector3 vB = 0.5 * (v0[static_cast<std::size_t>(j)] + B.getLinearVelocity());
    const btVector3 wB = 0.5 * (w0[static_cast<std::size_t>(j)] + B.getAngularVelocity());
    return f.m_appliedForceBodyA.dot(vA) + f.m_appliedTorqueBodyA.dot(wA) + f.m_appliedForceBodyB.dot(vB) +
           f.m_appliedTorqueBodyB.dot(wB);
  }
  /// Work of the ground's impulses on the robot over the last step: each manifold point's normal
  /// and friction impulses times the mean (pre/post) velocity of the robot point it acts on.
  double GroundWork(const std::array<btVector3, kParts>& v0, const std::array<btVector3, kParts>& w0) {
    double work = 0;
    const int n = dispatcher_.getNumManifolds();
    for (int k = 0; k < n; ++k) {
      const btPersistentManifold* m = dispatcher_.getManifoldByIndexInternal(k);
      for (int i = 0; i < kParts; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        const btCollisionObject* o = parts_[ui].get();
        const bool is_a = m->getBody0() == o;
        if (!is_a && m->getBody1() != o) continue;
        const btRigidBody& b = *parts_[ui];
        for (int c = 0; c < m->getNumContacts(); ++c) {
          const btManifoldPoint& cp = m->getContactPoint(c);
          // Impulse on body A is along the normal on B (pointing to A) and the friction directions.
          btVector3 J = cp.m_normalWorldOnB * cp.getAppliedImpulse() + cp.m_lateralFrictionDir1 * cp.m_appliedImpulseLateral1 +
                        cp.m_lateralFrictionDir2 * cp.m_appliedImpulseLateral2;
          if (!is_a) J = -J;
          const btVector3 p = is_a ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB();
          const btVector3 arm = p - b.getCenterOfMassPosition();
          const btVector3 v_pre = v0[ui] + w0[ui].cross(arm), v_post = b.getLinearVelocity() + b.getAngularVelocity().cross(arm);
          work += J.dot(0.5 * (v_pre + v_post));
        }
      }
    }
    return work;
  }

  /// Which parts touch the ground (a manifold point within 1e-5 m, a hundredth of a tip radius).
  std::array<bool, kParts> Touching() {
    std::array<bool, kParts> t{};
    const int n = dispatcher_.getNumManifolds();
    for (int k = 0; k < n; ++k) {
      const btPersistentManifold* m = dispatcher_.getManifoldByIndexInternal(k);
      for (int c = 0; c < m->getNumContacts(); ++c) {
        if (m->getContactPoint(c).getDistance() > 1e-5) continue;
        for (int i = 0; i < kParts; ++i) {
          const btCollisionObject* o = parts_[static_cast<std::size_t>(i)].get();
          if (m->getBody0() == o || m->getBody1() == o) t[static_cast<std::size_t>(i)] = true;
        }
      }
    }
    return t;
  }

 private:
  const AnchorTrialSpec& spec_;
  btDefaultCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  btDiscreteDynamicsWorld world_;
  std::unique_ptr<btStaticPlaneShape> ground_shape_;
  std::unique_ptr<btRigidBody> ground_;
  std::unique_ptr<btSphereShape> sphere_;
  std::array<std::unique_ptr<btCompoundShape>, 2> wing_shape_;
  std::array<double, kParts> masses_{};
  std::array<std::unique_ptr<btDefaultMotionState>, kParts> motion_;
  std::array<std::unique_ptr<btRigidBody>, kParts> parts_;
  std::array<std::unique_ptr<btHingeConstraint>, kParts> hinges_;
  std::array<btJointFeedback, kParts> feedback_{};
  std::array<double, kParts> unwrapped_{};
};

/// Barrier of the anchor's own mass distribution (wing masses included): the CoM rising from
/// rest on both tips to straight above the lower-barrier tip (Fig. 4A), tip-sphere centres as pivots.
double AnchorBarrier(const AnchorTrialSpec& s, double tw, double tl) {
  const double M = s.robot.body_mass, m = s.robot.leg_mass, mw = s.bullet.wing_mass;
  const double R = s.robot.wing_length, r = s.robot.leg_length, mt = M + m + 2 * mw;
  const double xc = m * r * std::sin(tl) / mt;
  // Above the tip centres; each wing rod's mass sits at its middle, (R / 2) sin(tw) up.
  const double zc = ((M + m + mw) * R * std::sin(tw) + m * r * std::cos(tl)) / mt;
  const double h = R * std::cos(tw);
  auto side = [&](double dx) { return dx <= 0 ? 0.0 : mt * s.robot.gravity * (std::hypot(dx, zc) - zc); };
  return std::min(side(h + xc), side(h - xc));
}

}  // namespace

AnchorTrialSpec MakeAnchorTrialSpec(const model::ExperimentSpec& e, const model::TrialPoint& point) {
  return AnchorTrialSpec{e.robot, e.actuation, point, e.bullet, e.control};
}

model::TrialResult RunAnchorTrial(const AnchorTrialSpec& spec, std::vector<model::TrajectorySample>* trajectory,
                                  int sample_every) {
  model::TrialResult res;
  res.engine = "bullet";
  const auto& bs = spec.bullet;
  const double dt = bs.time_step, ramp = bs.motor_ramp, a = bs.tip_radius, g = spec.robot.gravity;
  // Sec. VI control: after wing stop the leg waits for the first wing-tip contact onset (the
  // anchor's collision), then strokes. The motor ramp is a centred box filter, so a stroke whose
  // ramp begins at the step that saw the contact starts nominally half a ramp later.
  const bool controlled = spec.control.strategy == model::ControlStrategy::kLegAfterCollision;
  model::ActuationProfile prof(spec.actuation, spec.point, spec.control.single_stroke, controlled);
  Scene scene(spec, 0.0, 0.0, 0.0, btVector3(0, 0, -g));
  const double pe_ref = g * a * (scene.mass(kBody) + scene.mass(kLeftWing) + scene.mass(kRightWing) + scene.mass(kLeg));
  auto energy = [&] { return scene.Kinetic() + scene.Potential() - pe_ref; };

  model::AnchorDiagnostics& D = res.anchor;
  D.present = true;
  D.ramp = ramp;
  res.ledger.E_initial = energy();
  const double t_end = prof.t_end() + bs.success_hold;
  const long n_steps = static_cast<long>(std::ceil(t_end / dt));
  std::array<double, kParts> wing_work{}, q_ref{};
  double contact_work = 0, step_residual_max = 0;
  std::array<bool, kParts> touching = scene.Touching();
  double cross_start = -1;
  int cross_side = 0;

  // Budget windows (Sec. V.B) on the template's instants, widened by the ramp.
  const auto& strokes = prof.strokes();
  const double half = 0.5 * ramp;
  const double t_stop_wing = prof.t_wing_stop() + half;
  int k1 = -1;
  double t_window_end = 0;
  model::EnergyBudget& B = res.budget;
  const auto windows = [&] {  // again after the control changes the strokes
    k1 = prof.first_stroke();
    t_window_end = prof.t_end();
    if (k1 >= 0 && static_cast<std::size_t>(k1 + 1) < strokes.size()) t_window_end = strokes[static_cast<std::size_t>(k1) + 1].t_start - half;
    B.first_stroke = k1;
  };
  windows();
  bool control_seen = false;
  double control_start = std::numeric_limits<double>::infinity();
  double stroke_leg_work = 0;
  bool e0_taken = false;

  for (long k = 0; k < n_steps; ++k) {
    const double t = static_cast<double>(k) * dt, t1 = static_cast<double>(k + 1) * dt;
    // The controlled stroke enters the profile before any command reads past its start
    // (the command at t1 averages the profile over [t1 - ramp/2, t1 + ramp/2]).
    if (t1 + half >= control_start - 1e-12) {
      if (prof.LegHolding(control_start)) prof.StartLegStrokeAt(control_start);
      control_start = std::numeric_limits<double>::infinity();
      windows();
    }
    // References at the end of the step (ramped profile, same schedules as the template).
    const double w_ref = prof.wing().RampedAngle(t1, ramp), l_ref = prof.leg().RampedAngle(t1, ramp);
    q_ref = {0.0, w_ref, w_ref, l_ref};
    // The rate over the step is the mean rate, (q_ref(t1) - q_ref(t)) / dt, exact for the profile.
    const double w_rate = (w_ref - prof.wing().RampedAngle(t, ramp)) / dt, l_rate = (l_ref - prof.leg().RampedAngle(t, ramp)) / dt;
    scene.DriveMotors(q_ref, {0.0, w_rate, w_rate, l_rate}, dt);
    std::array<btVector3, kParts> v0, w0;
    for (int i = 0; i < kParts; ++i) {
      v0[static_cast<std::size_t>(i)] = scene.part(i).getLinearVelocity();
      w0[static_cast<std::size_t>(i)] = scene.part(i).getAngularVelocity();
    }
    const double e_before = energy();
    scene.Step(dt);
    ++res.steps;
    const double e_after = energy();
    double joint_work = 0;
    for (int j = 1; j < kParts; ++j) {
      const double w = scene.JointPower(j, v0, w0) * dt;
      wing_work[static_cast<std::size_t>(j)] += w;
      joint_work += w;
    }
    const double leg_w = scene.JointPower(kLeg, v0, w0) * dt;
    const double ground_w = scene.GroundWork(v0, w0);  // from the contact impulses themselves
    contact_work += ground_w;
    step_residual_max = std::max(step_residual_max, std::abs((e_after - e_before) - joint_work - ground_w));

    // Budget terms.
    // The first stroke's leg work, split into start (the ramp around its start), stop (the ramp
    // around its stop, or the one step holding the impulse when ramp = 0) and rotation between.
    if (k1 >= 0) {
      const auto& s = strokes[static_cast<std::size_t>(k1)];
      const double lo = s.t_start - half, hi = s.t_stop + half;
      if (t >= lo - 1e-12 && t < hi + dt - 1e-12) {
        stroke_leg_work += leg_w;
        if (t < s.t_start + half + dt - 1e-12) B.W_start += leg_w;
        else if (t >= s.t_stop - half - 1e-12) B.W_stop += leg_w;
        else B.W_rotation += leg_w;
      }
    }
    if (!e0_taken && t1 >= t_stop_wing - 1e-12) {
      e0_taken = true;
      B.E0 = e_after;
      // A bad phase: the first stroke was already running when the wings stopped.
      if (k1 >= 0 && strokes[static_cast<std::size_t>(k1)].t_start < prof.t_wing_stop()) B.W_leg_before = stroke_leg_work;
    }
    if (t1 > t_stop_wing && t < t_window_end) B.E_collision -= ground_w;

    // Contact events, rebuilt from the manifolds after the step.
    const std::array<bool, kParts> now = scene.Touching();
    for (int i = 0; i < kParts; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      if (now[ui] != touching[ui]) {
        model::EventRecord e;
        e.t = t1;
        e.kind = now[ui] ? "contact_onset" : "liftoff";
        e.tip = i == kLeftWing ? "left" : i == kRightWing ? "right" : i == kBody ? "body" : "leg";
        e.dE = e_after - e_before;
        e.contact_work = ground_w;
        e.motor_work = joint_work;
        if (now[ui]) {
          ++D.contact_onsets;
          D.contact_onset_loss += ground_w;
          const bool wing_tip = i == kLeftWing || i == kRightWing;
          if (controlled && wing_tip && !control_seen && t1 > t_stop_wing && prof.waiting_for_control()) {
            // The first collision after wing stop: stroke now, or right after a running stroke.
            control_seen = true;
            control_start = t1 + half;
            for (const auto& st : strokes) {
              if (st.t_start - half <= t1 && t1 < st.t_stop + half) {
                control_start = std::max(control_start, st.t_stop);
                ++res.counts["control_deferred"];
              }
            }
          }
        } else {
          ++D.liftoffs;
        }
        res.events.push_back(e);
      }
    }
    touching = now;

    // Diagnostics and numerical faults.
    double worst = 0;
    bool finite = true;
    for (int i = 0; i < kParts; ++i) {
      const btVector3 p = scene.ContactCentre(i);
      const btVector3 v = scene.part(i).getLinearVelocity();
      finite = finite && std::isfinite(p.x()) && std::isfinite(p.z()) && std::isfinite(v.x()) && std::isfinite(v.z());
      worst = std::max(worst, a - p.z());
      D.max_out_of_plane = std::max(D.max_out_of_plane, std::abs(p.y()));
      if (v.length() > 100.0) finite = false;
    }
    D.max_penetration = std::max(D.max_penetration, worst);
    D.max_tracking_error_wing_left = std::max(D.max_tracking_error_wing_left, std::abs(scene.JointAngle(kLeftWing) - w_ref));
    D.max_tracking_error_wing_right = std::max(D.max_tracking_error_wing_right, std::abs(scene.JointAngle(kRightWing) - w_ref));
    D.max_tracking_error_wing = std::max(D.max_tracking_error_wing_left, D.max_tracking_error_wing_right);
    D.max_tracking_error_leg = std::max(D.max_tracking_error_leg, std::abs(scene.JointAngle(kLeg) - l_ref));
    if (!finite) {
      res.outcome = model::Outcome::kNumericalFault;
      res.reason = "non-finite or runaway state at t = " + std::to_string(t1) + " s";
      break;
    }
    if (worst > bs.max_penetration) {
      res.outcome = model::Outcome::kNumericalFault;
      res.reason = "penetration " + std::to_string(worst) + " m beyond the bound at t = " + std::to_string(t1) + " s";
      break;
    }

    // Outcome: the CoM beyond the outer tip, staying there for success_hold.
    const btVector3 c = scene.CoM();
    const double xl = scene.ContactCentre(kLeftWing).x(), xr = scene.ContactCentre(kRightWing).x();
    const int side = c.x() > xr && c.x() > xl ? 1 : (c.x() < xl && c.x() < xr ? -1 : 0);
    if (side != 0 && side == cross_side) {
      if (t1 - cross_start >= bs.success_hold - 1e-12) {
        res.t_success = cross_start;
        res.side = side > 0 ? "right" : "left";
        res.outcome = cross_start < prof.t_close_start() ? model::Outcome::kSuccess : model::Outcome::kSuccessWhileClosing;
        res.reason = "CoM passed over the " + res.side + " wing tip and stayed beyond it " +
                     std::to_string(bs.success_hold) + " s";
        res.t_end = t1;
        break;
      }
    } else {
      cross_side = side;
      cross_start = side != 0 ? t1 : -1;
    }
    if (trajectory && (k % sample_every == 0)) {
      const btVector3 pB = scene.part(kBody).getCenterOfMassPosition();
      std::string mode;
      mode = std::string(now[kLeftWing] ? "contact" : "off") + "/" + (now[kRightWing] ? "contact" : "off");
      trajectory->push_back(model::TrajectorySample{t1, pB.x(), pB.z() - a, scene.BodyRoll(),
                                                    scene.JointAngle(kRightWing), scene.JointAngle(kLeg), scene.Kinetic(),
                                                    scene.Potential() - pe_ref, mode});
    }
    res.t_end = t1;
  }
  if (res.outcome == model::Outcome::kFailure && res.reason.empty()) res.reason = "wings closed without rolling over";

  // Ledger: E(end) - E(0) = joint work + ground work, each measured from its own impulses (the
  // joints' feedback forces and the manifolds' contact impulses) at mean step velocities.
  model::Ledger& L = res.ledger;
  L.E_final = energy();
  L.wing_motor_work = wing_work[kLeftWing] + wing_work[kRightWing];
  L.leg_motor_work = wing_work[kLeg];
  L.impact_work = contact_work;
  L.residual = L.E_final - L.E_initial - (L.wing_motor_work + L.leg_motor_work + L.impact_work);
  D.wing_motor_work = L.wing_motor_work;
  D.max_step_residual = step_residual_max;
  D.leg_motor_work = L.leg_motor_work;

  // Budget in the template's terms (Sec. V.B), on the anchor's own mass distribution.
  if (k1 >= 0) {
    const auto& s = strokes[static_cast<std::size_t>(k1)];
    B.theta_L_end = prof.leg().Angle(s.t_stop);
    B.complete = res.t_end >= s.t_stop + half;
  }
  const double tw = spec.point.wing_amplitude;
  const double M = spec.robot.body_mass, m = spec.robot.leg_mass, R = spec.robot.wing_length, r = spec.robot.leg_length;
  B.E_min = g * (M * R * std::sin(tw) + m * (R * std::sin(tw) + r * std::cos(B.theta_L_end)));
  B.E_barrier = AnchorBarrier(spec, tw, B.theta_L_end);
  B.W_leg = B.W_start + B.W_rotation + B.W_stop;
  B.W_wing = B.E0 - B.E_min - B.W_leg_before;
  B.E_cum = B.W_wing + B.W_leg - B.E_collision;
  B.margin = B.E_cum - B.E_barrier;
  res.predicted_success = B.margin > 0;
  if (res.t_success >= 0 && k1 >= 0) {
    int n = 0;
    for (std::size_t i = static_cast<std::size_t>(k1); i < strokes.size(); ++i) n += strokes[i].t_start <= res.t_success;
    res.success_stroke = n;
  }
  return res;
}

double BareStepLoop(const AnchorTrialSpec& spec, long steps) {
  // The same scene driven by the same motor commands (the scene's input), and nothing else: no
  // energies, joint or contact work, contact events, diagnostics or outcome checks.
  Scene scene(spec, 0.0, 0.0, 0.0, btVector3(0, 0, -spec.robot.gravity));
  const model::ActuationProfile prof(spec.actuation, spec.point, spec.control.single_stroke, false);
  const double dt = spec.bullet.time_step, ramp = spec.bullet.motor_ramp;
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt, t1 = t + dt;
    const double w = prof.wing().RampedAngle(t1, ramp), l = prof.leg().RampedAngle(t1, ramp);
    const double wr = (w - prof.wing().RampedAngle(t, ramp)) / dt, lr = (l - prof.leg().RampedAngle(t, ramp)) / dt;
    scene.DriveMotors({0.0, w, w, l}, {0.0, wr, wr, lr}, dt);
    scene.Step(dt);
  }
  return scene.part(kBody).getCenterOfMassPosition().z();
}

SceneProbe ProbeRest(const AnchorTrialSpec& spec, double wing_angle, double duration) {
  Scene scene(spec, wing_angle, 0.0, 0.0, btVector3(0, 0, -spec.robot.gravity));
  const double dt = spec.bullet.time_step;
  const btVector3 p0 = scene.part(kBody).getCenterOfMassPosition();
  SceneProbe out;
  const std::array<double, kParts> hold{0.0, wing_angle, wing_angle, 0.0};
  for (long k = 0; k < static_cast<long>(std::round(duration / dt)); ++k) {
    scene.DriveMotors(hold, {0.0, 0.0, 0.0, 0.0}, dt);
    scene.Step(dt);
    out.max_drift = std::max(out.max_drift, (scene.part(kBody).getCenterOfMassPosition() - p0).length());
    for (int i : {kLeftWing, kRightWing}) {
      out.max_penetration = std::max(out.max_penetration, spec.bullet.tip_radius - scene.ContactCentre(i).z());
    }
  }
  return out;
}

SceneProbe ProbeDrop(const AnchorTrialSpec& spec, double wing_angle, double height, double duration) {
  Scene scene(spec, wing_angle, 0.0, height, btVector3(0, 0, -spec.robot.gravity));
  const double dt = spec.bullet.time_step;
  SceneProbe out;
  const std::array<double, kParts> hold{0.0, wing_angle, wing_angle, 0.0};
  bool landed = false;
  double v_impact = 0, v_up = 0, z_low = std::numeric_limits<double>::infinity();
  auto com_vz = [&] { return scene.CoMVelocity().z(); };
  for (long k = 0; k < static_cast<long>(std::round(duration / dt)); ++k) {
    scene.DriveMotors(hold, {0.0, 0.0, 0.0, 0.0}, dt);
    const double vz_before = com_vz();
    scene.Step(dt);
    const auto t = scene.Touching();
    if (!landed && (t[kLeftWing] || t[kRightWing])) {
      landed = true;
      v_impact = -vz_before;
    }
    if (landed) {
      // Rebound: the CoM's largest upward speed after touch-down (as a fraction of the impact
      // speed, an effective restitution) and its rise above its lowest point.
      v_up = std::max(v_up, com_vz());
      z_low = std::min(z_low, scene.CoM().z());
      out.max_rebound = std::max(out.max_rebound, scene.CoM().z() - z_low);
    }
    for (int i : {kLeftWing, kRightWing}) {
      out.max_penetration = std::max(out.max_penetration, spec.bullet.tip_radius - scene.ContactCentre(i).z());
    }
  }
  out.restitution = v_impact > 0 ? v_up / v_impact : 0.0;
  return out;
}

SlopeProbe ProbeIncline(const AnchorTrialSpec& spec, double wing_angle, double incline, double duration) {
  // Tilting gravity by `incline` about y is the same as tilting the ground the other way.
  const double g = spec.robot.gravity;
  Scene scene(spec, wing_angle, 0.0, 0.0, btVector3(g * std::sin(incline), 0, -g * std::cos(incline)));
  const double dt = spec.bullet.time_step;
  const std::array<double, kParts> hold{0.0, wing_angle, wing_angle, 0.0};
  const double x0 = scene.CoM().x();
  const long n = static_cast<long>(std::round(duration / dt));
  // Acceleration from the CoM velocity between 20% and 100% of the run (after the contact has
  // settled); displacement of the CoM over the whole run.
  const long k_from = n / 5;
  double v_from = 0, t_from = 0;
  auto com_vx = [&] { return scene.CoMVelocity().x(); };
  for (long k = 0; k < n; ++k) {
    scene.DriveMotors(hold, {0.0, 0.0, 0.0, 0.0}, dt);
    scene.Step(dt);
    if (k + 1 == k_from) {
      v_from = com_vx();
      t_from = static_cast<double>(k + 1) * dt;
    }
  }
  SlopeProbe out;
  out.displacement = scene.CoM().x() - x0;
  out.acceleration = (com_vx() - v_from) / (static_cast<double>(n) * dt - t_from);
  return out;
}

}  // namespace selfright::anchor
