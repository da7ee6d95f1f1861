// From result rows to maps, pairings, agreement.json, report.md and figures (pure).
#pragma once

#include <map>
#include <nlohmann/json.hpp>

#include "agreement.h"
#include <string>
#include <utility>
#include <vector>

namespace selfright::compare {

/// One results.csv row, the columns the comparison reads.
struct ResultRow {
  std::size_t cell = 0;
  std::string engine, attempt;  ///< "template"/"bullet", "whole"/"single_stroke"
  double wing_deg = 0, leg_deg = 0, phase = 0;
  std::string setting;  ///< the cell's [grid.sweep] values, "" when none
  std::string outcome, predicted;
  double margin_J = 0, W_wing_J = 0, W_leg_J = 0, E_collision_J = 0;
  double W_start_J = 0, W_rotation_J = 0, W_stop_J = 0, E_cum_J = 0, E_barrier_J = 0;
};

/// Parses results.csv text (header names the columns). Throws std::runtime_error on a malformed
/// table, naming the line.
std::vector<ResultRow> ParseResultsCsv(const std::string& text);

/// Where a map sits: its [grid.sweep] setting and its phase.
using MapKey = std::pair<std::string, double>;

/// Outcome maps per (setting, phase) of the rows of one engine and attempt ("prediction" with
/// engine "template" gives the Eq. 22 prediction from the whole-attempt rows).
std::map<MapKey, OutcomeMap> MapsOf(const std::vector<ResultRow>& rows, const std::string& engine, const std::string& attempt);

/// Everything the comparison writes.
struct ReportFiles {
  nlohmann::json agreement;                                  ///< agreement.json
  std::string markdown;                                      ///< report.md
  std::vector<std::pair<std::string, std::string>> figures;  ///< relative path -> SVG text
  std::string energy_csv;                                    ///< energy_comparison.csv
  std::string summary;                                       ///< the short stdout table
};

/// Builds maps per phase and the pairings whose two sides are present: whole attempt
/// (template vs anchor), single stroke (template vs anchor), prediction (template's Eq. 22 vs
/// the anchor's single stroke). `provenance_md` is appended to the report.
/// Anchor boundaries refined by bisection (`selfright run --refine`), per (phase, attempt), one
/// point per leg amplitude of the grid.
using RefinedBoundaries = std::map<std::pair<MapKey, std::string>, std::vector<BoundaryPoint>>;

/// What the report adds beyond the comparison.
struct ReportOptions {
  bool energy_figures = false;  ///< a heatmap of each budget term per engine, setting and phase
};

ReportFiles MakeReport(const std::vector<ResultRow>& rows, const std::string& title, const std::string& provenance_md,
                       const RefinedBoundaries& refined = {}, const ReportOptions& options = {});

}  // namespace selfright::compare
