// The main job: sweeps, per-cell append, resume, results table, comparison report, manifest.
#include "run_job.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>

#include "bullet_anchor/anchor_trial.h"
#include "compare/report.h"
#include "compare/results.h"
#include "dynamics/simulator.h"
#include "model/config.h"
#include "model/errors.h"
#include "model/grid.h"
#include "sweep.h"

namespace selfright::cli {

namespace fs = std::filesystem;

namespace {

struct Sweep {
  model::Engine engine;
  std::string attempt;
};

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

model::InputError FolderError(const std::string& out, const std::string& why) {
  return model::InputError({model::InputProblem{"<command line>", 0, 0, "--out", out, why}});
}

/// A string member of a JSON object, or "" when absent.
std::string JsonString(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_string()) return "";
  return *it->get_ptr<const std::string*>();
}

model::TrialResult RunCell(const model::ExperimentSpec& spec, const Sweep& s, std::size_t cell) {
  model::ExperimentSpec e = model::SpecForCell(spec, cell);
  e.control.single_stroke = s.attempt == "single_stroke";
  const model::TrialPoint p = model::CellPoint(spec.grid, cell);
  switch (s.engine) {
    case model::Engine::kTemplate:
      return tmpl::RunTemplateTrial(tmpl::MakeTrialSpec(e, p));
    case model::Engine::kBullet:
      return anchor::RunAnchorTrial(anchor::MakeAnchorTrialSpec(e, p));
  }
  return {};
}

/// Bisection of the anchor's success boundary along wing amplitude at each leg amplitude and
/// phase, for each anchor attempt: starts from the grid's last failure and the next amplitude
/// (which succeeds) and halves the bracket `steps` times with fresh anchor trials.
compare::RefinedBoundaries RefineAnchorBoundaries(const model::ExperimentSpec& spec, const std::vector<compare::ResultRow>& rows,
                                                  int steps, int threads) {
  compare::RefinedBoundaries out;
  for (const std::string& attempt : spec.attempts) {
    for (const auto& [where, m] : compare::MapsOf(rows, "bullet", attempt)) {
      const double phase = where.second;
      // The experiment at this map's setting: the first cell of the grid that has it.
      model::ExperimentSpec at = spec;
      for (const auto& r : rows) {
        if (r.setting == where.first) {
          at = model::SpecForCell(spec, r.cell);
          break;
        }
      }
      std::vector<compare::BoundaryPoint> pts = compare::OutcomeBoundary(m);
      std::vector<std::thread> pool;
      std::atomic<std::size_t> next{0};
      auto worker = [&] {
        for (std::size_t l = next++; l < pts.size(); l = next++) {
          if (pts[l].kind != "crossing") continue;
          const double half_step = std::lower_bound(m.wing_deg.begin(), m.wing_deg.end(), pts[l].wing_deg) != m.wing_deg.end()
                                       ? *std::lower_bound(m.wing_deg.begin(), m.wing_deg.end(), pts[l].wing_deg) - pts[l].wing_deg
                                       : 0.0;
          double lo = pts[l].wing_deg - half_step, hi = pts[l].wing_deg + half_step;  // fails at lo, succeeds at hi
          for (int s = 0; s < steps; ++s) {
            const double mid = 0.5 * (lo + hi);
            model::ExperimentSpec e = at;
            e.control.single_stroke = attempt == "single_stroke";
            const model::TrialPoint p{model::DegToRad(mid), model::DegToRad(m.leg_deg[l]), phase};
            const model::TrialResult r = anchor::RunAnchorTrial(anchor::MakeAnchorTrialSpec(e, p));
            (r.outcome == model::Outcome::kSuccess ? hi : lo) = mid;
          }
          pts[l].wing_deg = 0.5 * (lo + hi);
        }
      };
      for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
      worker();
      for (auto& t : pool) t.join();
      out[{where, attempt}] = pts;
    }
  }
  return out;
}

}  // namespace

