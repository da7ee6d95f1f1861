// `selfright trial --view FILE.html`: each engine's trial at one point, sampled
// uniformly, turned into the page of compare/view.h.
#pragma once

#include <string>
#include <vector>

#include "compare/view.h"
#include "model/experiment.h"
#include "model/trial_result.h"

namespace selfright::cli {

/// One engine's trial at the experiment's point with its trajectory sampled at `hz` (positions
/// by the template's kinematics from the recorded body pose and joint angles, for every engine,
/// so the drawings are comparable); `uniform` (optional) receives the samples the view uses.
compare::ViewEngine ViewOfTrial(model::Engine engine, const model::ExperimentSpec& spec, double hz,
                                std::vector<model::TrajectorySample>* uniform = nullptr);

}  // namespace selfright::cli
