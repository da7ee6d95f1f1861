// The Bullet anchor's scene and step: planar rigid bodies, hinge motors, contact manifolds, and
// the work of the joints and of the ground from Bullet's own impulses. Decisions and measured
// settings are in docs/anchor.md.
#include "bullet_engine.h"

#include <BulletDynamics/MLCPSolvers/btMLCPSolver.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "coulomb_bounds.h"
#include "model/actuation.h"
#include "model/engines.h"
#include "model/frames.h"
#include "multibody_engine.h"
#include "scene_parts.h"

namespace selfright::bullet_anchor {

namespace {

using namespace anchor::anchor_names;  // kBody, ..., kParts, kTouchDistance

/// Rotation about +y of a body (clockwise as drawn, frames.h), from its basis.
double AngleOf(const btRigidBody& b) {
  const btVector3 x = b.getWorldTransform().getBasis().getColumn(0);
  return std::atan2(-x.z(), x.x());
}

/// Continuous (unwrapped) angle from a wrapped reading and the previous unwrapped value.
double Unwrap(double wrapped, double previous) {
  return previous + model::WrapToPi(wrapped - previous);
}

/// An MLCP solver that honours a compliant contact (setContactStiffnessAndDamping): Bullet's
/// sequential-impulse setup turns a contact's spring k and damper c into the row's CFM
/// 1 / (dt (dt k + c)) and ERP dt k / (dt k + c), the implicit spring-damper, but btMLCPSolver
/// puts only the global CFM on its matrix's diagonal, so the row would be rigid. The row's own CFM
/// is added here (rigid rows are left as they are), so both solvers rest a tip as deep as F / k.
template <class Base>
class CompliantRows : public Base {
 public:
  using Base::Base;

 protected:
  void createMLCPFast(const btContactSolverInfo& info) override {
    Base::createMLCPFast(info);
    AddRowCompliance(info);
  }
  void createMLCP(const btContactSolverInfo& info) override {
    Base::createMLCP(info);
    AddRowCompliance(info);
  }

 private:
  void AddRowCompliance(const btContactSolverInfo& info) {
    const auto& normals = this->m_tmpSolverContactConstraintPool;
    if (normals.size() == 0) return;
    const btSolverConstraint* first = &normals[0];
    const btSolverConstraint* end = first + normals.size();
    const std::less<const btSolverConstraint*> before;
    for (int i = 0; i < this->m_allConstraintPtrArray.size(); ++i) {
      const btSolverConstraint* c = this->m_allConstraintPtrArray[i];
      if (before(c, first) || !before(c, end) || c->m_jacDiagABInv == 0) continue;  // not a normal
      const auto* cp = static_cast<const btManifoldPoint*>(c->m_originalContactPoint);
      if (cp == nullptr || !(cp->m_contactPointFlags & BT_CONTACT_FLAG_CONTACT_STIFFNESS_DAMPING))
        continue;
      const btScalar extra = c->m_cfm / c->m_jacDiagABInv - info.m_globalCfm / info.m_timeStep;
      if (extra > 0) this->m_A.setElem(i, i, this->m_A(i, i) + extra);
    }
  }
};

/// btMLCPSolver (compliant rows honoured) whose friction bounds are made Coulomb-consistent with
/// the solution's own normal impulses (CoulombBounds).
class CoulombMlcpSolver : public CompliantRows<btMLCPSolver> {
 public:
  CoulombMlcpSolver(btMLCPSolverInterface* lcp, bool warm_bounds)
      : CompliantRows<btMLCPSolver>(lcp), bounds_(warm_bounds) {}
  const CoulombBounds& bounds() const { return bounds_; }

 protected:
  bool solveMLCP(const btContactSolverInfo& info) override {
    if (m_A.rows() == 0) return true;
    // The previous step's impulses (Bullet's warm start, scaled by its warmstarting factor 0.85;
    // only a first guess, the fixed point settles the bounds).
    const btVectorXu warm = m_x;
    if (!btMLCPSolver::solveMLCP(info)) return false;
    return bounds_.Settle(*m_solver, m_A, m_b, m_x, m_lo, m_hi, m_limitDependencies,
                          info.m_numIterations, warm);
  }

