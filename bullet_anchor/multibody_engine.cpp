// The Bullet anchor in reduced coordinates: the "2-D" robot as one
// btMultiBody (Featherstone's articulated-body algorithm) whose hinges are exact, so the step's
// solve has only the contacts and the drives. Same parts, masses, contact spheres, ground and
// drives as the maximal-coordinate scene (bullet_engine.cpp); docs/anchor.md has the measurements.
#include "multibody_engine.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <BulletDynamics/Featherstone/btMultiBodyMLCPConstraintSolver.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "coulomb_bounds.h"
#include "scene_parts.h"

namespace selfright::bullet_anchor {

namespace {

using namespace anchor::anchor_names;  // kBody, ..., kParts, kTouchDistance

/// The multibody's links: two massless slides carry the body hinge (the planar base), then the
/// three driven hinges. Part i of the protocol is link kLinkOf[i].
enum Link : int {
  kSlideX = 0,
  kSlideZ = 1,
  kBodyLink = 2,
  kLeftLink = 3,
  kRightLink = 4,
  kLegLink = 5,
  kLinks = 6
};
constexpr std::array<int, kParts> kLinkOf{kBodyLink, kLeftLink, kRightLink, kLegLink};

/// A joint speed or a contact impulse no trial of this robot comes near: Bullet's own caps on
/// multibody coordinates (100 rad/s) and impulses (1000 N s) are lifted to these, so they never
/// bind.
constexpr double kNoSpeedCap = 1e6, kNoImpulseCap = 1e6;

/// Rotation about +y of a link (clockwise as drawn, frames.h), from its x axis in the world.
double AngleOf(const btMultiBody& mb, int link) {
  const btVector3 x = mb.localDirToWorld(link, btVector3(1, 0, 0));
  return std::atan2(-x.z(), x.x());
}

/// btMultiBodyMLCPConstraintSolver whose friction bounds are made Coulomb-consistent with its own
/// normal impulses (CoulombBounds), as mlcp_coulomb does for the maximal-coordinate scene. Every
/// row of this scene is a multibody row (the ground is static), so only the multibody MLCP is
/// settled.
class CoulombMultiBodyMlcpSolver : public btMultiBodyMLCPConstraintSolver {
 public:
  CoulombMultiBodyMlcpSolver(btMLCPSolverInterface* lcp, bool warm_bounds)
      : btMultiBodyMLCPConstraintSolver(lcp), bounds_(warm_bounds) {}
  const CoulombBounds& bounds() const { return bounds_; }

 protected:
  bool solveMLCP(const btContactSolverInfo& info) override {
    if (m_multiBodyA.rows() == 0) return btMultiBodyMLCPConstraintSolver::solveMLCP(info);
    // The previous step's normal impulses, as the maximal scene's fixed point starts from. Bullet
    // does not warm-start multibody contacts (btMultiBodyConstraintSolver leaves them at 0, "it
    // has issues gaining energy"), so they are read from the contact points, where it writes each
    // step's impulses back, scaled by the warm-starting factor as Bullet's rigid warm start is.
    const int n = m_multiBodyA.rows();
    btVectorXu warm;
    warm.resize(n);
    for (int i = 0; i < n; ++i) warm[i] = 0;
    for (int i = 0; i < n; ++i) {
      const int normal = m_multiBodyLimitDependencies[i];
      if (normal < 0) continue;  // only a friction row's normal is read
      const auto* point = static_cast<const btManifoldPoint*>(
          m_multiBodyAllConstraintPtrArray[normal]->m_originalContactPoint);
      if (point != nullptr) warm[normal] = point->m_appliedImpulse * info.m_warmstartingFactor;
    }
    if (!btMultiBodyMLCPConstraintSolver::solveMLCP(info)) return false;
    return bounds_.Settle(*m_solver, m_multiBodyA, m_multiBodyB, m_multiBodyX, m_multiBodyLo,
                          m_multiBodyHi, m_multiBodyLimitDependencies, info.m_numIterations, warm);
  }

