// Dormand-Prince 5(4) Runge-Kutta step (Hairer, Norsett & Wanner, Solving ODEs I, Table 5.2).
#pragma once

#include <Eigen/Dense>

namespace selfright::tmpl {

using StateVec = Eigen::Matrix<double, 9, 1>;

/// One DP5(4) step of size h from (t, y). `rhs(t, y)` returns dy/dt. Returns the 5th-order
/// solution in *y_new and the embedded error estimate (5th minus 4th order) in *err.
template <typename Rhs>
void Dopri5Step(const Rhs& rhs, double t, const StateVec& y, double h, StateVec* y_new, StateVec* err,
                StateVec* f_start = nullptr, StateVec* f_end = nullptr, const StateVec* f_known = nullptr) {
  constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  constexpr double a21 = 1.0 / 5;
  constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
  constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                   a65 = -5103.0 / 18656;
  constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
  // e = b - b_hat (5th minus 4th order weights).
  constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                   e6 = 22.0 / 525, e7 = -1.0 / 40;
  // First same as last: the previous accepted step's final slope is this step's first one.
  const StateVec k1 = f_known ? *f_known : rhs(t, y);
  const StateVec k2 = rhs(t + c2 * h, StateVec(y + h * a21 * k1));
  const StateVec k3 = rhs(t + c3 * h, StateVec(y + h * (a31 * k1 + a32 * k2)));
  const StateVec k4 = rhs(t + c4 * h, StateVec(y + h * (a41 * k1 + a42 * k2 + a43 * k3)));
  const StateVec k5 = rhs(t + c5 * h, StateVec(y + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4)));
  const StateVec k6 = rhs(t + h, StateVec(y + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5)));
  *y_new = y + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
  const StateVec k7 = rhs(t + h, *y_new);
  *err = h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7);
  if (f_start) *f_start = k1;
  if (f_end) *f_end = k7;
}

/// Cubic Hermite interpolation on a step: value at t0 + u h from both ends' values and slopes.
inline StateVec HermiteAt(const StateVec& y0, const StateVec& f0, const StateVec& y1, const StateVec& f1, double h, double u) {
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * y0 + (u3 - 2 * u2 + u) * h * f0 + (-2 * u3 + 3 * u2) * y1 + (u3 - u2) * h * f1;
}

}  // namespace selfright::tmpl