int RunJob(const model::ExperimentSpec& spec, const RunOptions& opt) {
  const std::string hash = model::ConfigHash(spec);
  std::string out = opt.out;
  const std::string started = compare::UtcNow();
  if (out.empty()) {
    std::string stamp = started;
    stamp.erase(std::remove_if(stamp.begin(), stamp.end(), [](char c) { return c == ':' || c == '-'; }), stamp.end());
    out = "results/" + spec.name + "-" + stamp;
  }
  const fs::path dir(out), partial = dir / "cells.partial.csv", marker = dir / "run.json";
  if (fs::exists(dir / "manifest.json")) throw FolderError(out, "already holds a finished run (allowed: a new folder)");
  if (opt.resume) {
    if (!fs::exists(marker)) throw FolderError(out, "holds no interrupted run to resume (no run.json)");
    const auto m = nlohmann::json::parse(Slurp(marker), nullptr, false);
    const std::string was = m.is_discarded() ? std::string("unreadable") : JsonString(m, "config_hash");
    if (was != hash) {
      throw FolderError(out, "was started with another config (config_hash " + was + ", this config " + hash +
                                 "); resume it with the same config");
    }
  } else if (fs::exists(marker)) {
    throw FolderError(out, "holds an interrupted run (allowed: --resume with the same config, or a new folder)");
  }
  fs::create_directories(dir);
  if (!opt.resume) {
    const nlohmann::json m{{"config_hash", hash}, {"started_utc", started}, {"effective_config_toml", model::FormatEffectiveConfig(spec)}};
    compare::WriteFileAtomic(marker.string(), m.dump(2) + "\n");
  }

  std::vector<Sweep> sweeps;
  for (model::Engine e : spec.engines) {
    for (const std::string& a : spec.attempts) sweeps.push_back({e, a});
  }
  const std::size_t n = model::CellCount(spec.grid);
  // Rows already finished (complete lines only: a line cut by an interruption is dropped).
  std::map<std::tuple<std::size_t, std::string, std::string>, std::string> done;
  if (opt.resume && fs::exists(partial)) {
    const std::string text = Slurp(partial);
    std::size_t pos = 0;
    while (true) {
      const std::size_t nl = text.find('\n', pos);
      if (nl == std::string::npos) break;
      const std::string line = text.substr(pos, nl + 1 - pos);
      pos = nl + 1;
      std::istringstream ls(line);
      std::string cell, engine, attempt;
      std::getline(ls, cell, ',');
      std::getline(ls, engine, ',');
      std::getline(ls, attempt, ',');
      try {
        done[{std::stoul(cell), engine, attempt}] = line;
      } catch (const std::logic_error&) {
        // A damaged line is simply run again.
      }
    }
    // Rewrite the partial file with complete lines only, so appends start on a fresh line.
    std::string clean;
    for (const auto& [k, line] : done) clean += line;
    compare::WriteFileAtomic(partial.string(), clean);
  }
  struct Job {
    std::size_t cell, sweep;
  };
  std::vector<Job> jobs;
  for (std::size_t c = 0; c < n; ++c) {
    for (std::size_t s = 0; s < sweeps.size(); ++s) {
      if (!done.count({c, model::EngineName(sweeps[s].engine), sweeps[s].attempt})) jobs.push_back({c, s});
    }
  }
  const int threads = ResolveThreads(opt.threads);
  const bool show = !opt.quiet && ::isatty(STDERR_FILENO);
  std::mutex mu;
  std::ofstream append(partial, std::ios::binary | std::ios::app);
  if (!append) throw std::runtime_error("cannot append to " + partial.string());
  std::atomic<std::size_t> next{0};
  std::size_t finished = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto worker = [&] {
    for (std::size_t j = next++; j < jobs.size(); j = next++) {
      const Job job = jobs[j];
      const Sweep& s = sweeps[job.sweep];
      const model::TrialResult r = RunCell(spec, s, job.cell);
      const std::string row = compare::ResultsCsvRow(job.cell, s.attempt, model::CellSetting(spec, job.cell),
                                                     model::CellPoint(spec.grid, job.cell), r);
      std::lock_guard<std::mutex> lock(mu);
      // One write and a flush per finished cell: an interruption loses at most the cells running.
      append << row;
      append.flush();
      done[{job.cell, model::EngineName(s.engine), s.attempt}] = row;
      ++finished;
      if (show) {
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double rate = static_cast<double>(finished) / std::max(el, 1e-9);
        std::fprintf(stderr, "\r%zu/%zu trials, %.1f trials/s, %.0f s left   ", finished, jobs.size(), rate,
                     static_cast<double>(jobs.size() - finished) / rate);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  append.close();
  if (show) std::fprintf(stderr, "\n");

  // results.csv in a fixed order: cell, then sweep (engine, attempt) as configured.
  std::string csv = compare::ResultsCsvHeader();
  for (std::size_t c = 0; c < n; ++c) {
    for (const Sweep& s : sweeps) csv += done.at({c, model::EngineName(s.engine), s.attempt});
  }
  compare::WriteFileAtomic((dir / "results.csv").string(), csv);

  // The comparison: maps, pairings, figures, report.
  std::ostringstream prov;
  const nlohmann::json info = BuildInfo();
  prov << "## Provenance\n\nconfig_hash `" << hash << "`; selfright " << JsonString(info, "version") << " (git "
       << JsonString(info, "git_commit") << "); effective config and library versions in `manifest.json`.\n";
  const std::vector<compare::ResultRow> rows = compare::ParseResultsCsv(csv);
  compare::RefinedBoundaries refined;
  if (opt.refine > 0) refined = RefineAnchorBoundaries(spec, rows, opt.refine, threads);
  if (opt.refine > 0) {
    prov << "\nAnchor boundaries refined by " << opt.refine << " bisection steps along wing amplitude per leg amplitude "
         << "(`refined_boundary_offset_deg` in agreement.json).\n";
  }
  prov << "\nSettings: template integrator " << model::IntegratorName(spec.template_settings.integrator)
       << "; anchor time step " << model::FormatDouble(spec.bullet.time_step) << " s, " << spec.bullet.solver_iterations
       << " solver iterations, motor ramp " << model::FormatDouble(spec.bullet.motor_ramp) << " s, wing mass "
       << model::FormatDouble(spec.bullet.wing_mass) << " kg (all settings: manifest.json).\n";
  const compare::ReportFiles rep = compare::MakeReport(rows, "selfright: " + spec.name, prov.str(), refined);
  fs::create_directories(dir / "figures");
  for (const auto& [path, svg] : rep.figures) compare::WriteFileAtomic((dir / path).string(), svg);
  compare::WriteFileAtomic((dir / "agreement.json").string(), rep.agreement.dump(2) + "\n");
  compare::WriteFileAtomic((dir / "energy_comparison.csv").string(), rep.energy_csv);
  compare::WriteFileAtomic((dir / "report.md").string(), rep.markdown);

  // Threshold checks (CI agreement tests), then the manifest last: it marks the folder complete.
  int rc = 0;
  std::string threshold_lines;
  for (const auto& m : rep.agreement["maps"]) {
    if (JsonString(m, "pairing") != spec.thresholds.pairing) continue;
    const double agr = m["agreement"].is_null() ? 0.0 : m["agreement"].get<double>();
    if (agr < spec.thresholds.min_agreement) {
      rc = 1;
      threshold_lines += "threshold failed: phase " + model::FormatDouble(m["phase"].get<double>()) + " " +
                         spec.thresholds.pairing + " agreement " + model::FormatDouble(agr) + " < " +
                         model::FormatDouble(spec.thresholds.min_agreement) + "\n";
    }
    const auto& off = m["mean_abs_boundary_offset_deg"];
    if (!off.is_null() && off.get<double>() > spec.thresholds.max_mean_abs_offset_deg) {
      rc = 1;
      threshold_lines += "threshold failed: phase " + model::FormatDouble(m["phase"].get<double>()) + " " +
                         spec.thresholds.pairing + " mean |boundary offset| " + model::FormatDouble(off.get<double>()) +
                         " deg > " + model::FormatDouble(spec.thresholds.max_mean_abs_offset_deg) + " deg\n";
    }
  }
  const auto manifest = compare::MakeManifest(BuildInfo(), spec, threads, started, compare::UtcNow(), n);
  compare::WriteFileAtomic((dir / "manifest.json").string(), manifest.dump(2) + "\n");
  fs::remove(partial);
  fs::remove(marker);
  std::printf("%s", rep.summary.c_str());
  if (!threshold_lines.empty()) std::fprintf(stderr, "%s", threshold_lines.c_str());
  std::printf("%zu cells x %zu sweeps; report: %s\n", n, sweeps.size(), (dir / "report.md").string().c_str());
  return rc;
}

}  // namespace selfright::cli
