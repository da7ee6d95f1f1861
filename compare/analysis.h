// The paper's claims measured on a results table: which phases are good and bad,
// how each budget term differs between them, whether success grows with both amplitudes, and
// heatmaps of every budget term (Figs. 6, 8). Pure: rows in, JSON, Markdown and SVG out.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "maps.h"
#include "results.h"

namespace selfright::compare {

/// One phase of one (setting, engine, attempt): successes among the cells with a valid outcome.
struct PhaseScore {
  double phase = 0;
  std::size_t successes = 0, cells = 0;
  double mean_margin_J = 0;  ///< mean E_cum - E_barrier over the cells
};

/// Phases ranked for one (setting, engine, attempt). Good: the largest success fraction (ties:
/// larger mean margin); bad: the smallest (ties: smaller mean margin). Margins within 1e-9 J
/// tie (mirror-image phases p and p + 0.5 differ by round-off), and such a tie goes to the
/// later phase, so the choice does not hang on round-off.
struct PhaseRanking {
  std::string setting, engine, attempt;
  std::vector<PhaseScore> phases;  ///< in phase order
  double good = 0, bad = 0;
};
std::vector<PhaseRanking> RankPhases(const std::vector<ResultRow>& rows);

/// One budget term at the good phase against the bad phase, cell by cell (same wing and leg
/// amplitude and setting); good_greater counts cells where it is larger by more than 1e-9 J.
struct TermContrast {
  std::string term;
  std::size_t cells = 0, good_greater = 0;
  double mean_good_J = 0, mean_bad_J = 0, mean_abs_difference_J = 0;
};
std::vector<TermContrast> ContrastPhases(const std::vector<ResultRow>& rows,
                                         const PhaseRanking& ranking);

/// Success against each amplitude in one map: a violation is a success followed by a failure
/// one grid step further along the axis. Every (engine, attempt) present, plus (engine,
/// "prediction"): the Eq. 22 verdict of the whole-attempt rows.
struct Monotonicity {
  std::string setting, engine, attempt;
  double phase = 0;
  std::size_t successes = 0, cells = 0, wing_violations = 0, leg_violations = 0;
};
std::vector<Monotonicity> CheckMonotonicity(const std::vector<ResultRow>& rows);

struct PaperAnalyses {
  nlohmann::json json;
  std::string markdown;
  std::vector<std::pair<std::string, std::string>> figures;
};
/// All of the above; `energy_figures` adds figures/energy/*.svg.
PaperAnalyses AnalyseRows(const std::vector<ResultRow>& rows, bool energy_figures);

}  // namespace selfright::compare
