// Hybrid simulation of the template: modes, guards, resets, event isolation, energy ledger and
// the Sec. V budget. The structure follows STYLE.md section 5; decisions are in docs/template.md.
#include "simulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include "barrier.h"
#include "contact.h"
#include "kinematics.h"
#include "rkf78.h"
#include "model/actuation.h"
#include "model/config.h"
#include "model/errors.h"

namespace selfright::tmpl {

namespace {

using model::Outcome;
constexpr double kInf = std::numeric_limits<double>::infinity();
/// Longest correction step (s) event isolation takes by Heun's method instead of a full step.
constexpr double kShortStep = 1e-6;
/// Newton corrections on real steps before event isolation falls back to the Illinois method:
/// from an interpolant root 1e-5 s off (the loosest tolerances), three reach kShortStep.
constexpr int kNewtonSteps = 4;

/// Guards: a signed margin that fires when it crosses below -eps (eps = 1e-3 of the matching
/// contact tolerance, so the state after the event is well inside the tolerance bands).
enum class GuardKind { kCollision, kLiftoff, kSlip, kSlideStop, kConeTotal, kSuccess };

struct GuardValue {
  GuardKind kind;
  int tip;
  double g;    ///< margin; fires below -eps
  double eps;
};

/// Guard baselines of a phase: a margin that starts slightly negative (inside the tolerance band
/// that let the mode be chosen) is measured from its start value, so a guard is armed from the
/// first instant and a tip that starts to sink at once is still caught.
std::vector<double> Baselines(const std::vector<GuardValue>& g0) {
  std::vector<double> base(g0.size());
  for (std::size_t j = 0; j < g0.size(); ++j) base[j] = std::min(0.0, g0[j].g);
  return base;
}

const char* GuardEventName(GuardKind k) {
  switch (k) {
    case GuardKind::kCollision: return "collision";
    case GuardKind::kLiftoff: return "liftoff";
    case GuardKind::kSlip: return "slip";
    case GuardKind::kSlideStop: return "slide_stop";
    case GuardKind::kConeTotal: return "slip";
    case GuardKind::kSuccess: return "success";
  }
  return "?";
}

/// Indices into the continuous state: q (3), qdot (3), continuous work integrals (3).
constexpr int kWingWork = 6, kLegWork = 7, kFrictionWork = 8;

class Simulator {
 public:
  Simulator(const TrialSpec& spec, std::vector<model::TrajectorySample>* trajectory)
      : spec_(spec),
        robot_(spec.robot),
        tol_(ContactTolerances::For(spec.robot)),
        profile_(spec.actuation, spec.point, spec.control.single_stroke,
                 spec.control.strategy == model::ControlStrategy::kLegAfterCollision),
        trajectory_(trajectory) {}

  model::TrialResult Run();

 private:
  // --- state access ---
  Vec3 q() const { return y_.segment<3>(0); }
  Vec3 qd() const { return y_.segment<3>(3); }
  Drive DriveAt(double t) const {
    return Drive{profile_.wing().Angle(t), profile_.wing().Rate(t), profile_.leg().Angle(t),
                 profile_.leg().Rate(t)};
  }
  /// Drive inside a continuous phase: angles from the profile, rates fixed for the phase (a
  /// stage at the phase's end breakpoint must not see the next segment's rate).
  Drive PhaseDrive(double t) const {
    return Drive{profile_.wing().Angle(t), phase_omega_w_, profile_.leg().Angle(t), phase_omega_l_};
  }
  Kinematics KinAt(double t, const StateVec& y) const {
    return CalcKinematics(robot_, y.segment<3>(0), y.segment<3>(3), PhaseDrive(t));
  }
  double EnergyOf(const Kinematics& k) const {
    return CalcKineticEnergy(robot_, k) + CalcPotentialEnergy(robot_, k);
  }
  bool grounded() const { return !wing_started_; }

  // --- continuous dynamics ---
  ContactSolution Solve(double t, const StateVec& y, const Kinematics& k) const;
  ContactSolution SolveUncached(double t, const Kinematics& k) const;
  StateVec Rhs(double t, const StateVec& y) const;
  void Guards(double t, const StateVec& y, std::vector<GuardValue>* out) const;
  /// The value of one guard of the current mode (the same as Guards() computes for it).
  double GuardValueAt(const GuardValue& which, double t, const StateVec& y) const;
  bool AllOff() const { return modes_[0] == TipMode::kOff && modes_[1] == TipMode::kOff; }

