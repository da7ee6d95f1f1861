// The main job: sweeps, per-cell append, resume, results table, comparison report, manifest.
#include "run_job.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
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
#include "sweep.h"
#include "variants.h"

namespace selfright::app {

namespace fs = std::filesystem;

namespace {

/// One sweep over the grid: an engine, an attempt, and an anchor variant ("" for the engine's
/// own settings).
struct Sweep {
  model::Engine engine;
  std::string attempt;
  std::string variant;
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

std::vector<Sweep> SweepsOf(const model::ExperimentSpec& spec) {
  std::vector<Sweep> sweeps;
  for (model::Engine e : spec.engines) {
    for (const std::string& a : spec.attempts) sweeps.push_back({e, a, ""});
  }
  // Every anchor's numerical variants, after the engines' own sweeps.
  for (model::Engine e : spec.engines) {
    if (!IsAnchor(e)) continue;
    for (const std::string& v : spec.anchor_variants) {
      for (const std::string& a : spec.attempts) sweeps.push_back({e, a, v});
    }
  }
  return sweeps;
}

model::TrialResult RunCell(const model::ExperimentSpec& spec, const Sweep& s, std::size_t cell) {
  model::ExperimentSpec e = model::SpecForCell(spec, cell);
  if (!s.variant.empty()) e = ApplyAnchorVariant(e, s.engine, s.variant);
  e.control.single_stroke = s.attempt == "single_stroke";
  const model::TrialPoint p = model::CellPoint(spec.grid, cell);
  return RunEngineTrial(s.engine, e, p);
}

std::vector<std::string> SweptKeys(const model::ExperimentSpec& spec) {
  std::vector<std::string> keys;
  for (const auto& sw : spec.grid.sweep) keys.push_back(sw.key);
  return keys;
}

/// Whether a [grid.sweep] key changes what an engine computes: a key of another engine's own
/// table ([template], [bullet], [mujoco]; [anchor] for the template) does not.
bool SweptKeyAffects(const std::string& key, model::Engine e) {
  const std::string table = key.substr(0, key.find('.'));
  if (const model::EngineInfo* owner = model::FindEngine(table)) return owner->engine == e;
  if (table == "anchor") return model::IsAnchor(e);
  return true;
}

/// The cells whose trials of `engine` are the same trial as cell `c0`'s: those that differ from
/// it only in swept keys the engine does not read (a template rule swept beside the
/// anchors runs each anchor once). `c0` is the representative: those digits at 0.
std::vector<std::size_t> SameTrialCells(const model::ExperimentSpec& spec, model::Engine engine,
                                        std::size_t c0) {
  std::vector<std::size_t> cells{c0};
  std::size_t stride = model::BaseCellCount(spec.grid);
  // Strides of the sweep digits: the last listed varies fastest (grid.h).
  for (std::size_t i = spec.grid.sweep.size(); i-- > 0;) {
    const std::size_t size = spec.grid.sweep[i].values.size();
    if (!SweptKeyAffects(spec.grid.sweep[i].key, engine)) {
      const std::vector<std::size_t> base = cells;
      for (std::size_t d = 1; d < size; ++d) {
        for (std::size_t c : base) cells.push_back(c + d * stride);
      }
    }
    stride *= size;
  }
  return cells;
}

/// The representative of a cell's group (its digits of keys the engine does not read at 0).
std::size_t RepresentativeCell(const model::ExperimentSpec& spec, model::Engine engine,
                               std::size_t cell) {
  std::size_t stride = model::BaseCellCount(spec.grid), out = cell % stride, rest = cell / stride;
  for (std::size_t i = spec.grid.sweep.size(); i-- > 0;) {
    const std::size_t size = spec.grid.sweep[i].values.size();
    const std::size_t digit = rest % size;
    rest /= size;
    if (SweptKeyAffects(spec.grid.sweep[i].key, engine)) out += digit * stride;
    stride *= size;
  }
  return out;
}

/// The results.csv rows of one trial of one sweep: the representative cell's trial, one row for
/// every cell that shares it (each with its own cell index and setting).
std::string CellRows(const model::ExperimentSpec& spec, const Sweep& s, std::size_t c0) {
  const model::TrialResult r = RunCell(spec, s, c0);
  std::string rows;
  for (std::size_t cell : SameTrialCells(spec, s.engine, c0)) {
    compare::RowContext at;
    at.cell = cell;
    at.attempt = s.attempt;
    at.variant = s.variant;
    at.setting = model::CellSetting(spec, cell);
    at.point = model::CellPoint(spec.grid, cell);
    const std::vector<double> v = model::CellSweepValues(spec.grid, cell);
    for (std::size_t i = 0; i < v.size(); ++i) {
      const auto& sw = spec.grid.sweep[i];
      at.swept_values.push_back(sw.choices.empty() ? model::FormatDouble(v[i])
                                                   : sw.choices.at(static_cast<std::size_t>(v[i])));
    }
    rows += compare::ResultsCsvRow(at, r);
  }
  return rows;
}

using RowKey = std::tuple<std::size_t, std::string, std::string,
                          std::string>;  // cell, engine, attempt, variant

RowKey KeyOf(std::size_t cell, const Sweep& s) {
  return {cell, model::EngineName(s.engine), s.attempt, s.variant};
}

/// The key of a results.csv row (its first four fields), or nullopt for a damaged line.
std::optional<RowKey> KeyOfRow(const std::string& line) {
  std::istringstream ls(line);
  std::string cell, engine, attempt, variant;
  std::getline(ls, cell, ',');
  std::getline(ls, engine, ',');
  std::getline(ls, attempt, ',');
  std::getline(ls, variant, ',');
  if (cell.empty() || cell.size() > 18 ||
      cell.find_first_not_of("0123456789") != std::string::npos || !ls)
    return std::nullopt;
  return RowKey{std::stoul(cell), engine, attempt, compare::NameFromCsv(variant)};
}

/// The complete lines of a text (a last line without its newline is dropped).
std::vector<std::string> CompleteLines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  for (std::size_t nl = text.find('\n'); nl != std::string::npos; nl = text.find('\n', pos)) {
    out.push_back(text.substr(pos, nl + 1 - pos));
    pos = nl + 1;
  }
  return out;
}

/// cells.partial.csv keeps each row with a checksum of its text as one more field, so a resume
/// trusts no row that was edited or damaged: "...,row_sum=<16 hex digits of FNV-1a 64>".
constexpr const char* kRowSumTag = "row_sum=";

std::string RowSum(const std::string& row_text) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a 64 offset basis
  for (const char c : row_text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;  // FNV-1a 64 prime
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

/// A results row (with its newline) as cells.partial.csv keeps it.
std::string WithRowSum(const std::string& line) {
  const std::string text = line.substr(0, line.size() - 1);
  return text + "," + kRowSumTag + RowSum(text) + "\n";
}

/// The results row of a cells.partial.csv line (with its newline), or "" when its checksum is
/// missing or does not match its text.
std::string WithoutRowSum(const std::string& line) {
  const std::size_t comma = line.rfind(',');
  if (comma == std::string::npos || line.compare(comma + 1, std::strlen(kRowSumTag), kRowSumTag))
    return "";
  const std::string text = line.substr(0, comma);
  const std::string sum = line.substr(comma + 1 + std::strlen(kRowSumTag));
  return sum == RowSum(text) + "\n" ? text + "\n" : "";
}

/// Why a line of cells.partial.csv is not a row this run writes ("" when it is): resume copies
/// these rows into results.csv, so each must be of this grid, its sweeps and its cell.
std::string PartialRowProblem(const model::ExperimentSpec& spec, const std::vector<Sweep>& sweeps,
                              const std::string& header, const std::string& line) {
  const auto key = KeyOfRow(line);
  if (!key)
    return "not a results row (it does not begin with cell index, engine, attempt, variant)";
  std::vector<compare::ResultRow> parsed;
  try {
    parsed = compare::ParseResultsCsv(header + line);
  } catch (const std::runtime_error& e) {
    std::string why = e.what();
    const std::string lead = "results table line 2 ";
    if (why.rfind(lead, 0) == 0) why = why.substr(lead.size());
    return "not a results row: " + why;
  }
  if (parsed.size() != 1) return "not one results row";
  const compare::ResultRow& r = parsed[0];
  const std::size_t n = model::CellCount(spec.grid);
  if (r.cell >= n) {
    return "cell " + std::to_string(r.cell) + " is outside this config's grid (cells 0 to " +
           std::to_string(n - 1) + ")";
  }
  if (std::none_of(sweeps.begin(), sweeps.end(),
                   [&](const Sweep& sw) { return KeyOf(r.cell, sw) == *key; })) {
    return "engine " + r.engine + ", attempt " + r.attempt + ", variant '" + r.variant +
           "' is not a sweep of this config";
  }
  const model::TrialPoint p = model::CellPoint(spec.grid, r.cell);
  constexpr double kPointTolerance = 1e-6;  // the row keeps 12 digits of each degree value
  if (std::abs(r.wing_deg - model::RadToDeg(p.wing_amplitude)) > kPointTolerance ||
      std::abs(r.leg_deg - model::RadToDeg(p.leg_amplitude)) > kPointTolerance ||
      std::abs(r.phase - p.phase) > kPointTolerance) {
    return "(wing, leg, phase) = (" + model::FormatDouble(r.wing_deg) + ", " +
           model::FormatDouble(r.leg_deg) + ", " + model::FormatDouble(r.phase) + ") is not cell " +
           std::to_string(r.cell) + "'s grid point (" +
           model::FormatDouble(model::RadToDeg(p.wing_amplitude)) + ", " +
           model::FormatDouble(model::RadToDeg(p.leg_amplitude)) + ", " +
           model::FormatDouble(p.phase) + ")";
  }
  if (r.setting != model::CellSetting(spec, r.cell)) {
    return "setting '" + r.setting + "' is not cell " + std::to_string(r.cell) + "'s ('" +
           model::CellSetting(spec, r.cell) + "')";
  }
  bool known = false;
  for (model::Outcome o :
       {model::Outcome::kSuccess, model::Outcome::kSuccessWhileClosing, model::Outcome::kFailure,
        model::Outcome::kEventCap, model::Outcome::kNumericalFault}) {
    known = known || r.outcome == model::OutcomeName(o);
  }
  if (!known) return "outcome '" + r.outcome + "' is not one selfright writes";
  return "";
}

/// "3, 7-9, 12" for sorted cell indices; the first `limit` runs, then "and N more".
std::string CellList(const std::vector<std::size_t>& cells, std::size_t limit = 12) {
  std::string out;
  std::size_t runs = 0, i = 0;
  for (; i < cells.size() && runs < limit; ++runs) {
    std::size_t j = i;
    while (j + 1 < cells.size() && cells[j + 1] == cells[j] + 1) ++j;
    if (!out.empty()) out += ", ";
    out += std::to_string(cells[i]) + (j > i ? "-" + std::to_string(cells[j]) : "");
    i = j + 1;
  }
  if (i < cells.size()) out += " and " + std::to_string(cells.size() - i) + " more";
  return out;
}

/// Bisection of each anchor's success boundary along wing amplitude at each leg amplitude and
/// phase, for each attempt: starts from the grid's last failure and the next amplitude (which
/// succeeds) and halves the bracket `steps` times with fresh trials of that anchor.
compare::RefinedBoundaries RefineAnchorBoundaries(const model::ExperimentSpec& spec,
                                                  const std::vector<compare::ResultRow>& rows,
                                                  int steps, int threads) {
  compare::RefinedBoundaries out;
  for (model::Engine engine : spec.engines) {
    if (!IsAnchor(engine)) continue;
    for (const std::string& attempt : spec.attempts) {
      for (const auto& [where, m] : compare::MapsOf(rows, model::EngineName(engine), attempt)) {
        const double phase = where.second;
        // The experiment at this map's setting: the first cell of the grid that has it.
        model::ExperimentSpec at = spec;
        for (const auto& r : rows) {
          if (r.setting == where.first) {
            at = model::SpecForCell(spec, r.cell);
            break;
          }
        }
        const std::vector<compare::BoundaryPoint> pts =
            BisectBoundary(m, steps, threads, [&](std::size_t l, std::size_t, double wing_deg) {
              model::ExperimentSpec e = at;
              e.control.single_stroke = attempt == "single_stroke";
              const model::TrialPoint p{model::DegToRad(wing_deg), model::DegToRad(m.leg_deg[l]),
                                        phase};
              return RunEngineTrial(engine, e, p).outcome == model::Outcome::kSuccess;
            });
        out[{where, std::string(model::EngineName(engine)) + "/" + attempt}] = pts;
      }
    }
  }
  return out;
}

}  // namespace

std::string OutFolder(const std::string& out, const model::ExperimentSpec& spec,
                      const std::string& started_utc, const std::string& suffix) {
  if (!out.empty()) return out;
  std::string stamp = started_utc;
  stamp.erase(
      std::remove_if(stamp.begin(), stamp.end(), [](char c) { return c == ':' || c == '-'; }),
      stamp.end());
  return "results/" + spec.name + "-" + stamp + suffix;
}

namespace {

/// A name this process or an earlier one wrote while making a file (WriteFileAtomic's
/// NAME.tmp-PID), or the folder lock: neither is a user's file.
bool IsOurScratch(const fs::path& p) {
  const std::string name = p.filename().string();
  if (name == OutputFolder::kLockName) return true;
  const std::size_t at = name.rfind(".tmp-");
  return at != std::string::npos && at + 5 < name.size() &&
         name.find_first_not_of("0123456789", at + 5) == std::string::npos;
}

std::runtime_error FolderEnvironmentError(const fs::path& p, const std::string& what, int err) {
  return std::runtime_error(what + " " + p.string() + ": " + std::strerror(err));
}

}  // namespace

OutputFolder::OutputFolder(const std::string& dir, Use use) : dir_(dir) {
  if (dir.empty()) {
    throw FolderError(
        dir, "is empty (allowed: a folder path; leave --out out for results/NAME-UTCSTAMP)");
  }
  std::error_code ec;
  const fs::file_status st = fs::status(dir_, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    throw FolderError(dir, "is a file, not a folder (allowed: a new folder)");
  // Nothing is created for a resume: a folder that is not there holds nothing to resume.
  if (use == Use::kResume && !fs::exists(st)) {
    throw FolderError(dir,
                      "does not exist, so there is nothing to resume (allowed: the --out "
                      "folder of an interrupted run)");
  }
  if (fs::is_directory(st)) {
    const bool finished = fs::exists(dir_ / "manifest.json"),
               interrupted = fs::exists(dir_ / "run.json");
    if (finished) throw FolderError(dir, "already holds a finished run (allowed: a new folder)");
    if (use == Use::kResume && !interrupted) {
      throw FolderError(dir, "holds no interrupted run to resume (no run.json)");
    }
    if (use != Use::kResume && interrupted) {
      throw FolderError(
          dir,
          use == Use::kRun
              ? "holds an interrupted run (allowed: --resume with the same config, or a new folder)"
              : "holds an interrupted run (allowed: a new folder)");
    }
    if (use != Use::kResume) {
      // A user's own files are never overwritten: only an empty folder (or our scratch) is new.
      for (const auto& entry : fs::directory_iterator(dir_, ec)) {
        if (IsOurScratch(entry.path())) continue;
        throw FolderError(dir, "holds files that are not a selfright run (" +
                                   entry.path().filename().string() +
                                   "; allowed: a new or empty folder)");
      }
    }
  }
  fs::create_directories(dir_, ec);
  if (ec) throw FolderEnvironmentError(dir_, "cannot create the results folder", ec.value());
  // One writer per folder: an advisory lock held until this object goes (the process's exit
  // releases it too, so a killed run never leaves the folder locked).
  const fs::path lock = dir_ / kLockName;
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw FolderEnvironmentError(lock, "cannot create the folder lock", errno);
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK) {
      throw std::runtime_error(dir_.string() +
                               " is being written by another selfright process (it holds " +
                               lock.string() + "); wait for it to finish or choose another --out");
    }
    throw FolderEnvironmentError(lock, "cannot lock", err);
  }
  // Scratch files of an earlier, interrupted process: the lock says no one else writes here.
  for (const fs::path& sub : {dir_, dir_ / "figures"}) {
    for (const auto& entry : fs::directory_iterator(sub, ec)) {
      if (entry.path().filename() != kLockName && IsOurScratch(entry.path()))
        fs::remove(entry.path(), ec);
    }
  }
}

OutputFolder::~OutputFolder() {
  if (fd_ < 0) return;
  std::error_code ec;
  fs::remove(dir_ / kLockName, ec);
  ::close(fd_);
}

void WriteFigures(const fs::path& dir,
                  const std::vector<std::pair<std::string, std::string>>& figures,
                  const model::OutputSettings& output) {
  const auto wants = [&](const char* f) {
    return std::find(output.figure_formats.begin(), output.figure_formats.end(), f) !=
           output.figure_formats.end();
  };
  for (const auto& [path, svg] : figures) {
    const fs::path p = dir / path;
    fs::create_directories(p.parent_path());
    compare::WriteFileAtomic(p.string(), svg);
    if (wants("png")) compare::RenderPng(svg, fs::path(p).replace_extension(".png").string());
    if (wants("pdf")) compare::RenderPdf(svg, fs::path(p).replace_extension(".pdf").string());
  }
}

std::vector<std::string> ReportHeader(const model::ExperimentSpec& spec,
                                      const std::string& config_label,
                                      const std::vector<std::string>& overrides) {
  std::vector<std::string> h;
  h.push_back("Experiment `" + spec.name + "`" +
              (config_label.empty() ? std::string() : ", config " + config_label) + ".");
  for (const std::string& o : overrides) h.push_back("Override: `--set " + o + "`.");
  for (const auto& sw : spec.grid.sweep) {
    std::string vals;
    for (std::size_t i = 0; i < sw.values.size(); ++i) {
      vals += (i ? ", " : "") +
              (sw.choices.empty() ? model::FormatDouble(sw.values[i]) : sw.choices[i]);
    }
    h.push_back("Swept setting: `" + sw.key + "` = " + vals + ".");
  }
  return h;
}

std::string ProvenanceMarkdown(const model::ExperimentSpec& spec) {
  const nlohmann::json info = BuildInfo();
  return "## Provenance\n\nconfig_hash `" + model::ConfigHash(spec) + "`; selfright " +
         JsonString(info, "version") + " (git " + JsonString(info, "git_commit") +
         "); effective config and library versions in `manifest.json`.\n";
}

Shard ParseShard(const std::string& text) {
  const auto bad = [&](const std::string& why) {
    return model::InputError({model::InputProblem{"<command line>", 0, 0, "--shard", text, why}});
  };
  const std::size_t slash = text.find('/');
  const std::string k = text.substr(0, slash),
                    n = slash == std::string::npos ? "" : text.substr(slash + 1);
  const std::string max = std::to_string(kMaxShards);
  const auto digits = [&](const std::string& s) {
    return !s.empty() && s.size() <= max.size() &&
           s.find_first_not_of("0123456789") == std::string::npos;
  };
  if (!digits(k) || !digits(n))
    throw bad("not K/N (allowed: K/N with 0 <= K < N, 1 <= N <= " + max + ")");
  const Shard s{std::stoul(k), std::stoul(n)};
  if (s.count < 1 || s.count > kMaxShards)
    throw bad("N outside the allowed range (allowed: 1 <= N <= " + max + ")");
  if (s.index >= s.count)
    throw bad("K outside the allowed range (allowed: 0 <= K < N = " + n + ")");
  return s;
}

namespace {

/// The report's settings line: what each engine ran with (every setting: manifest.json).
std::string SettingsLine(const model::ExperimentSpec& spec) {
  std::ostringstream prov;
  prov << "\nSettings: ";
  for (const EngineEntry& e : EngineRegistry()) prov << e.settings_text(spec) << "; ";
  prov << "anchor motor ramp " << model::FormatDouble(spec.anchor.motor_ramp) << " s, wing mass "
       << model::FormatDouble(spec.anchor.wing_mass) << " kg (every setting: manifest.json).\n";
  return prov.str();
}

/// The config's agreement thresholds against the report's maps: 1 when one is missed, each miss
/// a line in `lines`.
int CheckThresholds(const model::ExperimentSpec& spec, const nlohmann::json& agreement,
                    std::string* threshold_lines) {
  int rc = 0;
  for (const auto& m : agreement["maps"]) {
    if (JsonString(m, "pairing") != spec.thresholds.pairing ||
        JsonString(m["a"], "engine") != model::kTemplateName)
      continue;
    const nlohmann::json& counts = spec.thresholds.certain_cells_only ? m["certain"] : m;
    const double agr = counts["agreement"].is_null() ? 0.0 : counts["agreement"].get<double>();
    const std::string what = "phase " + model::FormatDouble(m["phase"].get<double>()) + " " +
                             spec.thresholds.pairing + " template vs " +
                             JsonString(m["b"], "engine") +
                             (spec.thresholds.certain_cells_only ? " (certain cells)" : "");
    if (agr < spec.thresholds.min_agreement) {
      rc = 1;
      *threshold_lines += "threshold failed: " + what + " agreement " + model::FormatDouble(agr) +
                          " < " + model::FormatDouble(spec.thresholds.min_agreement) + "\n";
    }
    const auto& off = m["mean_abs_boundary_offset_deg"];
    if (!off.is_null() && off.get<double>() > spec.thresholds.max_mean_abs_offset_deg) {
      rc = 1;
      *threshold_lines += "threshold failed: " + what + " mean |boundary offset| " +
                          model::FormatDouble(off.get<double>()) + " deg > " +
                          model::FormatDouble(spec.thresholds.max_mean_abs_offset_deg) + " deg\n";
    }
  }
  return rc;
}

/// The comparison stage of a finished run, from its results.csv (read back from the folder, so
/// the table is never held as text): maps, pairings, figures, report, thresholds, then
/// manifest.json last (it marks the folder complete). Shared by run and merge, so a merged
/// folder is made by the same code as a single-machine one.
int FinishRun(const model::ExperimentSpec& spec, const fs::path& dir, int refine, int threads,
              const std::string& started, const nlohmann::json& extra_manifest,
              const std::vector<std::string>& header) {
  std::ostringstream prov;
  prov << ProvenanceMarkdown(spec);
  const std::vector<compare::ResultRow> rows =
      compare::ParseResultsCsvFile((dir / "results.csv").string());
  compare::ReportContext ctx;
  if (refine > 0) {
    ctx.refined = RefineAnchorBoundaries(spec, rows, refine, threads);
    prov << "\nAnchor boundaries refined by " << refine
         << " bisection steps along wing amplitude per leg amplitude "
         << "(`refined_boundary_offset_deg` in agreement.json).\n";
  }
  prov << SettingsLine(spec);
  ctx.title = "selfright: " + spec.name;
  ctx.header = header;
  ctx.provenance_md = prov.str();
  ctx.energy_figures = spec.analysis.energy_figures;
  ctx.style = compare::FigureStyle{spec.output.figure_width_in, spec.output.figure_font_pt};
  // The explanation stage: the trials of each certain cell where the template differs, run again.
  ctx.explained = std::any_of(spec.engines.begin(), spec.engines.end(), model::IsAnchor);
  if (ctx.explained) ctx.explanations = ExplainCells(spec, rows);
  const compare::ReportFiles rep = compare::MakeReport(rows, ctx);
  WriteFigures(dir, rep.figures, spec.output);
  compare::WriteFileAtomic((dir / "agreement.json").string(), rep.agreement.dump(2) + "\n");
  compare::WriteFileAtomic((dir / "energy_comparison.csv").string(), rep.energy_csv);
  compare::WriteFileAtomic((dir / "report.md").string(), rep.markdown);
  {
    // report.html: the same, figures inline, map cells clickable.
    std::string config = JsonString(extra_manifest, "config");
    if (!config.empty() && config.front() == '<') config.clear();  // the embedded default
    compare::WriteFileAtomic((dir / "report.html").string(),
                             compare::ReportHtml(rep.markdown, rep.figures, rows, config));
  }
  // Each engine's model as the engine loads it, so its own tools can open what ran.
  for (const model::Engine e : spec.engines) {
    if (const EngineEntry& entry = RegistryEntry(e); entry.write_model)
      entry.write_model(spec, dir);
  }

  // Threshold checks (CI agreement tests): the template against each anchor, on the certain
  // cells unless the config says all.
  std::string threshold_lines;
  const int rc = CheckThresholds(spec, rep.agreement, &threshold_lines);
  const std::size_t n = model::CellCount(spec.grid);
  nlohmann::json manifest =
      compare::MakeManifest(BuildInfo(), spec, threads, started, compare::UtcNow(), n);
  manifest.update(extra_manifest);
  compare::WriteFileAtomic((dir / "manifest.json").string(), manifest.dump(2) + "\n");
  std::printf("%s", rep.summary.c_str());
  if (!threshold_lines.empty()) std::fprintf(stderr, "%s", threshold_lines.c_str());
  std::printf("%zu cells x %zu sweeps; report: %s\n", n, SweepsOf(spec).size(),
              (dir / "report.md").string().c_str());
  return rc;
}

nlohmann::json ShardJson(const Shard& s, std::size_t cells) {
  return {{"index", s.index}, {"count", s.count}, {"cells", cells}};
}

/// run.json: on a resume, the folder's config and shard must be this run's; on a new run it is
/// written, marking the folder as a run in progress.
void CheckOrWriteMarker(const model::ExperimentSpec& spec, bool resume, const fs::path& marker,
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
                           {"effective_config_toml", model::FormatEffectiveConfig(spec)}};
    compare::WriteFileAtomic(marker.string(), m.dump(2) + "\n");
  }
}

