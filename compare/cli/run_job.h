// `selfright run`: every (engine, attempt) sweep of a config into one results folder, appended per
// cell as it finishes, resumable, then the comparison report.
#pragma once

#include <string>

#include "model/experiment.h"

namespace selfright::cli {

struct RunOptions {
  std::string out;           ///< results folder ("" = results/NAME-UTCSTAMP)
  int threads = 0;           ///< 0 = all cores
  bool quiet = false;
  bool resume = false;
  int refine = 0;            ///< bisection steps of the anchor boundary per leg amplitude (0 = off)
  std::string config_label;  ///< the config's path (or the embedded default) for messages
};

/// Runs the job; returns the exit code (0 ok, 1 a threshold failed). Throws InputError (exit 2)
/// for a folder that cannot be used (finished, or resumed with another config).
int RunJob(const model::ExperimentSpec& spec, const RunOptions& opt);

}  // namespace selfright::cli
