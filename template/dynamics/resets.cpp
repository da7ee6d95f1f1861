// Resets: contact modes chosen again, impulses (collisions, motor starts and stops) and the
// actuation events at the profiles' breakpoints.
#include <algorithm>
#include <cmath>

#include "hybrid_simulator.h"

namespace selfright::tmpl::detail {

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
    ApplyImpulse(d, d, ImpulseKind::kActuation, -1, model::EventKind::kPainleveJam,
                 model::Part::kNone);
    const Kinematics kj = CalcKinematics(robot_, q(), qd(), d);
    c = ChooseContactModes(robot_, tol_, kj, d, {0, 0});
    if (c.fallback) Count("no_consistent_contact_mode");
  }
  if (c.consistent_count > 1) Count("ambiguous_contact_mode");
  if (c.modes != modes_) {
    model::EventRecord e;
    e.t = t_;
    e.step = res_.steps;
    e.kind = model::EventKind::kContactMode;
    e.modes_before = ModesName(modes_);
    e.modes_after = ModesName(c.modes);
    res_.events.push_back(e);
    modes_ = c.modes;
  }
}

void Simulator::ApplyImpulse(const Drive& before, const Drive& after, ImpulseKind kind,
                             int collider, model::EventKind name, model::Part tip_name) {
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
    r = SolveImpulse(robot_, tol_, k, before, after, kind, collider,
                     spec_.settings.airborne_leg_rule, spec_.settings.pivot_impulse_rule);
    const bool airborne = k.tip[0].p.y() > tol_.height && k.tip[1].p.y() > tol_.height;
    if (airborne && before.omega_l != after.omega_l) Count("airborne_leg_events");
    if (r.consistent_count > 1) Count("ambiguous_impulse");
    if (r.fallback) Count("no_consistent_impulse");
    if (r.cone_exit) Count("impulse_cone_exit");
    if (r.rest_forced) Count("rest_forced");
    if (kind == ImpulseKind::kActuation && before.omega_w == 0 && after.omega_w > 0)
      Count("wing_start_impulse");
  }
  y_.segment<3>(3) = r.qd_plus;
  imp_wing_ += r.motor_work_wing;
  imp_leg_ += r.motor_work_leg;
  imp_contact_ += r.contact_work;
  model::EventRecord e;
  e.t = t_;
  e.step = res_.steps;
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
    ApplyImpulse(before, after, ImpulseKind::kActuation, -1, model::EventKind::kLegStop,
                 model::Part::kNone);
    stop_work = last_impulse_.motor_work_leg;
    before = after;
  }
  StrokeBoundaries(t_bp, true, stop_work);
  if (l1 != 0 && before.omega_l != l1) {
    Drive after = before;
    after.omega_l = l1;
    ApplyImpulse(before, after, ImpulseKind::kActuation, -1, model::EventKind::kLegStart,
                 model::Part::kNone);
    start_work = last_impulse_.motor_work_leg;
    before = after;
  }
  StrokeBoundaries(t_bp, false, start_work);
  const double w0 = before.omega_w, w1 = wing.Rate(t_bp);
  if (w0 != w1) {
    Drive after = before;
    after.omega_w = w1;
    const model::EventKind name = w0 == 0 && w1 > 0   ? model::EventKind::kWingStart
                                  : w0 > 0 && w1 == 0 ? model::EventKind::kWingStop
                                  : w0 == 0 && w1 < 0 ? model::EventKind::kWingCloseStart
                                                      : model::EventKind::kWingCloseStop;
    if (w0 == 0 && w1 > 0 && !wing_started_) {
      wing_started_ = true;  // the wings lift the body off the ground (impulse at theta_W = 0)
      modes_ = {TipMode::kStick, TipMode::kStick};
    }
    ApplyImpulse(before, after, ImpulseKind::kActuation, -1, name, model::Part::kBoth);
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
        if (strokes[i].t_start <= t_ && t_ < strokes[i].t_stop)
          budget_stroke_ = static_cast<int>(i);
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

void Simulator::HandleGuard(const GuardValue& g) {
  std::array<int, 2> exclude{0, 0};
  model::EventKind event_kind = model::EventKind::kLiftoff;
  const auto ui = static_cast<std::size_t>(std::max(g.tip, 0));
  auto bit = [](TipMode m) { return 1 << static_cast<int>(m); };
  const model::Part tip =
      g.tip >= 0 ? model::PartOf(static_cast<model::Tip>(g.tip)) : model::Part::kBoth;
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
      const double v_rest =
          spec_.settings.rest_speed * std::sqrt(robot_.gravity * robot_.wing_length);
      const bool rest = k.tip[other].p.y() <= tol_.height && std::abs(k.tip[ui].v.y()) < v_rest;
      // Both tips arriving together (the other one in flight but already on the ground): a double
      // collision, whose candidates are ordered without favouring either tip.
      const bool together = !rest && modes_[other] == TipMode::kOff &&
                            k.tip[other].p.y() <= tol_.height && k.tip[other].v.y() <= tol_.speed;
      if (rest) Count("rest_snaps");
      if (together) Count("double_collisions");
      const ImpulseKind kind = rest       ? ImpulseKind::kRest
                               : together ? ImpulseKind::kDoubleCollision
                                          : ImpulseKind::kCollision;
      ApplyImpulse(d, d, kind, g.tip, model::EventKind::kCollision,
                   together ? model::Part::kBoth : tip);
      if (after_wing_stop_ && window_open_ && t_ < WindowEnd())
        res_.budget.E_collision -= last_impulse_.dE;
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
      event_kind = model::EventKind::kSlip;
      exclude[ui] = bit(TipMode::kStick);
      if (modes_[1 - ui] == TipMode::kOff) Count("pivot_slip");
      break;
    case GuardKind::kConeTotal:
      event_kind = model::EventKind::kSlip;
      exclude = {bit(TipMode::kStick), bit(TipMode::kStick)};
      break;
    case GuardKind::kSlideStop:
      event_kind = model::EventKind::kSlideStop;
      exclude[ui] = bit(modes_[ui]);
      break;
  }
  model::EventRecord e;
  e.t = t_;
  e.step = res_.steps;
  e.kind = event_kind;
  e.tip = tip;
  e.modes_before = ModesName(modes_);
  SelectModes(exclude);
  e.modes_after = ModesName(modes_);
  res_.events.push_back(e);
  ++events_;
  CheckSuccessNow();
}
}  // namespace selfright::tmpl::detail
