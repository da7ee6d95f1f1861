// A run's trials as results.csv rows: its sweeps, the trial of each cell and the cells that share
// it, and the checks a resume makes of each row it keeps (checksums, grid, sweep and cell).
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
#include "model/repeated.h"
#include "run_job.h"
#include "run_parts.h"
#include "sweep.h"
#include "variants.h"

namespace selfright::app {

namespace fs = std::filesystem;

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

std::vector<Sweep> SweepsOf(const experiment::ExperimentSpec& spec) {
  std::vector<Sweep> sweeps;
  // Repeated attempts: one sweep per replicate, so each replicate is a trial of its own.
  const auto add = [&](model::Engine e, model::Attempt a, const std::string& v) {
    const long n = a == model::Attempt::kRepeated ? spec.repeated.replicates : 1;
    for (long r = 0; r < n; ++r) sweeps.push_back({e, a, v, r});
  };
  for (model::Engine e : spec.engines) {
    for (const model::Attempt a : spec.attempts) add(e, a, "");
  }
  // Every anchor's numerical variants, after the engines' own sweeps.
  for (model::Engine e : spec.engines) {
    if (!IsAnchor(e)) continue;
    for (const std::string& v : spec.anchor_variants) {
      for (const model::Attempt a : spec.attempts) add(e, a, v);
    }
  }
  return sweeps;
}

namespace {

model::TrialResult RunCell(const experiment::ExperimentSpec& spec, const Sweep& s,
                           std::size_t cell) {
  experiment::ExperimentSpec e = experiment::SpecForCell(spec, cell);
  if (!s.variant.empty()) e = ApplyAnchorVariant(e, s.engine, s.variant);
  e.control.single_stroke = s.attempt == model::Attempt::kSingleStroke;
  const model::TrialPoint p = model::CellPoint(spec.grid, cell);
  if (s.attempt == model::Attempt::kRepeated) {
    int raised = 0;
    e.control.wing_cycle_periods =
        model::WingCyclePeriods(e.repeated, e.actuation, p, s.replicate, &raised);
    model::TrialResult r = RunEngineTrial(s.engine, e, p);
    if (raised > 0) r.counts["wing_cycles_raised"] += raised;
    return r;
  }
  return RunEngineTrial(s.engine, e, p);
}

/// The leg phase each wing cycle of a repeated trial opens at, all repeated.attempts of them
/// (those after a success are drawn but not run), as results.csv's attempt_phases.
std::vector<double> PlannedPhases(const experiment::ExperimentSpec& spec, const Sweep& s,
                                  std::size_t cell) {
  if (s.attempt != model::Attempt::kRepeated) return {};
  const experiment::ExperimentSpec e = experiment::SpecForCell(spec, cell);
  const model::TrialPoint p = model::CellPoint(spec.grid, cell);
  std::vector<double> phases;
  const auto starts = model::WingCycleStarts(
      e.actuation, p.phase, model::WingCyclePeriods(e.repeated, e.actuation, p, s.replicate));
  for (std::size_t k = 0; k < starts.size(); ++k)
    phases.push_back(k == 0 ? p.phase : model::LegPhaseAt(e.actuation, starts[k]));
  return phases;
}

}  // namespace

std::vector<std::string> SweptKeys(const experiment::ExperimentSpec& spec) {
  std::vector<std::string> keys;
  for (const auto& sw : spec.grid.sweep) keys.push_back(sw.key);
  return keys;
}

namespace {

/// Whether a [grid.sweep] key changes what a sweep computes: a key of another engine's own
/// table ([template], [bullet], [mujoco]; [anchor] for the template) does not, nor a
/// [repeated] key a single attempt.
bool SweptKeyAffects(const std::string& key, const Sweep& s) {
  const model::Engine e = s.engine;
  const std::string table = key.substr(0, key.find('.'));
  if (table == "repeated") return s.attempt == model::Attempt::kRepeated;
  if (const model::EngineInfo* owner = model::FindEngine(table)) return owner->engine == e;
  if (table == "anchor") return model::IsAnchor(e);
  return true;
}

/// The cells whose trials of `engine` are the same trial as cell `c0`'s: those that differ from
/// it only in swept keys the engine does not read (a template rule swept beside the
/// anchors runs each anchor once). `c0` is the representative: those digits at 0.
std::vector<std::size_t> SameTrialCells(const experiment::ExperimentSpec& spec, const Sweep& engine,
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

}  // namespace

/// The representative of a cell's group (its digits of keys the engine does not read at 0).
std::size_t RepresentativeCell(const experiment::ExperimentSpec& spec, const Sweep& engine,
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
std::string CellRows(const experiment::ExperimentSpec& spec, const Sweep& s, std::size_t c0) {
  const model::TrialResult r = RunCell(spec, s, c0);
  std::string rows;
  for (std::size_t cell : SameTrialCells(spec, s, c0)) {
    compare::RowContext at;
    at.cell = cell;
    at.attempt = model::Name(s.attempt);
    at.variant = s.variant;
    at.replicate = s.replicate;
    at.attempt_phases = PlannedPhases(spec, s, cell);
    at.setting = experiment::CellSetting(spec, cell);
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

RowKey KeyOf(std::size_t cell, const Sweep& s) {
  return {cell, model::EngineName(s.engine), model::Name(s.attempt), s.variant, s.replicate};
}

/// The key of a results.csv row (its first four fields), or nullopt for a damaged line.
std::optional<RowKey> KeyOfRow(const std::string& line) {
  std::istringstream ls(line);
  std::string cell, engine, attempt, variant, replicate;
  std::getline(ls, cell, ',');
  std::getline(ls, engine, ',');
  std::getline(ls, attempt, ',');
  std::getline(ls, variant, ',');
  std::getline(ls, replicate, ',');
  const auto digits = [](const std::string& t) {
    return !t.empty() && t.size() <= 18 && t.find_first_not_of("0123456789") == std::string::npos;
  };
  if (!digits(cell) || !digits(replicate) || !ls) return std::nullopt;
  return RowKey{std::stoul(cell), engine, attempt, compare::NameFromCsv(variant),
                std::stol(replicate)};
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

namespace {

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

}  // namespace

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
std::string PartialRowProblem(const experiment::ExperimentSpec& spec,
                              const std::vector<Sweep>& sweeps, const std::string& header,
                              const std::string& line) {
  const auto key = KeyOfRow(line);
  if (!key)
    return "not a results row (it does not begin with cell index, engine, attempt, variant, "
           "replicate)";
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
           "', replicate " + std::to_string(std::get<4>(*key)) + " is not a sweep of this config";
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
  if (r.setting != experiment::CellSetting(spec, r.cell)) {
    return "setting '" + r.setting + "' is not cell " + std::to_string(r.cell) + "'s ('" +
           experiment::CellSetting(spec, r.cell) + "')";
  }
  if (!model::FindName(model::kOutcomeNames, r.outcome))
    return "outcome '" + r.outcome + "' is not one selfright writes";
  return "";
}

/// "3, 7-9, 12" for sorted cell indices; the first `limit` runs, then "and N more".
std::string CellList(const std::vector<std::size_t>& cells, std::size_t limit) {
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

}  // namespace selfright::app
