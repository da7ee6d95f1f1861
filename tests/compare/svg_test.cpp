// The SVG figures: what is drawn is what the spec holds, labels are escaped, ticks are round.
#include "compare/svg.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace selfright::compare {
namespace {

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

/// The text of every <text class='cls' ...> element, in order.
std::vector<std::string> Texts(const std::string& svg, const std::string& cls) {
  std::vector<std::string> out;
  const std::string open = "<text class='" + cls + "'";
  for (std::size_t p = svg.find(open); p != std::string::npos; p = svg.find(open, p + 1)) {
    const std::size_t b = svg.find('>', p) + 1;
    out.push_back(svg.substr(b, svg.find('<', b) - b));
  }
  return out;
}

/// The numeric attribute `name` of the first element holding `marker` from position `from`.
double Attr(const std::string& svg, std::size_t from, const std::string& name) {
  const std::size_t a = svg.find(" " + name + "='", from) + name.size() + 3;
  return std::stod(svg.substr(a, svg.find('\'', a) - a));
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

// Every figure kind read back from its SVG as a reader of the paper would: each axis has its
// tick labels, the colour bar has at least three (negative, zero, positive) and its unit, and
// the legend names exactly what is drawn, outside the axes.
TEST(Figures, EveryKindHasItsTickLabelsAndLegendEntries) {
  const std::vector<double> wing{66, 68, 70, 72, 74, 76, 78, 80}, leg{20, 30, 40, 50, 60};
  OverlaySpec sp;
  sp.title = "phase 0.5, whole attempt";
  sp.wing_deg = wing;
  sp.leg_deg = leg;
  sp.has_heat = true;
  sp.heat_label = "template E_cum - E_barrier (mJ)";
  OutcomeMap m;
  m.wing_deg = wing;
  m.leg_deg = leg;
  for (std::size_t l = 0; l < leg.size(); ++l) {
    sp.heat.emplace_back();
    m.outcome.emplace_back();
    for (std::size_t w = 0; w < wing.size(); ++w) {
      sp.heat.back().push_back(1e-3 * (static_cast<double>(w + l) * 6.0 - 20.0));  // -20..46 mJ
      m.outcome.back().push_back(w + l >= 5 ? 1 : 0);
    }
  }
  m.margin = sp.heat;
  for (const char* e : {"template", "bullet", "mujoco"})
    sp.markers.push_back({e, std::string(e) == "template" ? "diamond" : "circle", m});
  for (const char* e : {"template", "bullet", "mujoco"})
    sp.lines.push_back({std::string(e) + " boundary", "black", false, OutcomeBoundary(m)});
  sp.uncertain.assign(leg.size(), std::vector<bool>(wing.size(), false));
  sp.uncertain[0][0] = true;
  sp.uncertain_label = "uncertain";
  const std::string svg = OverlaySvg(sp);
  EXPECT_EQ(Texts(svg, "xtick"),
            (std::vector<std::string>{"66", "68", "70", "72", "74", "76", "78", "80"}));
  EXPECT_EQ(Texts(svg, "ytick"), (std::vector<std::string>{"20", "30", "40", "50", "60"}));
  const auto bar = Texts(svg, "colourbar-tick");
  ASSERT_GE(bar.size(), 3u);
  EXPECT_NE(std::find(bar.begin(), bar.end(), "0"), bar.end());
  EXPECT_LT(std::stod(bar.front()), 0);
  EXPECT_GT(std::stod(bar.back()), 0);
  EXPECT_EQ(Texts(svg, "colourbar-label"),
            std::vector<std::string>{"template E_cum - E_barrier (mJ)"});
  EXPECT_EQ(Texts(svg, "legend"),
            (std::vector<std::string>{"template", "bullet", "mujoco",
                                      "filled: success, open: failure", "template boundary",
                                      "bullet boundary", "mujoco boundary", "uncertain"}));
  // Outside the axes: every legend entry below them, the colour bar right of them.
  const std::size_t axes = svg.find("class='axes'");
  ASSERT_NE(axes, std::string::npos);
  const double bottom = Attr(svg, axes, "y") + Attr(svg, axes, "height"),
               right = Attr(svg, axes, "x") + Attr(svg, axes, "width");
  for (std::size_t p = svg.find("<text class='legend'"); p != std::string::npos;
       p = svg.find("<text class='legend'", p + 1))
    EXPECT_GT(Attr(svg, p, "y"), bottom);
  EXPECT_GT(Attr(svg, svg.find("<text class='colourbar-tick'"), "x"), right);

  // The outcome grid (phase x leg amplitude): its axis values and the two outcomes.
  const std::string grid =
      OutcomeGridSvg("t", "phase", {0, 0.25, 0.5}, "leg (deg)", {20, 40}, {{1, 0, 1}, {0, 1, -1}});
  EXPECT_EQ(Texts(grid, "xtick"), (std::vector<std::string>{"0", "0.25", "0.5"}));
  EXPECT_EQ(Texts(grid, "ytick"), (std::vector<std::string>{"20", "40"}));
  EXPECT_EQ(Texts(grid, "legend"), (std::vector<std::string>{"success", "failure"}));

  // A heatmap: the colour bar's ticks and its unit.
  const std::string heat = HeatmapSvg("t", "x", {1, 2, 3}, "y", {1, 2},
                                      {{-0.03, 0.0, 0.041}, {0.01, 0.02, kNaN}}, "mJ", 1e3, true);
  EXPECT_GE(Texts(heat, "colourbar-tick").size(), 3u);
  EXPECT_EQ(Texts(heat, "colourbar-label"), std::vector<std::string>{"mJ"});

  // Curves over a narrow range still get at least three y ticks, and a legend entry each.
  const std::string curves = CurvesSvg("t", "roll (deg)", "energy (mJ)",
                                       {{"bullet", "#e08000", false, {{0, 73.2}, {10, 74.9}}},
                                        {"mujoco", "#2a7f3f", true, {{0, 73.6}, {10, 74.1}}}},
                                       {});
  EXPECT_GE(Texts(curves, "ytick").size(), 3u);
  EXPECT_GE(Texts(curves, "xtick").size(), 3u);
  EXPECT_EQ(Texts(curves, "legend"), (std::vector<std::string>{"bullet", "mujoco"}));

  // Measurements as points with an interval that is not symmetric, and an unlabelled curve (an
  // interval's other end) without a legend entry.
  Curve measured;
  measured.label = "measured";
  measured.colour = "#7a3fb0";
  measured.points_only = true;
  measured.points = {{20, 0.2}, {40, 0.8}};
  measured.error = {0.16, 0.43};
  measured.error_hi = {0.42, 0.16};
  Curve other_end;
  other_end.colour = "#e08000";
  other_end.points = {{20, 0.9}, {40, 1.0}};
  const std::string pts = CurvesSvg("t", "leg (deg)", "P", {measured, other_end}, {}, 0.0, 1.0);
  EXPECT_EQ(Texts(pts, "legend"), std::vector<std::string>{"measured"});
  std::size_t circles = 0;
  for (std::size_t at = pts.find("class='point'"); at != std::string::npos;
       at = pts.find("class='point'", at + 1))
    ++circles;
  EXPECT_EQ(circles, 2u);
  std::size_t lines = 0;
  for (std::size_t at = pts.find("<polyline"); at != std::string::npos;
       at = pts.find("<polyline", at + 1))
    ++lines;
  EXPECT_EQ(lines, 1u) << "the points are not joined; the unlabelled curve is";
  EXPECT_EQ(pts.find("<path class='errorbar'") != std::string::npos, true);
}

/// The bytes of a base64 text (the test's own decoder, independent of the one under test).
std::string FromBase64(const std::string& b64) {
  std::string out;
  int bits = 0;
  unsigned v = 0;
  for (char c : b64) {
    const char* set = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const char* at = std::strchr(set, c);
    if (c == '=' || !at) break;
    v = (v << 6) | static_cast<unsigned>(at - set);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((v >> bits) & 0xff));
    }
  }
  return out;
}

