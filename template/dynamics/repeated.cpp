// The template's repeated attempts (docs/template.md, "Repeated attempts"). The template's robot
// is a point body on two massless wing links: it has no shell to land on, so when its wings close
// after a failed attempt it settles on its back at rest, the grounded state every trial starts in,
// while its prescribed leg keeps oscillating. Attempt k is then the template's single attempt at
// the leg phase phi_k its wings open at, shifted in time by whole leg periods, and it is run as
// that: what a failed attempt leaves behind beyond the leg's motion (a rocking body, a drifted
// pose) is carried only by the anchors, whose bodies do land.
#include "model/repeated.h"

#include <cmath>

#include "simulator.h"

namespace selfright::tmpl {

namespace {

/// Moves a single attempt's record to its place on the repeated trial's clock.
void ShiftTimes(model::TrialResult& r, double offset) {
  if (r.t_success >= 0) r.t_success += offset;
  r.t_end += offset;
  for (model::EventRecord& e : r.events) e.t += offset;
  if (r.budget.window_start >= 0) r.budget.window_start += offset;
  if (r.budget.window_end >= 0) r.budget.window_end += offset;
}

/// The fields that say how a trial ended.
void CopyEnding(model::TrialResult& to, const model::TrialResult& from) {
  to.outcome = from.outcome;
  to.reason = from.reason;
  to.side = from.side;
  to.t_success = from.t_success;
  to.success_stroke = from.success_stroke;
  to.t_end = from.t_end;
}

/// Adds attempt `r`'s ledger to the trial's; the energy the body loses settling on its back
/// between attempts (from the last attempt's end to the next one's rest) is the ground's work.
void AddLedger(model::Ledger& total, const model::Ledger& r) {
  total.impact_work += r.E_initial - total.E_final;
  total.wing_motor_work += r.wing_motor_work;
  total.leg_motor_work += r.leg_motor_work;
  total.friction_work += r.friction_work;
  total.impact_work += r.impact_work;
  total.residual += r.residual;
  total.E_final = r.E_final;
}

}  // namespace

model::TrialResult RunRepeatedTemplateTrial(const TrialSpec& spec,
                                            std::vector<model::TrajectorySample>* trajectory) {
  const model::ActuationParams& act = spec.actuation;
  const std::vector<double> starts =
      model::WingCycleStarts(act, spec.point.phase, spec.control.wing_cycle_periods);
  model::TrialResult out, first;  // the ending so far; the first attempt with what accumulates
  model::Ledger ledger;
  double x_drift = 0;  // m, where the body settled after the attempts so far
  for (std::size_t k = 0; k < starts.size(); ++k) {
    TrialSpec one = spec;
    one.control.wing_cycle_periods.clear();
    one.point.phase = k == 0 ? spec.point.phase : model::LegPhaseAt(act, starts[k]);
    // Whole leg periods before this attempt's own clock starts.
    const double offset = starts[k] - one.point.phase * act.leg_period;
    std::vector<model::TrajectorySample> part;
    model::TrialResult r = RunTemplateTrial(one, trajectory ? &part : nullptr);
    ShiftTimes(r, offset);
    if (trajectory) {
      // From where the last attempt ended: before that, this attempt's clock repeats the
      // grounded lead-in the last attempt's closing already covered.
      const double from = k == 0 ? -1.0 : out.t_end;
      double x_end = x_drift;
      for (model::TrajectorySample s : part) {
        s.t += offset;
        s.x_B += x_drift;
        x_end = s.x_B;
        if (s.t >= from) trajectory->push_back(s);
      }
      x_drift = x_end;
    }
    if (k == 0) {
      first = r;  // the first attempt's budget is the row's
    } else {
      AddLedger(ledger, r.ledger);
      first.events.insert(first.events.end(), r.events.begin(), r.events.end());
      for (const auto& [name, n] : r.counts) first.counts[name] += n;
      first.steps += r.steps;
    }
    if (k == 0) ledger = r.ledger;
    model::AttemptRecord a;
    a.phase = one.point.phase;
    a.t_start = starts[k];
    a.outcome = r.outcome;
    a.E_cum = r.budget.E_cum;
    a.margin = r.budget.margin;
    first.attempts.push_back(a);
    CopyEnding(out, r);  // the trial's ending is the last attempt's
    if (model::IsRighted(r.outcome)) {
      out.success_attempt = static_cast<int>(k) + 1;
      break;
    }
    if (r.outcome != model::Outcome::kFailure) break;  // a fault ends the trial, as the attempt's
  }
  CopyEnding(first, out);
  first.success_attempt = out.success_attempt;
  first.ledger = ledger;
  out = std::move(first);
  if (out.success_attempt == 0 && out.outcome == model::Outcome::kFailure) {
    out.reason = "not righted in " + std::to_string(starts.size()) + " wing cycles";
  }
  return out;
}

}  // namespace selfright::tmpl
