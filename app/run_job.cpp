// The main job: the trials of a run on worker processes (or MPI ranks), each one's rows appended
// as it ends, the resume of an interrupted run, a shard's folder, then the run's finish.
#include "run_job.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <tuple>

#include "cluster.h"
#include "compare/render.h"
#include "compare/report.h"
#include "compare/report_html.h"
#include "compare/results.h"
#include "engine_registry.h"
#include "experiment/config.h"
#include "explain_stage.h"
#include "model/errors.h"
#include "model/grid.h"
#include "run_job.h"
#include "run_parts.h"
#include "sweep.h"
#include "variants.h"

namespace selfright::app {

namespace fs = std::filesystem;

namespace {

nlohmann::json ShardJson(const Shard& s, std::size_t cells) {
  return {{"index", s.index}, {"count", s.count}, {"cells", cells}};
}

/// run.json: on a resume, the folder's config and shard must be this run's; on a new run it is
/// written, marking the folder as a run in progress.
void CheckOrWriteMarker(const experiment::ExperimentSpec& spec, bool resume, const fs::path& marker,
                        const std::string& out, const std::string& hash,
                        const std::string& shard_text, const std::string& started) {
  if (resume) {
    const auto m = nlohmann::json::parse(Slurp(marker), nullptr, false);
    if (m.is_discarded() || !m.is_object() || JsonString(m, "config_hash").empty()) {
      throw model::InputError(
          {model::InputProblem{marker.string(), 0, 0, "", "",
                               "is damaged (not the JSON object with config_hash that run writes); "
                               "the folder cannot be resumed, start a new one"}});
    }
    const std::string was = JsonString(m, "config_hash");
    if (was != hash) {
      throw FolderError(out, "was started with another config (config_hash " + was +
                                 ", this config " + hash + "); resume it with the same config");
    }
    const std::string was_shard = JsonString(m, "shard");
    if (was_shard != shard_text) {
      throw FolderError(out, "was started as shard " + was_shard + ", not " + shard_text +
                                 "; resume it with --shard " + was_shard);
    }
  } else {
    const nlohmann::json m{{"config_hash", hash},
                           {"shard", shard_text},
                           {"started_utc", started},
                           {"effective_config_toml", experiment::FormatEffectiveConfig(spec)}};
    compare::WriteFileAtomic(marker.string(), m.dump(2) + "\n");
  }
}

/// The rows of an interrupted run's cells.partial.csv, each checked against what this run would
/// write; the file is rewritten with complete lines only.
std::map<RowKey, std::string> ResumedRows(const experiment::ExperimentSpec& spec,
                                          const std::vector<Sweep>& sweeps,
                                          const fs::path& partial) {
  std::map<RowKey, std::string> done;
  // Every complete line must be a row this run would write at that cell; a last line cut by
  // the interruption (no newline) is dropped and its trial run again.
  const std::string header = compare::ResultsCsvHeader(SweptKeys(spec));
  std::size_t number = 0;
  for (const std::string& kept : CompleteLines(Slurp(partial))) {
    ++number;
    const std::string line = WithoutRowSum(kept);
    const std::string why =
        line.empty() ? "its row_sum is missing or does not match the row (it was edited or damaged)"
                     : PartialRowProblem(spec, sweeps, header, line);
    if (!why.empty()) {
      throw model::InputError(
          {model::InputProblem{partial.string(), static_cast<long>(number), 0, "", "",
                               why + " (the file holds only rows run writes; "
                                     "delete the line to run that trial again)"}});
    }
    done[*KeyOfRow(line)] = line;
  }
  // Rewrite the partial file with complete lines only, so appends start on a fresh line.
  std::string clean;
  for (const auto& [k, line] : done) clean += WithRowSum(line);
  compare::WriteFileAtomic(partial.string(), clean);
  return done;
}

/// A shard is a table of its cells and a manifest that says which; `selfright merge` makes the
/// report from all shards (a partial map would be misleading). Its results.csv is written already.
void WriteShard(const experiment::ExperimentSpec& spec, const fs::path& dir, int threads,
                const std::string& started, const nlohmann::json& extra, const Shard& shard,
                std::size_t cells, std::size_t n_sweeps) {
  const std::size_t n = model::CellCount(spec.grid);
  const std::string shard_text = std::to_string(shard.index) + "/" + std::to_string(shard.count);
  nlohmann::json manifest =
      compare::MakeManifest(BuildInfo(), spec, threads, started, compare::UtcNow(), n);
  manifest.update(extra);
  manifest["shard"] = ShardJson(shard, cells);
  manifest["files"] = {
      {"results.csv", "this shard's rows only; `selfright merge` joins the shards"}};
  compare::WriteFileAtomic((dir / "manifest.json").string(), manifest.dump(2) + "\n");
  std::printf(
      "shard %s: %zu of %zu cells x %zu sweeps in %s; join the shards with selfright merge\n",
      shard_text.c_str(), cells, n, n_sweeps, dir.string().c_str());
}

/// The trials this shard still has to run: one per (representative cell, sweep) not yet done.
/// `mine` receives the shard's cells.
std::vector<cluster::Job> PlanTrials(const experiment::ExperimentSpec& spec,
                                     const std::vector<Sweep>& sweeps, const Shard& shard,
                                     const std::map<RowKey, std::string>& done,
                                     std::vector<std::size_t>* mine) {
  const std::size_t n = model::CellCount(spec.grid);
  std::vector<cluster::Job> jobs;
  std::set<std::pair<std::size_t, std::size_t>> queued;  // (representative, sweep)
  for (std::size_t c = shard.index; c < n; c += shard.count) {
    mine->push_back(c);
    for (std::size_t s = 0; s < sweeps.size(); ++s) {
      if (done.count(KeyOf(c, sweeps[s]))) continue;
      const std::size_t c0 = RepresentativeCell(spec, sweeps[s], c);
      if (queued.insert({c0, s}).second) jobs.push_back({c0, s});
    }
  }
  return jobs;
}

/// Appends `text` to `fd` (O_APPEND) whole or not at all: on a failed or short write the file is
/// cut back to its size before. 0, or the errno of the failure.
int AppendWhole(int fd, const std::string& text) {
  const off_t before = ::lseek(fd, 0, SEEK_END);
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : EIO;
      if (before >= 0 && ::ftruncate(fd, before) != 0) {
        // The cut failed too: the first error is the one to report; resume drops a torn line.
      }
      return err;
    }
    done += static_cast<std::size_t>(n);
  }
  return 0;
}