 private:
  CoulombBounds bounds_;
};

/// The step's solver for the multibody: Bullet's iterative multibody solver, its MLCP, or the
/// Coulomb-consistent MLCP.
using MultiBodySolverBox = SolverBox<btMultiBodyConstraintSolver, btMultiBodyConstraintSolver,
                                     btMultiBodyMLCPConstraintSolver, CoulombMultiBodyMlcpSolver>;

class MultiBodyEngine final : public anchor::AnchorEngine {
 public:
  MultiBodyEngine(const anchor::AnchorTrialSpec& spec, const bullet_anchor::BulletSettings& bullet,
                  const anchor::AnchorPose& pose, anchor::PlanarVector gravity)
      : spec_(spec),
        bullet_(bullet),
        dispatcher_(&config_),
        solver_(bullet_),
        world_(&dispatcher_, &broadphase_, solver_.solver.get(), &config_),
        ground_(bullet_.ground_margin),
        shapes_(spec_.anchor.tip_radius, spec_.robot.wing_length) {
    world_.setGravity(btVector3(gravity.x, 0, gravity.z));
    ConfigureSolverInfo(world_.getSolverInfo(), bullet_);
    world_.addRigidBody(ground_.body.get(), kGroundGroup, kRobotGroup);

    BuildMultiBody(pose);
    world_.addMultiBody(mb_.get(), kRobotGroup, kGroundGroup);
    AddCollidersAndMotors();
    roll_ = AngleOf(*mb_, kBodyLink);
    Observe();
  }

  ~MultiBodyEngine() override {
    for (int j = 1; j < kParts; ++j)
      world_.removeMultiBodyConstraint(motors_[static_cast<std::size_t>(j)].get());
    for (int i = 0; i < kParts; ++i)
      world_.removeCollisionObject(colliders_[static_cast<std::size_t>(i)].get());
    world_.removeMultiBody(mb_.get());
    world_.removeRigidBody(ground_.body.get());
  }

  double time_step() const override { return bullet_.time_step; }

  void Drive(const anchor::AnchorDrive& d) override { drive_ = d; }

  /// One protocol step, whole or in `impact_substeps` substeps where a part lands in it, as in the
  /// maximal scene (ImpactSubsteps): each substep's motor rate is the reference's mean rate plus
  /// `motor_position_gain` of the position error against the reference interpolated linearly to
  /// the substep's end.
  void Step() override {
    const double dt = bullet_.time_step, gain = bullet_.motor_position_gain;
    std::array<ContactApproach, kParts> approach;
    for (int i = 0; i < kParts; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const btVector3 arm = ContactCentre(i) - CentreOfMass(i);
      const double vz = v1_[u].z() + btVector3(0, w1_[u], 0).cross(arm).z();
      approach[u] = {obs_.contact_centre[u].z - spec_.anchor.tip_radius, vz, obs_.touching[u]};
    }
    const int n = landings_.Split(approach, dt, spec_.robot.gravity, bullet_.impact_substeps);
    const double h = dt / n;
    work_ = {};
    for (int s = 1; s <= n; ++s) {
      const std::array<double, kParts> target = SubstepTarget(drive_, s, n);
      for (int j = 1; j < kParts; ++j) {
        const auto uj = static_cast<std::size_t>(j);
        const double err = target[uj] - (JointAngle(j) + drive_.mean_rate[uj] * h);
        motors_[uj]->setVelocityTarget(Sign(j) * (drive_.mean_rate[uj] + gain * err / h), 1.0);
        motors_[uj]->setMaxAppliedImpulse(bullet_.motor_torque_cap * h);
      }
      std::array<double, kLinks> qd0{};
      for (int l = 0; l < kLinks; ++l) qd0[static_cast<std::size_t>(l)] = mb_->getJointVel(l);
      v0_ = v1_;  // the velocities at the substep's start: the state has not moved since
      w0_ = w1_;
      landings_.BeforeBulletStep(dispatcher_, h);
      world_.stepSimulation(h, 0, h);
      LinkVelocities(v1_, w1_);  // the substep's end, which the work needs
      for (int j = 1; j < kParts; ++j) {
        const int l = kLinkOf[static_cast<std::size_t>(j)];
        // A generalized impulse on the joint times its mean rate over the substep.
        work_.joint[static_cast<std::size_t>(j)] +=
            motors_[static_cast<std::size_t>(j)]->getAppliedImpulse(0) * 0.5 *
            (qd0[static_cast<std::size_t>(l)] + mb_->getJointVel(l));
      }
      const GroundWorkParts g = GroundWork();
      work_.ground += g.total;
      work_.ground_normal += g.normal;
      work_.ground_normal_impulse += g.normal_impulse;
    }
    const double wrapped = AngleOf(*mb_, kBodyLink);
    roll_ += model::WrapToPi(wrapped - roll_);
    Observe();
  }