  /// Advances to t_stop or the first guard crossing; returns the guard that fired, if any.
  std::optional<GuardValue> AdvanceAccurate(double t_stop);
  /// Moves (t_, y_) to within event_time_tolerance past the real crossing of `which` on the
  /// step [t_, t_ + h] that ended at (y1, f1); t_est is the crossing on the step's interpolant.
  double RefineOnRealSteps(const GuardValue& which, double base, double t_est, double h, const StateVec& y1,
                           const StateVec& f0, const StateVec& f1, double g_start, double g_end);
  /// Max over components of |e_i| / (atol + rtol max(|ya_i|, |yb_i|)): the step's error norm.
  double ErrorNorm(const StateVec& e, const StateVec& ya, const StateVec& yb) const;
  /// Starting step for a phase from (t_, y_) with slope f0 (one extra evaluation).
  double StartingStep(const StateVec& f0) const;
  std::optional<GuardValue> AdvanceFlight(double t_stop);
  std::optional<GuardValue> AdvanceEuler(double t_stop);
  void AdvanceGrounded(double t_stop);
  StateVec FlightState(double t) const;

  // --- events ---
  void SelectModes(const std::array<int, 2>& exclude);
  void ApplyImpulse(const Drive& before, const Drive& after, ImpulseKind kind, int collider,
                    const char* name, const char* tip_name);
  void ActuationEvents(double t);
  void HandleGuard(const GuardValue& g);
  void StrokeBoundaries(double t, bool stop_side, double impulsive_leg_work);
  bool CheckSuccessNow();
  void Record();
  void Fault(const std::string& why) {
    done_ = true;
    res_.outcome = Outcome::kNumericalFault;
    res_.reason = why;
  }
  /// Counts one integrator step (accepted or rejected) against the trial's caps; true, with the
  /// trial ended as a numerical fault, once a cap is passed (issue 17: no accepted input may
  /// hang a sweep). The wall clock is read every 256 steps.
  bool OverBudget() {
    ++attempted_steps_;
    const auto& st = spec_.settings;
    if (attempted_steps_ > st.max_steps) {
      Fault("step cap: more than " + std::to_string(st.max_steps) + " integrator steps (template.max_steps) at t = " +
            std::to_string(t_) + " s");
      return true;
    }
    if ((attempted_steps_ & 255) == 0) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
      if (wall > st.max_trial_wall_s) {
        Fault("wall-clock cap: the trial ran past " + model::FormatDouble(st.max_trial_wall_s) +
              " s (template.max_trial_wall_s) at t = " + std::to_string(t_) + " s");
        return true;
      }
    }
    return false;
  }
  bool Finite() const { return y_.allFinite(); }
  void Count(const char* name, long n = 1) { res_.counts[name] += n; }
  void Finalize();
  void Succeed(int tip);
  /// E_collision's window closes when the stroke after the first one starts, or would start:
  /// the first stroke's stop plus one leg hold (Sec. V.B), so a single-stroke run and a whole
  /// attempt share the same budget.
  double WindowEnd() const {
    if (budget_stroke_ < 0) return kInf;
    return profile_.strokes()[static_cast<std::size_t>(budget_stroke_)].t_stop + spec_.actuation.leg_hold;
  }

  const TrialSpec& spec_;
  const model::RobotParams& robot_;
  ContactTolerances tol_;
  model::ActuationProfile profile_;
  Rkf78 stepper_;
  std::vector<model::TrajectorySample>* trajectory_;

  double t_ = 0;
  StateVec y_ = StateVec::Zero();
  TipModes modes_{TipMode::kStick, TipMode::kStick};
  double phase_omega_w_ = 0, phase_omega_l_ = 0;
  bool wing_started_ = false;
  double h_ = 1e-4;  ///< last accepted step size (s), a starting guess for the next phase
  long events_ = 0;
  long attempted_steps_ = 0;  ///< accepted and rejected integrator steps, against max_steps
  std::chrono::steady_clock::time_point wall_start_ = std::chrono::steady_clock::now();
  bool done_ = false;
  model::TrialResult res_;

  // Impulsive work, summed over the trial (J).
  double imp_wing_ = 0, imp_leg_ = 0, imp_contact_ = 0;

