// The "2-D" robot every anchor engine builds and the template approximations they may relax
// (docs/anchor.md): the [anchor] settings, in SI units.
#pragma once

#include <limits>

#include "model/vocabulary.h"

namespace selfright::anchor {

/// How an anchor's body carries its mass M (the template's is a point).
enum class AnchorBodyShape {
  kPoint,    ///< a sphere of the tip radius (inertia 0.4 M a^2) plus robot.body_roll_inertia
  kEllipse,  ///< a uniform elliptical plate: I = M (a^2 + b^2) / 4
  kShell,    ///< a thin elliptical shell (a ring of uniform mass per length)
};
inline constexpr model::NameTable<AnchorBodyShape, 3> kAnchorBodyShapeNames{
    {{AnchorBodyShape::kPoint, "point"},
     {AnchorBodyShape::kEllipse, "ellipse"},
     {AnchorBodyShape::kShell, "shell"}}};
/// The paper's Chrono contact (Sec. V.C): Young's modulus (Pa) and Poisson's ratio.
inline constexpr double kChronoYoungsModulus = 1e5;
inline constexpr double kChronoPoissonRatio = 0.1;
/// m: the radius of curvature Chrono's SMC Hertz contact uses where the collision shapes give
/// none (ChCollisionInfo's default effective radius, 0.1 m), the paper's robot a thin-edged wing
/// tip on a flat; chrono_paper's Hertz law takes it in place of the 3 mm tip sphere's
/// (docs/anchor.md, "What chrono_paper matches").
inline constexpr double kChronoEffectiveRadius = 0.1;
/// An anchor's ground contact.
enum class AnchorContactModel {
  kRigid,        ///< each engine's own stiff contact (the template's rigid point contact)
  kHertz,        ///< compliant: Hertz linearised at the resting load (docs/anchor.md)
  kChronoPaper,  ///< kHertz at the paper's Chrono values (E = 1e5 Pa, nu = 0.1, Sec. V.C) and
                 ///< Chrono's effective radius of curvature (kChronoEffectiveRadius)
};
inline constexpr model::NameTable<AnchorContactModel, 3> kAnchorContactModelNames{
    {{AnchorContactModel::kRigid, "rigid"},
     {AnchorContactModel::kHertz, "hertz"},
     {AnchorContactModel::kChronoPaper, "chrono_paper"}}};

/// The "2-D" robot that every anchor engine builds (docs/anchor.md), and the rules both anchors
/// measure it by. Every value is recorded in the manifest.
struct AnchorSettings {
  double wing_mass = 0.002;    ///< kg, each wing rod (the template's wings are massless)
  double tip_radius = 0.003;   ///< m, sphere at each wing tip (and the body and leg spheres)
  double motor_ramp = 0.01;    ///< s, each motor rate change is ramped over this time (the robot's
                               ///< motors take < 0.04 s, Sec. III)
  double success_hold = 0.03;  ///< s, CoM beyond the outer tip this long = success
  double max_penetration = 0.005;  ///< m, deeper is a numerical fault
  bool start_before_ramp =
      true;  ///< the trial starts at -motor_ramp / 2, where the first ramp begins (false: at t = 0)
  long max_steps =
      2000000;  ///< cap on time steps per anchor trial (duration / dt); a config past it is refused
  double max_trial_wall_s =
      300;  ///< s, wall-clock cap per anchor trial (ends as a numerical fault)

  // Relaxations of the template's approximations (docs/anchor.md, "Relaxing the template"). Each
  // default is the robot the template describes (as closely as a rigid-body engine builds it).
  double leg_link_mass =
      0.0;  ///< kg, a uniform leg link from B to the leg's point mass (0: massless)
  AnchorBodyShape body_shape = AnchorBodyShape::kPoint;  ///< how the body's mass is distributed
  double body_half_length = 0.06;  ///< m, the ellipse's semi-axis along the wings (x in the body)
  double body_half_height = 0.02;  ///< m, its semi-axis across them (z in the body)
  /// N m / rad, a torsion spring between each wing's motor and the wing (the motor follows the
  /// profile, the wing follows the motor through the spring); infinite: the rigid drive.
  double wing_spring_stiffness = std::numeric_limits<double>::infinity();
  double wing_spring_damping = 0.0;  ///< N m s / rad, in parallel with the spring
  AnchorContactModel contact_model = AnchorContactModel::kRigid;
  double contact_youngs_modulus = 1e5;  ///< Pa, hertz / chrono_paper (Sec. V.C: 1e5)
  double contact_poisson_ratio = 0.1;   ///< hertz / chrono_paper (Sec. V.C: 0.1)
};

}  // namespace selfright::anchor
