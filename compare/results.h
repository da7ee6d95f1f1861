// Results folders: atomically written files, manifest.json with provenance, CSV tables whose
// column names carry units.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "agreement.h"
#include "experiment/spec.h"
#include "interned.h"
#include "model/trial_result.h"

namespace selfright::compare {

/// Writes `content` to `path` via a temporary name in the same folder and a rename, so an
/// interrupted run never leaves a file that looks whole. Throws std::runtime_error on I/O errors.
void WriteFileAtomic(const std::string& path, const std::string& content);
/// The same, the content streamed by `fill` (a table too big to hold twice in memory).
void WriteFileAtomicWith(const std::string& path, const std::function<void(std::ostream&)>& fill);
/// Creates a folder (and its parents) or throws std::runtime_error naming it and the reason.
void CreateFolder(const std::string& dir);

/// Current UTC time as ISO 8601 (seconds).
std::string UtcNow();

/// manifest.json for a results folder; `build_info` is the provenance of the build (CLI side).
nlohmann::json MakeManifest(const nlohmann::json& build_info,
                            const experiment::ExperimentSpec& spec, int threads,
                            const std::string& started, const std::string& finished,
                            std::size_t cells);

/// What the `variant` and `setting` columns hold for an engine's own settings and for a run
/// with nothing swept ("" inside: ResultRow and RowContext keep the empty string).
inline constexpr const char* kDefaultName = "default";
/// A CSV field: in double quotes (a quote doubled) when it holds a comma, quote or newline.
std::string CsvQuote(const std::string& field);
/// "" as kDefaultName, anything else unchanged (the CSV's spelling of a variant or setting).
std::string CsvName(const std::string& variant_or_setting);
/// kDefaultName as "", anything else unchanged (a CSV field read back).
std::string NameFromCsv(const std::string& field);

/// One results.csv column: its name, its unit ("" when it has none) and what it holds.
struct CsvColumn {
  const char* name;
  const char* unit;
  /// How to read it: integer, number, boolean (true/false), category (one of a few names), text,
  /// or list (numbers separated by ';'); an empty field is a missing value whatever the type.
  const char* type;
  const char* meaning;
};
/// Every column of results.csv in order; the [grid.sweep] keys come after `setting`.
const std::vector<CsvColumn>& ResultsCsvColumns();
/// docs/columns.md: the column dictionary as markdown (`selfright check --columns`).
std::string ResultsCsvColumnsMarkdown();

/// The results.csv header (units in every numeric column name); `swept_keys` are the
/// [grid.sweep] keys, each its own column after `setting`.
std::string ResultsCsvHeader(const std::vector<std::string>& swept_keys = {});
/// What a row is beside its trial: the cell, the attempt ("whole" or "single_stroke"), the
/// anchor variant ("" for an engine's own settings, else e.g. "time_step/2"), the cell's
/// [grid.sweep] setting ("key=value;...", "" when nothing else is swept) and its values as text.
struct RowContext {
  std::size_t cell = 0;
  std::string attempt, variant, setting;
  long replicate = 0;  ///< repeated attempts: the replicate; 0 for the single-attempt kinds
  /// Repeated attempts: the leg phase of every wing cycle the replicate's noise draws.
  std::vector<double> attempt_phases;
  std::vector<std::string> swept_values;
  model::TrialPoint point;
};
/// One results.csv row. A time the trial has not (t_success_s of a failure) is an empty field.
std::string ResultsCsvRow(const RowContext& at, const model::TrialResult& r);

/// An input angle in degrees as given: the radians converted back, the conversion's round-off
/// trimmed (model::TrimRoundOff: a grid value of 30 deg reads 30, not 29.999999999999996).
double EchoDeg(double rad);

/// A number for the JSON files: NaN (a quantity the data do not define) as null.
inline nlohmann::json JsonNum(double v) {
  return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v);
}

/// A trial as the JSON object of `selfright trial --json`.
nlohmann::json TrialJson(const model::TrialPoint& point, const model::TrialResult& r);
/// One field of `trial --json`: its path ("energy.W_wing_J", "events[].kind", "counts.*" for a
/// map of counts), JSON type (string, number, integer, boolean, object, array; "|null" when it can
/// be null), unit and meaning. Tests keep it equal to what TrialJson writes, both ways.
struct JsonField {
  const char* path;
  const char* type;
  const char* unit;
  const char* meaning;
};
const std::vector<JsonField>& TrialJsonSchema();
/// docs/trial_json.md (`selfright check --trial-schema`).
std::string TrialJsonSchemaMarkdown();

/// Trajectory CSV (t, mode, body x, z, roll, wing and leg angles, energies).
std::string TrajectoryCsv(const std::vector<model::TrajectorySample>& samples);
/// Samples at t0 + k / hz from the first record to the last: positions by cubic
/// Hermite interpolation with the recorded velocities (the integrator's own dense output for
/// them), wing and leg angles, energies and velocities linearly (the angles are piecewise linear
/// in time and the template's steps end at every motor breakpoint). Modes are the record's at or
/// before t. An impulse (records at one instant: before and after it) is kept as those records
/// at its own instant, between the uniform samples around it, and never interpolated across.
std::vector<model::TrajectorySample> ResampleUniform(
    const std::vector<model::TrajectorySample>& samples, double hz);

/// One results.csv row, the columns the comparison reads; its texts are Interned, so a row is
/// 184 bytes whatever its names (a million-cell map reads two million of them).
struct ResultRow {
  std::size_t cell = 0;
  Interned engine, attempt;  ///< an engine's name (model/engines.h), an attempt's (vocabulary.h)
  Interned variant;  ///< "" for the engine's own settings, else an anchor variant ("time_step/2")
  double wing_deg = 0, leg_deg = 0, phase = 0;
  Interned setting;  ///< the cell's [grid.sweep] values, "" when none
  Interned outcome, predicted;
  /// The physical-validity check that refused an invalid trial (model::kInvalidCheckNames), ""
  /// for every other outcome.
  Interned invalid_check;
  double margin_J = 0, W_wing_J = 0, W_leg_J = 0, E_collision_J = 0;
  double W_start_J = 0, W_rotation_J = 0, W_stop_J = 0, E_cum_J = 0, E_barrier_J = 0;
  /// An anchor's wing-tip lift-offs before the wing stop; NaN for the template or an older table.
  double tip_liftoffs = kNaN;
  /// Repeated attempts: the replicate, the wing cycle that righted the robot (0: none), and
  /// the leg phase of every cycle its noise draws as results.csv spells them ("0.25;0.75;...",
  /// AttemptPhases reads them; kept as text so a million-cell map's rows stay small).
  std::int32_t replicate = 0;
  std::int32_t success_attempt = 0;
  Interned attempt_phases;
};
/// A row's attempt_phases as numbers (empty for a single attempt).
std::vector<double> AttemptPhases(const ResultRow& r);

/// Parses results.csv text (header names the columns). Throws std::runtime_error on a malformed
/// table, naming the line.
std::vector<ResultRow> ParseResultsCsv(const std::string& text);
/// The same, read from a results.csv file line by line (the table is never held as text).
std::vector<ResultRow> ParseResultsCsvFile(const std::string& path);
/// The same from a source of lines: `next(line)` sets the next line (no newline), false at the end.
std::vector<ResultRow> ParseResultsLines(const std::function<bool(std::string&)>& next);

}  // namespace selfright::compare
