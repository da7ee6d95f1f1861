// Measured trials ([measured] file): one row per attempt of a physical (or other) experiment,
// read strictly. The layout is documented in docs/measured.md; selfright's own analysis of the
// rows is compare/probabilities.h.
#pragma once

#include <string>
#include <vector>

#include "experiment/spec.h"

namespace selfright::experiment {

/// The columns a trials.csv has, in any order: wing_amplitude_deg, leg_amplitude_deg, trial,
/// attempt, outcome (success or failure); phase is optional. Lines starting with '#' are comments
/// (where the data came from).
const std::vector<std::string>& MeasuredColumns();

/// Reads `path` (named `shown` in messages). Throws model::InputError listing every bad row as
/// FILE:LINE:COL: column = value: what is wrong (at most the first 20).
std::vector<MeasuredAttempt> ReadMeasuredFile(const std::string& path, const std::string& shown);
/// The same from text.
std::vector<MeasuredAttempt> ParseMeasured(const std::string& text, const std::string& shown);

}  // namespace selfright::experiment
