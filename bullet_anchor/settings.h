// The Bullet anchor's numerical settings ([bullet]), and what its scenes cannot build.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "anchor/relaxations.h"
#include "anchor/settings.h"
#include "model/engines.h"
#include "model/experiment.h"
#include "model/vocabulary.h"

namespace selfright::bullet_anchor {

/// How the Bullet anchor solves its joints and contacts each step.
enum class BulletSolver {
  kSequentialImpulse,  ///< Bullet's projected Gauss-Seidel, cut off at solver_iterations (or the
                       ///< residual threshold)
  kMlcpDantzig,        ///< btMLCPSolver + btDantzigSolver: a direct solve of the step's mixed LCP
  kMlcpCoulomb,  ///< the same, re-solved until the friction bounds match its own normal impulses
};
inline constexpr model::NameTable<BulletSolver, 3> kBulletSolverNames{
    {{BulletSolver::kMlcpDantzig, "mlcp_dantzig"},
     {BulletSolver::kMlcpCoulomb, "mlcp_coulomb"},
     {BulletSolver::kSequentialImpulse, "sequential_impulse"}}};
/// How the Bullet anchor represents the robot.
enum class BulletCoordinates {
  kMaximal,  ///< btRigidBody parts joined by btHingeConstraint: the joints are constraint rows of
             ///< the solve
  kReduced,  ///< one btMultiBody (Featherstone): slide x, slide z and hinge y for the body, exact
             ///< hinges; only contacts and drives are solved
};
inline constexpr model::NameTable<BulletCoordinates, 2> kBulletCoordinatesNames{
    {{BulletCoordinates::kMaximal, "maximal"}, {BulletCoordinates::kReduced, "reduced"}}};

/// The Bullet anchor's numerical settings. Every value is recorded in the manifest.
struct BulletSettings {
  double time_step = 1e-4;  ///< s, fixed step: stepSimulation(dt, 0, dt)
  BulletSolver solver = BulletSolver::kMlcpCoulomb;
  BulletCoordinates coordinates = BulletCoordinates::kMaximal;
  int solver_iterations =
      10000;  ///< sequential impulse iteration cap (also the MLCPs' fallback), [1, 100000]
  double solver_residual_threshold = 1e-12;  ///< sequential impulse: stop below this least-squares
                                             ///< residual (0 = run every iteration)
  bool split_impulse = false;                ///< penetration recovery by a separate position solve
  /// mlcp_coulomb: start the friction-bound fixed point from the previous step's normal impulses
  /// (the solution branch the motion is on) rather than from Bullet's frictionless-normal bounds,
  /// which can land on a lift-off solution at a pivot (docs/anchor.md, "Which Coulomb solution").
  bool coulomb_warm_bounds = true;
  double erp = 0.2;                          ///< error reduction parameter (joints and contacts)
  double cfm = 1e-10;                        ///< constraint force mixing (regularizes the MLCP)
  double split_penetration_threshold = 0.0;  ///< m; Bullet's default -0.04 adds energy
  double ground_margin = 0.0;                ///< m, collision margin of the ground plane
  /// N m, each joint motor (impulse cap = torque * dt). Unbounded by default: the template's
  /// profiles are prescribed whatever torque they take, and a finite cap binds at impacts once
  /// the step is small enough (50 N m yielded 0.07 deg at dt 2.5e-5), so a time-step variant
  /// would change the robot, not only the numerics (docs/anchor.md).
  double motor_torque_cap = std::numeric_limits<double>::infinity();
  double motor_position_gain =
      1.0;  ///< fraction of a joint's position error corrected per step, (0, 1]
  /// Substeps of a step in which a contact sphere lands (reaches the ground, or is still
  /// approaching it): Bullet resolves an impact within the step it happens in, with that whole
  /// step's gravity and drive impulses mixed in, so a landing's outcome carried an error of the
  /// order of the step (docs/anchor.md, "Impacts in substeps"). 1: every step whole.
  int impact_substeps = 8;
};

inline const char* BulletSolverName(BulletSolver s) { return model::NameIn(kBulletSolverNames, s); }
inline const char* BulletCoordinatesName(BulletCoordinates c) {
  return model::NameIn(kBulletCoordinatesNames, c);
}

/// What the Bullet scenes cannot build of the anchor's relaxations (the config refuses it): the
/// btMultiBody scene has no wing springs, compliant contact or leg link mass.
inline std::vector<model::EngineRefusal> BulletRefusals(const model::RobotParams& robot,
                                                        const anchor::AnchorSettings& an,
                                                        const BulletSettings& bullet) {
  const bool relaxed = anchor::HasWingSpring(an) ||
                       anchor::AnchorContactSpring(robot, an).stiffness > 0 || an.leg_link_mass > 0;
  if (!relaxed || bullet.coordinates != BulletCoordinates::kReduced) return {};
  return {{model::EngineName(model::Engine::kBullet), "coordinates", "reduced",
           "the btMultiBody anchor builds no wing springs, compliant contact or leg link mass "
           "(allowed: \"maximal\" with those, or the template's rigid drive, contact and "
           "massless leg link)"}};
}

}  // namespace selfright::bullet_anchor
