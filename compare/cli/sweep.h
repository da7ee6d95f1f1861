// Sweep orchestration: every cell of an experiment's grid through the template runner, on a
// pool of threads, with results in cell order whatever the thread count.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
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

/// Progress of a batch of trials on stderr that works in a terminal and in a log (issue 16): a
/// start line; then on a terminal one line rewritten in place at most twice a second, and
/// otherwise a new line every `log_interval_s`; a last line when done. The ETA comes from the
/// measured cost of finished trials per kind (engine), times the trials of that kind left, over
/// the threads, so a cheap kind finishing first does not make it jump.
class Progress {
 public:
  /// `totals`: trials per kind. Prints the start line unless disabled.
  Progress(const std::string& start_line, std::map<std::string, std::size_t> totals, int threads, bool enabled,
           double log_interval_s = 5.0);
  /// One trial of `kind` finished after `seconds` of its thread's time. Thread-safe.
  void Done(const std::string& kind, double seconds);
  /// The last line (elapsed time).
  void Finish();

 private:
  void Print(bool last);
  std::map<std::string, std::size_t> totals_, done_;
  std::map<std::string, double> cost_;
  int threads_;
  bool enabled_, tty_;
  double log_interval_;
  std::chrono::steady_clock::time_point start_, last_print_;
  std::mutex mu_;
};

/// Provenance of this build (version, commit, compiler, libraries).
nlohmann::json BuildInfo();

}  // namespace selfright::cli