/// The rows of an interrupted run's cells.partial.csv, each checked against what this run would
/// write; the file is rewritten with complete lines only.
std::map<RowKey, std::string> ResumedRows(const model::ExperimentSpec& spec,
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
void WriteShard(const model::ExperimentSpec& spec, const fs::path& dir, int threads,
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
std::vector<cluster::Job> PlanTrials(const model::ExperimentSpec& spec,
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
      const std::size_t c0 = RepresentativeCell(spec, sweeps[s].engine, c);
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
std::string StartLine(const model::ExperimentSpec& spec, const std::vector<Sweep>& sweeps,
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
void RunTrials(const model::ExperimentSpec& spec, const std::vector<Sweep>& sweeps,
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
    if (opt.on_progress && !opt.on_progress(++finished, jobs.size())) {
      interrupted = true;
      stop = true;
    }
  };
  if (cluster::Current().size > 1) {
    // Under mpirun: the other ranks run the cells, one at a time each; this rank writes.
    cluster::ShareConfig(model::FormatEffectiveConfig(spec));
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

int RunJob(const model::ExperimentSpec& spec, const RunOptions& opt) {
  if (opt.resume && opt.out.empty()) {
    throw model::InputError({model::InputProblem{
        "<command line>", 0, 0, "--resume", "",
        "needs --out DIR, the folder of the interrupted run (without --out a run writes a new "
        "folder, results/NAME-UTCSTAMP)"}});
  }
  const std::string hash = model::ConfigHash(spec);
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
  const model::ExperimentSpec spec = model::LoadConfigText(text, "<effective config from rank 0>");
  const std::vector<Sweep> sweeps = SweepsOf(spec);
  cluster::Serve(
      [&](const cluster::Job& job) { return CellRows(spec, sweeps.at(job.second), job.first); });
  return 0;
}

namespace {

model::InputError ShardError(const std::string& dir, const std::string& why) {
  return model::InputError({model::InputProblem{"<command line>", 0, 0, "shard folder", dir, why}});
}

/// A finished shard folder and its manifest.
struct ShardFolder {
  std::string dir;
  nlohmann::json manifest;
};

std::vector<ShardFolder> ReadShardFolders(const std::vector<std::string>& shards) {
  const auto bad = ShardError;
  std::vector<ShardFolder> folders;
  for (const std::string& d : shards) {
    const fs::path m = fs::path(d) / "manifest.json";
    if (!fs::exists(m)) {
      throw bad(d, fs::exists(fs::path(d) / "run.json")
                       ? "holds an unfinished shard (finish it with run --resume)"
                       : "holds no finished shard (no manifest.json)");
    }
    auto j = nlohmann::json::parse(Slurp(m), nullptr, false);
    if (j.is_discarded() || JsonString(j, "config_hash").empty() ||
        JsonString(j, "effective_config_toml").empty()) {
      throw bad(d, "manifest.json is unreadable or lacks config_hash / effective_config_toml");
    }
    folders.push_back({d, std::move(j)});
  }
  return folders;
}

/// The config every shard ran, which must be one and the same.
model::ExperimentSpec ShardsConfig(const std::vector<ShardFolder>& folders) {
  const auto bad = ShardError;
  const std::string hash = JsonString(folders[0].manifest, "config_hash");
  for (const auto& f : folders) {
    if (JsonString(f.manifest, "config_hash") != hash) {
      throw bad(f.dir, "was run with another config (config_hash " +
                           JsonString(f.manifest, "config_hash") + ", " + folders[0].dir + " has " +
                           hash + "); every shard must come from the same config");
    }
  }
  const model::ExperimentSpec spec = model::LoadConfigText(
      JsonString(folders[0].manifest, "effective_config_toml"), folders[0].dir + "/manifest.json");
  if (model::ConfigHash(spec) != hash) {
    throw bad(folders[0].dir,
              "manifest's effective config does not give its config_hash back (built by another "
              "selfright version?)");
  }
  return spec;
}

/// Every shard's rows by key, with the rows outside the grid and the duplicates as problems.
std::map<RowKey, std::pair<std::string, std::size_t>> ShardRows(
    const model::ExperimentSpec& spec, const std::vector<Sweep>& sweeps,
    const std::vector<ShardFolder>& folders, std::vector<model::InputProblem>& problems) {
  const auto bad = ShardError;
  const std::size_t n = model::CellCount(spec.grid);
  std::map<RowKey, std::pair<std::string, std::size_t>> rows;  // row, folder index
  std::map<std::pair<std::size_t, std::size_t>, std::set<std::size_t>>
      duplicates;                                        // (first, second folder) -> cells
  std::map<std::size_t, std::set<std::size_t>> foreign;  // folder -> cells not in the grid
  for (std::size_t i = 0; i < folders.size(); ++i) {
    const fs::path table = fs::path(folders[i].dir) / "results.csv";
    if (!fs::exists(table)) throw bad(folders[i].dir, "has no results.csv");
    const std::vector<std::string> lines = CompleteLines(Slurp(table));
    if (lines.empty() || lines[0] != compare::ResultsCsvHeader(SweptKeys(spec))) {
      throw bad(folders[i].dir, "results.csv does not start with this selfright's header");
    }
    for (std::size_t l = 1; l < lines.size(); ++l) {
      const auto key = KeyOfRow(lines[l]);
      if (!key)
        throw bad(folders[i].dir, "results.csv line " + std::to_string(l + 1) + " is damaged");
      const std::size_t cell = std::get<0>(*key);
      const bool known = cell < n && std::any_of(sweeps.begin(), sweeps.end(), [&](const Sweep& s) {
                           return KeyOf(cell, s) == *key;
                         });
      if (!known) {
        foreign[i].insert(cell);
        continue;
      }
      const auto [it, fresh] = rows.emplace(*key, std::make_pair(lines[l], i));
      if (!fresh) duplicates[{it->second.second, i}].insert(cell);
    }
  }
  for (const auto& [i, cells] : foreign) {
    problems.push_back({"<command line>", 0, 0, "shard folder", folders[i].dir,
                        "rows outside this config's grid or sweeps: cells " +
                            CellList(std::vector<std::size_t>(cells.begin(), cells.end()))});
  }
  for (const auto& [pair, cells] : duplicates) {
    problems.push_back({"<command line>", 0, 0, "shard folder", folders[pair.second].dir,
                        "duplicates cells already in " + folders[pair.first].dir + ": " +
                            CellList(std::vector<std::size_t>(cells.begin(), cells.end()))});
  }
  return rows;
}

}  // namespace

int MergeJob(const MergeOptions& opt) {
  const std::string started = compare::UtcNow();
  if (opt.shards.empty()) {
    throw ShardError("(none)",
                     "no shard folders given (allowed: one or more finished shard folders)");
  }
  const std::vector<ShardFolder> folders = ReadShardFolders(opt.shards);
  const model::ExperimentSpec spec = ShardsConfig(folders);
  const std::vector<Sweep> sweeps = SweepsOf(spec);
  const std::size_t n = model::CellCount(spec.grid);
  std::vector<model::InputProblem> problems;
  const auto rows = ShardRows(spec, sweeps, folders, problems);
  std::vector<std::size_t> missing;
  for (std::size_t c = 0; c < n; ++c) {
    for (const Sweep& s : sweeps) {
      if (!rows.count(KeyOf(c, s))) {
        missing.push_back(c);
        break;
      }
    }
  }
  if (!missing.empty()) {
    problems.push_back({"<command line>", 0, 0, "shard folders",
                        std::to_string(folders.size()) + " given",
                        "cells missing from every shard (a shard not given or not finished?): " +
                            CellList(missing) + " of " + std::to_string(n)});
  }
  if (!problems.empty()) throw model::InputError(problems);

  const fs::path dir(opt.out);
  const OutputFolder folder(opt.out, OutputFolder::Use::kNew);
  std::string csv = compare::ResultsCsvHeader(SweptKeys(spec));
  for (std::size_t c = 0; c < n; ++c) {
    for (const Sweep& s : sweeps) csv += rows.at(KeyOf(c, s)).first;
  }
  nlohmann::json from = nlohmann::json::array();
  for (const auto& f : folders) {
    from.push_back(
        {{"folder", f.dir},
         {"shard", f.manifest.contains("shard") ? f.manifest["shard"] : nlohmann::json()},
         {"git_commit", JsonString(f.manifest, "git_commit")},
         {"started_utc", JsonString(f.manifest, "started_utc")},
         {"finished_utc", JsonString(f.manifest, "finished_utc")}});
  }
  std::vector<std::string> overrides;
  if (folders[0].manifest.contains("overrides") && folders[0].manifest["overrides"].is_array()) {
    for (const auto& o : folders[0].manifest["overrides"]) {
      if (o.is_string()) overrides.push_back(o.get<std::string>());
    }
  }
  compare::WriteFileAtomic((dir / "results.csv").string(), csv);
  std::string().swap(csv);
  return FinishRun(spec, dir, opt.refine, ResolveThreads(opt.threads), started,
                   {{"merged_from", from}},
                   ReportHeader(spec, JsonString(folders[0].manifest, "config"), overrides));
}

}  // namespace selfright::app
