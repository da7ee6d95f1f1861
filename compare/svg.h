// A small SVG writer for the report's figures (heatmaps with markers and boundary lines, outcome
// grids, line plots). Sized for a paper: a width in inches and a font size in points, ticks
// thinned so their labels never overlap, colour bars with round tick values. PNG and PDF copies
// come from compare/render.h.
#pragma once

#include <string>
#include <vector>

#include "agreement.h"

namespace selfright::compare {

/// Size of a figure as it will be printed: single column 3.5 in, double 7 in.
struct FigureStyle {
  double width_in = 7.0;  ///< in, (0, 20]
  double font_pt = 9.0;   ///< pt, text at that width, [4, 24]
};

/// One line drawn over a map: a boundary, x = wing amplitude per leg amplitude.
struct BoundaryLine {
  std::string label;
  std::string colour;  ///< SVG colour
  bool dashed = false;
  std::vector<BoundaryPoint> points;  ///< per leg amplitude of the map
};

/// Outcomes of one engine and attempt drawn as markers (filled: success, open: failure, "?": no
/// valid outcome).
struct MarkerSet {
  std::string label;  ///< e.g. "bullet whole attempt"
  std::string shape;  ///< "circle", "square" or "diamond"
  OutcomeMap map;
};

/// Above this many cells (on evenly spaced axes) a map's cells are one PNG image inside the SVG,
/// a pixel per cell, and its markers are left out: at 5,000 cells a cell is about 10 x 10 px at
/// 7 in, a marker no longer fits, and one rect and title per cell would make a 100,000-cell
/// figure 35 MB of SVG.
inline constexpr std::size_t kVectorCellCap = 5000;

/// A map figure: an optional heatmap of one map's margin (mJ, diverging, zero white), marker
/// sets side by side in each cell, boundary lines, and uncertain cells hatched.
struct OverlaySpec {
  std::string title;
  std::vector<double> wing_deg, leg_deg;  ///< the grid (x and y)
  bool has_heat = false;
  std::string heat_label;  ///< colour bar title, e.g. "template E_cum - E_barrier (mJ)"
  std::vector<std::vector<double>> heat;  ///< [leg][wing], J
  std::vector<MarkerSet> markers;
  std::vector<BoundaryLine> lines;  ///< a line with no crossing on the grid is left out, legend too
  std::vector<std::vector<bool>> uncertain;  ///< [leg][wing]; empty: none marked
  std::string uncertain_label = "uncertain cell";
};
std::string OverlaySvg(const OverlaySpec& spec, const FigureStyle& style = {});

/// Outcome map with arbitrary axes (e.g. phase x leg amplitude, Fig. 1F): white success, black
/// failure, grey no data.
std::string OutcomeGridSvg(const std::string& title, const std::string& x_label,
                           const std::vector<double>& x, const std::string& y_label,
                           const std::vector<double>& y,
                           const std::vector<std::vector<int>>& outcome,
                           const FigureStyle& style = {});

/// A scalar field on a grid (values[y][x], NaN = no data): a diverging scale centred on zero
/// when `signed_scale`, else white to dark red from the minimum to the maximum. `scale`
/// multiplies the values for display (1e3: J shown in mJ), `unit` names the displayed unit.
std::string HeatmapSvg(const std::string& title, const std::string& x_label,
                       const std::vector<double>& x, const std::string& y_label,
                       const std::vector<double>& y, const std::vector<std::vector<double>>& values,
                       const std::string& unit, double scale, bool signed_scale,
                       const FigureStyle& style = {});

/// A line plot: curves (x, y) and labelled dots.
struct Curve {
  std::string label, colour;
  bool dashed = false;
  std::vector<std::pair<double, double>> points;
  /// Half-widths of an uncertainty bar at each point (empty: none; NaN: none at that point).
  std::vector<double> error = {};
  /// The bar's upper half-width where it differs from the lower (a binomial interval); empty:
  /// the bar is symmetric.
  std::vector<double> error_hi = {};
  bool points_only = false;  ///< markers at the points, no line between them (measurements)
};
struct Dot {
  std::string label, colour;
  double x = 0, y = 0;
};
/// Axis limits: NaN = from the data; points outside [y_lo, y_hi] are drawn on the edge.
std::string CurvesSvg(const std::string& title, const std::string& x_label,
                      const std::string& y_label, const std::vector<Curve>& curves,
                      const std::vector<Dot>& dots, double y_lo = kNaN, double y_hi = kNaN,
                      const FigureStyle& style = {});

/// Round tick values covering [lo, hi] (steps of 1, 2, 2.5 or 5 times a power of ten), at most
/// `max_ticks` of them.
std::vector<double> NiceTicks(double lo, double hi, int max_ticks);
/// Every `stride`-th value of `values` starting with the first, so that labels of `max_chars`
/// characters at `font_px` fit in `span_px` without overlapping.
std::vector<std::size_t> ThinTicks(std::size_t count, double span_px, std::size_t max_chars,
                                   double font_px);

}  // namespace selfright::compare
