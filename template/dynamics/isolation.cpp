// Stepping and event isolation: the accurate mode's RKF 7(8) with guard crossings located on
// real steps, the closed-form flight, the grounded phase and the paper's Euler.
#include <algorithm>
#include <cmath>

#include "hybrid_simulator.h"

namespace selfright::tmpl::detail {

namespace {
/// Illinois (modified regula falsi) root of G on [a, b] with G(a) >= 0 > G(b); returns the end of
/// the final bracket on the crossed side, within `tol` of the root.
template <typename Fn>
double IsolateCrossing(const Fn& G, double a, double b, double Ga, double Gb, double tol) {
  int side = 0;
  for (int it = 0; it < 200 && b - a > tol; ++it) {
    double c = b - Gb * (b - a) / (Gb - Ga);
    if (!(c > a && c < b)) c = 0.5 * (a + b);
    const double Gc = G(c);
    if (Gc < 0) {
      b = c;
      Gb = Gc;
      if (side == -1) Ga *= 0.5;
      side = -1;
    } else {
      a = c;
      Ga = Gc;
      if (side == 1) Gb *= 0.5;
      side = 1;
    }
  }
  return b;
}
}  // namespace

std::optional<GuardValue> Simulator::AdvanceAccurate(double t_stop) {
  const auto& st = spec_.settings;
  auto rhs = [this](double t, const StateVec& y) { return Rhs(t, y); };
  std::vector<GuardValue> g0, g1;
  Guards(t_, y_, &g0);
  const std::vector<double> base = Baselines(g0);
  int rejects = 0;
  StateVec f0 = Rhs(t_, y_);  // slope at the current state, reused as the next step's first stage
  // A sliding tip's contact system H M^-1 G is not symmetric (the friction column), so it can be
  // singular (Painleve) and the mode's dynamics can run into a pole past a guard. Fehlberg's
  // error estimate sees only four of the 13 stages and can pass a step carried over from the
  // previous phase that jumps into it (seen on the paper grid: a 17 ms first step past a slide
  // stop). A phase with a sliding tip therefore starts from the starting-step estimate of
  // Hairer, Norsett & Wanner (Solving ODEs I, II.4). Stick and free modes have an SPD system
  // (G = H^T) and no poles; they keep the previous phase's step.
  if (IsSliding(modes_[0]) || IsSliding(modes_[1])) h_ = std::min(h_, StartingStep(f0));
  while (t_ < t_stop) {
    double h = std::min(h_, t_stop - t_);
    const bool to_stop = t_stop - (t_ + h) < 1e-13;  // no sliver step before a breakpoint
    if (to_stop) h = t_stop - t_;
    if (OverBudget()) return std::nullopt;
    StateVec y1, err;
    stepper_.Step(rhs, t_, y_, f0, h, &y1, &err);
    const double en = ErrorNorm(err, y_, y1);
    if (!std::isfinite(en) || en > 1.0) {
      h_ =
          h * (std::isfinite(en) ? std::max(0.2, 0.9 * std::pow(en, -Rkf78::kErrorExponent)) : 0.1);
      if (h_ < 1e-15 || ++rejects > 100000) {
        Fault("integrator step size underflow at t = " + std::to_string(t_) + " s");
        return std::nullopt;
      }
      continue;
    }
    ++res_.steps;
    const StateVec f1 = Rhs(t_ + h, y1);
    Guards(t_ + h, y1, &g1);
    double t_hit = kInf;
    std::optional<GuardValue> hit;
    std::size_t j_hit = 0;
    for (std::size_t j = 0; j < g1.size(); ++j) {
      const double eps = g1[j].eps;
      if (!(g0[j].g - base[j] >= -eps && g1[j].g - base[j] < -eps)) continue;
      // Isolate on the step's interpolant first (no integration per evaluation).
      auto G = [&](double tau) {
        return GuardValueAt(g1[j], tau, HermiteAt(y_, f0, y1, f1, h, (tau - t_) / h)) - base[j] +
               eps;
      };
      const double tr = IsolateCrossing(G, t_, t_ + h, g0[j].g - base[j] + eps,
                                        g1[j].g - base[j] + eps, st.event_time_tolerance);
      if (tr < t_hit) {
        t_hit = tr;
        hit = g1[j];
        j_hit = j;
      }
    }
    if (hit) {
      t_hit = RefineOnRealSteps(*hit, base[j_hit], t_hit, h, y1, f0, f1, g0[j_hit].g, g1[j_hit].g);
      Record();
      return hit;
    }
    t_ += h;
    if (to_stop) t_ = t_stop;
    y_ = y1;
    f0 = f1;
    g0.swap(g1);
    Record();
    const double grow = std::min(5.0, 0.9 * std::pow(std::max(en, 1e-10), -Rkf78::kErrorExponent));
    if (!to_stop || h * grow > h_) h_ = h * grow;
  }
  return std::nullopt;
}

double Simulator::ErrorNorm(const StateVec& e, const StateVec& ya, const StateVec& yb) const {
  const auto& st = spec_.settings;
  double en = 0;
  for (int i = 0; i < 9; ++i) {
    const double sc =
        st.absolute_tolerance + st.relative_tolerance * std::max(std::abs(ya(i)), std::abs(yb(i)));
    en = std::max(en, std::abs(e(i)) / sc);
  }
  return en;
}

double Simulator::StartingStep(const StateVec& f0) const {
  // HNW I, II.4 (max norm, error order 7): an explicit Euler probe gives the second derivative.
  const double d0 = ErrorNorm(y_, y_, y_), d1 = ErrorNorm(f0, y_, y_);
  const double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
  const StateVec y1 = y_ + h0 * f0;
  const double d2 = ErrorNorm(Rhs(t_ + h0, y1) - f0, y_, y_) / h0;
  const double dm = std::max(d1, d2);
  const double h1 =
      dm <= 1e-15 ? std::max(1e-6, 1e-3 * h0) : std::pow(0.01 / dm, Rkf78::kErrorExponent);
  return std::min(100 * h0, h1);
}

double Simulator::RefineOnRealSteps(const GuardValue& which, double base, double t_est, double h,
                                    const StateVec& y1, const StateVec& f0, const StateVec& f1,
                                    double g_start, double g_end) {
  // The interpolant's root t_est is off by its O(h^6) error. Real steps from the step's start
  // (t_, y_) decide: a real step to t_est gives the guard's true value G there, and the guard's
  // slope (from the interpolant, accurate to O(h^5)) turns it into the distance past the true
  // root, G / slope to first order. A state past the root by at most event_time_tolerance is
  // accepted; otherwise a short Heun step to half a tolerance past the root, else Newton
  // corrections on real steps, then the Illinois method on real steps inside the bracket.
  const double tol = spec_.settings.event_time_tolerance;
  const double eps = which.eps;
  auto rhs = [this](double t, const StateVec& y) { return Rhs(t, y); };
  auto G_real = [&](double tau, StateVec* ys) {
    StateVec es;
    stepper_.Step(rhs, t_, y_, f0, tau - t_, ys, &es);
    return GuardValueAt(which, tau, *ys) - base + eps;
  };
  auto G_interp = [&](double tau) {
    return GuardValueAt(which, tau, HermiteAt(y_, f0, y1, f1, h, (tau - t_) / h)) - base + eps;
  };
  // Slope by a one-sided difference over 1e-6 of the step: truncation ~1e-6 relative, far above
  // round-off for guards of this size.
  const double dt_slope = 1e-6 * h;
  const double slope =
      (G_interp(t_est) - G_interp(std::max(t_, t_est - dt_slope))) / std::min(dt_slope, t_est - t_);
  double a = t_, b = t_ + h, Ga = g_start - base + eps, Gb = g_end - base + eps;
  StateVec ys;
  double t_try = t_est;
  for (int newton = 0; newton < kNewtonSteps && slope < 0 && std::isfinite(slope); ++newton) {
    const double Gt = G_real(t_try, &ys);
    // The first real state is usually off the root by the interpolant's error (1e-10 to 1e-8 s
    // at the default tolerances): a Heun step that short from it is exact far below the tolerances
    // (local error delta^3 |y'''| / 12 < 1e-14 for delta <= kShortStep even at a jerk of 1e5 per
    // s^3) and costs two evaluations instead of a 13-stage step from t_.
    const double delta = -Gt / slope + 0.5 * tol;
    if (std::abs(delta) <= kShortStep && !(Gt < 0 && Gt / slope <= tol)) {
      const StateVec fs = Rhs(t_try, ys);
      const StateVec yp = ys + delta * fs;
      const StateVec yh = ys + 0.5 * delta * (fs + Rhs(t_try + delta, yp));
      const double Gh = GuardValueAt(which, t_try + delta, yh) - base + eps;
      if (Gh < 0 && Gh / slope <= tol) {
        t_ = t_try + delta;
        y_ = yh;
        return t_;
      }
    }
    if (Gt < 0) {
      if (Gt / slope <= tol) {  // past the root by at most tol: take this state
        t_ = t_try;
        y_ = ys;
        return t_;
      }
      b = t_try;
      Gb = Gt;
    } else {
      a = t_try;
      Ga = Gt;
    }
    // Newton step to just past the root (half a tolerance, so the guard has crossed).
    t_try = t_try - Gt / slope + 0.5 * tol;
    if (!(t_try > a && t_try <= b)) break;
  }
  if (b - a > tol) {
    auto G = [&](double tau) {
      StateVec yy;
      return G_real(tau, &yy);
    };
    b = IsolateCrossing(G, a, b, Ga, Gb, tol);
  }
  G_real(b, &ys);
  t_ = b;
  y_ = ys;
  return t_;
}

StateVec Simulator::FlightState(double t) const {
  // Ballistic CoM, constant body roll rate, leg at its prescribed rate (Eqs. 17-18).
  const double M = robot_.body_mass, m = robot_.leg_mass, r = robot_.leg_length;
  const double tau = t - flight_t0_;
  const Vec2 g(0.0, -robot_.gravity);
  const Vec2 pC = flight_pC_ + flight_vC_ * tau + 0.5 * g * tau * tau;
  const Vec2 vC = flight_vC_ + g * tau;
  const double phi = flight_phi0_ + flight_phid_ * tau;
  const double psi = phi + profile_.leg().Angle(t), psid = flight_phid_ + phase_omega_l_;
  const double frac = m / (M + m);
  const Vec2 pB = pC - frac * r * Vec2(std::sin(psi), std::cos(psi));
  const Vec2 vB = vC - frac * r * Vec2(std::cos(psi), -std::sin(psi)) * psid;
  StateVec y = y_;
  y.segment<3>(0) = Vec3(pB.x(), pB.y(), phi);
  y.segment<3>(3) = Vec3(vB.x(), vB.y(), flight_phid_);
  return y;
}

std::optional<GuardValue> Simulator::AdvanceFlight(double t_stop) {
  const Kinematics k0 = KinAt(t_, y_);
  flight_t0_ = t_;
  flight_pC_ = k0.p_C;
  flight_vC_ = k0.v_C;
  flight_phi0_ = y_(2);
  flight_phid_ = y_(5);
  auto height = [&](double t, int tip) {
    return KinAt(t, FlightState(t)).tip[static_cast<std::size_t>(tip)].p.y();
  };
  const double eps = 1e-3 * tol_.height;
  // Sample the closed form every 1 ms (far finer than any tip's height oscillation, whose
  // period is > 0.1 s at these rates), then isolate the first crossing exactly.
  constexpr double kSample = 1e-3;
  double ta = t_;
  const std::array<double, 2> base{std::min(0.0, height(ta, 0)), std::min(0.0, height(ta, 1))};
  auto G = [&](double tau, int tip) {
    return height(tau, tip) - base[static_cast<std::size_t>(tip)] + eps;
  };
  std::array<double, 2> ga{G(ta, 0), G(ta, 1)};
  while (ta < t_stop) {
    const double tb = std::min(ta + kSample, t_stop);
    const std::array<double, 2> gb{G(tb, 0), G(tb, 1)};
    ++res_.steps;
    if (OverBudget()) return std::nullopt;
    double t_hit = kInf;
    int tip_hit = -1;
    for (int i = 0; i < 2; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      if (!(ga[ui] >= 0 && gb[ui] < 0)) continue;
      auto Gi = [&](double tau) { return G(tau, i); };
      const double tr =
          IsolateCrossing(Gi, ta, tb, ga[ui], gb[ui], spec_.settings.event_time_tolerance);
      if (tr < t_hit) {
        t_hit = tr;
        tip_hit = i;
      }
    }
    if (tip_hit >= 0) {
      y_ = FlightState(t_hit);
      t_ = t_hit;
      Record();
      return GuardValue{GuardKind::kCollision, tip_hit, height(t_hit, tip_hit), eps};
    }
    ta = tb;
    ga = gb;
    y_ = FlightState(ta);
    t_ = ta;
    Record();
  }
  return std::nullopt;
}

void Simulator::AdvanceGrounded(double t_stop) {
  // Body held by the ground, leg at a constant rate about the fixed B: the leg's kinetic energy
  // is constant, so the motor's work is the leg's potential energy change (closed form), and no
  // guard is active. One step to the next breakpoint.
  const double psi0 = profile_.leg().Angle(t_), psi1 = profile_.leg().Angle(t_stop);
  y_(kLegWork) +=
      robot_.leg_mass * robot_.gravity * robot_.leg_length * (std::cos(psi1) - std::cos(psi0));
  t_ = t_stop;
  ++res_.steps;
  Record();
}

std::optional<GuardValue> Simulator::AdvanceEuler(double t_stop) {
  // Explicit Euler at a fixed step, events checked at the end of each step (Sec. IV). Time is
  // k * dt from an integer count.
  const double dt = spec_.settings.euler_time_step;
  long k = std::lround(t_ / dt);
  const long k_stop = static_cast<long>(std::ceil(t_stop / dt - 1e-9));
  std::vector<GuardValue> g0, g1;
  Guards(t_, y_, &g0);
  const std::vector<double> base = Baselines(g0);
  while (k < k_stop) {
    if (OverBudget()) return std::nullopt;
    const StateVec f = Rhs(t_, y_);
    const StateVec y1 = y_ + dt * f;
    ++k;
    const double t1 = static_cast<double>(k) * dt;
    ++res_.steps;
    Guards(t1, y1, &g1);
    t_ = t1;
    y_ = y1;
    Record();
    for (std::size_t j = 0; j < g1.size(); ++j) {
      if (g0[j].g - base[j] >= -g0[j].eps && g1[j].g - base[j] < -g1[j].eps) return g1[j];
    }
    g0.swap(g1);
    if (!Finite()) return std::nullopt;
  }
  return std::nullopt;
}
}  // namespace selfright::tmpl::detail
