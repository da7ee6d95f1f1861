// Repeated attempts as probabilities (pure): per engine, variant, setting and cell, how many of
// the replicates were righted by attempt k, P(righted by k) with its 95 % Wilson interval, and
// the independence prediction from the same run's single-attempt phase map; the engines compared
// (|dP|, Brier score, the P = 0.5 contour); measured trials against every engine.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiment/spec.h"
#include "results.h"

namespace selfright::compare {

/// One engine's ensemble at one cell.
struct CellProbability {
  std::string engine, variant, setting;
  std::size_t cell = 0;
  double wing_deg = 0, leg_deg = 0, phase = 0;
  long trials = 0;  ///< replicates with a valid outcome (success, success while closing, failure)
  long not_valid =
      0;  ///< replicates without one (numerical fault, event cap, invalid): not counted
  std::vector<long> righted_by;  ///< [k - 1]: replicates righted by attempt k
  /// [k - 1]: P(righted by k) if attempts were independent, 1 - prod_j (1 - p(phi_j)) averaged
  /// over the replicates' drawn phases, p from this engine's single-attempt (whole) map at the
  /// nearest grid phase; empty when the run has fewer than kPhaseMapMin grid phases there.
  std::vector<double> independent;
  double P(std::size_t k) const {
    return trials > 0 ? static_cast<double>(righted_by[k - 1]) / static_cast<double>(trials) : kNaN;
  }
};
/// Grid phases a single-attempt map needs before the independence prediction is made from it.
inline constexpr std::size_t kPhaseMapMin = 4;

/// The ensembles of every repeated row (attempt "repeated"), in (engine, variant, setting, cell)
/// order; `attempts` is repeated.attempts (the length of each row's attempt_phases).
std::vector<CellProbability> Probabilities(const std::vector<ResultRow>& rows);
/// probabilities.csv: per engine, variant, setting, cell and k = 1..attempts: trials, righted,
/// P(righted by k), its Wilson bounds and the independence prediction.
std::string ProbabilitiesCsv(const std::vector<CellProbability>& p);
/// The attempts the ensembles ran (0 when none).
std::size_t AttemptsOf(const std::vector<CellProbability>& p);

/// Two engines' P(righted within N) compared on the cells both have.
struct CellDeltaP {
  std::size_t cell = 0;
  double wing_deg = 0, leg_deg = 0, phase = 0;
  double dP = 0;  ///< P_B - P_A
  bool certain = false;
};
struct ProbabilityComparison {
  std::string a, b, setting;
  std::vector<CellDeltaP> per_cell;
  std::size_t cells = 0, certain = 0;
  double mean_abs_dP = kNaN, max_abs_dP = kNaN, brier = kNaN;
  double mean_abs_contour_offset_deg = kNaN;  ///< P = 0.5 along wing amplitude, per leg and phase
  std::size_t contour_rows = 0;               ///< the (leg, phase) rows where both cross 0.5
};
std::vector<ProbabilityComparison> CompareProbabilities(const std::vector<CellProbability>& p);
/// Whether the cell's comparison is certain: both anchors' intervals at N overlap, and every
/// variant's interval overlaps its anchor's; false when an anchor or its ensemble is missing.
bool ProbabilityCertain(const std::vector<CellProbability>& p, const std::string& setting,
                        std::size_t cell);

/// Measured trials against every engine (docs/measured.md).
struct MeasuredCell {
  double wing_deg = 0, leg_deg = 0, phase = -1;  ///< phase -1: not controlled
  long trials = 0;
  std::vector<long> righted_by, reached;  ///< [k - 1]; reached: trials observed through k
};
struct EngineVsMeasured {
  std::string engine;
  std::size_t cells = 0;             ///< measured cells the engine ran
  std::size_t trials = 0;            ///< measured trials scored
  double brier = kNaN;               ///< mean (P_engine(righted within N_i) - y_i)^2 over trials
  double log_likelihood = kNaN;      ///< sum over attempts of log P_engine(that attempt's outcome)
  std::vector<std::string> outside;  ///< cells where P_engine(N) lies outside the measured interval
};
struct MeasuredComparison {
  std::vector<MeasuredCell> cells;
  std::vector<EngineVsMeasured> engines;
  std::vector<std::string> not_run;  ///< measured cells no engine ran
  std::size_t attempts = 0;          ///< N
};
MeasuredComparison CompareMeasured(const std::vector<CellProbability>& p,
                                   const std::vector<experiment::MeasuredAttempt>& measured);
/// measured_comparison.csv: per measured cell and k, the measured P with its interval and each
/// engine's P with its interval.
std::string MeasuredCsv(const MeasuredComparison& m, const std::vector<CellProbability>& p);

}  // namespace selfright::compare

namespace selfright::compare {

/// The report's "Repeated attempts" and "Measured trials" sections, their agreement.json parts,
/// figures and tables, from a run's rows (those of attempt "repeated", and the whole attempts the
/// independence prediction reads) and the config's measured trials.
struct RepeatedReport {
  std::string markdown, summary;
  nlohmann::json json;
  std::vector<std::pair<std::string, std::string>> figures;
  std::string probabilities_csv, measured_csv;
};
struct FigureStyle;
RepeatedReport RepeatedSection(const std::vector<ResultRow>& rows,
                               const std::vector<experiment::MeasuredAttempt>& measured,
                               const std::string& measured_file, const FigureStyle& style);

}  // namespace selfright::compare
