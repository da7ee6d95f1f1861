// Sweep orchestration: every cell of an experiment's grid through the template runner, on a
// pool of threads, with results in cell order whatever the thread count.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "model/experiment.h"
#include "model/trial_result.h"

namespace selfright::cli {

struct SweepOptions {
  int threads = 0;       ///< 0: all hardware threads
  bool progress = true;  ///< progress line on stderr (only when it is a terminal)
};

/// Runs one engine on every cell; results[i] is cell i.
std::vector<model::TrialResult> RunSweep(const model::ExperimentSpec& spec, model::Engine engine, const SweepOptions& opt);
inline std::vector<model::TrialResult> RunTemplateSweep(const model::ExperimentSpec& spec, const SweepOptions& opt) {
  return RunSweep(spec, model::Engine::kTemplate, opt);
}

/// Thread count actually used for `requested` (0 = hardware concurrency, at least 1).
int ResolveThreads(int requested);

/// Provenance of this build (version, commit, compiler, libraries).
nlohmann::json BuildInfo();

}  // namespace selfright::cli
