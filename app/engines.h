// One trial of any engine: the template or an anchor, by name, from the same experiment.
#pragma once

#include <vector>

#include "model/engines.h"
#include "model/experiment.h"
#include "model/trial_result.h"

namespace selfright::app {

/// Runs one trial of `engine` at `point` with the experiment's settings; `trajectory` (optional)
/// receives samples (the template's at its steps and events, an anchor's every `sample_interval`
/// s).
model::TrialResult RunEngineTrial(model::Engine engine, const model::ExperimentSpec& e,
                                  const model::TrialPoint& point,
                                  std::vector<model::TrajectorySample>* trajectory = nullptr,
                                  double sample_interval = 1e-3);

}  // namespace selfright::app
