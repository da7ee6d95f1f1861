// What the files of `selfright run` share (run_rows, output_folder, finish_run, run_job,
// merge_job): not an interface of the application, which is run_job.h.
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "compare/report.h"
#include "compare/results.h"
#include "experiment/spec.h"
#include "model/errors.h"
#include "model/trial_result.h"
#include "run_job.h"

namespace selfright::app {

/// One sweep over the grid: an engine, an attempt, an anchor variant ("" for the engine's
/// own settings), and for repeated attempts the replicate (0 for the single-attempt kinds).
struct Sweep {
  model::Engine engine;
  model::Attempt attempt;
  std::string variant;
  long replicate = 0;
};

using RowKey = std::tuple<std::size_t, std::string, std::string, std::string,
                          long>;  // cell, engine, attempt, variant, replicate

std::string Slurp(const std::filesystem::path& p);

model::InputError FolderError(const std::string& out, const std::string& why);

/// A string member of a JSON object, or "" when absent.
std::string JsonString(const nlohmann::json& j, const char* key);

std::vector<Sweep> SweepsOf(const experiment::ExperimentSpec& spec);

std::vector<std::string> SweptKeys(const experiment::ExperimentSpec& spec);

/// The representative of a cell's group (its digits of keys the sweep does not read at 0).
std::size_t RepresentativeCell(const experiment::ExperimentSpec& spec, const Sweep& sweep,
                               std::size_t cell);

/// The results.csv rows of one trial of one sweep: the representative cell's trial, one row for
/// every cell that shares it (each with its own cell index and setting).
std::string CellRows(const experiment::ExperimentSpec& spec, const Sweep& s, std::size_t c0);

RowKey KeyOf(std::size_t cell, const Sweep& s);

/// The key of a results.csv row (its first five fields), or nullopt for a damaged line.
std::optional<RowKey> KeyOfRow(const std::string& line);

/// The complete lines of a text (a last line without its newline is dropped).
std::vector<std::string> CompleteLines(const std::string& text);

/// A results row (with its newline) as cells.partial.csv keeps it.
std::string WithRowSum(const std::string& line);

/// The results row of a cells.partial.csv line (with its newline), or "" when its checksum is
/// missing or does not match its text.
std::string WithoutRowSum(const std::string& line);

/// Why a line of cells.partial.csv is not a row this run writes ("" when it is): resume copies
/// these rows into results.csv, so each must be of this grid, its sweeps and its cell.
std::string PartialRowProblem(const experiment::ExperimentSpec& spec,
                              const std::vector<Sweep>& sweeps, const std::string& header,
                              const std::string& line);

/// "3, 7-9, 12" for sorted cell indices; the first `limit` runs, then "and N more".
std::string CellList(const std::vector<std::size_t>& cells, std::size_t limit = 12);

// output_folder.cpp
std::runtime_error FolderEnvironmentError(const std::filesystem::path& p, const std::string& what,
                                          int err);

// finish_run.cpp
/// The comparison stage of a finished run, from its results.csv (read back from the folder, so
/// the table is never held as text): maps, pairings, figures, report, thresholds, then
/// manifest.json last (it marks the folder complete). Shared by run and merge, so a merged
/// folder is made by the same code as a single-machine one.
int FinishRun(const experiment::ExperimentSpec& spec, const std::filesystem::path& dir, int refine,
              int threads, const std::string& started, const nlohmann::json& extra_manifest,
              const std::vector<std::string>& header);

}  // namespace selfright::app
