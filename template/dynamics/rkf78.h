// The accurate mode's integrator: Runge-Kutta-Fehlberg 7(8) steps from Boost.Odeint, and the
// step's Hermite interpolant that event isolation searches before it takes real steps.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <boost/numeric/odeint/stepper/runge_kutta_fehlberg78.hpp>

namespace selfright::tmpl {

/// Continuous state: q (3), qdot (3), continuous work integrals (3).
using StateVec = Eigen::Matrix<double, 9, 1>;

/// One Runge-Kutta-Fehlberg 7(8) step (13 stages; Boost.Odeint `runge_kutta_fehlberg78`). It
/// advances with the 8th-order solution; the error estimate is its difference from the embedded
/// 7th-order one, so the local error scales as h^8 and the step controller's exponent is 1/8.
class Rkf78 {
 public:
  static constexpr double kErrorExponent = 1.0 / 8.0;

  /// Step of size h from (t, y) whose slope f0 = rhs(t, y) is known (the previous step's end
  /// slope, or an evaluation at the phase's start). `rhs(t, y)` returns dy/dt.
  template <typename Rhs>
  void Step(const Rhs& rhs, double t, const StateVec& y, const StateVec& f0, double h,
            StateVec* y_new, StateVec* err) {
    auto system = [&rhs](const Array& x, Array& dxdt, double tt) {
      Eigen::Map<StateVec>(dxdt.data()) = rhs(tt, Eigen::Map<const StateVec>(x.data()));
    };
    Array in, dxdt, out, xerr;
    Eigen::Map<StateVec>(in.data()) = y;
    Eigen::Map<StateVec>(dxdt.data()) = f0;
    stepper_.do_step(system, in, dxdt, t, out, h, xerr);
    *y_new = Eigen::Map<const StateVec>(out.data());
    *err = Eigen::Map<const StateVec>(xerr.data());
  }

 private:
  using Array = std::array<double, 9>;
  boost::numeric::odeint::runge_kutta_fehlberg78<Array> stepper_;
};

/// The state at t0 + u h on a step from (y0, f0) to (y1, f1). Positions q are the quintic
/// Hermite interpolant of q, qdot and qddot at both ends (all known from y and f; error
/// O(h^6)), velocities its derivative, the work integrals the cubic Hermite of their values and
/// rates. Used only to find where a guard crosses; the state at an event comes from real steps.
inline StateVec HermiteAt(const StateVec& y0, const StateVec& f0, const StateVec& y1,
                          const StateVec& f1, double h, double u) {
  const double u2 = u * u, u3 = u2 * u, u4 = u3 * u, u5 = u4 * u;
  // Quintic basis for (q0, h v0, h^2 a0, q1, h v1, h^2 a1) and its u-derivatives.
  const double H0 = 1 - 10 * u3 + 15 * u4 - 6 * u5, H1 = u - 6 * u3 + 8 * u4 - 3 * u5,
               H2 = 0.5 * u2 - 1.5 * u3 + 1.5 * u4 - 0.5 * u5, H3 = 10 * u3 - 15 * u4 + 6 * u5,
               H4 = -4 * u3 + 7 * u4 - 3 * u5, H5 = 0.5 * u3 - u4 + 0.5 * u5;
  const double D0 = -30 * u2 + 60 * u3 - 30 * u4, D1 = 1 - 18 * u2 + 32 * u3 - 15 * u4,
               D2 = u - 4.5 * u2 + 6 * u3 - 2.5 * u4, D3 = 30 * u2 - 60 * u3 + 30 * u4,
               D4 = -12 * u2 + 28 * u3 - 15 * u4, D5 = 1.5 * u2 - 4 * u3 + 2.5 * u4;
  using V3 = Eigen::Matrix<double, 3, 1>;
  const V3 q0 = y0.segment<3>(0), v0 = y0.segment<3>(3), a0 = f0.segment<3>(3);
  const V3 q1 = y1.segment<3>(0), v1 = y1.segment<3>(3), a1 = f1.segment<3>(3);
  StateVec y;
  y.segment<3>(0) =
      H0 * q0 + H1 * h * v0 + H2 * h * h * a0 + H3 * q1 + H4 * h * v1 + H5 * h * h * a1;
  y.segment<3>(3) =
      (D0 * q0 + D1 * h * v0 + D2 * h * h * a0 + D3 * q1 + D4 * h * v1 + D5 * h * h * a1) / h;
  y.segment<3>(6) = (2 * u3 - 3 * u2 + 1) * y0.segment<3>(6) +
                    (u3 - 2 * u2 + u) * h * f0.segment<3>(6) +
                    (-2 * u3 + 3 * u2) * y1.segment<3>(6) + (u3 - u2) * h * f1.segment<3>(6);
  return y;
}

}  // namespace selfright::tmpl
