// The template's hybrid simulation: continuous dynamics (the contact solve and its cache), the
// run loop, and the entry points. Its other parts are listed in hybrid_simulator.h.
#include "simulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include "barrier.h"
#include "contact.h"
#include "hybrid_simulator.h"
#include "kinematics.h"
#include "model/actuation.h"
#include "model/errors.h"
#include "model/number_format.h"
#include "rkf78.h"

namespace selfright::tmpl {

namespace detail {

ContactSolution Simulator::Solve(double t, const StateVec& y, const Kinematics& k) const {
  // The guards at a step's end ask for the same (t, y, modes) as the step's last stage: reuse it.
  if (cache_valid_ && t == cache_t_ && y == cache_y_ && modes_ == cache_modes_ &&
      grounded() == cache_grounded_ && phase_omega_w_ == cache_ww_ && phase_omega_l_ == cache_wl_) {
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

void Simulator::Record() {
  if (!trajectory_) return;
  const Drive d = DriveAt(t_);
  const Kinematics k = CalcKinematics(robot_, q(), qd(),
                                      Drive{d.theta_w, phase_omega_w_, d.theta_l, phase_omega_l_});
  trajectory_->push_back(
      model::TrajectorySample{t_, y_(0), y_(1), y_(2), d.theta_w, d.theta_l,
                              CalcKineticEnergy(robot_, k), CalcPotentialEnergy(robot_, k),
                              grounded() ? "grounded" : ModesName(modes_), y_(3), y_(4), y_(5)});
}

void Simulator::RecordAfterEvent() {
  if (!trajectory_ || trajectory_->empty() || trajectory_->back().t != t_) return;
  // The drive rates from this instant on, as the next step will run with them.
  phase_omega_w_ = profile_.wing().Rate(t_);
  phase_omega_l_ = profile_.leg().Rate(t_);
  Record();
}

model::TrialResult Simulator::Run() {
  const double t_end = profile_.t_end();
  // At rest on the ground, wings closed (theta_W = 0, so z_B = 0), leg up (Sec. IV).
  y_.setZero();
  res_.ledger.E_initial = EnergyOf(CalcKinematics(robot_, q(), qd(), Drive{}));
  Record();
  ActuationEvents(0.0);
  RecordAfterEvent();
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
    if (std::abs(y_(0)) > 100.0 * robot_.wing_length ||
        std::abs(y_(1)) > 100.0 * robot_.wing_length) {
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
    // The state after the event, at the same instant as the step's last row (the state before
    // it): an impulse is a jump, and the trajectory keeps both sides of it.
    if (!done_) RecordAfterEvent();
  }
  Finalize();
  return res_;
}

}  // namespace detail

model::TrialResult RunTemplateTrial(const TrialSpec& spec,
                                    std::vector<model::TrajectorySample>* trajectory) {
  if (!spec.control.wing_cycle_periods.empty()) return RunRepeatedTemplateTrial(spec, trajectory);
  detail::Simulator sim(spec, trajectory);
  return sim.Run();
}

}  // namespace selfright::tmpl
