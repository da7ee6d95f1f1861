// Why the template and an anchor give different outcomes at one point, from their trials: the
// budgets side by side, the term whose difference decides, the landings after the wing stop
// aligned with their first divergence, and a named cause from a small documented vocabulary
// (docs/compare.md, "Why they differ").
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiment/spec.h"
#include "model/engines.h"
#include "model/trial_result.h"

namespace selfright::compare {

/// The causes explain can name: one anchor's against the template, and kMixed for a point whose
/// anchors differ from the template for different causes.
enum class Cause {
  kSameOutcome,
  kLaterStroke,
  kMarginMissesOutcome,
  kRocksAfterLanding,
  kLandsOnOtherTip,
  kTipsDifferWhileOpening,
  kMotorImpulseWork,
  kLegRotationWork,
  kBarrierDiffers,
  kPivotRuleWhileOpening,
  kPivotRuleAtMotorEvent,
  kAnchorTipsSlip,
  kRollsTowardHigherBarrier,
  kUnexplained,
  kMixed,
};
/// Each cause with the name files and reports spell and what it means (docs/compare.md prints
/// them), in the enum's order.
struct CauseInfo {
  Cause cause;
  const char* name;
  const char* meaning;
};
const std::vector<CauseInfo>& ExplainCauses();
const char* CauseName(Cause c);
/// The vocabulary as the markdown table docs/compare.md holds (`selfright explain --causes`).
std::string ExplainCausesMarkdown();

/// Two landings on different tips closer in time than this are one landing on both tips: an
/// anchor's tips touch down apart by a few ms where the template's rigid reset lands both at once,
/// and its motor events are smeared over a 0.01 s ramp.
inline constexpr double kSimultaneousLandingS = 0.02;
/// Two engines' tip contacts that differ for longer than this have diverged: twice the motor ramp
/// over which an anchor's events are spread.
inline constexpr double kLandingToleranceS = 0.02;
/// A roll this large in the budget window says which tip the robot pivots toward (deg): above the
/// tenth of a degree a robot resting on both tips rocks by.
inline constexpr double kPivotRollDeg = 1.0;

/// One engine's trial at the point, with what explain reads from it.
struct ExplainRun {
  model::Engine engine = model::Engine::kTemplate;
  model::TrialResult result;
  std::vector<model::TrajectorySample> trajectory;
};

/// A wing-tip landing: on the left, the right or both tips.
struct Landing {
  double t = 0;
  model::Part tip = model::Part::kNone;
};
/// Which wing tips touch the ground from `t` on, until the next change.
struct TipContact {
  double t = 0;
  bool left = true, right = true;
  bool operator==(const TipContact& o) const { return left == o.left && right == o.right; }
};
/// A trial's wing-tip contact over time, one entry per change, from its start on both tips: the
/// template's contact modes after each event (any mode but "off" touches), an anchor's contact
/// onsets and lift-offs.
std::vector<TipContact> TipContactsOf(const model::TrialResult& r);
/// Where two engines' tip contacts first part: the first instant from which the tips touching
/// differ for longer than kLandingToleranceS (so a ramp's few ms do not count); -1 when never.
double FirstContactDivergence(const std::vector<TipContact>& a, const std::vector<TipContact>& b,
                              double end);

/// The wing-tip landings of a trial from `from` to `to` (template collisions; an anchor's
/// wing-tip contact onsets, those of the other tip within kSimultaneousLandingS merged to "both").
std::vector<Landing> LandingsOf(const model::TrialResult& r, double from, double to);

/// A cause is a hypothesis until a rerun without it removes the difference: one engine rerun at
/// the point with one config key changed so that a named mechanism is gone. It confirms when the
/// rerun's outcome is the one the other side had (the template's for an anchor's rerun, the
/// anchor's for the template's).
struct Counterfactual {
  model::Engine engine = model::Engine::kTemplate;  ///< the engine rerun
  std::string key, value;  ///< the config key and its new value as a config file spells it
  Cause cause = Cause::kUnexplained;  ///< the cause it tests
  std::string removes;                ///< the mechanism it removes, in words
};
struct CounterfactualRun {
  Counterfactual what;
  model::TrialResult result;
};
/// The counterfactuals that test the differing pairs of `runs` (runs[0] the template): the
/// template under each other template.pivot_impulse_rule; each differing anchor with its motor
/// ramp a tenth as long (kRampCounterfactual) and with friction doubled
/// (kFrictionCounterfactual). None where every anchor agrees with the template.
std::vector<Counterfactual> CounterfactualsFor(const experiment::ExperimentSpec& spec,
                                               const std::vector<ExplainRun>& runs);
/// The anchor's ramp under the counterfactual that removes it: a tenth of the ramp, still
/// resolved by the engines' steps (a ramp far below the step is no ramp; docs/anchor.md).
inline constexpr double kRampCounterfactual = 0.1;
/// The anchor's friction coefficient under the counterfactual that stops its tips slipping.
inline constexpr double kFrictionCounterfactual = 2.0;

/// The template (runs[0]) against each anchor in `runs`, with the counterfactual reruns judged:
/// text for the terminal and the JSON `explain --json` prints.
struct Explanation {
  std::string text;
  nlohmann::json json;
};
/// What a point's counts are ranked against, so that evidence tells trials apart: per anchor, its
/// wing-tip lift-offs before the wing stop on every trial of the run's grid (the rows' column);
/// empty for a point explained alone, where no count is evidence.
using LiftoffsOnGrid = std::map<std::string, std::vector<double>>;
/// A count is evidence when at least this share of the grid's trials has fewer: the top tenth.
inline constexpr double kUnusualCountShare = 0.9;
Explanation Explain(const experiment::ExperimentSpec& spec, const std::vector<ExplainRun>& runs,
                    const std::vector<CounterfactualRun>& reruns = {},
                    const LiftoffsOnGrid& grid = {});

/// One line for a report: the point, each engine's outcome and the cause with its numbers.
std::string ExplanationLine(const Explanation& e);

}  // namespace selfright::compare