  // Budget bookkeeping (Sec. V.B).
  bool after_wing_stop_ = false;
  int budget_stroke_ = -1;          ///< index into profile_.strokes(), -1 until known
  bool budget_pending_ = false;     ///< the budget stroke is the next one to start
  bool budget_stroke_done_ = false;
  bool window_open_ = false;        ///< collisions count toward E_collision
  double stroke_start_leg_work_ = 0, stroke_W_start_ = 0;
  int current_stroke_ = -1;
  double pending_control_start_ = kInf;
  bool control_triggered_ = false;
  ImpulseResult last_impulse_;
  // One-entry cache of the last contact solve (see Solve).
  mutable bool cache_valid_ = false, cache_grounded_ = false;
  mutable double cache_t_ = 0, cache_ww_ = 0, cache_wl_ = 0;
  mutable StateVec cache_y_ = StateVec::Zero();
  mutable TipModes cache_modes_{TipMode::kOff, TipMode::kOff};
  mutable ContactSolution cache_sol_;
  // Flight phase origin (closed-form ballistic motion).
  double flight_t0_ = 0, flight_phi0_ = 0, flight_phid_ = 0;
  Vec2 flight_pC_ = Vec2::Zero(), flight_vC_ = Vec2::Zero();
};

ContactSolution Simulator::Solve(double t, const StateVec& y, const Kinematics& k) const {
  // The guards at a step's end ask for the same (t, y, modes) as the step's last stage: reuse it.
  if (cache_valid_ && t == cache_t_ && y == cache_y_ && modes_ == cache_modes_ && grounded() == cache_grounded_ &&
      phase_omega_w_ == cache_ww_ && phase_omega_l_ == cache_wl_) {
    return cache_sol_;
  }
  const ContactSolution sol = SolveUncached(t, k);
  cache_valid_ = true;
  cache_t_ = t;
  cache_y_ = y;
  cache_modes_ = modes_;
  cache_grounded_ = grounded();
  cache_ww_ = phase_omega_w_;
  cache_wl_ = phase_omega_l_;
  cache_sol_ = sol;
  return sol;
}

ContactSolution Simulator::SolveUncached(double t, const Kinematics& k) const {
  if (grounded()) {
    // Before the wings open the body lies on the ground (B at z = 0 with the wings closed): the
    // ground holds it still and only the leg moves (docs/template.md).
    ContactSolution sol;
    sol.solved = true;
    const Vec2 g(0.0, -robot_.gravity);
    sol.leg_torque = CrossY(k.r_BL, robot_.leg_mass * (k.c_L - g));
    sol.leg_power = sol.leg_torque * PhaseDrive(t).omega_l;
    return sol;
  }
  return SolveContactModes(robot_, k, PhaseDrive(t), modes_);
}

StateVec Simulator::Rhs(double t, const StateVec& y) const {
  const Kinematics k = KinAt(t, y);
  const ContactSolution sol = Solve(t, y, k);
  StateVec dy;
  dy.segment<3>(0) = y.segment<3>(3);
  dy.segment<3>(3) = sol.qdd;
  dy(kWingWork) = sol.wing_power;
  dy(kLegWork) = sol.leg_power;
  dy(kFrictionWork) = sol.friction_power;
  return dy;
}

void Simulator::Guards(double t, const StateVec& y, std::vector<GuardValue>* out) const {
  out->clear();
  if (grounded()) return;
  const Kinematics k = KinAt(t, y);
  const ContactSolution sol = Solve(t, y, k);
  const bool both_stick = modes_[0] == TipMode::kStick && modes_[1] == TipMode::kStick;
  for (std::size_t i = 0; i < 2; ++i) {
    const int tip = static_cast<int>(i);
    const TipKinematics& tk = k.tip[i];
    const Vec2& f = sol.force[i];
    switch (modes_[i]) {
      case TipMode::kOff:
        out->push_back({GuardKind::kCollision, tip, tk.p.y(), 1e-3 * tol_.height});
        break;
      case TipMode::kStick:
        out->push_back({GuardKind::kLiftoff, tip, f.y(), 1e-3 * tol_.force});
        if (!both_stick) {
          out->push_back({GuardKind::kSlip, tip, robot_.friction * f.y() - std::abs(f.x()), 1e-3 * tol_.force});
        }
        break;
      case TipMode::kSlideNeg:
      case TipMode::kSlidePos:
        out->push_back({GuardKind::kLiftoff, tip, f.y(), 1e-3 * tol_.force});
        out->push_back({GuardKind::kSlideStop, tip, SlideSign(modes_[i]) * tk.v.x(), 1e-3 * tol_.speed});
        break;
    }
    if (InContact(modes_[i])) {
      // Success: the CoM passes vertically over this contact tip, outward (Sec. V.A, Fig. 4A).
      const double s = model::TipSign(static_cast<model::Tip>(i));
      out->push_back({GuardKind::kSuccess, tip, -s * (k.p_C.x() - tk.p.x()), 1e-3 * tol_.height});
    }
  }
  if (both_stick) {
    const double n = sol.force[0].y() + sol.force[1].y();
    const double tt = sol.force[0].x() + sol.force[1].x();
    out->push_back({GuardKind::kConeTotal, -1, robot_.friction * n - std::abs(tt), 1e-3 * tol_.force});
  }
}

double Simulator::GuardValueAt(const GuardValue& which, double t, const StateVec& y) const {
  // Kinematic guards need no contact solve; force guards do (and hit the solve cache when they can).
  const Kinematics k = KinAt(t, y);
  const auto ui = static_cast<std::size_t>(std::max(which.tip, 0));
  const double s = model::TipSign(static_cast<model::Tip>(ui));
  switch (which.kind) {
    case GuardKind::kCollision:
      return k.tip[ui].p.y();
    case GuardKind::kSlideStop:
      return SlideSign(modes_[ui]) * k.tip[ui].v.x();
    case GuardKind::kSuccess:
      return -s * (k.p_C.x() - k.tip[ui].p.x());
    case GuardKind::kLiftoff:
    case GuardKind::kSlip:
    case GuardKind::kConeTotal:
      break;
  }
  const ContactSolution sol = Solve(t, y, k);
  if (which.kind == GuardKind::kLiftoff) return sol.force[ui].y();
  if (which.kind == GuardKind::kSlip) return robot_.friction * sol.force[ui].y() - std::abs(sol.force[ui].x());
  const double n = sol.force[0].y() + sol.force[1].y(), tt = sol.force[0].x() + sol.force[1].x();
  return robot_.friction * n - std::abs(tt);
}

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
      h_ = h * (std::isfinite(en) ? std::max(0.2, 0.9 * std::pow(en, -Rkf78::kErrorExponent)) : 0.1);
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
        return GuardValueAt(g1[j], tau, HermiteAt(y_, f0, y1, f1, h, (tau - t_) / h)) - base[j] + eps;
      };
      const double tr = IsolateCrossing(G, t_, t_ + h, g0[j].g - base[j] + eps, g1[j].g - base[j] + eps,
                                        st.event_time_tolerance);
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
    const double sc = st.absolute_tolerance + st.relative_tolerance * std::max(std::abs(ya(i)), std::abs(yb(i)));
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
  const double h1 = dm <= 1e-15 ? std::max(1e-6, 1e-3 * h0) : std::pow(0.01 / dm, Rkf78::kErrorExponent);
  return std::min(100 * h0, h1);
}

