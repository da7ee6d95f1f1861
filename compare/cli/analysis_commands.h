// `selfright compare DIR_A DIR_B`.
#pragma once

#include <string>
#include <vector>

#include "model/experiment.h"

namespace selfright::cli {

struct CompareOptions {
  std::string dir_a, dir_b;
  std::string engine_a = "template", engine_b = "bullet";
  std::string attempt = "whole";  ///< whole | single_stroke | prediction (for A)
  std::string attempt_b;  ///< default: the same as A's ("single_stroke" when A is "prediction")
  std::string out;        ///< optional: write agreement.json there
  std::vector<double> phases;  ///< only these phases of A's maps; empty: every phase
};
/// B's attempt: --attempt-b, else A's ("single_stroke" when A is "prediction").
std::string CompareAttemptOfB(const CompareOptions& opt);
/// Agreement between two results folders on the same grid; exit code.
int CmdCompare(const CompareOptions& opt);

}  // namespace selfright::cli
