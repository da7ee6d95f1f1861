#include "scene_parts.h"

#include <algorithm>

namespace selfright::bullet_anchor {

void ConfigureSolverInfo(btContactSolverInfo& info, const bullet_anchor::BulletSettings& bullet) {
  info.m_numIterations = bullet.solver_iterations;
  info.m_leastSquaresResidualThreshold = bullet.solver_residual_threshold;
  info.m_erp = bullet.erp;
  info.m_erp2 = bullet.erp;
  info.m_globalCfm = bullet.cfm;
  info.m_splitImpulse = bullet.split_impulse ? 1 : 0;
  info.m_splitImpulsePenetrationThreshold = bullet.split_penetration_threshold;
  // Warm starting stays on: Bullet writes the solved contact impulses back into the manifold
  // points (which the energy ledger reads) only when it is (off: ledger residual -0.3 to -0.6 J).
  // Two friction directions: Bullet aims a rigid body's first friction row along the tip's slip
  // before the solve, but where the tip does not slip (< 1.5e-8 m/s: every stuck tip) along a
  // fixed tangent that on the ground is y, out of the plane, and a multibody's always along that
  // tangent; with one row such a tip would have no in-plane friction on that step and slide
  // (BulletScene.TipsHeldByFrictionDoNotSlideUnderASwingingLeg). The second row is
  // then x; where the first is x the second is y, which no planar part can load (impulse 0).
  info.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_SIMD | SOLVER_USE_2_FRICTION_DIRECTIONS;
  info.m_restitution = 0;
}

int ImpactSubsteps(const std::array<ContactApproach, anchor::kAnchorParts>& parts, double dt,
                   double gravity, int substeps) {
  if (substeps <= 1) return 1;
  for (const ContactApproach& p : parts) {
    const bool lands_in_air = !p.touching && p.gap + 2.0 * dt * std::min(p.normal_speed, 0.0) <
                                                 anchor::kAnchorTouchDistance;
    const bool lands_on_ground = p.touching && p.normal_speed < -gravity * dt;
    if (lands_in_air || lands_on_ground) return substeps;
  }
  return 1;
}

std::array<double, anchor::kAnchorParts> SubstepTarget(const anchor::AnchorDrive& drive, int s,
                                                       int n) {
  if (s >= n) return drive.angle_end;
  const double f = static_cast<double>(s) / n;
  std::array<double, anchor::kAnchorParts> target{};
  for (std::size_t j = 0; j < target.size(); ++j)
    target[j] = drive.angle[j] + f * (drive.angle_end[j] - drive.angle[j]);
  return target;
}

void RescaleWarmImpulses(btDispatcher& dispatcher, double ratio) {
  const int n = dispatcher.getNumManifolds();
  for (int k = 0; k < n; ++k) {
    btPersistentManifold* m = dispatcher.getManifoldByIndexInternal(k);
    for (int c = 0; c < m->getNumContacts(); ++c) {
      btManifoldPoint& cp = m->getContactPoint(c);
      cp.m_appliedImpulse *= ratio;
      cp.m_appliedImpulseLateral1 *= ratio;
      cp.m_appliedImpulseLateral2 *= ratio;
    }
  }
}

GroundPlane::GroundPlane(double margin)
    : shape(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0)) {
  shape->setMargin(margin);
  body = std::make_unique<btRigidBody>(
      btRigidBody::btRigidBodyConstructionInfo(0, nullptr, shape.get()));
  body->setFriction(1.0);
  body->setRestitution(0.0);
}

PartShapes::PartShapes(double tip_radius, double wing_length, double leg_offset)
    : sphere_(std::make_unique<btSphereShape>(tip_radius)) {
  if (leg_offset != 0) {
    leg_ = std::make_unique<btCompoundShape>();
    btTransform child = btTransform::getIdentity();
    child.setOrigin(btVector3(0, 0, leg_offset));  // the leg frame's z points B -> tip
    leg_->addChildShape(child, sphere_.get());
  }
  for (int w = 0; w < 2; ++w) {
    wing_[static_cast<std::size_t>(w)] = std::make_unique<btCompoundShape>();
    btTransform child = btTransform::getIdentity();
    child.setOrigin(btVector3(w == 0 ? -0.5 * wing_length : 0.5 * wing_length, 0,
                              0));  // left frame points tip -> B
    wing_[static_cast<std::size_t>(w)]->addChildShape(child, sphere_.get());
  }
}

btCollisionShape* PartShapes::of(int part) const {
  if (part == anchor::kAnchorLeftWing) return wing_[0].get();
  if (part == anchor::kAnchorRightWing) return wing_[1].get();
  if (part == anchor::kAnchorLeg && leg_) return leg_.get();
  return sphere_.get();
}

}  // namespace selfright::bullet_anchor