  const anchor::AnchorObservation& observation() const override { return obs_; }
  const anchor::AnchorStepWork& last_work() const override { return work_; }
  void AddDiagnostics(model::AnchorDiagnostics& d) const override {
    solver_.AddDiagnostics(d);
    d.impact_steps = landings_.split();
  }

 private:
  /// The robot as one btMultiBody: a fixed base, x and z slides, the body's roll, and the wings
  /// and the leg as revolute links, set to the pose.
  void BuildMultiBody(const anchor::AnchorPose& pose) {
    const double a = spec_.anchor.tip_radius, R = spec_.robot.wing_length,
                 r = spec_.robot.leg_length;
    masses_ = {spec_.robot.body_mass, spec_.anchor.wing_mass, spec_.anchor.wing_mass,
               spec_.robot.leg_mass};
    const double I_wing = spec_.anchor.wing_mass * R * R / 12.0;
    const auto sphere_inertia = [a](double m) {
      const double I = 0.4 * m * a * a;
      return btVector3(I, I, I);
    };
    const double I_body = anchor::AnchorBodyInertia(spec_.robot, spec_.anchor);
    inertia_ = {I_body, I_wing, I_wing, sphere_inertia(masses_[kLeg]).y()};
    const btVector3 zero(0, 0, 0), y(0, 1, 0);
    const btQuaternion id = btQuaternion::getIdentity();
    mb_ = std::make_unique<btMultiBody>(kLinks, 0.0, zero, /*fixedBase=*/true, /*canSleep=*/false);
    mb_->setupPrismatic(kSlideX, 0.0, zero, -1, id, btVector3(1, 0, 0), zero, zero, true);
    mb_->setupPrismatic(kSlideZ, 0.0, zero, kSlideX, id, btVector3(0, 0, 1), zero, zero, true);
    mb_->setupRevolute(kBodyLink, masses_[kBody], btVector3(I_body, I_body, I_body), kSlideZ, id, y,
                       zero, zero, true);
    // Wing frames at the rod's middle (x along B -> tip for the right wing, tip -> B for the left).
    mb_->setupRevolute(kLeftLink, masses_[kLeftWing], btVector3(I_wing, I_wing, I_wing), kBodyLink,
                       id, y, zero, btVector3(-0.5 * R, 0, 0), true);
    mb_->setupRevolute(kRightLink, masses_[kRightWing], btVector3(I_wing, I_wing, I_wing),
                       kBodyLink, id, y, zero, btVector3(0.5 * R, 0, 0), true);
    mb_->setupRevolute(kLegLink, masses_[kLeg], sphere_inertia(masses_[kLeg]), kBodyLink, id, y,
                       zero, btVector3(0, 0, r), true);
    mb_->finalizeMultiDof();
    mb_->setBaseWorldTransform(btTransform::getIdentity());
    mb_->setLinearDamping(0);
    mb_->setAngularDamping(0);
    mb_->setUseGyroTerm(true);
    mb_->setCanSleep(false);
    mb_->setHasSelfCollision(false);
    mb_->setMaxCoordinateVelocity(kNoSpeedCap);
    mb_->setMaxAppliedImpulse(kNoImpulseCap);
    mb_->setJointPos(kSlideZ, a + R * std::sin(pose.wing_angle) + pose.lift);
    for (int j = 1; j < kParts; ++j) {
      const double angle = j == kLeg ? pose.leg_angle : pose.wing_angle;
      mb_->setJointPos(kLinkOf[static_cast<std::size_t>(j)], Sign(j) * angle);
    }
  }

