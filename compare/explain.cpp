#include "explain.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <utility>

#include "format.h"
#include "model/actuation.h"
#include "model/engines.h"
#include "model/frames.h"
#include "model/number_format.h"
#include "results.h"

namespace selfright::compare {
namespace {

double Mj(double joules) { return joules * 1e3; }

/// Two decimals with the sign always shown (a difference).
std::string Signed(double x) { return (x >= 0 ? "+" : "") + Fmt(x, 2); }

/// The sample nearest `t` (the trajectory is in time order).
const model::TrajectorySample* SampleAt(const std::vector<model::TrajectorySample>& traj,
                                        double t) {
  if (traj.empty()) return nullptr;
  const auto it =
      std::lower_bound(traj.begin(), traj.end(), t,
                       [](const model::TrajectorySample& s, double x) { return s.t < x; });
  if (it == traj.begin()) return &*it;
  if (it == traj.end()) return &traj.back();
  return (it->t - t < t - std::prev(it)->t) ? &*it : &*std::prev(it);
}

nlohmann::json StateAt(const ExplainRun& run, double t) {
  const model::TrajectorySample* s = SampleAt(run.trajectory, t);
  if (!s) return nullptr;
  return {{"t_s", s->t},
          {"tips", s->mode},
          {"roll_deg", model::RadToDeg(s->roll)},
          {"roll_rate_deg_per_s", model::RadToDeg(s->roll_rate)},
          {"z_B_m", s->z_B},
          {"energy_J", s->kinetic + s->potential}};
}

std::string StateText(const nlohmann::json& s) {
  if (s.is_null()) return "(no sample)";
  return "tips " + s["tips"].get<std::string>() + ", roll " + Fmt(s["roll_deg"].get<double>(), 2) +
         " deg, roll rate " + Fmt(s["roll_rate_deg_per_s"].get<double>(), 1) + " deg/s";
}

/// The parts of the margin whose differences explain compares, each with its sign in the margin.
/// W_wing and E_collision are taken together: the template books the robot's kinetic energy at
/// its instant wing stop (the body rising, and sliding sideways after a leg event that stuck a
/// tip) as W_wing and loses it at the landing, where an anchor's braking ramp spends part of it
/// before E0 is taken, so the two terms move together across engines (docs/anchor.md, "What E0
/// and W_wing hold in each engine") and only their difference compares.
enum class TermKind { kWingMinusCollision, kLeg, kBarrier };
struct Term {
  TermKind kind;
  const char* name;
  double (*value)(const model::EnergyBudget&);
  double sign;
};
constexpr Term kTerms[] = {
    {TermKind::kWingMinusCollision, "W_wing - E_collision",
     [](const model::EnergyBudget& b) { return b.W_wing - b.E_collision; }, 1.0},
    {TermKind::kLeg, "W_leg", [](const model::EnergyBudget& b) { return b.W_leg; }, 1.0},
    {TermKind::kBarrier, "E_barrier", [](const model::EnergyBudget& b) { return b.E_barrier; },
     -1.0},
};

nlohmann::json BudgetJson(const model::EnergyBudget& b) {
  return {{"E0_J", b.E0},
          {"E_min_J", b.E_min},
          {"W_wing_J", b.W_wing},
          {"W_leg_before_J", b.W_leg_before},
          {"W_leg_J", b.W_leg},
          {"W_start_J", b.W_start},
          {"W_rotation_J", b.W_rotation},
          {"W_stop_J", b.W_stop},
          {"E_collision_J", b.E_collision},
          {"E_cum_J", b.E_cum},
          {"E_barrier_J", b.E_barrier},
          {"margin_J", b.margin}};
}

/// Mechanical energy above the engine's own rest potential E_min at the start of each leg stroke
/// from the budget's first one, while the trial ran: index 0 is stroke 1 (the budget's). Above
/// E_min, so the anchors' wing rods (mass the template's wings lack) do not count. An anchor's is
/// read where its motor ramp begins, half a ramp before the nominal start: the middle of the ramp
/// has part of the stroke's start work in it already.
std::vector<double> StrokeEnergies(const experiment::ExperimentSpec& spec, const ExplainRun& run) {
  const model::ActuationProfile prof(spec.actuation, spec.point, spec.control.single_stroke, false);
  std::vector<double> out;
  const int first = run.result.budget.first_stroke;
  if (first < 0) return out;
  const double before = model::IsAnchor(run.engine) ? 0.5 * spec.anchor.motor_ramp : 0.0;
  for (std::size_t k = static_cast<std::size_t>(first); k < prof.strokes().size(); ++k) {
    const double t = prof.strokes()[k].t_start - before;
    if (t > run.result.t_end) break;
    const model::TrajectorySample* s = SampleAt(run.trajectory, t);
    out.push_back(s ? s->kinetic + s->potential - run.result.budget.E_min : std::nan(""));
  }
  return out;
}

/// The landings as "0.482 s both, 0.583 s left", the first `most` of them.
std::string LandingsText(const std::vector<Landing>& l, std::size_t most = SIZE_MAX) {
  std::string out;
  for (std::size_t i = 0; i < l.size() && i < most; ++i)
    out += (out.empty() ? "" : ", ") + Fmt(l[i].t, 3) + " s " + model::Name(l[i].tip);
  return out.empty() ? "none" : out;
}

/// What one anchor's difference from the template comes from.
struct Verdict {
  Cause cause = Cause::kUnexplained;
  std::string deciding, because;
};

/// A run that fails against its positive margin because it pivots toward the tip whose barrier
/// is the higher: the largest roll in its budget window (positive rolls right, frames.h) beyond
/// kPivotRollDeg, toward a side whose barrier is above E_barrier and above its E_cum.
bool TowardHigherBarrier(const ExplainRun& run, Verdict& v) {
  const model::EnergyBudget& b = run.result.budget;
  if (b.margin <= 0 || b.window_start < 0 || model::IsSuccess(run.result.outcome)) return false;
  const model::TrajectorySample* far = nullptr;
  for (const model::TrajectorySample& s : run.trajectory) {
    if (s.t < b.window_start || s.t > b.window_end) continue;
    if (!far || std::abs(s.roll) > std::abs(far->roll)) far = &s;
  }
  if (!far || std::abs(model::RadToDeg(far->roll)) < kPivotRollDeg) return false;
  const bool right = far->roll > 0;
  const double toward = right ? b.E_barrier_right : b.E_barrier_left;
  const double other = right ? b.E_barrier_left : b.E_barrier_right;
  if (!(toward > b.E_barrier) || !(b.E_cum < toward)) return false;
  const std::string e = model::EngineName(run.engine);
  v.cause = Cause::kRollsTowardHigherBarrier;
  v.deciding = "E_barrier of the " + std::string(right ? "right" : "left") + " tip";
  v.because = e + " fails with margin " + Signed(Mj(b.margin)) +
              " mJ: in the budget window its roll reaches " + Fmt(model::RadToDeg(far->roll), 1) +
              " deg at " + Fmt(far->t, 3) + " s, toward the " + (right ? "right" : "left") +
              " tip, whose barrier " + Fmt(Mj(toward), 2) + " mJ is above its E_cum " +
              Fmt(Mj(b.E_cum), 2) + " mJ; E_barrier counts the " + (right ? "left" : "right") +
              " tip's " + Fmt(Mj(other), 2) + " mJ";
  return true;
}

/// Outcomes differ while both margins have the same sign: decided outside the budget window.
Verdict OutsideTheWindow(const experiment::ExperimentSpec& spec, const ExplainRun& t,
                         const ExplainRun& a) {
  const ExplainRun& winner = model::IsSuccess(t.result.outcome) ? t : a;
  const ExplainRun& loser = &winner == &t ? a : t;
  const std::string w = model::EngineName(winner.engine), l = model::EngineName(loser.engine);
  Verdict v;
  if (TowardHigherBarrier(loser, v)) return v;
  const std::string margins = "margins " + Signed(Mj(t.result.budget.margin)) + " / " +
                              Signed(Mj(a.result.budget.margin)) +
                              " mJ (template / anchor) agree in sign";
  const int stroke = winner.result.success_stroke;
  if (stroke <= 1) {
    // The outcome inside the window contradicts one margin: the loser's when both are positive,
    // the winner's when both are negative.
    const bool positive = t.result.budget.margin > 0;
    v.cause = Cause::kMarginMissesOutcome;
    v.deciding = "none";
    v.because = margins + ", but " + (positive ? l + " fails" : w + " rolls over") +
                " within the budget window against its own Eq. 22 verdict";
    return v;
  }
  const std::vector<double> ew = StrokeEnergies(spec, winner), el = StrokeEnergies(spec, loser);
  const auto k = static_cast<std::size_t>(stroke - 1);
  v.cause = Cause::kLaterStroke;
  v.because = margins + "; " + w + " rolls over on leg stroke " + std::to_string(stroke) +
              ", after the budget window (stroke 1)";
  const std::string s = std::to_string(stroke);
  if (k < ew.size() && k < el.size()) {
    v.because += "; energy above rest (E - E_min) at that stroke's start: " + w + " " +
                 Fmt(Mj(ew[k]), 2) + " mJ, " + l + " " + Fmt(Mj(el[k]), 2) + " mJ";
    // More energy going into the stroke decides it; less, and the stroke itself differs.
    v.deciding = ew[k] > el[k] ? "energy at the start of stroke " + s
                               : "stroke " + s + " itself (" + w + " enters it with less energy)";
  } else {
    v.deciding = "stroke " + s;
  }
  return v;
}

/// Margins of opposite sign: the term whose difference decides, and what made it differ.
/// Where `count` ranks among the grid's counts of `engine`: the share of them below it and their
/// median, as words; false when there is no grid or the count is not in its top tenth.
bool UnusualCount(const LiftoffsOnGrid& grid, const std::string& engine, double count,
                  std::string& words) {
  const auto it = grid.find(engine);
  if (it == grid.end() || it->second.empty()) {
    words = "no grid to rank that count against";
    return false;
  }
  std::vector<double> v = it->second;
  std::sort(v.begin(), v.end());
  const double below =
      static_cast<double>(std::lower_bound(v.begin(), v.end(), count) - v.begin()) /
      static_cast<double>(v.size());
  const auto fewer =
      static_cast<std::size_t>(std::lower_bound(v.begin(), v.end(), count) - v.begin());
  words = std::to_string(fewer) + " of its " + std::to_string(v.size()) +
          " trials on the grid hop fewer times (median " + Fmt(v[v.size() / 2], 0) + ")";
  return below >= kUnusualCountShare;
}

Verdict DecidingTerm(const ExplainRun& t, const ExplainRun& a, const std::vector<Landing>& lt,
                     const std::vector<Landing>& la, const LiftoffsOnGrid& grid) {
  const model::EnergyBudget &bt = t.result.budget, &ba = a.result.budget;
  const double dm = ba.margin - bt.margin;
  const Term* best = nullptr;
  double best_c = 0;
  for (const Term& term : kTerms) {
    const double c = term.sign * (term.value(ba) - term.value(bt));
    if (c * dm > 0 && std::abs(c) > std::abs(best_c)) best = &term, best_c = c;
  }
  Verdict v;
  if (!best) return {Cause::kUnexplained, "none", "no term moves the margin the way it moved"};
  v.deciding = best->name;
  const std::string an = model::EngineName(a.engine);
  v.because = v.deciding + " " + Fmt(Mj(best->value(bt)), 2) + " mJ (template), " +
              Fmt(Mj(best->value(ba)), 2) + " mJ (" + an + "): " + Signed(Mj(best_c)) +
              " of the margin's " + Signed(Mj(dm)) + " mJ";
  if (best->kind == TermKind::kWingMinusCollision) {
    // What the wing phase left after the landings: rocking, another tip, or the opening itself.
    const long extra = static_cast<long>(la.size()) - static_cast<long>(lt.size());
    if (std::abs(extra) >= 2) {
      v.cause = Cause::kRocksAfterLanding;
      v.because += "; landings in the budget window: template " + std::to_string(lt.size()) + ", " +
                   an + " " + std::to_string(la.size());
    } else if (!lt.empty() && !la.empty() && lt[0].tip != la[0].tip) {
      v.cause = Cause::kLandsOnOtherTip;
      v.because += "; landings after the wing stop: template " + LandingsText(lt, 2) + ", " + an +
                   " " + LandingsText(la, 2);
    } else {
      // The tips hopping while the wings open is evidence only where this trial's hops stand
      // out from the grid's: every Bullet trial of the paper grid hops 2 or 3 times.
      const double hops = static_cast<double>(a.result.anchor.wing_tip_liftoffs_before_wing_stop);
      std::string rank;
      const bool unusual = hops > 0 && UnusualCount(grid, an, hops, rank);
      v.cause = unusual ? Cause::kTipsDifferWhileOpening : Cause::kUnexplained;
      v.because += "; " + an + "'s wing tips left the ground " + Fmt(hops, 0) +
                   " times while the wings opened, " + rank + "; E0 - E_min " +
                   Fmt(Mj(bt.E0 - bt.E_min), 2) + " / " + Fmt(Mj(ba.E0 - ba.E_min), 2) + " mJ";
    }
  } else if (best->kind == TermKind::kLeg) {
    const double ds = ba.W_start - bt.W_start, dr = ba.W_rotation - bt.W_rotation,
                 dp = ba.W_stop - bt.W_stop;
    const bool rotation = std::abs(dr) >= std::max(std::abs(ds), std::abs(dp));
    v.cause = rotation ? Cause::kLegRotationWork : Cause::kMotorImpulseWork;
    v.because += "; W_start " + Signed(Mj(ds)) + ", W_rotation " + Signed(Mj(dr)) + ", W_stop " +
                 Signed(Mj(dp)) + " mJ (" + an + " - template)";
  } else {
    v.cause = Cause::kBarrierDiffers;
  }
  return v;
}

}  // namespace

const std::vector<CauseInfo>& ExplainCauses() {
  static const std::vector<CauseInfo> kCauses = {
      {Cause::kSameOutcome, "same_outcome", "the engines agree; nothing to explain"},
      {Cause::kLaterStroke, "later_stroke",
       "both margins have the same sign: the budget window (stroke 1) predicts the same, and one "
       "engine rolls over on a later stroke; the deciding quantity is its energy above rest at "
       "that stroke's start, or the stroke itself when it enters it with less than the other"},
      {Cause::kMarginMissesOutcome, "margin_misses_outcome",
       "both margins have the same sign, yet one engine's outcome within the window contradicts "
       "its own Eq. 22 verdict"},
      {Cause::kRocksAfterLanding, "rocks_after_landing",
       "W_wing - E_collision decides (what the wing phase leaves after the landings), and one "
       "engine lands at least twice more in the budget window: it rocks from tip to tip"},
      {Cause::kLandsOnOtherTip, "lands_on_other_tip",
       "W_wing - E_collision decides, and the first landing after the wing "
       "stop is on another tip"},
      {Cause::kTipsDifferWhileOpening, "tips_differ_while_opening",
       "W_wing - E_collision decides with the same landings, and the anchor's tips left the "
       "ground while the wings opened more often than 90 % of its trials on the run's grid: they "
       "stick, slide or hop differently there (alone, with no grid to rank the count against, "
       "the count is no evidence)"},
      {Cause::kMotorImpulseWork, "motor_impulse_work",
       "W_leg decides, most of it at the leg's start or stop impulse (the template's instant "
       "impulse against the anchor's ramp, a tip held or slipping there)"},
      {Cause::kLegRotationWork, "leg_rotation_work",
       "W_leg decides, most of it during the leg's rotation"},
      {Cause::kBarrierDiffers, "barrier_differs",
       "E_barrier decides (the anchors' wing rods have mass)"},
      {Cause::kPivotRuleWhileOpening, "pivot_rule_while_opening",
       "the template's rule for a tip touching the ground at a motor start or stop "
       "(template.pivot_impulse_rule; the paper's Eq. 21 sticks it, whatever friction that takes, "
       "also at a leg start or stop while the wings open): only a counterfactual names it, the "
       "template under paper_pivot (Coulomb sliding at a leg start or stop while the wings open, "
       "Eq. 21 elsewhere) matching the anchor"},
      {Cause::kPivotRuleAtMotorEvent, "pivot_rule_at_motor_event",
       "the template's rule for a tip touching the ground at a motor start or stop, wherever it "
       "happens: only a counterfactual names it, the template under coulomb (a touching tip "
       "held only within its friction cone at every motor event) or, from another rule, under "
       "Eq. 21 (paper) matching the anchor"},
      {Cause::kAnchorTipsSlip, "anchor_tips_slip",
       "the anchor's tips slip or lift where the template's hold: only a counterfactual names it, "
       "the anchor with friction doubled matching the template"},
      {Cause::kRollsTowardHigherBarrier, "rolls_toward_higher_barrier",
       "an engine fails against its own positive margin because in the budget window it pivots "
       "toward the tip whose barrier is the higher one, not the lower one E_barrier counts, and "
       "its E_cum falls short of that side's barrier"},
      {Cause::kUnexplained, "unexplained", "none of the above fits; the numbers are given"},
      {Cause::kMixed, "mixed",
       "a point's overall cause when its anchors differ from the template for different causes "
       "(each anchor's own cause is given beside it)"},
  };
  return kCauses;
}

const char* CauseName(Cause c) { return ExplainCauses()[static_cast<std::size_t>(c)].name; }

std::string ExplainCausesMarkdown() {
  std::string md = "| cause | when |\n| --- | --- |\n";
  for (const CauseInfo& c : ExplainCauses())
    md += "| `" + std::string(c.name) + "` | " + c.meaning + " |\n";
  return md;
}

std::vector<Landing> LandingsOf(const model::TrialResult& r, double from, double to) {
  std::vector<Landing> out;
  for (const model::EventRecord& e : r.events) {
    if (e.t < from || e.t > to) continue;
    const bool tmpl_landing = e.kind == model::EventKind::kCollision;
    const bool anchor_landing =
        e.kind == model::EventKind::kContactOnset && model::IsWingTip(e.tip);
    if (!tmpl_landing && !anchor_landing) continue;
    if (!out.empty() && out.back().tip != model::Part::kBoth && out.back().tip != e.tip &&
        e.tip != model::Part::kBoth && e.t - out.back().t < kSimultaneousLandingS) {
      out.back().tip = model::Part::kBoth;
      continue;
    }
    out.push_back({e.t, e.tip});
  }
  return out;
}

std::vector<Counterfactual> CounterfactualsFor(const experiment::ExperimentSpec& spec,
                                               const std::vector<ExplainRun>& runs) {
  std::vector<Counterfactual> out;
  if (runs.empty()) return out;
  const bool ts = model::IsSuccess(runs[0].result.outcome);
  std::vector<model::Engine> differing;
  for (std::size_t i = 1; i < runs.size(); ++i) {
    if (model::IsSuccess(runs[i].result.outcome) != ts) differing.push_back(runs[i].engine);
  }
  if (differing.empty()) return out;
  // The narrowest change first: paper_pivot departs from Eq. 21 only at a leg start or stop while
  // the wings open, coulomb at every motor event.
  const model::PivotImpulseRule rule = spec.template_settings.pivot_impulse_rule;
  for (const model::PivotImpulseRule r :
       {model::PivotImpulseRule::kPaperPivot, model::PivotImpulseRule::kCoulomb,
        model::PivotImpulseRule::kPaper}) {
    if (r == rule) continue;
    out.push_back(
        {model::Engine::kTemplate, "template.pivot_impulse_rule",
         model::NameIn(model::kPivotImpulseRuleNames, r),
         r == model::PivotImpulseRule::kPaperPivot ? Cause::kPivotRuleWhileOpening
                                                   : Cause::kPivotRuleAtMotorEvent,
         std::string("the template's rule for touching tips at motor starts and stops (") +
             model::NameIn(model::kPivotImpulseRuleNames, rule) + ")"});
  }
  for (const model::Engine e : differing) {
    if (spec.anchor.motor_ramp > 0) {
      out.push_back({e, "anchor.motor_ramp_s",
                     model::FormatDouble(spec.anchor.motor_ramp * kRampCounterfactual),
                     Cause::kMotorImpulseWork,
                     "most of the anchor's motor ramp (the template's starts and stops are "
                     "instant)"});
    }
    out.push_back({e, "robot.friction_coefficient",
                   model::FormatDouble(spec.robot.friction * kFrictionCounterfactual),
                   Cause::kAnchorTipsSlip, "most of the anchor's tip slip"});
  }
  return out;
}

std::vector<TipContact> TipContactsOf(const model::TrialResult& r) {
  std::vector<TipContact> out{{-1e300, true, true}};
  TipContact now = out.back();
  for (const model::EventRecord& e : r.events) {
    TipContact next = now;
    if (!model::IsAnchorName(r.engine)) {
      const std::string& m = e.modes_after;
      const std::size_t slash = m.find('/');
      if (slash == std::string::npos) continue;  // "grounded": both tips down before the wings move
      next.left = m.substr(0, slash) != "off";
      next.right = m.substr(slash + 1) != "off";
    } else {
      if (!model::IsWingTip(e.tip)) continue;
      if (e.kind != model::EventKind::kContactOnset && e.kind != model::EventKind::kLiftoff)
        continue;
      (e.tip == model::Part::kLeft ? next.left : next.right) =
          e.kind == model::EventKind::kContactOnset;
    }
    if (next == now) continue;
    next.t = e.t;
    now = next;
    out.push_back(now);
  }
  return out;
}

namespace {

/// The tips' contact at `t`: the last change at or before it.
TipContact ContactAt(const std::vector<TipContact>& s, double t) {
  TipContact c = s.front();
  for (const TipContact& x : s) {
    if (x.t <= t) c = x;
  }
  return c;
}

}  // namespace

double FirstContactDivergence(const std::vector<TipContact>& a, const std::vector<TipContact>& b,
                              double end) {
  std::vector<double> times;
  for (const auto& x : a) times.push_back(x.t);
  for (const auto& x : b) times.push_back(x.t);
  std::sort(times.begin(), times.end());
  double parted = -1;
  for (const double t : times) {
    if (t > end) break;
    const bool differ = !(ContactAt(a, t) == ContactAt(b, t));
    if (differ && parted < 0) parted = t;
    if (!differ && parted >= 0) {
      if (t - parted > kLandingToleranceS) return std::max(parted, 0.0);
      parted = -1;
    }
  }
  return parted >= 0 && end - parted > kLandingToleranceS ? std::max(parted, 0.0) : -1;
}

namespace {

/// The tips touching, as the trajectories spell it ("contact/off").
std::string ContactText(const TipContact& c) {
  return std::string(c.left ? "contact" : "off") + "/" + (c.right ? "contact" : "off");
}
/// The template's motor events within kLandingToleranceS of `t` ("leg stop at 0.875 s"), the
/// likeliest trigger of a divergence there.
std::string MotorEventsNear(const model::TrialResult& r, double t) {
  std::string out;
  for (const model::EventRecord& e : r.events) {
    const bool motor =
        e.kind == model::EventKind::kLegStart || e.kind == model::EventKind::kLegStop ||
        e.kind == model::EventKind::kWingStart || e.kind == model::EventKind::kWingStop;
    if (!motor || std::abs(e.t - t) > kLandingToleranceS) continue;
    out += (out.empty() ? "" : ", ") + std::string(model::EventKindName(e.kind)) + " at " +
           Fmt(e.t, 3) + " s";
  }
  return out;
}

/// How a trial ended, as a verb: "succeeds", "fails", or no outcome.
std::string Ends(const model::TrialResult& r) {
  if (model::IsSuccess(r.outcome)) return "succeeds";
  if (model::IsValidOutcome(r.outcome)) return "fails";
  return std::string("has no outcome (") + model::OutcomeName(r.outcome) + ")";
}

/// This pair's counterfactual reruns judged (the template's and this anchor's): the JSON of each,
/// and the one that confirms, preferring one that tests `hypothesis`; null when none does.
const CounterfactualRun* JudgeCounterfactuals(const ExplainRun& t, const ExplainRun& a,
                                              const std::vector<CounterfactualRun>& reruns,
                                              Cause hypothesis, nlohmann::json& tests,
                                              std::string& sentence) {
  const std::string an = model::EngineName(a.engine);
  const CounterfactualRun* confirmed = nullptr;
  tests = nlohmann::json::array();
  for (const CounterfactualRun& c : reruns) {
    const bool of_template = c.what.engine == model::Engine::kTemplate;
    if (!of_template && c.what.engine != a.engine) continue;
    // The rerun must reach the other side's outcome.
    const ExplainRun& other = of_template ? a : t;
    const bool confirms =
        model::IsValidOutcome(c.result.outcome) &&
        model::IsSuccess(c.result.outcome) == model::IsSuccess(other.result.outcome);
    const std::string who = of_template ? "the template" : an;
    const std::string said =
        "with " + c.what.key + " = " + c.what.value + " " + who + " " +
        (confirms ? Ends(c.result) + " like " + (of_template ? an : std::string("the template"))
                  : (Ends(c.result) == Ends(of_template ? t.result : a.result) ? "still " : "") +
                        Ends(c.result));
    tests.push_back({{"engine", model::EngineName(c.what.engine)},
                     {"key", c.what.key},
                     {"value", c.what.value},
                     {"removes", c.what.removes},
                     {"tests", CauseName(c.what.cause)},
                     {"outcome", model::OutcomeName(c.result.outcome)},
                     {"confirms", confirms},
                     {"sentence", said}});
    if (confirms &&
        (!confirmed || (confirmed->what.cause != hypothesis && c.what.cause == hypothesis))) {
      confirmed = &c;
      sentence = said;
    }
  }
  return confirmed;
}

/// Where the tips' contacts part first, from the start (a pivot tip lifting at a leg stop as much
/// as a landing on another tip), with each engine's state there; null when they never part.
nlohmann::json Divergence(const ExplainRun& t, const ExplainRun& a, double end, std::string& text) {
  const std::string an = model::EngineName(a.engine);
  const std::vector<TipContact> ct = TipContactsOf(t.result), ca = TipContactsOf(a.result);
  const double at = FirstContactDivergence(ct, ca, end);
  if (at < 0) {
    text += "  wing-tip contacts: the same (any difference shorter than " +
            model::FormatDouble(kLandingToleranceS) + " s)\n";
    return nullptr;
  }
  const std::string near = MotorEventsNear(t.result, at);
  const std::string what = "tips touching: template " + ContactText(ContactAt(ct, at)) + ", " + an +
                           " " + ContactText(ContactAt(ca, at)) +
                           (near.empty() ? std::string() : " (near the template's " + near + ")");
  const nlohmann::json d = {
      {"t_s", at}, {"what", what}, {"template", StateAt(t, at)}, {"anchor", StateAt(a, at)}};
  text += "  first divergence at " + Fmt(at, 3) + " s" + ": " + what +
          "\n    template: " + StateText(d["template"]) + "\n    " + an + ": " +
          StateText(d["anchor"]) + "\n";
  return d;
}

/// The template against one anchor: the verdict, tested by the counterfactual reruns, and the
/// first divergence of their landings.
nlohmann::json ComparePair(const experiment::ExperimentSpec& spec, const ExplainRun& t,
                           const ExplainRun& a, const std::vector<CounterfactualRun>& reruns,
                           const LiftoffsOnGrid& grid, std::string& text, Cause* cause) {
  const std::string an = model::EngineName(a.engine);
  const double from = std::max(0.0, t.result.budget.window_start);
  const double window_end = std::max(t.result.budget.window_end, a.result.budget.window_end);
  const double end = std::min(t.result.t_end, a.result.t_end);
  const std::vector<Landing> lt = LandingsOf(t.result, from, end),
                             la = LandingsOf(a.result, from, end);
  const auto in_window = [&](const std::vector<Landing>& l) {
    std::vector<Landing> w;
    for (const Landing& x : l) {
      if (x.t <= window_end) w.push_back(x);
    }
    return w;
  };
  const bool ts = model::IsSuccess(t.result.outcome), as = model::IsSuccess(a.result.outcome);
  Verdict v;
  if (ts == as) {
    v = {Cause::kSameOutcome, "none", "both " + std::string(ts ? "succeed" : "fail")};
  } else if ((t.result.budget.margin > 0) == (a.result.budget.margin > 0)) {
    v = OutsideTheWindow(spec, t, a);
  } else {
    v = DecidingTerm(t, a, in_window(lt), in_window(la), grid);
  }
  // The pattern's cause is a hypothesis; a rerun without a mechanism that removes the difference
  // names the cause instead, and the pattern's stays beside it.
  nlohmann::json tests = nlohmann::json::array();
  std::string confirmed_by;
  const CounterfactualRun* confirmed =
      ts != as ? JudgeCounterfactuals(t, a, reruns, v.cause, tests, confirmed_by) : nullptr;
  const Cause pattern = v.cause;
  if (confirmed) v.cause = confirmed->what.cause;
  *cause = v.cause;
  nlohmann::json j{{"anchor", an},
                   {"template_outcome", model::OutcomeName(t.result.outcome)},
                   {"anchor_outcome", model::OutcomeName(a.result.outcome)},
                   {"differs", ts != as},
                   {"cause", CauseName(v.cause)},
                   {"deciding_term", v.deciding},
                   {"because", v.because},
                   {"pattern_cause", CauseName(pattern)},
                   {"confirmed_by", confirmed ? nlohmann::json(confirmed_by) : nullptr},
                   {"counterfactuals", tests}};
  nlohmann::json diffs = nlohmann::json::object();
  for (const Term& term : kTerms) {
    std::string key = term.name;  // "W_wing - E_collision" -> "W_wing_minus_E_collision_J"
    if (const auto at = key.find(" - "); at != std::string::npos) key.replace(at, 3, "_minus_");
    diffs[key + "_J"] = term.value(a.result.budget) - term.value(t.result.budget);
  }
  diffs["margin_J"] = a.result.budget.margin - t.result.budget.margin;
  diffs["W_wing_J"] = a.result.budget.W_wing - t.result.budget.W_wing;
  diffs["E_collision_J"] = a.result.budget.E_collision - t.result.budget.E_collision;
  j["differences_J"] = diffs;  // anchor - template
  text += "template vs " + an + ": template " + model::OutcomeName(t.result.outcome) + ", " + an +
          " " + model::OutcomeName(a.result.outcome) + "\n  cause: " + CauseName(v.cause) +
          (pattern != v.cause ? std::string(" (the pattern alone read ") + CauseName(pattern) + ")"
                              : std::string()) +
          " (" + v.because + ")\n  deciding term: " + v.deciding + "\n";
  if (ts != as) {
    text += "  confirmed by: " + (confirmed ? confirmed_by : std::string("none")) + "\n";
    for (const auto& c : tests) {
      if (c["sentence"].get<std::string>() == confirmed_by) continue;
      text +=
          std::string(c["confirms"].get<bool>() ? "  also confirming: " : "  counterfactual: ") +
          c["sentence"].get<std::string>() + "\n";
    }
  }
  j["divergence"] = Divergence(t, a, end, text);
  return j;
}

/// The budgets side by side, in mJ.
std::string BudgetTable(const std::vector<ExplainRun>& runs) {
  std::string out(22, ' ');
  char buf[64];
  for (const ExplainRun& r : runs) {
    std::snprintf(buf, sizeof buf, "%12s", model::EngineName(r.engine));
    out += buf;
  }
  out += "\n";
  const auto row = [&](const char* name, const std::function<std::string(const ExplainRun&)>& f) {
    std::snprintf(buf, sizeof buf, "%-22s", name);
    out += buf;
    for (const ExplainRun& r : runs) {
      std::snprintf(buf, sizeof buf, "%12s", f(r).c_str());
      out += buf;
    }
    out += "\n";
  };
  row("outcome",
      [](const ExplainRun& r) { return std::string(model::OutcomeName(r.result.outcome)); });
  row("success stroke", [](const ExplainRun& r) {
    return r.result.t_success >= 0 ? std::to_string(r.result.success_stroke) : std::string("-");
  });
  const std::pair<const char*, double model::EnergyBudget::*> terms[] = {
      {"E0 (mJ)", &model::EnergyBudget::E0},
      {"W_wing", &model::EnergyBudget::W_wing},
      {"W_leg", &model::EnergyBudget::W_leg},
      {"  W_start", &model::EnergyBudget::W_start},
      {"  W_rotation", &model::EnergyBudget::W_rotation},
      {"  W_stop", &model::EnergyBudget::W_stop},
      {"E_collision", &model::EnergyBudget::E_collision},
      {"E_cum", &model::EnergyBudget::E_cum},
      {"E_barrier", &model::EnergyBudget::E_barrier},
      {"margin", &model::EnergyBudget::margin}};
  for (const auto& [name, member] : terms) {
    const auto m = member;
    row(name, [m](const ExplainRun& r) { return Fmt(Mj(r.result.budget.*m), 3); });
  }
  return out;
}

}  // namespace

Explanation Explain(const experiment::ExperimentSpec& spec, const std::vector<ExplainRun>& runs,
                    const std::vector<CounterfactualRun>& reruns, const LiftoffsOnGrid& grid) {
  Explanation e;
  const model::TrialPoint& p = spec.point;
  char head[160];
  std::snprintf(head, sizeof head, "explain: wing %g deg, leg %g deg, phase %g (%s)\n",
                model::RadToDeg(p.wing_amplitude), model::RadToDeg(p.leg_amplitude), p.phase,
                spec.control.single_stroke ? "single stroke" : "whole attempt");
  e.text = head + BudgetTable(runs);
  e.json = {
      {"wing_amplitude_deg", EchoDeg(p.wing_amplitude)},
      {"leg_amplitude_deg", EchoDeg(p.leg_amplitude)},
      {"phase", p.phase},
      {"attempt", spec.control.single_stroke ? model::kSingleStrokeAttempt : model::kWholeAttempt}};
  nlohmann::json engines = nlohmann::json::array();
  for (const ExplainRun& r : runs) {
    const double from = std::max(0.0, r.result.budget.window_start);
    nlohmann::json landings = nlohmann::json::array();
    for (const Landing& l : LandingsOf(r.result, from, r.result.t_end))
      landings.push_back({{"t_s", l.t}, {"tip", model::Name(l.tip)}});
    e.text += "landings after the wing stop, " + std::string(model::EngineName(r.engine)) + ": " +
              LandingsText(LandingsOf(r.result, from, r.result.t_end)) + "\n";
    engines.push_back(
        {{"engine", model::EngineName(r.engine)},
         {"outcome", model::OutcomeName(r.result.outcome)},
         {"success_stroke", r.result.t_success >= 0 ? nlohmann::json(r.result.success_stroke)
                                                    : nlohmann::json(nullptr)},
         {"budget", BudgetJson(r.result.budget)},
         {"stroke_energy_above_rest_J", StrokeEnergies(spec, r)},
         {"landings", landings}});
  }
  e.json["engines"] = engines;
  nlohmann::json pairs = nlohmann::json::array();
  Cause overall = Cause::kSameOutcome;
  for (std::size_t i = 1; i < runs.size(); ++i) {
    Cause c = Cause::kSameOutcome;
    pairs.push_back(ComparePair(spec, runs[0], runs[i], reruns, grid, e.text, &c));
    if (c == Cause::kSameOutcome) continue;
    overall = overall == Cause::kSameOutcome || overall == c ? c : Cause::kMixed;
  }
  e.json["comparisons"] = pairs;
  e.json["cause"] = CauseName(overall);
  e.text += "cause: " + e.json["cause"].get<std::string>() + "\n";
  return e;
}

std::string ExplanationLine(const Explanation& e) {
  const nlohmann::json& j = e.json;
  std::string line = "(" + model::FormatDouble(j["wing_amplitude_deg"].get<double>()) + ", " +
                     model::FormatDouble(j["leg_amplitude_deg"].get<double>()) + ", " +
                     model::FormatDouble(j["phase"].get<double>()) + ") " +
                     j["attempt"].get<std::string>() + ":";
  for (const auto& en : j["engines"]) {
    line += " " + en["engine"].get<std::string>() + " " + en["outcome"].get<std::string>() + ";";
  }
  line += " cause " + j["cause"].get<std::string>();
  for (const auto& c : j["comparisons"]) {
    if (c["differs"].get<bool>()) {
      line += "; " + c["anchor"].get<std::string>() + ": " + c["cause"].get<std::string>() +
              ", deciding " + c["deciding_term"].get<std::string>() + " (" +
              c["because"].get<std::string>() + "), " +
              (c["confirmed_by"].is_null() ? std::string("no counterfactual confirmed")
                                           : "confirmed: " + c["confirmed_by"].get<std::string>());
    }
  }
  return line;
}

}  // namespace selfright::compare