 private:
  CoulombBounds bounds_;
};

/// The step's constraint solver: the iterative sequential-impulse solver or the direct MLCP
/// (btMLCPSolver, which falls back to sequential impulse on a step whose LCP fails; counted).
using RigidSolverBox = SolverBox<btConstraintSolver, btSequentialImpulseConstraintSolver,
                                 CompliantRows<btMLCPSolver>, CoulombMlcpSolver>;

/// One robot in one world. Everything lives here so a trial owns a fresh world.
class Scene {
 public:
  Scene(const anchor::AnchorTrialSpec& spec, const bullet_anchor::BulletSettings& bullet,
        double wing_angle, double leg_angle, double lift, const btVector3& gravity)
      : spec_(spec),
        bullet_(bullet),
        dispatcher_(&config_),
        solver_(bullet),
        world_(&dispatcher_, &broadphase_, solver_.solver.get(), &config_),
        ground_(bullet.ground_margin),
        leg_(anchor::AnchorLegOf(spec.robot, spec.anchor)),
        shapes_(spec.anchor.tip_radius, spec.robot.wing_length, spec.robot.leg_length - leg_.com),
        contact_(anchor::AnchorContactSpring(spec.robot, spec.anchor)) {
    const auto& bs = bullet;
    world_.setGravity(gravity);
    ConfigureSolverInfo(world_.getSolverInfo(), bs);
    world_.addRigidBody(ground_.body.get(), kGroundGroup, kRobotGroup);

    // Parts. Body and leg: spheres of radius a carrying the point masses M and m. Wings: thin
    // uniform rods of mass m_w from B to a sphere of radius a at the tip, the body frame at the
    // rod's middle (x along B -> tip for the right wing, tip -> B for the left), I = m_w R^2 / 12.
    // A wing whose mass sat in its tip sphere would have an inertia ~1e-9 kg m^2: its effective
    // mass at the hinge (I / R^2) would be 1e-7 of the body's and the solver could not lift the
    // body through it (the hinges stretch by millimetres and the ERP correction then adds energy).
    // The leg's frame is at its centre of mass, leg_.com from B (its sphere r from B: at the
    // frame when the link is massless, as in the template).
    const double a = spec.anchor.tip_radius, R = spec.robot.wing_length, r = leg_.com;
    const double z_B = a + R * std::sin(wing_angle) + lift;
    const btVector3 pB(0, 0, z_B);
    masses_ = {spec.robot.body_mass, spec.anchor.wing_mass, spec.anchor.wing_mass, leg_.mass};
    // Frames (frames.h): right wing rotated by +theta_W, left by -theta_W, leg by theta_L.
    const std::array<double, kParts> angle{0.0, -wing_angle, wing_angle, leg_angle};
    const std::array<btVector3, kParts> pos{
        pB, pB + btVector3(-0.5 * R * std::cos(wing_angle), 0, -0.5 * R * std::sin(wing_angle)),
        pB + btVector3(0.5 * R * std::cos(wing_angle), 0, -0.5 * R * std::sin(wing_angle)),
        pB + btVector3(r * std::sin(leg_angle), 0, r * std::cos(leg_angle))};
    for (int i = 0; i < kParts; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      btVector3 inertia(0, 0, 0);
      btCollisionShape* shape = shapes_.of(i);
      if (i == kLeftWing || i == kRightWing) {
        const double I = masses_[ui] * R * R / 12.0;
        inertia = btVector3(I, I, I);
      } else if (i == kBody) {
        const double I = anchor::AnchorBodyInertia(spec.robot, spec.anchor);
        inertia = btVector3(I, I, I);
      } else if (spec.anchor.leg_link_mass > 0) {
        inertia = btVector3(leg_.inertia, leg_.inertia, leg_.inertia);
      } else {
        shape->calculateLocalInertia(masses_[ui], inertia);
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
      if (contact_.stiffness > 0)
        body->setContactStiffnessAndDamping(contact_.stiffness, contact_.damping);
      world_.addRigidBody(body.get(), kRobotGroup, kGroundGroup);
      parts_[static_cast<std::size_t>(i)] = std::move(body);
    }
    // A compliant contact's spring and damper are the robot part's alone: Bullet puts the two
    // bodies' stiffnesses in series and adds their dampings, so the ground is made infinitely
    // stiff and undamped (its defaults would add 0.1 N s/m).
    if (contact_.stiffness > 0) ground_.body->setContactStiffnessAndDamping(BT_LARGE_FLOAT, 0.0);
    AddHinges(R, r);
    for (int i = 0; i < kParts; ++i)
      unwrapped_[static_cast<std::size_t>(i)] = angle[static_cast<std::size_t>(i)];
  }

  /// Hinges at B, axis y, joining each wing (its frame at the rod's middle, R long) and the leg
  /// (its frame r from B) to the body; pivots in each part's frame.
  void AddHinges(double R, double r) {
    const std::array<btVector3, kParts> pivot{btVector3(0, 0, 0), btVector3(0.5 * R, 0, 0),
                                              btVector3(-0.5 * R, 0, 0), btVector3(0, 0, -r)};
    btVector3 axis(0, 1, 0);
    for (int j = 1; j < kParts; ++j) {
      auto h = std::make_unique<btHingeConstraint>(
          *parts_[kBody], *parts_[static_cast<std::size_t>(j)], btVector3(0, 0, 0),
          pivot[static_cast<std::size_t>(j)], axis, axis);
      h->setJointFeedback(&feedback_[static_cast<std::size_t>(j)]);
      world_.addConstraint(h.get(), true);
      hinges_[static_cast<std::size_t>(j)] = std::move(h);
    }
  }

  ~Scene() {
    for (int j = 1; j < kParts; ++j)
      world_.removeConstraint(hinges_[static_cast<std::size_t>(j)].get());
    for (int i = 0; i < kParts; ++i)
      world_.removeRigidBody(parts_[static_cast<std::size_t>(i)].get());
    world_.removeRigidBody(ground_.body.get());
  }

  btRigidBody& part(int i) { return *parts_[static_cast<std::size_t>(i)]; }
  const RigidSolverBox& solver() const { return solver_; }
  LandingSteps& landings() { return landings_; }
  const LandingSteps& landings() const { return landings_; }
  double mass(int i) const { return masses_[static_cast<std::size_t>(i)]; }
  double BodyRoll() const { return unwrapped_[kBody]; }
  /// Centre of the contact sphere of part i (wing tips at the rod's far end).
  btVector3 ContactCentre(int i) const {
    const btRigidBody& b = *parts_[static_cast<std::size_t>(i)];
    if (i == kLeg && spec_.anchor.leg_link_mass > 0)
      return b.getWorldTransform() * btVector3(0, 0, spec_.robot.leg_length - leg_.com);
    if (i != kLeftWing && i != kRightWing) return b.getCenterOfMassPosition();
    const double half = 0.5 * spec_.robot.wing_length * (i == kLeftWing ? -1.0 : 1.0);
    return b.getWorldTransform() * btVector3(half, 0, 0);
  }

  /// Velocity of the centre of part i's contact sphere.
  btVector3 ContactVelocity(int i) const {
    const btRigidBody& b = *parts_[static_cast<std::size_t>(i)];
    return b.getVelocityInLocalPoint(ContactCentre(i) - b.getCenterOfMassPosition());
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
  void DriveMotors(const std::array<double, kParts>& q_next, const std::array<double, kParts>& rate,
                   double dt) {
    const double cap = bullet_.motor_torque_cap * dt, gain = bullet_.motor_position_gain;
    for (int j = 1; j < kParts; ++j) {
      const auto uj = static_cast<std::size_t>(j);
      // Error against the reference at the end of the step, less what the reference rate covers.
      const double err = q_next[uj] - (JointAngle(j) + rate[uj] * dt);
      const double rel_rate = RelSign(j) * (rate[uj] + gain * err / dt);
      // btHingeConstraint drives (omega_A - omega_B) . axis to the target: the opposite sign of
      // our part-minus-body rate (checked by the tracking test).
      hinges_[static_cast<std::size_t>(j)]->enableAngularMotor(
          !(IsWing(j) && anchor::HasWingSpring(spec_.anchor)), -rel_rate, cap);
    }
  }

  static bool IsWing(int j) { return j == kLeftWing || j == kRightWing; }
  /// Joint rate of joint j in the template's convention, rad/s.
  double JointRate(int j) const {
    return RelSign(j) * (parts_[static_cast<std::size_t>(j)]->getAngularVelocity().y() -
                         parts_[kBody]->getAngularVelocity().y());
  }
  /// With wing springs: each wing's spring torque for the next (sub)step toward the motor at
  /// `ref` moving at `rate`, applied to wing and body (equal and opposite, about y); returns the
  /// torques (template convention; 0 for the rigidly driven joints).
  std::array<double, kParts> ApplyWingSprings(const std::array<double, kParts>& ref,
                                              const std::array<double, kParts>& rate) {
    std::array<double, kParts> tau{};
    if (!anchor::HasWingSpring(spec_.anchor)) return tau;
    for (const int j : {kLeftWing, kRightWing}) {
      const auto u = static_cast<std::size_t>(j);
      tau[u] = anchor::WingSpringTorque(spec_.anchor, ref[u], rate[u], JointAngle(j), JointRate(j));
      const btVector3 t(0, RelSign(j) * tau[u], 0);
      parts_[u]->applyTorque(t);
      parts_[kBody]->applyTorque(-t);
    }
    return tau;
  }

  /// One Bullet step of length dt (the step, or a substep of it).
  void Step(double dt) {
    landings_.BeforeBulletStep(dispatcher_, dt);
    world_.stepSimulation(dt, 0, dt);
    for (int i = 0; i < kParts; ++i) {
      unwrapped_[static_cast<std::size_t>(i)] = Unwrap(
          AngleOf(*parts_[static_cast<std::size_t>(i)]), unwrapped_[static_cast<std::size_t>(i)]);
    }
  }

  double Kinetic() const {
    double k = 0;
    for (int i = 0; i < kParts; ++i) {
      const btRigidBody& b = *parts_[static_cast<std::size_t>(i)];
      const double w = b.getAngularVelocity().y();
      const double I = 1.0 / std::max(b.getInvInertiaDiagLocal().y(), 1e-300);
      k += 0.5 * masses_[static_cast<std::size_t>(i)] * b.getLinearVelocity().length2() +
           0.5 * I * w * w;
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
  btVector3 CoM() const {
    return MassWeighted([](const btRigidBody& b) { return b.getCenterOfMassPosition(); });
  }
  btVector3 CoMVelocity() const {
    return MassWeighted([](const btRigidBody& b) { return b.getLinearVelocity(); });
  }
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
  double JointPower(int j, const std::array<btVector3, kParts>& v0,
                    const std::array<btVector3, kParts>& w0) const {
    const btJointFeedback& f = feedback_[static_cast<std::size_t>(j)];
    const btRigidBody& A = *parts_[kBody];
    const btRigidBody& B = *parts_[static_cast<std::size_t>(j)];
    const btVector3 vA = 0.5 * (v0[kBody] + A.getLinearVelocity()),
                    wA = 0.5 * (w0[kBody] + A.getAngularVelocity());
    const btVector3 vB = 0.5 * (v0[static_cast<std::size_t>(j)] + B.getLinearVelocity());
    const btVector3 wB = 0.5 * (w0[static_cast<std::size_t>(j)] + B.getAngularVelocity());
    return f.m_appliedForceBodyA.dot(vA) + f.m_appliedTorqueBodyA.dot(wA) +
           f.m_appliedForceBodyB.dot(vB) + f.m_appliedTorqueBodyB.dot(wB);
  }
  /// Work of the ground's impulses on the robot over the last step: each manifold point's normal
  /// and friction impulses times the mean (pre/post) velocity of the robot point it acts on.
  GroundWorkParts GroundWork(const std::array<btVector3, kParts>& v0,
                             const std::array<btVector3, kParts>& w0) {
    GroundWorkParts work;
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
          work += ContactPointWork(m->getContactPoint(c), is_a, b.getCenterOfMassPosition(), v0[ui],
                                   w0[ui], b.getLinearVelocity(), b.getAngularVelocity());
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
        if (m->getContactPoint(c).getDistance() > kTouchDistance) continue;
        for (int i = 0; i < kParts; ++i) {
          const btCollisionObject* o = parts_[static_cast<std::size_t>(i)].get();
          if (m->getBody0() == o || m->getBody1() == o) t[static_cast<std::size_t>(i)] = true;
        }
      }
    }
    return t;
  }

 private:
  const anchor::AnchorTrialSpec& spec_;
  const bullet_anchor::BulletSettings& bullet_;
  btDefaultCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  RigidSolverBox solver_;
  btDiscreteDynamicsWorld world_;
  GroundPlane ground_;
  anchor::AnchorLeg leg_;
  PartShapes shapes_;
  anchor::ContactSpring contact_;
  std::array<double, kParts> masses_{};
  std::array<std::unique_ptr<btDefaultMotionState>, kParts> motion_;
  std::array<std::unique_ptr<btRigidBody>, kParts> parts_;
  std::array<std::unique_ptr<btHingeConstraint>, kParts> hinges_;
  std::array<btJointFeedback, kParts> feedback_{};
  std::array<double, kParts> unwrapped_{};
  LandingSteps landings_;
};

/// The protocol's view of a Scene: drive, step, and what it measures after each step.
class BulletEngine final : public anchor::AnchorEngine {
 public:
  BulletEngine(const anchor::AnchorTrialSpec& spec, const bullet_anchor::BulletSettings& bullet,
               const anchor::AnchorPose& pose, anchor::PlanarVector gravity)
      : spec_(spec),
        bullet_(bullet),
        scene_(spec_, bullet_, pose.wing_angle, pose.leg_angle, pose.lift,
               btVector3(gravity.x, 0, gravity.z)) {
    Observe();
  }

  double time_step() const override { return bullet_.time_step; }

  void Drive(const anchor::AnchorDrive& d) override { drive_ = d; }

  /// One protocol step: whole, or in `impact_substeps` equal substeps where a part lands in it
  /// (ImpactSubsteps). The motor rate over each substep is the reference's mean rate, its target
  /// the reference interpolated linearly to the substep's end (the reference at t1 at the last).
  void Step() override {
    const double dt = bullet_.time_step;
    std::array<ContactApproach, kParts> approach;
    for (int i = 0; i < kParts; ++i) {
      const auto u = static_cast<std::size_t>(i);
      approach[u] = {obs_.contact_centre[u].z - spec_.anchor.tip_radius,
                     scene_.ContactVelocity(i).z(), obs_.touching[u]};
    }
    const int n =
        scene_.landings().Split(approach, dt, spec_.robot.gravity, bullet_.impact_substeps);
    const double h = dt / n;
    work_ = {};
    for (int s = 1; s <= n; ++s) {
      scene_.DriveMotors(SubstepTarget(drive_, s, n), drive_.mean_rate, h);
      // Wing springs pull toward the motor where it is at the substep's start.
      const std::array<double, kParts> tau =
          scene_.ApplyWingSprings(SubstepTarget(drive_, s - 1, n), drive_.mean_rate);
      std::array<btVector3, kParts> v0, w0;
      std::array<double, kParts> rate0{};
      for (int i = 0; i < kParts; ++i) {
        v0[static_cast<std::size_t>(i)] = scene_.part(i).getLinearVelocity();
        w0[static_cast<std::size_t>(i)] = scene_.part(i).getAngularVelocity();
        if (i != kBody) rate0[static_cast<std::size_t>(i)] = scene_.JointRate(i);
      }
      scene_.Step(h);
      for (int j = 1; j < kParts; ++j) {
        const auto u = static_cast<std::size_t>(j);
        // The hinge's own forces, and a spring's constant torque, both at the substep's mean
        // velocities.
        work_.joint[u] +=
            (scene_.JointPower(j, v0, w0) + tau[u] * 0.5 * (rate0[u] + scene_.JointRate(j))) * h;
      }
      const GroundWorkParts g = scene_.GroundWork(v0, w0);  // from the contact impulses themselves
      work_.ground += g.total;
      work_.ground_normal += g.normal;
      work_.ground_normal_impulse += g.normal_impulse;
    }
    Observe();
  }

  const anchor::AnchorObservation& observation() const override { return obs_; }
  const anchor::AnchorStepWork& last_work() const override { return work_; }
  void AddDiagnostics(model::AnchorDiagnostics& d) const override {
    scene_.solver().AddDiagnostics(d);
    d.impact_steps = scene_.landings().split();
  }

 private:
  void Observe() {
    const std::array<bool, kParts> touching = scene_.Touching();
    double out_of_plane = 0;
    for (int i = 0; i < kParts; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const btVector3 p = scene_.ContactCentre(i), v = scene_.part(i).getLinearVelocity();
      obs_.contact_centre[u] = {p.x(), p.z()};
      obs_.velocity[u] = {v.x(), v.z()};
      obs_.touching[u] = touching[u];
      out_of_plane = std::max(out_of_plane, std::abs(scene_.part(i).getCenterOfMassPosition().y()));
      if (i != kBody) obs_.joint_angle[u] = scene_.JointAngle(i);
    }
    const btVector3 b = scene_.part(kBody).getCenterOfMassPosition(), c = scene_.CoM(),
                    cv = scene_.CoMVelocity();
    obs_.body = {b.x(), b.z()};
    obs_.com = {c.x(), c.z()};
    obs_.com_velocity = {cv.x(), cv.z()};
    obs_.body_roll = scene_.BodyRoll();
    obs_.kinetic = scene_.Kinetic();
    obs_.potential = scene_.Potential();
    obs_.out_of_plane = out_of_plane;
  }

  anchor::AnchorTrialSpec spec_;
  bullet_anchor::BulletSettings bullet_;
  Scene scene_;
  anchor::AnchorObservation obs_;
  anchor::AnchorStepWork work_;
  anchor::AnchorDrive drive_;
};

}  // namespace

anchor::AnchorEngineFactory BulletFactory(const anchor::AnchorTrialSpec& spec,
                                          const bullet_anchor::BulletSettings& bullet) {
  if (bullet.coordinates == bullet_anchor::BulletCoordinates::kReduced)
    return MultiBodyFactory(spec, bullet);
  return [spec, bullet](const anchor::AnchorPose& pose,
                        anchor::PlanarVector gravity) -> std::unique_ptr<anchor::AnchorEngine> {
    return std::make_unique<BulletEngine>(spec, bullet, pose, gravity);
  };
}

model::TrialResult RunBulletTrial(const experiment::ExperimentSpec& e,
                                  const model::TrialPoint& point,
                                  std::vector<model::TrajectorySample>* trajectory,
                                  double sample_interval) {
  const anchor::AnchorTrialSpec spec = anchor::MakeAnchorTrialSpec(e, point);
  return anchor::RunAnchorTrial(spec, model::EngineName(model::Engine::kBullet),
                                BulletFactory(spec, e.bullet), trajectory, sample_interval);
}

}  // namespace selfright::bullet_anchor