  /// Each part's contact sphere (or rod) as a link collider, and a rate motor on each joint.
  void AddCollidersAndMotors() {
    for (int i = 0; i < kParts; ++i) {
      const int link = kLinkOf[static_cast<std::size_t>(i)];
      auto col = std::make_unique<btMultiBodyLinkCollider>(mb_.get(), link);
      col->setCollisionShape(shapes_.of(i));
      col->setFriction(spec_.robot.friction);
      col->setRestitution(0.0);
      col->setRollingFriction(0.0);
      col->setActivationState(DISABLE_DEACTIVATION);
      world_.addCollisionObject(col.get(), kRobotGroup, kGroundGroup);
      mb_->getLink(link).m_collider = col.get();
      colliders_[static_cast<std::size_t>(i)] = std::move(col);
    }
    btAlignedObjectArray<btQuaternion> w2l;
    btAlignedObjectArray<btVector3> origin;
    mb_->forwardKinematics(w2l, origin);
    mb_->updateCollisionObjectWorldTransforms(w2l, origin);

    for (int j = 1; j < kParts; ++j) {
      auto m = std::make_unique<btMultiBodyJointMotor>(
          mb_.get(), kLinkOf[static_cast<std::size_t>(j)], 0, 0.0,
          bullet_.motor_torque_cap * bullet_.time_step);
      m->setPositionTarget(0,
                           0);  // a pure rate drive: the position correction is in the rate (Drive)
      world_.addMultiBodyConstraint(m.get());
      motors_[static_cast<std::size_t>(j)] = std::move(m);
    }
  }

  /// Sign turning a template joint angle (or the body roll, clockwise positive) into the link's
  /// joint coordinate: a revolute link turns by +q about its +y axis, clockwise as drawn, and the
  /// left wing's template angle opens the other way (frames.h).
  static double Sign(int part) { return part == kLeftWing ? -1.0 : 1.0; }
  double JointAngle(int part) const {
    return Sign(part) * mb_->getJointPos(kLinkOf[static_cast<std::size_t>(part)]);
  }

  /// World velocity of each part's centre of mass and its angular velocity about y.
  void LinkVelocities(std::array<btVector3, kParts>& v, std::array<double, kParts>& w) const {
    btAlignedObjectArray<btVector3> omega, vel;
    omega.resize(kLinks + 1);
    vel.resize(kLinks + 1);
    mb_->compTreeLinkVelocities(&omega[0], &vel[0]);
    for (int i = 0; i < kParts; ++i) {
      const int l = kLinkOf[static_cast<std::size_t>(i)];
      v[static_cast<std::size_t>(i)] = mb_->localDirToWorld(l, vel[l + 1]);
      w[static_cast<std::size_t>(i)] = mb_->localDirToWorld(l, omega[l + 1]).y();
    }
  }
  btVector3 CentreOfMass(int part) const {
    return mb_->localPosToWorld(kLinkOf[static_cast<std::size_t>(part)], btVector3(0, 0, 0));
  }
  btVector3 ContactCentre(int part) const {
    const int l = kLinkOf[static_cast<std::size_t>(part)];
    if (part != kLeftWing && part != kRightWing) return CentreOfMass(part);
    const double half = 0.5 * spec_.robot.wing_length * (part == kLeftWing ? -1.0 : 1.0);
    return mb_->localPosToWorld(l, btVector3(half, 0, 0));
  }
  int PartOf(const btCollisionObject* o) const {
    for (int i = 0; i < kParts; ++i) {
      if (colliders_[static_cast<std::size_t>(i)].get() == o) return i;
    }
    return -1;
  }

