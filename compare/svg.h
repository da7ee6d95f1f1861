// A small SVG writer for the overlay figures (no figure library in Debian is worth its weight
// for one heatmap with markers and lines).
#pragma once

#include <string>
#include <vector>

#include "agreement.h"

namespace selfright::compare {

/// One line drawn over the map: a boundary, x = wing amplitude per leg amplitude.
struct BoundaryLine {
  std::string label;
  std::string colour;  ///< SVG colour
  bool dashed = false;
  std::vector<BoundaryPoint> points;  ///< per leg amplitude of the map
};

/// Heatmap of `heat` (its margin, shown in mJ on a diverging scale centred on zero), `markers`'
/// outcomes as cell markers (filled: success, open: failure), and the boundary lines. Axes in
/// degrees: wing amplitude (x) and leg amplitude (y).
std::string OverlaySvg(const std::string& title, const OutcomeMap& heat, const OutcomeMap& markers,
                       const std::string& marker_label, const std::vector<BoundaryLine>& lines);

/// Outcome map with arbitrary axes (e.g. phase x leg amplitude, Fig. 1F): white success, black
/// failure, grey no data.
std::string OutcomeGridSvg(const std::string& title, const std::string& x_label, const std::vector<double>& x,
                           const std::string& y_label, const std::vector<double>& y,
                           const std::vector<std::vector<int>>& outcome);

}  // namespace selfright::compare

namespace selfright::compare {

/// A scalar field on a grid (values[y][x], NaN = no data): a diverging scale centred on zero
/// when `signed_scale`, else white to dark red from the minimum to the maximum. `scale`
/// multiplies the values for display (1e3: J shown in mJ), `unit` names the displayed unit.
std::string HeatmapSvg(const std::string& title, const std::string& x_label, const std::vector<double>& x,
                       const std::string& y_label, const std::vector<double>& y,
                       const std::vector<std::vector<double>>& values, const std::string& unit, double scale,
                       bool signed_scale);

/// A line plot: curves (x, y) and labelled dots.
struct Curve {
  std::string label, colour;
  bool dashed = false;
  std::vector<std::pair<double, double>> points;
};
struct Dot {
  std::string label, colour;
  double x = 0, y = 0;
};
/// Axis limits: NaN = from the data; points outside [y_lo, y_hi] are drawn on the edge.
std::string CurvesSvg(const std::string& title, const std::string& x_label, const std::string& y_label,
                      const std::vector<Curve>& curves, const std::vector<Dot>& dots, double y_lo = kNaN, double y_hi = kNaN);

}  // namespace selfright::compare