double Simulator::RefineOnRealSteps(const GuardValue& which, double base, double t_est, double h,
                                    const StateVec& y1, const StateVec& f0, const StateVec& f1, double g_start,
                                    double g_end) {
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
  const double slope = (G_interp(t_est) - G_interp(std::max(t_, t_est - dt_slope))) / std::min(dt_slope, t_est - t_);
  double a = t_, b = t_ + h, Ga = g_start - base + eps, Gb = g_end - base + eps;
  StateVec ys;
  double t_try = t_est;
  for (int newton = 0; newton < kNewtonSteps && slope < 0 && std::isfinite(slope); ++newton) {
    const double Gt = G_real(t_try, &ys);
    // The first real state is usually off the root by the interpolant's error (1e-10 to 1e-8 s
    // at the default tolerances): a Heun step that short from it is exact far below the tolerances (local error
    // delta^3 |y'''| / 12 < 1e-14 for delta <= kShortStep even at a jerk of 1e5 per s^3) and
    // costs two evaluations instead of a 13-stage step from t_.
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
  auto G = [&](double tau, int tip) { return height(tau, tip) - base[static_cast<std::size_t>(tip)] + eps; };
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
      const double tr = IsolateCrossing(Gi, ta, tb, ga[ui], gb[ui], spec_.settings.event_time_tolerance);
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
  y_(kLegWork) += robot_.leg_mass * robot_.gravity * robot_.leg_length * (std::cos(psi1) - std::cos(psi0));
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

void Simulator::Record() {
  if (!trajectory_) return;
  const Drive d = DriveAt(t_);
  const Kinematics k = CalcKinematics(robot_, q(), qd(), Drive{d.theta_w, phase_omega_w_, d.theta_l, phase_omega_l_});
  trajectory_->push_back(model::TrajectorySample{t_, y_(0), y_(1), y_(2), d.theta_w, d.theta_l,
                                                 CalcKineticEnergy(robot_, k), CalcPotentialEnergy(robot_, k),
                                                 grounded() ? "grounded" : ModesName(modes_), y_(3), y_(4), y_(5)});
}

void Simulator::SelectModes(const std::array<int, 2>& exclude) {
  if (grounded() || done_) return;
  const Drive d = DriveAt(t_);
  const Kinematics k = CalcKinematics(robot_, q(), qd(), d);
  ModeChoice c = ChooseContactModes(robot_, tol_, k, d, exclude);
  if (c.fallback) {
    // Painleve inconsistency: no contact mode is consistent (a sliding tip with mu = 1 and no
    // roll inertia). Resolved as an impact without collision: the touching tips are jammed by an
    // impulse (stick first), then the modes are chosen again (docs/template.md).
    Count("painleve_jam");
    ApplyImpulse(d, d, ImpulseKind::kActuation, -1, "painleve_jam", "");
    const Kinematics kj = CalcKinematics(robot_, q(), qd(), d);
    c = ChooseContactModes(robot_, tol_, kj, d, {0, 0});
    if (c.fallback) Count("no_consistent_contact_mode");
  }
  if (c.consistent_count > 1) Count("ambiguous_contact_mode");
  if (c.modes != modes_) {
    model::EventRecord e;
    e.t = t_;
    e.kind = "contact_mode";
    e.modes_before = ModesName(modes_);
    e.modes_after = ModesName(c.modes);
    res_.events.push_back(e);
    modes_ = c.modes;
  }
}

void Simulator::ApplyImpulse(const Drive& before, const Drive& after, ImpulseKind kind, int collider,
                             const char* name, const char* tip_name) {
  const Kinematics k = CalcKinematics(robot_, q(), qd(), before);
  ImpulseResult r;
  if (grounded()) {
    // The ground under the body holds it: only the leg's velocity changes, all by the motor.
    r.qd_plus = Vec3::Zero();
    r.modes = modes_;
    const Kinematics kp = CalcKinematics(robot_, q(), r.qd_plus, after);
    r.dE = CalcKineticEnergy(robot_, kp) - CalcKineticEnergy(robot_, k);
    r.motor_work_leg = r.dE;
    r.consistent_count = 1;
  } else {
    r = SolveImpulse(robot_, tol_, k, before, after, kind, collider, spec_.settings.airborne_leg_rule,
                     spec_.settings.pivot_impulse_rule);
    const bool airborne = k.tip[0].p.y() > tol_.height && k.tip[1].p.y() > tol_.height;
    if (airborne && before.omega_l != after.omega_l) Count("airborne_leg_events");
    if (r.consistent_count > 1) Count("ambiguous_impulse");
    if (r.fallback) Count("no_consistent_impulse");
    if (r.cone_exit) Count("impulse_cone_exit");
    if (r.rest_forced) Count("rest_forced");
    if (kind == ImpulseKind::kActuation && before.omega_w == 0 && after.omega_w > 0) Count("wing_start_impulse");
  }
  y_.segment<3>(3) = r.qd_plus;
  imp_wing_ += r.motor_work_wing;
  imp_leg_ += r.motor_work_leg;
  imp_contact_ += r.contact_work;
  model::EventRecord e;
  e.t = t_;
  e.kind = name;
  e.tip = tip_name;
  e.dE = r.dE;
  e.contact_work = r.contact_work;
  e.motor_work = r.motor_work_wing + r.motor_work_leg;
  e.modes_before = grounded() ? "grounded" : ModesName(modes_);
  if (!grounded()) modes_ = r.modes;
  e.modes_after = grounded() ? "grounded" : ModesName(modes_);
  res_.events.push_back(e);
  last_impulse_ = r;
  ++events_;
}

void Simulator::StrokeBoundaries(double t, bool stop_side, double impulsive_leg_work) {
  const auto& strokes = profile_.strokes();
  for (std::size_t i = 0; i < strokes.size(); ++i) {
    const double edge = stop_side ? strokes[i].t_stop : strokes[i].t_start;
    if (std::abs(edge - t) > 1e-12) continue;
    const int idx = static_cast<int>(i);
    if (stop_side) {
      if (idx == budget_stroke_ && !budget_stroke_done_) {
        res_.budget.W_start = stroke_W_start_;
        res_.budget.W_rotation = y_(kLegWork) - stroke_start_leg_work_;
        res_.budget.W_stop = impulsive_leg_work;
        budget_stroke_done_ = true;
      }
      current_stroke_ = -1;
    } else {
      current_stroke_ = idx;
      stroke_start_leg_work_ = y_(kLegWork);
      stroke_W_start_ = impulsive_leg_work;
      if (budget_pending_) {
        budget_stroke_ = idx;
        budget_pending_ = false;
      } else if (budget_stroke_done_ && window_open_) {
        window_open_ = false;  // the next stroke starts: E_collision's window closes (Sec. V.B)
        res_.budget.window_end = std::min(t_, WindowEnd());
      }
    }
  }
}

void Simulator::ActuationEvents(double t_bp) {
  const auto& wing = profile_.wing();
  const auto& leg = profile_.leg();
  Drive before{wing.Angle(t_), wing.RateBefore(t_bp), leg.Angle(t_), leg.RateBefore(t_bp)};
  // Simultaneous motor events are applied as the limit of the wing event coming just after the
  // leg's (docs/template.md): leg stop, then leg start, then the wing event. So at phase 0 the leg
  // starts on the ground (body held still) and the wings then open with the leg moving, the same
  // as at phase 1e-9, and phase 0 mirrors phase 0.5 (test PhaseZeroIsTheLimitFromAbove).
  const double l0 = before.omega_l, l1 = leg.Rate(t_bp);
  double stop_work = 0, start_work = 0;
  if (l0 != 0 && l0 != l1) {
    Drive after = before;
    after.omega_l = 0;
    ApplyImpulse(before, after, ImpulseKind::kActuation, -1, "leg_stop", "");
    stop_work = last_impulse_.motor_work_leg;
    before = after;
  }
  StrokeBoundaries(t_bp, true, stop_work);
  if (l1 != 0 && before.omega_l != l1) {
    Drive after = before;
    after.omega_l = l1;
    ApplyImpulse(before, after, ImpulseKind::kActuation, -1, "leg_start", "");
    start_work = last_impulse_.motor_work_leg;
    before = after;
  }
  StrokeBoundaries(t_bp, false, start_work);
  const double w0 = before.omega_w, w1 = wing.Rate(t_bp);
  if (w0 != w1) {
    Drive after = before;
    after.omega_w = w1;
    const char* name = w0 == 0 && w1 > 0   ? "wing_start"
                       : w0 > 0 && w1 == 0 ? "wing_stop"
                       : w0 == 0 && w1 < 0 ? "wing_close_start"
                                           : "wing_close_stop";
    if (w0 == 0 && w1 > 0 && !wing_started_) {
      wing_started_ = true;  // the wings lift the body off the ground (impulse at theta_W = 0)
      modes_ = {TipMode::kStick, TipMode::kStick};
    }
    ApplyImpulse(before, after, ImpulseKind::kActuation, -1, name, "both");
    before = after;
    if (w0 > 0 && w1 == 0) {
      // Wing opening stops (Sec. IV.B.i): start of the energy budget (Sec. V.B). A stroke that
      // started at this same instant is already running (the leg events came first).
      after_wing_stop_ = true;
      window_open_ = true;
      res_.budget.window_start = t_;
      res_.budget.E0 = EnergyOf(CalcKinematics(robot_, q(), qd(), before));
      const auto& strokes = profile_.strokes();
      for (std::size_t i = 0; i < strokes.size(); ++i) {
        if (strokes[i].t_start <= t_ && t_ < strokes[i].t_stop) budget_stroke_ = static_cast<int>(i);
      }
      if (budget_stroke_ >= 0) {
        res_.budget.W_leg_before = stroke_W_start_ + (y_(kLegWork) - stroke_start_leg_work_);
      } else {
        budget_pending_ = true;
      }
    }
  }
  if (t_bp == pending_control_start_) {
    pending_control_start_ = kInf;
    profile_.StartLegStrokeAt(t_);
    ActuationEvents(t_);
    return;
  }
  SelectModes({0, 0});
  CheckSuccessNow();
}

bool Simulator::CheckSuccessNow() {
  if (done_ || grounded()) return false;
  const Kinematics k = CalcKinematics(robot_, q(), qd(), DriveAt(t_));
  for (std::size_t i = 0; i < 2; ++i) {
    if (!InContact(modes_[i])) continue;
    const double s = model::TipSign(static_cast<model::Tip>(i));
    if (s * (k.p_C.x() - k.tip[i].p.x()) > 0) {
      Succeed(static_cast<int>(i));
      return true;
    }
  }
  return false;
}

void Simulator::Succeed(int tip) {
  done_ = true;
  res_.t_success = t_;
  res_.side = model::TipName(static_cast<model::Tip>(tip));
  res_.outcome = t_ < profile_.t_close_start() ? Outcome::kSuccess : Outcome::kSuccessWhileClosing;
  res_.reason = std::string("CoM passed over the ") + res_.side + " wing tip";
}

void Simulator::HandleGuard(const GuardValue& g) {
  std::array<int, 2> exclude{0, 0};
  const auto ui = static_cast<std::size_t>(std::max(g.tip, 0));
  auto bit = [](TipMode m) { return 1 << static_cast<int>(m); };
  const char* tip = g.tip >= 0 ? model::TipName(static_cast<model::Tip>(g.tip)) : "both";
  switch (g.kind) {
    case GuardKind::kSuccess:
      Succeed(g.tip);
      return;
    case GuardKind::kCollision: {
      const Drive d = PhaseDrive(t_);
      const Kinematics k = CalcKinematics(robot_, q(), qd(), d);
      const std::size_t other = 1 - ui;
      // Rest threshold: an impact slower than rest_speed * sqrt(g R) while the other tip is on
      // the ground ends the rocking on both tips (Zeno guard, docs/template.md).
      const double v_rest = spec_.settings.rest_speed * std::sqrt(robot_.gravity * robot_.wing_length);
      const bool rest = k.tip[other].p.y() <= tol_.height && std::abs(k.tip[ui].v.y()) < v_rest;
      // Both tips arriving together (the other one in flight but already on the ground): a double
      // collision, whose candidates are ordered without favouring either tip.
      const bool together = !rest && modes_[other] == TipMode::kOff && k.tip[other].p.y() <= tol_.height &&
                            k.tip[other].v.y() <= tol_.speed;
      if (rest) Count("rest_snaps");
      if (together) Count("double_collisions");
      const ImpulseKind kind = rest ? ImpulseKind::kRest : together ? ImpulseKind::kDoubleCollision : ImpulseKind::kCollision;
      ApplyImpulse(d, d, kind, g.tip, "collision", together ? "both" : tip);
      if (after_wing_stop_ && window_open_ && t_ < WindowEnd()) res_.budget.E_collision -= last_impulse_.dE;
      // Sec. VI control: the leg stroke starts right after the first collision after wing stop.
      if (after_wing_stop_ && profile_.waiting_for_control() && !control_triggered_) {
        control_triggered_ = true;
        if (profile_.LegHolding(t_)) {
          profile_.StartLegStrokeAt(t_);
          ActuationEvents(t_);
          return;
        }
        Count("control_deferred");
        for (const auto& s : profile_.strokes()) {
          if (s.t_start <= t_ && t_ < s.t_stop) pending_control_start_ = s.t_stop;
        }
      }
      SelectModes(exclude);
      CheckSuccessNow();
      return;
    }
    case GuardKind::kLiftoff:
      exclude[ui] = bit(TipMode::kStick) | bit(TipMode::kSlideNeg) | bit(TipMode::kSlidePos);
      break;
    case GuardKind::kSlip:
      exclude[ui] = bit(TipMode::kStick);
      if (modes_[1 - ui] == TipMode::kOff) Count("pivot_slip");
      break;
    case GuardKind::kConeTotal:
      exclude = {bit(TipMode::kStick), bit(TipMode::kStick)};
      break;
    case GuardKind::kSlideStop:
      exclude[ui] = bit(modes_[ui]);
      break;
  }
  model::EventRecord e;
  e.t = t_;
  e.kind = GuardEventName(g.kind);
  e.tip = tip;
  e.modes_before = ModesName(modes_);
  SelectModes(exclude);
  e.modes_after = ModesName(modes_);
  res_.events.push_back(e);
  ++events_;
  CheckSuccessNow();
}

model::TrialResult Simulator::Run() {
  const double t_end = profile_.t_end();
  // At rest on the ground, wings closed (theta_W = 0, so z_B = 0), leg up (Sec. IV).
  y_.setZero();
  res_.ledger.E_initial = EnergyOf(CalcKinematics(robot_, q(), qd(), Drive{}));
  Record();
  ActuationEvents(0.0);
  while (!done_) {
    if (events_ > spec_.settings.max_events) {
      done_ = true;
      res_.outcome = Outcome::kEventCap;
      res_.reason = "more than " + std::to_string(spec_.settings.max_events) + " hybrid events";
      break;
    }
    const double t_bp = std::min(profile_.NextBreakpoint(t_), pending_control_start_);
    const double t_stop = std::min(t_bp, t_end);
    phase_omega_w_ = profile_.wing().Rate(t_);
    phase_omega_l_ = profile_.leg().Rate(t_);
    std::optional<GuardValue> g;
    if (spec_.settings.integrator == model::Integrator::kPaperEuler) {
      g = AdvanceEuler(t_stop);
    } else if (grounded()) {
      AdvanceGrounded(t_stop);
    } else if (AllOff()) {
      g = AdvanceFlight(t_stop);
    } else {
      g = AdvanceAccurate(t_stop);
    }
    if (done_) break;
    if (!Finite()) {
      Fault("non-finite state at t = " + std::to_string(t_) + " s");
      break;
    }
    if (std::abs(y_(0)) > 100.0 * robot_.wing_length || std::abs(y_(1)) > 100.0 * robot_.wing_length) {
      Fault("blow-up: body more than 100 R from the start at t = " + std::to_string(t_) + " s");
      break;
    }
    if (g) {
      HandleGuard(*g);
    } else if (t_ >= t_end - 1e-15 || (t_stop == t_end && t_bp > t_end)) {
      if (t_bp <= t_end) ActuationEvents(t_bp);  // the closing stop itself at t_end
      if (!done_) {
        done_ = true;
        res_.outcome = Outcome::kFailure;
        res_.reason = "wings closed without rolling over";
      }
    } else {
      ActuationEvents(t_bp);
    }
  }
  Finalize();
  return res_;
}

void Simulator::Finalize() {
  res_.t_end = t_;
  // Ledger over the whole trial.
  model::Ledger& L = res_.ledger;
  L.E_final = EnergyOf(CalcKinematics(robot_, q(), qd(), DriveAt(t_)));
  L.wing_motor_work = y_(kWingWork) + imp_wing_;
  L.leg_motor_work = y_(kLegWork) + imp_leg_;
  L.friction_work = y_(kFrictionWork);
  L.impact_work = imp_contact_;
  L.residual = L.E_final - L.E_initial - (L.wing_motor_work + L.leg_motor_work + L.friction_work + L.impact_work);

  // Energy budget (Sec. V.B, Eq. 22).
  model::EnergyBudget& B = res_.budget;
  if (B.window_start >= 0 && B.window_end < 0) B.window_end = std::min(t_, WindowEnd());
  const auto& strokes = profile_.strokes();
  int k = budget_stroke_;
  if (k < 0) k = profile_.first_stroke();
  B.first_stroke = k;
  if (k >= 0 && !budget_stroke_done_ && budget_stroke_ == k && current_stroke_ == k) {
    B.W_start = stroke_W_start_;
    B.W_rotation = y_(kLegWork) - stroke_start_leg_work_;
  }
  const double t_leg_end = k >= 0 ? strokes[static_cast<std::size_t>(k)].t_stop : t_;
  B.theta_L_end = profile_.leg().Angle(std::isfinite(t_leg_end) ? t_leg_end : t_);
  const BarrierParams bp{spec_.point.wing_amplitude, B.theta_L_end, robot_.body_mass, robot_.leg_mass,
                         robot_.wing_length, robot_.leg_length};
  B.E_min = CalcRestPotential(bp, robot_.gravity);
  B.E_barrier = CalcBarrier(bp, robot_.gravity).value;
  B.W_wing = B.E0 - B.E_min - B.W_leg_before;
  B.W_leg = B.W_start + B.W_rotation + B.W_stop;
  B.E_cum = B.W_wing + B.W_leg - B.E_collision;
  B.margin = B.E_cum - B.E_barrier;
  B.complete = after_wing_stop_ && budget_stroke_done_;
  res_.predicted_success = B.margin > 0;

  if (res_.t_success >= 0 && k >= 0) {
    int n = 0;
    for (std::size_t i = static_cast<std::size_t>(k); i < strokes.size(); ++i) {
      if (strokes[i].t_start <= res_.t_success) ++n;
    }
    res_.success_stroke = n;
  }
  for (const char* c : {"ambiguous_contact_mode", "no_consistent_contact_mode", "ambiguous_impulse",
                        "no_consistent_impulse", "impulse_cone_exit", "pivot_slip", "airborne_leg_events",
                        "rest_snaps", "rest_forced", "painleve_jam", "double_collisions", "control_deferred", "wing_start_impulse"}) {
    res_.counts.emplace(c, 0);
  }
}

}  // namespace

TrialSpec MakeTrialSpec(const model::ExperimentSpec& e, const model::TrialPoint& point) {
  return TrialSpec{e.robot, e.actuation, point, e.template_settings, e.control};
}

model::TrialResult RunTemplateTrial(const TrialSpec& spec, std::vector<model::TrajectorySample>* trajectory) {
  Simulator sim(spec, trajectory);
  return sim.Run();
}

}  // namespace selfright::tmpl