/// What a trial counts toward in the progress lines: its engine and variant.
std::string ProgressKind(const Sweep& s) {
  return std::string(model::EngineName(s.engine)) + (s.variant.empty() ? "" : " " + s.variant);
}

/// The run's first progress line: what it runs, on how many workers, into which folder.
std::string StartLine(const experiment::ExperimentSpec& spec, const std::vector<Sweep>& sweeps,
                      std::size_t trials, std::size_t cells, int threads, const std::string& out) {
  std::string engines_text;
  for (model::Engine e : spec.engines)
    engines_text += (engines_text.empty() ? "" : ", ") + std::string(model::EngineName(e));
  return "selfright run: " + std::to_string(cells) + " cells x " + std::to_string(sweeps.size()) +
         " sweeps (" + engines_text + "; " + std::to_string(spec.anchor_variants.size()) +
         " anchor variants) = " + std::to_string(trials) + " trials to run, " +
         std::to_string(threads) + " workers, into " + out;
}

/// Runs the trials on worker processes (or MPI ranks), appending each one's rows to
/// cells.partial.csv as it finishes and to `done`.
void RunTrials(const experiment::ExperimentSpec& spec, const std::vector<Sweep>& sweeps,
               const std::vector<cluster::Job>& jobs, const std::vector<std::size_t>& mine,
               int threads, const fs::path& partial, const RunOptions& opt,
               std::map<RowKey, std::string>& done) {
  const std::string& out = opt.out;
  const std::set<std::size_t> mine_set(mine.begin(), mine.end());
  std::mutex mu;
  // Appended with write(2) on an O_APPEND descriptor: a write that fails part-way (a full disk,
  // a file-size limit) is cut back to the last whole row, so the file holds whole rows only.
  const int append = ::open(partial.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (append < 0) throw FolderEnvironmentError(partial, "cannot append to", errno);
  // A failed write (a full disk) stops the run at once: the rows on disk are then all a resume
  // can trust, and it reruns the rest.
  std::string write_error;
  std::atomic<bool> stop{false};
  // Progress: a start line, then lines a log can keep; ETA per engine and variant.
  std::map<std::string, std::size_t> totals;
  for (const cluster::Job& j : jobs) ++totals[ProgressKind(sweeps[j.second])];
  Progress progress(StartLine(spec, sweeps, jobs.size(), mine.size(), threads, out), totals,
                    threads, !opt.quiet);
  std::atomic<std::size_t> finished{0};
  std::atomic<bool> interrupted{false};
  const auto record = [&](std::size_t j, const std::string& rows, double seconds) {
    const cluster::Job job = jobs[j];
    const Sweep& s = sweeps[job.second];
    {
      std::lock_guard<std::mutex> lock(mu);
      if (stop) return;
      // One write and a flush per finished trial: an interruption loses at most the trials
      // running. Only this shard's cells of the trial's group, and only those not yet done.
      std::string text;
      std::vector<std::pair<RowKey, std::string>> fresh;
      for (const std::string& line : CompleteLines(rows)) {
        const auto key = KeyOfRow(line);
        if (!key || !mine_set.count(std::get<0>(*key)) || done.count(*key)) continue;
        text += WithRowSum(line);
        fresh.emplace_back(*key, line);
      }
      if (const int err = AppendWhole(append, text); err != 0) {
        write_error =
            "cannot write " + partial.string() + ": " + std::strerror(err) +
            " (the rows written so far are kept; free space, then run again with --resume)";
        stop = true;
        return;
      }
      for (auto& [key, line] : fresh) done[key] = std::move(line);
    }
    progress.Done(ProgressKind(s), seconds);
    // Outside the lock: the caller's hook may take a lock of its own (Python's GIL).
    const std::size_t n = ++finished;
    if (opt.on_progress && !opt.on_progress(n, jobs.size())) {
      interrupted = true;
      stop = true;
    }
  };
  if (cluster::Current().size > 1) {
    // Under mpirun: the other ranks run the cells, one at a time each; this rank writes.
    cluster::ShareConfig(experiment::FormatEffectiveConfig(spec));
    cluster::HandOut(jobs, [&](std::size_t j, const std::string& row) { record(j, row, 0.0); });
  } else {
    // Worker processes compute the rows; this process records them (ParallelMap).
    ParallelMap(
        jobs.size(), threads,
        [&](std::size_t j) { return CellRows(spec, sweeps[jobs[j].second], jobs[j].first); },
        [&](std::size_t j, const std::string& rows, double seconds) {
          record(j, rows, seconds);
          return !stop;
        });
  }
  ::close(append);
  if (!write_error.empty()) throw std::runtime_error(write_error);
  if (interrupted) {
    throw Interrupted("run stopped after " + std::to_string(finished) + " of " +
                      std::to_string(jobs.size()) + " trials; the finished rows are kept in " +
                      partial.string() + " (run again with --resume to finish it)");
  }
  progress.Finish();
}

}  // namespace

