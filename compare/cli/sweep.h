// Sweep orchestration: every cell of an experiment's grid through the template runner, on a
// pool of threads, with results in cell order whatever the thread count.
#pragma once

#include <functional>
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

/// Calls body(i) for every i in [0, n) on `threads` threads (this one included), each taking the
/// next index as it becomes free. body(i) must write only what belongs to i, so the result does
/// not depend on the thread count or the order indices finish in.
void ParallelFor(std::size_t n, int threads, const std::function<void(std::size_t)>& body);

/// Provenance of this build (version, commit, compiler, libraries).
nlohmann::json BuildInfo();

}  // namespace selfright::cli
