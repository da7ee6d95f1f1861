// `selfright convergence`: each anchor's maps under numerical variants of its own settings, with a
// verdict per map, and the motor-ramp variants reported apart.
#pragma once

#include <string>

#include "experiment/spec.h"

namespace selfright::app {

struct ConvergenceOptions {
  std::string out;  ///< optional: write convergence.json there
  int threads = 0;
  bool quiet = false;
  int refine =
      0;  ///< bisection steps measuring each map's boundary shift (0: grid boundaries only)
};

/// The bars a numerical variant's map must meet against the default's: at most
/// 1 flip per 40 cells on a single-stroke map, 2 per 40 on a whole-attempt map, and a mean
/// |boundary shift| <= 0.5 deg where bisection (--refine) measures the boundaries.
struct ConvergenceBars {
  double max_flip_fraction_single_stroke = 1.0 / 40.0;
  double max_flip_fraction_whole = 2.0 / 40.0;
  double max_mean_abs_shift_deg = 0.5;
};

/// Amplitude perturbation (deg, wing and leg) under which a cell whose outcome flips with a
/// numerical variant is tested at the default settings: a flip under a change this small is the
/// dynamics' sensitivity, not the solver's.
inline constexpr double kSensitivityProbeDeg = 0.1;

/// Runs every anchor of `[engines] run` (the template is skipped) under each variant, for every
/// attempt, and prints one line per (engine, attempt, map, variant). Exit code 0 when every
/// numerical variant meets the bars, 1 otherwise. Flipped cells are probed at +-0.1 deg of each
/// amplitude with the default settings; those that flip there too are counted as sensitive and
/// reported beside the verdict (they still count against the bars). With --refine, each map's
/// shift is also bisected with its sensitive flips left out of both maps and printed beside the
/// shift on every cell (`w/o_sens`), so that a coin-flip cell's share of a shift shows; the
/// verdict stays on every cell.
int CmdConvergence(const experiment::ExperimentSpec& spec, const ConvergenceOptions& opt);

}  // namespace selfright::app
