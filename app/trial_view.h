// `selfright trial --view FILE.html`: each engine's trial at one point, sampled
// uniformly, turned into the page of compare/view.h.
#pragma once

#include <string>
#include <vector>

#include "compare/view.h"
#include "experiment/spec.h"
#include "explain_stage.h"
#include "model/trial_result.h"

namespace selfright::app {

/// One engine's trial at the experiment's point with its trajectory sampled at `hz` (positions
/// by the template's kinematics from the recorded body pose and joint angles, for every engine,
/// so the drawings are comparable); `uniform` (optional) receives the samples the view uses and
/// `raw` (optional) the trajectory as the engine recorded it (what `selfright explain` reads).
compare::ViewEngine ViewOfTrial(model::Engine engine, const experiment::ExperimentSpec& spec,
                                double hz, std::vector<model::TrajectorySample>* uniform = nullptr,
                                std::vector<model::TrajectorySample>* raw = nullptr);

/// explain's JSON (`selfright explain --json`, its counterfactuals run) for the view when `runs`
/// hold the template and at least one anchor (the template is put first, the anchors keep their
/// order), else null.
nlohmann::json ViewExplanation(const experiment::ExperimentSpec& spec,
                               std::vector<compare::ExplainRun> runs);

/// The leg strokes of the experiment's prescribed profile, numbered as the budget counts them.
std::vector<compare::ViewStroke> ViewStrokes(const experiment::ExperimentSpec& spec);

}  // namespace selfright::app
