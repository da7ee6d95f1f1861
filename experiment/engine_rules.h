// What the config's rules need to know of each engine, from the engine's own settings header:
// its fixed time step (an anchor trial's step count is capped) and the relaxations its scene
// cannot build. The registry's config half; app/engine_registry.h is what runs.
#pragma once

#include <vector>

#include "model/engines.h"
#include "spec.h"

namespace selfright::experiment {

struct EngineRules {
  model::Engine engine;
  /// Its fixed time step, s (an anchor's); nullptr for the template's adaptive integrator.
  double (*time_step)(const ExperimentSpec& e);
  /// The anchor relaxations of `e` this engine cannot build (none for the template).
  std::vector<model::EngineRefusal> (*refusals)(const ExperimentSpec& e);
};
const EngineRules& RulesOf(model::Engine engine);

}  // namespace selfright::experiment
