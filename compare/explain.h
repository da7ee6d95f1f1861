// Why the template and an anchor give different outcomes at one point, from their trials: the
// budgets side by side, the term whose difference decides, the landings after the wing stop
// aligned with their first divergence, and a named cause from a small documented vocabulary
// (docs/compare.md, "Why they differ").
#pragma once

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
/// Landings of two engines further apart in time than this have diverged: twice the motor ramp
/// over which an anchor's events are spread.
inline constexpr double kLandingToleranceS = 0.02;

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
/// The wing-tip landings of a trial from `from` to `to` (template collisions; an anchor's
/// wing-tip contact onsets, those of the other tip within kSimultaneousLandingS merged to "both").
std::vector<Landing> LandingsOf(const model::TrialResult& r, double from, double to);

/// The template (runs[0]) against each anchor in `runs`: text for the terminal and the JSON
/// `explain --json` prints.
struct Explanation {
  std::string text;
  nlohmann::json json;
};
Explanation Explain(const experiment::ExperimentSpec& spec, const std::vector<ExplainRun>& runs);

/// One line for a report: the point, each engine's outcome and the cause with its numbers.
std::string ExplanationLine(const Explanation& e);

}  // namespace selfright::compare
