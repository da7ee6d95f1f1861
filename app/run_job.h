// `selfright run`: every (engine, attempt) sweep of a config into one results folder, appended per
// cell as it finishes, resumable, then the comparison report. Also shards of a run for cluster
// job arrays, `selfright merge` of the shards, and the MPI worker side.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "experiment/spec.h"

namespace selfright::app {

/// Shard `index` of `count`: the cells c with c % count == index (a pure function of the cell
/// index; round-robin, so every shard gets cells from all over the grid and a similar cost).
struct Shard {
  std::size_t index = 0;
  std::size_t count = 1;  ///< 1 = the whole grid
};

inline constexpr std::size_t kMaxShards = 1000000;
/// Parses "K/N" (0 <= K < N, 1 <= N <= kMaxShards); throws InputError naming --shard.
Shard ParseShard(const std::string& text);

struct RunOptions {
  std::string out;  ///< results folder ("" = results/NAME-UTCSTAMP)
  int threads = 0;  ///< 0 = all cores
  bool quiet = false;
  bool resume = false;
  int refine = 0;            ///< bisection steps of the anchor boundary per leg amplitude (0 = off)
  std::string config_label;  ///< the config's path (or the embedded default) for messages
  Shard shard;               ///< count > 1: run only this shard; no report (merge makes it)
  std::vector<std::string>
      overrides;             ///< the --set texts, as typed (the report and manifest show them)
  std::string command_line;  ///< the command as run (the manifest keeps it)
  /// Called as each trial's rows are on disk with (trials finished, trials to run), from the
  /// thread that recorded them (several at once where trials run on threads: it must be
  /// thread-safe). Returning false stops
  /// the run as an interruption would: no further trial starts, the finished rows stay in
  /// cells.partial.csv for --resume, and RunJob throws Interrupted. Empty: never asked.
  std::function<bool(std::size_t, std::size_t)> on_progress;
};

/// The options of a run as the command line and Python give them: `config_path` "" for the
/// embedded paper.toml (its label is kEmbeddedConfigLabel), the --set texts as typed.
inline constexpr const char* kEmbeddedConfigLabel = "<embedded paper.toml>";
RunOptions MakeRunOptions(const std::string& out, int threads, bool quiet, bool resume, int refine,
                          const std::string& config_path, const std::vector<std::string>& overrides,
                          const std::string& command_line);

/// The one way the tests stop a run at a known point, as the Python tests' on_progress does:
/// SELFRIGHT_STOP_AFTER_TRIALS=N (or N:KILL) makes the run's process kill itself with SIGKILL,
/// as a crash or a preempted job would end it, once N trials' rows are on disk; N:STOP stops it
/// with SIGSTOP there instead, still holding its folder's lock. Unset: never. Another value is
/// refused (InputError, exit 2).
inline constexpr const char* kStopAfterTrialsVariable = "SELFRIGHT_STOP_AFTER_TRIALS";
struct StopPoint {
  std::size_t after = 0;  ///< 0: no stop
  int signal = 0;
};
StopPoint StopPointFromEnvironment();

/// A run stopped by RunOptions::on_progress; what() says how far it got and how to finish it.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Runs the job; returns the exit code (0 ok, 1 a threshold failed). Throws Interrupted when
/// on_progress stopped it. Throws InputError (exit 2)
/// for a folder that cannot be used (finished, or resumed with another config). Under mpirun
/// this is rank 0's part: it hands the cells to the other ranks (RunJobWorker).
int RunJob(const experiment::ExperimentSpec& spec, const RunOptions& opt);

/// `out`, or results/NAME-UTCSTAMP[suffix] when empty (`started_utc` as compare::UtcNow()).
std::string OutFolder(const std::string& out, const experiment::ExperimentSpec& spec,
                      const std::string& started_utc, const std::string& suffix = "");
/// A results folder this process writes. Refuses, with InputError naming --out: an
/// empty path, a file, a folder holding a finished run, and one holding files that are not a
/// selfright run (unless resuming; resuming needs run.json). Creates the folder, takes an
/// exclusive advisory lock (DIR/.selfright.lock, flock) held for the object's life, and removes
/// scratch files (NAME.tmp-PID) an interrupted process left. Environment failures (cannot
/// create, locked by another process) throw std::runtime_error naming the path (exit 1).
class OutputFolder {
 public:
  enum class Use {
    kNew,     ///< merge and analyses: a new or empty folder
    kRun,     ///< run: a new or empty folder; an interrupted run there asks for --resume
    kResume,  ///< run --resume: a folder with run.json
  };
  static constexpr const char* kLockName = ".selfright.lock";
  OutputFolder(const std::string& dir, Use use);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  const std::filesystem::path& path() const { return dir_; }

 private:
  std::filesystem::path dir_;
  int fd_ = -1;
};
/// The report's provenance section: config hash, version, commit.
std::string ProvenanceMarkdown(const experiment::ExperimentSpec& spec);
/// Writes each figure's SVG under `dir`, and its PNG and PDF when [output] figure_formats asks.
void WriteFigures(const std::filesystem::path& dir,
                  const std::vector<std::pair<std::string, std::string>>& figures,
                  const experiment::OutputSettings& output);
/// The report's header lines: the experiment and its config, every --set override and every
/// swept setting.
std::vector<std::string> ReportHeader(const experiment::ExperimentSpec& spec,
                                      const std::string& config_label,
                                      const std::vector<std::string>& overrides);

/// Ranks > 0 under mpirun: run the cells rank 0 hands out until it says stop; exit code.
int RunJobWorker();

struct MergeOptions {
  std::vector<std::string> shards;  ///< finished shard folders (from run --shard K/N)
  std::string out;                  ///< the merged results folder (must not hold a finished run)
  int threads = 0;                  ///< for --refine
  int refine = 0;
};
/// Checks the shards (same config hash, every cell exactly once) and writes a results folder
/// whose tables equal a single-machine run's, then the report; exit code as RunJob. Throws
/// InputError naming the shard folder and cells on a mismatch, a gap or a duplicate.
int MergeJob(const MergeOptions& opt);

}  // namespace selfright::app
