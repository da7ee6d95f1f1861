// The energy budget (Sec. V.B) per leg stroke, success, and the ledger closed at the end.
#include <algorithm>
#include <cmath>

#include "barrier.h"
#include "hybrid_simulator.h"

namespace selfright::tmpl::detail {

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

void Simulator::Finalize() {
  res_.t_end = t_;
  // Ledger over the whole trial.
  model::Ledger& L = res_.ledger;
  L.E_final = EnergyOf(CalcKinematics(robot_, q(), qd(), DriveAt(t_)));
  L.wing_motor_work = y_(kWingWork) + imp_wing_;
  L.leg_motor_work = y_(kLegWork) + imp_leg_;
  L.friction_work = y_(kFrictionWork);
  L.impact_work = imp_contact_;
  L.residual = L.E_final - L.E_initial -
               (L.wing_motor_work + L.leg_motor_work + L.friction_work + L.impact_work);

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
  const BarrierParams bp{spec_.point.wing_amplitude, B.theta_L_end,
                         robot_.body_mass,           robot_.leg_mass,
                         robot_.wing_length,         robot_.leg_length};
  B.E_min = CalcRestPotential(bp, robot_.gravity);
  const Barrier barrier = CalcBarrier(bp, robot_.gravity);
  B.E_barrier = barrier.value;
  B.E_barrier_left = barrier.left;
  B.E_barrier_right = barrier.right;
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
                        "no_consistent_impulse", "impulse_cone_exit", "pivot_slip",
                        "airborne_leg_events", "rest_snaps", "rest_forced", "painleve_jam",
                        "double_collisions", "control_deferred", "wing_start_impulse"}) {
    res_.counts.emplace(c, 0);
  }
}
}  // namespace selfright::tmpl::detail
