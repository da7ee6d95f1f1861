// `selfright compare DIR_A DIR_B`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiment/spec.h"
#include "model/engines.h"

namespace selfright::app {

struct CompareOptions {
  std::string dir_a, dir_b;
  std::string engine_a = model::kTemplateName, engine_b = model::kFirstAnchorName;
  std::string attempt = "whole";  ///< whole | single_stroke | prediction (for A)
  std::string attempt_b;  ///< default: the same as A's ("single_stroke" when A is "prediction")
  std::string out;        ///< optional: write agreement.json there
  std::vector<double> phases;  ///< only these phases of A's maps; empty: every phase
};
/// The attempts compare reads: each side's rows of one attempt ("prediction": the template's
/// Eq. 22 verdicts, boundary from the margin's zero contour, as in the run's own report).
inline constexpr const char* kCompareAttempts = "whole, single_stroke, prediction";
/// B's attempt: --attempt-b, else A's ("single_stroke" when A is "prediction").
std::string CompareAttemptOfB(const CompareOptions& opt);
/// What compare finds: agreement.json's content and the terminal table.
struct CompareResult {
  nlohmann::json json;
  std::string text;
};
/// Agreement between two results folders on the maps and cells they share. Throws InputError
/// (naming the flag) for an unknown engine or attempt, a folder that is not a finished run, or
/// folders that share no map; nothing is written.
CompareResult CompareFolders(const CompareOptions& opt);
/// `selfright compare`: CompareFolders, agreement.json into --out when given, the table on
/// stdout; exit code.
int CmdCompare(const CompareOptions& opt);

}  // namespace selfright::app
