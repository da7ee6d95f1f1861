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
