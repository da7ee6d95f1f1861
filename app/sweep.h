// Sweep orchestration: every cell of an experiment's grid through an engine, on a pool of worker
// processes (threads where forking is unsafe), with results in cell order whatever their count.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "compare/agreement.h"
#include "experiment/spec.h"
#include "model/trial_result.h"
#include "workers.h"

namespace selfright::app {

struct SweepOptions {
  int threads = 0;       ///< 0: all hardware threads
  bool progress = true;  ///< progress line on stderr (only when it is a terminal)
};

/// Runs one engine on every cell; results[i] is cell i. Bullet's trials run on ParallelMap's
/// worker processes, each result coming back whole (every field, bit for bit); the template's and
/// MuJoCo's, which share no state, on threads.
std::vector<model::TrialResult> RunSweep(const experiment::ExperimentSpec& spec,
                                         model::Engine engine, const SweepOptions& opt);
inline std::vector<model::TrialResult> RunTemplateSweep(const experiment::ExperimentSpec& spec,
                                                        const SweepOptions& opt) {
  return RunSweep(spec, model::Engine::kTemplate, opt);
}

/// Thread count actually used for `requested` (0 = hardware concurrency, at least 1).
int ResolveThreads(int requested);

/// Calls body(i) for every i in [0, n) on `threads` threads (this one included), each taking the
/// next index as it becomes free. body(i) must write only what belongs to i, so the result does
/// not depend on the thread count or the order indices finish in.
void ParallelFor(std::size_t n, int threads, const std::function<void(std::size_t)>& body);

/// Calls body(i) for every i in [0, n) in `workers` worker processes forked from this one, each
/// taking the next index as it becomes free, and done(i, answer, seconds) here, in this process,
/// as each answer arrives (in the order trials finish; `seconds` is the worker's time for it).
/// When done returns false no further index is handed out; answers still arriving are dropped.
///
/// Processes, not threads: Bullet's Dantzig LCP keeps its error flag in a global variable, so
/// Bullet trials on threads of one process take turns on one lock (bullet_engine.cpp,
/// DantzigMutex) and a sweep on 2 threads ran at 0.87x of 1; each process has its own copy of
/// that flag. body runs in a copy of this process, so it must be a pure function of i whose
/// every result is in its answer (what it writes there is lost). With one worker, or where this
/// process already runs other threads (forking it would copy their locks held), the same calls
/// run on threads of this process (ParallelFor) instead; the answers are the same either way.
/// An exception in body, or a worker that dies, is rethrown here as std::runtime_error naming it.
/// `kind` kThreads asks for threads outright: for work without Bullet, whose answers would cost
/// more to encode than to store in place (RunSweep's template and MuJoCo sweeps).
void ParallelMap(std::size_t n, int workers, const std::function<std::string(std::size_t)>& body,
                 const std::function<bool(std::size_t, const std::string&, double)>& done,
                 Workers kind = Workers::kProcesses);

/// A map's outcome boundary bisected along wing amplitude at each leg amplitude l: from the
/// grid's last failure (grid index w_lo) and the next amplitude, which succeeds, the bracket is
/// halved `steps` times by succeeds(l, w_lo, wing_deg), a fresh trial; each leg amplitude's
/// bisection runs on a ParallelMap worker. Rows without a crossing stay as OutcomeBoundary has
/// them.
std::vector<compare::BoundaryPoint> BisectBoundary(
    const compare::OutcomeMap& m, int steps, int workers,
    const std::function<bool(std::size_t, std::size_t, double)>& succeeds);

/// A double as text that reads back exactly (hexadecimal, "%a"), for answers of ParallelMap.
std::string ExactDouble(double x);
double ReadExactDouble(const std::string& text);

/// Progress of a batch of trials on stderr that works in a terminal and in a log: a
/// start line; then on a terminal one line rewritten in place at most twice a second, and
/// otherwise a new line every `log_interval_s`; a last line when done. The ETA comes from the
/// measured cost of finished trials per kind (engine), times the trials of that kind left, over
/// the threads, so a cheap kind finishing first does not make it jump.
class Progress {
 public:
  /// `totals`: trials per kind. Prints the start line unless disabled.
  Progress(const std::string& start_line, std::map<std::string, std::size_t> totals, int threads,
           bool enabled, double log_interval_s = 5.0);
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

}  // namespace selfright::app
