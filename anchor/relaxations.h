// The anchors' relaxations of the template's approximations (docs/anchor.md, "Relaxing the
// template"): what each engine builds from anchor.body_shape, anchor.contact_model and the wing
// springs, computed once here so the engines and the config's rules agree.
#pragma once

#include "model/experiment.h"
#include "settings.h"

namespace selfright::anchor {

/// The anchors' body roll inertia about B, kg m^2, as anchor.body_shape distributes the mass M:
/// a tip-sized sphere (0.4 M a^2) plus robot.body_roll_inertia_kg_m2 for "point", a uniform
/// elliptical plate M (a^2 + b^2) / 4 or a thin elliptical ring of uniform mass per length (M
/// times the mean of r^2 along it; M a^2 for a circle).
double AnchorBodyInertia(const model::RobotParams& robot, const AnchorSettings& anchor);

/// The anchors' leg as one body: its point mass m at the tip (a tip-sized sphere) and a uniform
/// link of anchor.leg_link_mass_kg from B to it.
struct AnchorLeg {
  double mass = 0;     ///< kg, m + the link's
  double com = 0;      ///< m, the body's centre of mass from B along the leg
  double moment = 0;   ///< kg m, mass times com: what the potential energy and the barrier read
  double inertia = 0;  ///< kg m^2, about its centre of mass
};
AnchorLeg AnchorLegOf(const model::RobotParams& robot, const AnchorSettings& anchor);

/// A compliant ground contact as one linear spring and damper per wing tip.
struct ContactSpring {
  double radius = 0;               ///< m, the radius of curvature Hertz's law takes
  double stiffness = 0;            ///< N/m; 0 for the rigid contact
  double damping = 0;              ///< N s/m, critical for `tip_mass` (restitution 0)
  double tip_mass = 0;             ///< kg, the robot's mass per tip at rest on both tips
  double resting_penetration = 0;  ///< m, Hertz's at the resting load per tip
};
/// anchor.contact_model's spring (docs/anchor.md, "Compliant contact"): Hertz's sphere of radius
/// R on a flat of the same material, E* = E / (2 (1 - nu^2)), F = 4/3 E* sqrt(R) d^1.5, with R
/// the tip radius (hertz) or Chrono's effective radius of curvature (chrono_paper),
/// replaced by the secant spring through its resting point (F0 = the robot's weight / 2 per
/// tip), so the robot rests as deep as Hertz says; critically damped for F0 / g.
ContactSpring AnchorContactSpring(const model::RobotParams& robot, const AnchorSettings& anchor);

/// True when the wings are driven through anchor.wing_spring_* (a finite stiffness).
bool HasWingSpring(const AnchorSettings& anchor);
/// The wing spring's torque on the wing, N m (template convention: positive opens it), with the
/// motor on the reference `ref` (rad) moving at `ref_rate` and the wing at `angle`, `rate`.
double WingSpringTorque(const AnchorSettings& anchor, double ref, double ref_rate, double angle,
                        double rate);

}  // namespace selfright::anchor