  /// Work of the ground's impulses over the last step: each manifold point's normal and friction
  /// impulses times the mean (pre/post) velocity of the robot point it acts on.
  GroundWorkParts GroundWork() const {
    GroundWorkParts work;
    const int n = dispatcher_.getNumManifolds();
    for (int k = 0; k < n; ++k) {
      const btPersistentManifold* m = dispatcher_.getManifoldByIndexInternal(k);
      const int p0 = PartOf(m->getBody0()), p1 = PartOf(m->getBody1());
      const bool is_a = p0 >= 0;
      const int part = is_a ? p0 : p1;
      if (part < 0) continue;
      const auto u = static_cast<std::size_t>(part);
      const btVector3 com = CentreOfMass(part);
      const btVector3 w0(0, w0_[u], 0), w1(0, w1_[u], 0);
      for (int c = 0; c < m->getNumContacts(); ++c)
        work += ContactPointWork(m->getContactPoint(c), is_a, com, v0_[u], w0, v1_[u], w1);
    }
    return work;
  }

  void Observe() {
    std::array<bool, kParts> touching{};
    const int n = dispatcher_.getNumManifolds();
    for (int k = 0; k < n; ++k) {
      const btPersistentManifold* m = dispatcher_.getManifoldByIndexInternal(k);
      const int part = std::max(PartOf(m->getBody0()), PartOf(m->getBody1()));
      if (part < 0) continue;
      for (int c = 0; c < m->getNumContacts(); ++c) {
        if (m->getContactPoint(c).getDistance() <= kTouchDistance)
          touching[static_cast<std::size_t>(part)] = true;
      }
    }
    LinkVelocities(v1_, w1_);
    const double g = -world_.getGravity().z(), gx = -world_.getGravity().x();
    double kinetic = 0, potential = 0, mt = 0, out_of_plane = 0;
    btVector3 com(0, 0, 0), com_v(0, 0, 0);
    for (int i = 0; i < kParts; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const btVector3 c = ContactCentre(i), p = CentreOfMass(i);
      obs_.contact_centre[u] = {c.x(), c.z()};
      obs_.velocity[u] = {v1_[u].x(), v1_[u].z()};
      obs_.touching[u] = touching[u];
      if (i != kBody) obs_.joint_angle[u] = JointAngle(i);
      kinetic += 0.5 * masses_[u] * v1_[u].length2() + 0.5 * inertia_[u] * w1_[u] * w1_[u];
      potential += masses_[u] * (g * p.z() + gx * p.x());
      com += masses_[u] * p;
      com_v += masses_[u] * v1_[u];
      mt += masses_[u];
      out_of_plane = std::max(out_of_plane, std::abs(p.y()));
    }
    const btVector3 b = CentreOfMass(kBody);
    obs_.body = {b.x(), b.z()};
    obs_.com = {com.x() / mt, com.z() / mt};
    obs_.com_velocity = {com_v.x() / mt, com_v.z() / mt};
    obs_.body_roll = roll_;
    obs_.kinetic = kinetic;
    obs_.potential = potential;
    obs_.out_of_plane = out_of_plane;
  }

  anchor::AnchorTrialSpec spec_;
  bullet_anchor::BulletSettings bullet_;
  btDefaultCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  MultiBodySolverBox solver_;
  btMultiBodyDynamicsWorld world_;
  GroundPlane ground_;
  PartShapes shapes_;
  std::unique_ptr<btMultiBody> mb_;
  std::array<std::unique_ptr<btMultiBodyLinkCollider>, kParts> colliders_;
  std::array<std::unique_ptr<btMultiBodyJointMotor>, kParts> motors_;
  std::array<double, kParts> masses_{}, inertia_{};
  std::array<btVector3, kParts> v0_{}, v1_{};
  std::array<double, kParts> w0_{}, w1_{};
  double roll_ = 0;
  LandingSteps landings_;
  anchor::AnchorObservation obs_;
  anchor::AnchorStepWork work_;
  anchor::AnchorDrive drive_;
};

}  // namespace

anchor::AnchorEngineFactory MultiBodyFactory(const anchor::AnchorTrialSpec& spec,
                                             const bullet_anchor::BulletSettings& bullet) {
  return [spec, bullet](const anchor::AnchorPose& pose,
                        anchor::PlanarVector gravity) -> std::unique_ptr<anchor::AnchorEngine> {
    return std::make_unique<MultiBodyEngine>(spec, bullet, pose, gravity);
  };
}

}  // namespace selfright::bullet_anchor