std::uint32_t Be32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(s[at + i]);
  return v;
}

// A map finer than kVectorCellCap cells is one PNG inside the SVG, a pixel per cell (checked by
// decoding it: signature, size, and the pixels zlib inflates back), with no per-cell rects and
// no markers, and the legend says so; a map at the cap stays vector.
TEST(OverlaySvg, AMapFinerThanTheCapIsOneImageWithAPixelPerCell) {
  const auto spec_of = [](std::size_t nx, std::size_t ny) {
    OverlaySpec sp;
    for (std::size_t i = 0; i < nx; ++i) sp.wing_deg.push_back(60 + 0.1 * static_cast<double>(i));
    for (std::size_t i = 0; i < ny; ++i) sp.leg_deg.push_back(10 + 0.5 * static_cast<double>(i));
    sp.has_heat = true;
    sp.heat.assign(ny, std::vector<double>(nx, 0.0));
    sp.heat[ny - 1][0] = 1e-3;  // the top-left pixel: the largest leg amplitude, the first wing
    OutcomeMap m;
    m.wing_deg = sp.wing_deg;
    m.leg_deg = sp.leg_deg;
    m.outcome.assign(ny, std::vector<int>(nx, 1));
    m.margin = sp.heat;
    sp.markers.push_back({"template", "diamond", m});
    return sp;
  };
  const std::string vec = OverlaySvg(spec_of(50, kVectorCellCap / 50));
  EXPECT_EQ(vec.find("class='raster'"), std::string::npos);
  EXPECT_EQ(Count(vec, "class='cell'"), kVectorCellCap);

  const std::size_t nx = 101, ny = 60;  // 6,060 cells
  const std::string svg = OverlaySvg(spec_of(nx, ny));
  EXPECT_EQ(Count(svg, "class='cell'"), 0u);
  EXPECT_EQ(Count(svg, "class='marker'"), 0u);
  ASSERT_EQ(Count(svg, "class='raster'"), 1u);
  const std::string lead = "href='data:image/png;base64,";
  const std::size_t at = svg.find(lead) + lead.size();
  const std::string png = FromBase64(svg.substr(at, svg.find('\'', at) - at));
  ASSERT_GT(png.size(), 33u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(Be32(png, 16), nx);
  EXPECT_EQ(Be32(png, 20), ny);
  const std::size_t idat = png.find("IDAT");
  ASSERT_NE(idat, std::string::npos);
  const std::uint32_t len = Be32(png, idat - 4);
  std::vector<unsigned char> raw(ny * (1 + 3 * nx));
  uLongf raw_len = static_cast<uLongf>(raw.size());
  ASSERT_EQ(
      uncompress(raw.data(), &raw_len, reinterpret_cast<const Bytef*>(png.data() + idat + 4), len),
      Z_OK);
  ASSERT_EQ(raw_len, raw.size());
  EXPECT_EQ(raw[0], 0);  // filter type of row 0
  // The top-left pixel is the one positive margin: red; its neighbour (margin 0) white.
  EXPECT_GT(raw[1], raw[2]);
  EXPECT_EQ(raw[4], 255);
  EXPECT_EQ(raw[5], 255);
  const auto legend = Texts(svg, "legend");
  ASSERT_FALSE(legend.empty());
  EXPECT_EQ(legend[0], "6060 cells, drawn as an image: no outcome markers (results.csv has them)");
}

// A colour bar of +-41 mJ gets five round ticks, not the single 0 that a step of 50 leaves.
TEST(NiceTicks, CountsTheTicksNotTheIntervals) {
  EXPECT_EQ(NiceTicks(-41, 41, 5), (std::vector<double>{-40, -20, 0, 20, 40}));
  EXPECT_EQ(NiceTicks(-25, 25, 5), (std::vector<double>{-20, -10, 0, 10, 20}));
  EXPECT_EQ(NiceTicks(-41, 41, 4), (std::vector<double>{-25, 0, 25}));
}

// Ticks are round numbers (1, 2, 2.5 or 5 times a power of ten) covering the range, at most as many
// as asked for.
TEST(NiceTicks, RoundValuesCoveringTheRange) {
  const std::vector<double> t = NiceTicks(-3.7, 12.2, 6);
  ASSERT_FALSE(t.empty());
  EXPECT_LE(t.size(), 6u);
  const double step = t.size() > 1 ? t[1] - t[0] : 1.0;
  const double mantissa = step / std::pow(10.0, std::floor(std::log10(step)));
  EXPECT_TRUE(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 ||
              std::abs(mantissa - 2.5) < 1e-9 || std::abs(mantissa - 5) < 1e-9)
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
