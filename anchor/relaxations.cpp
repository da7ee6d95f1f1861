// The anchors' relaxations: body inertia, compliant contact spring, wing springs.
#include "relaxations.h"

#include <cmath>

#include "model/frames.h"

namespace selfright::anchor {

using namespace model;  // the template's parameters, profiles and result records

double AnchorBodyInertia(const RobotParams& robot, const AnchorSettings& anchor) {
  const double M = robot.body_mass, a = anchor.body_half_length, b = anchor.body_half_height;
  switch (anchor.body_shape) {
    case AnchorBodyShape::kPoint:
      return 0.4 * M * anchor.tip_radius * anchor.tip_radius + robot.body_roll_inertia;
    case AnchorBodyShape::kEllipse:
      return M * (a * a + b * b) / 4.0;
    case AnchorBodyShape::kShell: {
      // Uniform mass per length along the ellipse: M times the mean of r^2 over arc length
      // (midpoint rule in the parameter angle; 4096 points converge to 1e-12 for b / a >= 0.01).
      constexpr int kN = 4096;
      double r2 = 0, len = 0;
      for (int k = 0; k < kN; ++k) {
        const double t = 2.0 * kPi * (k + 0.5) / kN;
        const double x = a * std::cos(t), z = b * std::sin(t);
        const double ds = std::hypot(a * std::sin(t), b * std::cos(t));
        r2 += (x * x + z * z) * ds;
        len += ds;
      }
      return M * r2 / len;
    }
  }
  return 0.0;
}

AnchorLeg AnchorLegOf(const RobotParams& robot, const AnchorSettings& anchor) {
  const double m = robot.leg_mass, ml = anchor.leg_link_mass, r = robot.leg_length;
  const double sphere = 0.4 * m * anchor.tip_radius * anchor.tip_radius;
  if (ml == 0) return {m, r, m * r, sphere};  // the template's leg, exactly
  AnchorLeg leg;
  leg.mass = m + ml;
  leg.moment = m * r + ml * 0.5 * r;
  leg.com = leg.moment / leg.mass;
  const double tip = r - leg.com, mid = 0.5 * r - leg.com;
  leg.inertia = m * tip * tip + sphere + ml * (r * r / 12.0 + mid * mid);
  return leg;
}

ContactSpring AnchorContactSpring(const RobotParams& robot, const AnchorSettings& anchor) {
  ContactSpring c;
  if (anchor.contact_model == AnchorContactModel::kRigid) return c;
  const bool paper = anchor.contact_model == AnchorContactModel::kChronoPaper;
  const double E = paper ? kChronoYoungsModulus : anchor.contact_youngs_modulus;
  const double nu = paper ? kChronoPoissonRatio : anchor.contact_poisson_ratio;
  const double e_star = E / (2.0 * (1.0 - nu * nu));
  const double total = robot.body_mass + robot.leg_mass + 2.0 * anchor.wing_mass;
  const double f0 = 0.5 * total * robot.gravity;
  c.radius = paper ? kChronoEffectiveRadius : anchor.tip_radius;
  c.tip_mass = 0.5 * total;
  c.resting_penetration = std::pow(3.0 * f0 / (4.0 * e_star * std::sqrt(c.radius)), 2.0 / 3.0);
  c.stiffness = f0 / c.resting_penetration;
  c.damping = 2.0 * std::sqrt(c.stiffness * c.tip_mass);
  return c;
}

bool HasWingSpring(const AnchorSettings& anchor) {
  return std::isfinite(anchor.wing_spring_stiffness);
}

double WingSpringTorque(const AnchorSettings& anchor, double ref, double ref_rate, double angle,
                        double rate) {
  return anchor.wing_spring_stiffness * (ref - angle) +
         anchor.wing_spring_damping * (ref_rate - rate);
}

}  // namespace selfright::anchor
