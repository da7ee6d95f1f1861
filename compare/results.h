// Results folders: atomically written files, manifest.json with provenance, CSV tables whose
// column names carry units.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "model/experiment.h"
#include "model/trial_result.h"

namespace selfright::compare {

/// Writes `content` to `path` via a temporary name in the same folder and a rename, so an
/// interrupted run never leaves a file that looks whole. Throws std::runtime_error on I/O errors.
void WriteFileAtomic(const std::string& path, const std::string& content);

/// Current UTC time as ISO 8601 (seconds).
std::string UtcNow();

/// manifest.json for a results folder; `build_info` is the provenance of the build (CLI side).
nlohmann::json MakeManifest(const nlohmann::json& build_info, const model::ExperimentSpec& spec, int threads,
                            const std::string& started, const std::string& finished, std::size_t cells);

/// The results.csv header (units in every numeric column name).
std::string ResultsCsvHeader();
/// One results.csv row for a cell; `attempt` is "whole" or "single_stroke", `setting` the cell's
/// [grid.sweep] values ("key=value;...", "" when nothing else is swept).
std::string ResultsCsvRow(std::size_t cell, const std::string& attempt, const std::string& setting,
                          const model::TrialPoint& point, const model::TrialResult& r);

/// A trial as the JSON object of `selfright trial --json`.
nlohmann::json TrialJson(const model::TrialPoint& point, const model::TrialResult& r);

/// Trajectory CSV (t, mode, body x, z, roll, wing and leg angles, energies).
std::string TrajectoryCsv(const std::vector<model::TrajectorySample>& samples);

}  // namespace selfright::compare
