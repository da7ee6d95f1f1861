// From result rows to maps, pairings, certainty, agreement.json, report.md and figures (pure).
#pragma once

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "agreement.h"
#include "interned.h"
#include "svg.h"

namespace selfright::compare {

/// One results.csv row, the columns the comparison reads; its texts are Interned, so a row is
/// 168 bytes whatever its names (a million-cell map reads two million of them).
struct ResultRow {
  std::size_t cell = 0;
  Interned engine, attempt;  ///< "template"/"bullet"/"mujoco", "whole"/"single_stroke"
  Interned variant;  ///< "" for the engine's own settings, else an anchor variant ("time_step/2")
  double wing_deg = 0, leg_deg = 0, phase = 0;
  Interned setting;  ///< the cell's [grid.sweep] values, "" when none
  Interned outcome, predicted;
  double margin_J = 0, W_wing_J = 0, W_leg_J = 0, E_collision_J = 0;
  double W_start_J = 0, W_rotation_J = 0, W_stop_J = 0, E_cum_J = 0, E_barrier_J = 0;
  /// An anchor's wing-tip lift-offs before the wing stop; NaN for the template or an older table.
  double tip_liftoffs = kNaN;
};

/// Parses results.csv text (header names the columns). Throws std::runtime_error on a malformed
/// table, naming the line.
std::vector<ResultRow> ParseResultsCsv(const std::string& text);
/// The same, read from a results.csv file line by line (the table is never held as text).
std::vector<ResultRow> ParseResultsCsvFile(const std::string& path);
/// The same from a source of lines: `next(line)` sets the next line (no newline), false at the end.
std::vector<ResultRow> ParseResultsLines(const std::function<bool(std::string&)>& next);

/// Where a map sits: its [grid.sweep] setting and its phase.
using MapKey = std::pair<std::string, double>;

/// Outcome maps per (setting, phase) of the rows of one engine, attempt and variant
/// ("prediction" gives the Eq. 22 prediction from the whole-attempt rows).
std::map<MapKey, OutcomeMap> MapsOf(const std::vector<ResultRow>& rows, const std::string& engine,
                                    const std::string& attempt, const std::string& variant = "");

/// Engines in the rows, in the order template, bullet, mujoco (then any other, sorted).
std::vector<std::string> EnginesOf(const std::vector<ResultRow>& rows);
bool IsAnchorName(const std::string& engine);

/// Whether the anchors are sure of a cell: certain where every anchor has a valid
/// outcome, the anchors agree with each other and each keeps its outcome under every numerical
/// variant in the rows; otherwise uncertain, with the reason.
struct CellCertainty {
  bool certain = false;
  std::string why;  ///< empty when certain
};
/// Per (setting, phase): [leg][wing] of the attempt's maps ("prediction" uses single_stroke).
using CertaintyMaps = std::map<MapKey, std::vector<std::vector<CellCertainty>>>;
CertaintyMaps Certainty(const std::vector<ResultRow>& rows, const std::string& attempt);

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
};

/// Everything the comparison writes.
struct ReportFiles {
  nlohmann::json agreement;                                  ///< agreement.json
  std::string markdown;                                      ///< report.md
  std::vector<std::pair<std::string, std::string>> figures;  ///< relative path -> SVG text
  std::string energy_csv;                                    ///< energy_comparison.csv
  std::string summary;                                       ///< the short stdout table
};

/// Maps per (setting, phase); pairings whose two sides are present: the template against each
/// anchor (whole attempt, single stroke, and the Eq. 22 prediction against the anchor's single
/// stroke) and each anchor against each other; every one on all cells and on the certain cells;
/// settings against the first setting when [grid.sweep] varies one; figures; the paper analyses.
ReportFiles MakeReport(const std::vector<ResultRow>& rows, const ReportContext& context);

/// One leg amplitude's boundaries in two maps and what moved between them.
struct BoundaryShiftRow {
  double leg_deg = 0;
  BoundaryPoint a, b;
  double shift_deg = kNaN;           ///< b - a (NaN unless both cross)
  std::size_t gained = 0, lost = 0;  ///< cells that succeed in b but not a, and the other way
};
/// Per leg amplitude of two maps on the same grid (a margin map for "prediction" boundaries).
std::vector<BoundaryShiftRow> BoundaryShifts(const OutcomeMap& a, const OutcomeMap& b,
                                             bool a_from_margin = false,
                                             bool b_from_margin = false);
/// The rows as a fixed-width table (leg, boundary a, boundary b, signed shift, gained, lost).
std::string BoundaryShiftTable(const std::vector<BoundaryShiftRow>& rows, const std::string& a_name,
                               const std::string& b_name);

}  // namespace selfright::compare