RunOptions MakeRunOptions(const std::string& out, int threads, bool quiet, bool resume, int refine,
                          const std::string& config_path, const std::vector<std::string>& overrides,
                          const std::string& command_line) {
  RunOptions o;
  o.out = out;
  o.threads = threads;
  o.quiet = quiet;
  o.resume = resume;
  o.refine = refine;
  o.config_label = config_path.empty() ? kEmbeddedConfigLabel : config_path;
  o.overrides = overrides;
  o.command_line = command_line;
  return o;
}

StopPoint StopPointFromEnvironment() {
  const char* text = std::getenv(kStopAfterTrialsVariable);
  if (!text || !*text) return {};
  const std::string v = text;
  StopPoint p;
  std::size_t used = 0;
  long n = 0;
  try {
    n = std::stol(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  const std::string rest = used > 0 ? v.substr(used) : "";
  if (used == 0 || n < 1 || (!rest.empty() && rest != ":STOP" && rest != ":KILL")) {
    throw model::InputError(
        {model::InputProblem{"<environment>", 0, 0, kStopAfterTrialsVariable, v,
                             "not a number of trials (allowed: N, N:KILL or N:STOP, N >= 1)"}});
  }
  p.after = static_cast<std::size_t>(n);
  p.signal = rest == ":STOP" ? SIGSTOP : SIGKILL;
  return p;
}

int RunJob(const experiment::ExperimentSpec& spec, const RunOptions& opt) {
  const StopPoint stop = StopPointFromEnvironment();
  if (opt.resume && opt.out.empty()) {
    throw model::InputError({model::InputProblem{
        "<command line>", 0, 0, "--resume", "",
        "needs --out DIR, the folder of the interrupted run (without --out a run writes a new "
        "folder, results/NAME-UTCSTAMP)"}});
  }
  const std::string hash = experiment::ConfigHash(spec);
  const Shard shard = opt.shard;
  const bool sharded = shard.count > 1;
  const std::string started = compare::UtcNow();
  const std::string out =
      OutFolder(opt.out, spec, started, sharded ? "-shard" + std::to_string(shard.index) : "");
  const fs::path dir(out), partial = dir / "cells.partial.csv", marker = dir / "run.json";
  const OutputFolder folder(out, opt.resume ? OutputFolder::Use::kResume : OutputFolder::Use::kRun);
  const std::string shard_text = std::to_string(shard.index) + "/" + std::to_string(shard.count);
  CheckOrWriteMarker(spec, opt.resume, marker, out, hash, shard_text, started);
  const std::vector<Sweep> sweeps = SweepsOf(spec);
  // Rows already finished (complete lines only: a line cut by an interruption is dropped).
  std::map<RowKey, std::string> done;
  if (opt.resume && fs::exists(partial)) done = ResumedRows(spec, sweeps, partial);
  std::vector<std::size_t> mine;  // this shard's cells
  const std::vector<cluster::Job> jobs = PlanTrials(spec, sweeps, shard, done, &mine);
  const int threads = ResolveThreads(opt.threads);
  RunOptions trial_opt = opt;
  trial_opt.out = out;
  if (stop.after > 0) {
    // The test hook: the process ends (or freezes) right after that trial's rows are on disk.
    trial_opt.on_progress = [stop, inner = opt.on_progress](std::size_t trials, std::size_t total) {
      if (trials == stop.after) std::raise(stop.signal);
      return inner ? inner(trials, total) : true;
    };
  }
  RunTrials(spec, sweeps, jobs, mine, threads, partial, trial_opt, done);

  // results.csv in a fixed order: cell, then sweep (engine, attempt) as configured.
  // results.csv streamed from `done`, each row dropped once written: the table is never held
  // twice (the report reads it back from the file).
  compare::WriteFileAtomicWith((dir / "results.csv").string(), [&](std::ostream& os) {
    os << compare::ResultsCsvHeader(SweptKeys(spec));
    for (std::size_t c : mine) {
      for (const Sweep& s : sweeps) {
        const auto it = done.find(KeyOf(c, s));
        os << it->second;
        done.erase(it);
      }
    }
  });
  nlohmann::json extra = nlohmann::json::object();
  if (cluster::Current().size > 1) extra["mpi_ranks"] = cluster::Current().size;
  extra["config"] = opt.config_label;
  extra["overrides"] = opt.overrides;
  extra["command_line"] = opt.command_line;
  int rc = 0;
  if (sharded) {
    WriteShard(spec, dir, threads, started, extra, shard, mine.size(), sweeps.size());
  } else {
    rc = FinishRun(spec, dir, opt.refine, threads, started, extra,
                   ReportHeader(spec, opt.config_label, opt.overrides));
  }
  fs::remove(partial);
  fs::remove(marker);
  return rc;
}

int RunJobWorker() {
  const std::string text = cluster::ShareConfig("");
  if (text.empty()) return 0;  // rank 0 stopped before handing anything out
  const experiment::ExperimentSpec spec =
      experiment::LoadConfigText(text, "<effective config from rank 0>");
  const std::vector<Sweep> sweeps = SweepsOf(spec);
  cluster::Serve(
      [&](const cluster::Job& job) { return CellRows(spec, sweeps.at(job.second), job.first); });
  return 0;
}

}  // namespace selfright::app
