// The template's hybrid simulator, shared by the files that define its parts (internal to the
// dynamics target): simulator.cpp (continuous dynamics, the run loop), guards.cpp (every guard,
// defined once), isolation.cpp (stepping and event isolation), resets.cpp (modes, impulses and
// actuation events) and budget.cpp (the Sec. V budget, success and the ledger). The structure
// follows STYLE.md section 5; decisions are in docs/template.md.
#pragma once

#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "contact.h"
#include "kinematics.h"
#include "model/actuation.h"
#include "model/number_format.h"
#include "rkf78.h"
#include "simulator.h"

namespace selfright::tmpl::detail {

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
  double g;  ///< margin; fires below -eps
  double eps;
};

/// Guard baselines of a phase: see guards.cpp.
std::vector<double> Baselines(const std::vector<GuardValue>& g0);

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
  /// Every guard's margin, defined once (guards.cpp); `sol` is read by the force guards only.
  double GuardMargin(GuardKind kind, int tip, const Kinematics& k,
                     const ContactSolution& sol) const;
  /// How far below zero a margin must cross to fire: 1e-3 of the matching contact tolerance, so
  /// the state after the event is well inside the tolerance bands.
  double GuardTolerance(GuardKind kind) const;
  bool AllOff() const { return modes_[0] == TipMode::kOff && modes_[1] == TipMode::kOff; }

  /// Advances to t_stop or the first guard crossing; returns the guard that fired, if any.
  std::optional<GuardValue> AdvanceAccurate(double t_stop);
  /// Moves (t_, y_) to within event_time_tolerance past the real crossing of `which` on the
  /// step [t_, t_ + h] that ended at (y1, f1); t_est is the crossing on the step's interpolant.
  double RefineOnRealSteps(const GuardValue& which, double base, double t_est, double h,
                           const StateVec& y1, const StateVec& f0, const StateVec& f1,
                           double g_start, double g_end);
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
                    model::EventKind name, model::Part tip_name);
  void ActuationEvents(double t);
  void HandleGuard(const GuardValue& g);
  void StrokeBoundaries(double t, bool stop_side, double impulsive_leg_work);
  bool CheckSuccessNow();
  void Record();
  /// Records the state just after an event at the instant the last row has (its pre-event side).
  void RecordAfterEvent();
  void Fault(const std::string& why) {
    done_ = true;
    res_.outcome = Outcome::kNumericalFault;
    res_.reason = why;
  }
  /// Counts one integrator step (accepted or rejected) against the trial's caps; true, with the
  /// trial ended as a numerical fault, once a cap is passed (no accepted input may
  /// hang a sweep). The wall clock is read every 256 steps.
  bool OverBudget() {
    ++attempted_steps_;
    const auto& st = spec_.settings;
    if (attempted_steps_ > st.max_steps) {
      Fault("step cap: more than " + std::to_string(st.max_steps) +
            " integrator steps (template.max_steps) at t = " + std::to_string(t_) + " s");
      return true;
    }
    if ((attempted_steps_ & 255) == 0) {
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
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
    return profile_.strokes()[static_cast<std::size_t>(budget_stroke_)].t_stop +
           spec_.actuation.leg_hold;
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
  int budget_stroke_ = -1;       ///< index into profile_.strokes(), -1 until known
  bool budget_pending_ = false;  ///< the budget stroke is the next one to start
  bool budget_stroke_done_ = false;
  bool window_open_ = false;  ///< collisions count toward E_collision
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

}  // namespace selfright::tmpl::detail
