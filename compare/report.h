// From result rows to pairings, agreement.json, report.md and figures (pure): the report.
#pragma once

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "agreement.h"
#include "certainty.h"
#include "maps.h"
#include "results.h"
#include "svg.h"

namespace selfright::compare {

/// Anchor boundaries refined by bisection (`selfright run --refine`), per ((setting, phase),
/// engine + "/" + attempt), one point per leg amplitude of the grid.
using RefinedBoundaries = std::map<std::pair<MapKey, std::string>, std::vector<BoundaryPoint>>;

/// A cell the report's "Why they differ" explains: a certain cell where the template's outcome
/// differs from the anchors', under `attempt` ("whole" or "single_stroke").
struct CellToExplain {
  std::size_t cell = 0;
  std::string attempt;
  std::string setting;  ///< the map's [grid.sweep] setting (results.csv's `setting`)
};
/// Cells "Why they differ" explains at most: each costs a trial per engine again.
inline constexpr std::size_t kWhyCap = 200;
/// The cells the report explains, in the report's order, at most kWhyCap (the rest it counts):
/// the application runs their trials again (the explanation stage of a run) and hands the
/// explanations to MakeReport in the same order.
std::vector<CellToExplain> CellsToExplain(const std::vector<ResultRow>& rows);

/// Why the template and the anchors differ at one cell (explain's verdict on its trials): the
/// cell, its cause, one line with the numbers behind it, and the whole explanation as JSON.
struct CellExplanation {
  CellToExplain at;
  std::string cause, line;
  nlohmann::json json;
};

/// What the report says about how it was made, beside the rows.
struct ReportContext {
  std::string title;  ///< e.g. "selfright: paper"
  std::vector<std::string>
      header;                 ///< lines under the title: what ran, every override and swept setting
  std::string provenance_md;  ///< appended at the end
  RefinedBoundaries refined;
  bool energy_figures = false;  ///< a heatmap of each budget term per engine, setting and phase
  FigureStyle style;
  /// True: a "Why they differ" section explains every certain cell where the template differs
  /// from the anchors (agreement.json `why_they_differ`), from `explanations`: one for each of
  /// CellsToExplain(rows), in its order.
  bool explained = false;
  std::vector<CellExplanation> explanations;
  /// The config's measured trials ([measured] file) and the file as named in the report.
  std::vector<experiment::MeasuredAttempt> measured;
  std::string measured_file;
};

/// Everything the comparison writes.
struct ReportFiles {
  nlohmann::json agreement;                                  ///< agreement.json
  std::string markdown;                                      ///< report.md
  std::vector<std::pair<std::string, std::string>> figures;  ///< relative path -> SVG text
  std::string energy_csv;                                    ///< energy_comparison.csv
  std::string summary;                                       ///< the short stdout table
  std::string probabilities_csv;  ///< probabilities.csv ("" when no repeated attempts ran)
  std::string measured_csv;       ///< measured_comparison.csv ("" without measured trials)
};

/// Maps per (setting, phase); pairings whose two sides are present: the template against each
/// anchor (whole attempt, single stroke, and the Eq. 22 prediction against the anchor's single
/// stroke) and each anchor against each other; every one on all cells and on the certain cells;
/// settings against the first setting when [grid.sweep] varies one; figures; the paper analyses.
ReportFiles MakeReport(const std::vector<ResultRow>& rows, const ReportContext& context);

}  // namespace selfright::compare
