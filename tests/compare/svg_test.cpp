// The SVG figures: what is drawn is what the spec holds, labels are escaped, ticks are round.
#include "compare/svg.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace selfright::compare {
namespace {

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

OutcomeMap Map() {
  OutcomeMap m;
  m.wing_deg = {66, 68, 70};
  m.leg_deg = {20, 30};
  m.outcome = {{0, 1, 1}, {0, -1, 1}};
  m.margin = {{-1e-3, 2e-3, 3e-3}, {-2e-3, kNaN, 1e-3}};
  return m;
}

// Every grid cell is one rect, every valid outcome a marker shape and an invalid one a "?", a
// boundary without a crossing is left out with its legend entry.
TEST(OverlaySvg, DrawsACellPerGridPointAndAMarkerPerOutcome) {
  OverlaySpec sp;
  sp.title = "phase 0.5";
  sp.wing_deg = {66, 68, 70};
  sp.leg_deg = {20, 30};
  sp.markers.push_back({"bullet whole attempt", "circle", Map()});
  sp.lines.push_back({"crossing line",
                      "#e08000",
                      false,
                      {BoundaryPoint{67, "crossing"}, BoundaryPoint{69, "crossing"}}});
  sp.lines.push_back({"no crossing",
                      "black",
                      true,
                      {BoundaryPoint{kNaN, "all_failure"}, BoundaryPoint{kNaN, "all_failure"}}});
  const std::string svg = OverlaySvg(sp);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg xmlns="), std::string::npos);
  EXPECT_EQ(Count(svg, "class='cell'"), 6u);
  EXPECT_EQ(Count(svg, "class='marker'"), 6u);  // five shapes and one "?"
  EXPECT_EQ(Count(svg, ">?</text>"), 1u);
  EXPECT_EQ(Count(svg, "class='boundary'"), 1u);
  EXPECT_NE(svg.find("crossing line"), std::string::npos);
  EXPECT_EQ(svg.find("no crossing"), std::string::npos);
  EXPECT_EQ(svg.find("class='uncertain'"), std::string::npos);
}

// The margin heatmap is coloured from the values: a NaN cell says so in its tooltip, and the
// colour bar is drawn only when there is a heatmap.
TEST(OverlaySvg, HeatmapCellsCarryTheirMarginInMillijoules) {
  OverlaySpec sp;
  sp.wing_deg = {66, 68, 70};
  sp.leg_deg = {20, 30};
  sp.has_heat = true;
  sp.heat = Map().margin;
  sp.heat_label = "template E_cum - E_barrier (mJ)";
  sp.uncertain = {{false, true, false}, {false, false, false}};
  const std::string svg = OverlaySvg(sp);
  EXPECT_NE(svg.find("70 deg, 20 deg: margin 3.00 mJ"), std::string::npos);
  EXPECT_NE(svg.find(": no margin"), std::string::npos);
  EXPECT_EQ(Count(svg, "class='uncertain'"), 1u);
  EXPECT_NE(svg.find("template E_cum - E_barrier (mJ)"), std::string::npos);
}

// Text from the rows (labels, titles) is escaped: an '&' or '<' cannot break the document.
TEST(OverlaySvg, EscapesLabels) {
  OverlaySpec sp;
  sp.title = "a < b & c";
  sp.wing_deg = {66, 68};
  sp.leg_deg = {20};
  sp.lines.push_back({"x <y>", "black", false, {BoundaryPoint{67, "crossing"}}});
  const std::string svg = OverlaySvg(sp);
  EXPECT_EQ(svg.find("a < b"), std::string::npos);
  EXPECT_NE(svg.find("a &lt; b &amp; c"), std::string::npos);
  EXPECT_NE(svg.find("x &lt;y&gt;"), std::string::npos);
}

// Ticks are round numbers (1, 2 or 5 times a power of ten) covering the range, at most as many
// as asked for.
TEST(NiceTicks, RoundValuesCoveringTheRange) {
  const std::vector<double> t = NiceTicks(-3.7, 12.2, 6);
  ASSERT_FALSE(t.empty());
  EXPECT_LE(t.size(), 6u);
  const double step = t.size() > 1 ? t[1] - t[0] : 1.0;
  const double mantissa = step / std::pow(10.0, std::floor(std::log10(step)));
  EXPECT_TRUE(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 ||
              std::abs(mantissa - 5) < 1e-9)
      << step;
  for (double v : t) {
    EXPECT_GE(v, -3.7 - 1e-9);
    EXPECT_LE(v, 12.2 + 1e-9);
  }
}

// Labels too wide for their spacing are thinned to every k-th one, the first always kept.
TEST(ThinTicks, KeepsEveryKthLabelWhenTheyWouldOverlap) {
  EXPECT_EQ(ThinTicks(5, 1000, 4, 10).size(), 5u);  // room for all
  const std::vector<std::size_t> thin = ThinTicks(41, 400, 4, 12);
  ASSERT_GT(thin.size(), 1u);
  EXPECT_LT(thin.size(), 41u);
  EXPECT_EQ(thin[0], 0u);
}

}  // namespace
}  // namespace selfright::compare
