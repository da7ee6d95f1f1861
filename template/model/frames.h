// Frame convention and notation legend for the whole project (written once, here).
//
// Plane: the transverse plane of the robot, x right, z up; y points into the page. Rotations are
// about +y, so a positive angle turns z toward x: clockwise as drawn (Xuan & Li, Sec. IV).
//
// Monogram notation (Drake's, reduced to the plane): W world, B body point mass, L leg point
// mass, T a wing tip (Tl left, Tr right), C centre of mass. p_WB is B's position in W, v_WB its
// velocity. Paper symbols (Fig. 2A) are used for parameters: M body mass, m leg mass, R wing
// length, r leg length, mu friction, theta_W wing angle, theta_L leg angle.
//
// Generalized coordinates q = (x_B, z_B, phi): the body point and the body roll phi (Fig. 5A,
// the paper's gamma), positive clockwise. Zero pose: phi = 0 with both wing tips level.
//   right tip: p_WTr = p_WB + R (cos b, -sin b), b = phi + theta_W
//   left tip:  p_WTl = p_WB - R (cos b, -sin b), b = phi - theta_W
//   leg mass:  p_WL  = p_WB + r (sin psi, cos psi), psi = phi + theta_L
// so theta_W = 0 is wings closed (tips level with B) and theta_W grows as the wings open down
// against the ground, lifting B to z_B = R sin theta_W (paper eq. 2); theta_L = 0 is the leg
// along the body's up axis and theta_L > 0 leans it toward +x (paper eqs. 5-6).
#pragma once

#include <cmath>

#include "vocabulary.h"

namespace selfright::model {

/// Sign of a wing tip: -1 left (the paper's wing 1), +1 right (wing 2).
enum class Tip { kLeft = 0, kRight = 1 };

inline constexpr double TipSign(Tip tip) { return tip == Tip::kLeft ? -1.0 : 1.0; }
inline constexpr Part PartOf(Tip tip) { return tip == Tip::kLeft ? Part::kLeft : Part::kRight; }
inline constexpr const char* TipName(Tip tip) { return Name(PartOf(tip)); }

inline constexpr double kPi = 3.14159265358979323846;

/// Degrees to radians; used only at the I/O boundary.
inline constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
/// Radians to degrees; used only at the I/O boundary.
inline constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }

/// Wraps an angle to (-pi, pi]; only for classification and display, state stays unwrapped.
inline double WrapToPi(double a) {
  double w = std::remainder(a, 2.0 * kPi);
  if (w <= -kPi) w += 2.0 * kPi;
  return w;
}

}  // namespace selfright::model
