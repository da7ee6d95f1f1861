// SVG figures: a layout sized by FigureStyle, heatmaps, markers, boundary polylines, axes with
// thinned ticks, colour bars with round ticks, legends.
#include "svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "png.h"

namespace selfright::compare {

namespace {

/// CSS pixels per inch and per point: SVG lengths are in px at 96 per inch.
constexpr double kPxPerIn = 96.0, kPxPerPt = 96.0 / 72.0;
/// Width of an average character of DejaVu Sans, as a fraction of the font size (for layout).
constexpr double kCharWidth = 0.6;

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

std::string Tick(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  return b;
}

std::string Escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else if (c == '\'')
      o += "&apos;";
    else
      o += c;
  }
  return o;
}

/// Diverging colour: blue (negative) - white (0) - red (positive), |v| / vmax clamped to 1.
std::string Diverging(double v, double vmax) {
  if (std::isnan(v)) return "#bbbbbb";
  const double t = std::clamp(v / vmax, -1.0, 1.0);
  const auto mix = [](double a, double b, double u) {
    return static_cast<int>(std::lround(a + (b - a) * u));
  };
  int r, g, bl;
  if (t >= 0) {
    r = mix(255, 178, t), g = mix(255, 24, t), bl = mix(255, 43, t);
  } else {
    r = mix(255, 33, -t), g = mix(255, 102, -t), bl = mix(255, 172, -t);
  }
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", r, g, bl);
  return buf;
}

/// Sequential colour: white (t = 0) to dark red (t = 1).
std::string Sequential(double t) {
  if (std::isnan(t)) return "#bbbbbb";
  t = std::clamp(t, 0.0, 1.0);
  const auto mix = [](double a, double b, double u) {
    return static_cast<int>(std::lround(a + (b - a) * u));
  };
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", mix(255, 140, t), mix(255, 20, t),
                mix(255, 30, t));
  return buf;
}

std::size_t MaxChars(const std::vector<std::string>& labels) {
  std::size_t n = 0;
  for (const auto& s : labels) n = std::max(n, s.size());
  return n;
}

/// Words of `text` in lines of at most `max_chars` characters (a longer word stays whole).
std::vector<std::string> Wrap(const std::string& text, std::size_t max_chars) {
  std::vector<std::string> lines;
  std::string line, word;
  std::istringstream in(text);
  while (in >> word) {
    if (!line.empty() && line.size() + 1 + word.size() > max_chars) {
      lines.push_back(line);
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty() || lines.empty()) lines.push_back(line);
  return lines;
}

/// Where everything goes, from the style, the title, the tick labels and the legend labels.
struct Layout {
  std::vector<std::string> title;                   ///< the title's lines, wrapped to the width
  double W = 0, H = 0, fs = 0;                      ///< px; fs the font size
  double left = 0, right = 0, top = 0, bottom = 0;  ///< plot area edges
  double legend_x = 0, legend_y = 0;                ///< legend's top-left
  bool legend_below = false;
  int legend_columns = 1;
  double legend_column_w = 0;
  /// Where legend entry i goes (its row's vertical centre), below the colour bar if any.
  double EntryX(std::size_t i) const {
    return legend_x +
           static_cast<double>(i % static_cast<std::size_t>(legend_columns)) * legend_column_w;
  }
  double EntryY(std::size_t i, double first_y) const {
    return first_y + static_cast<double>(i / static_cast<std::size_t>(legend_columns)) * 1.5 * fs;
  }
  Layout(const FigureStyle& st, const std::string& title_text, std::size_t y_tick_chars,
         std::size_t legend_chars, std::size_t legend_rows, bool colour_bar) {
    W = std::clamp(st.width_in, 1.0, 20.0) * kPxPerIn;
    fs = std::clamp(st.font_pt, 4.0, 24.0) * kPxPerPt;
    title =
        Wrap(title_text,
             static_cast<std::size_t>(std::max(10.0, (W - 2.0 * fs) / (kCharWidth * 1.1 * fs))));
    const double legend_w = static_cast<double>(legend_chars) * kCharWidth * fs + 3.0 * fs;
    left = fs * (2.2 + kCharWidth * static_cast<double>(std::max<std::size_t>(y_tick_chars, 2)));
    top = (1.1 + 1.35 * static_cast<double>(title.size())) * fs;
    legend_below = legend_w > 0.4 * W;
    const double plot_h =
        0.55 * W;  // aspect of the plot area (cells near square on the paper grid)
    if (!legend_below) {
      right = W - legend_w - fs;
      legend_x = right + 1.5 * fs;
      legend_y = top;
      H = top + std::min(plot_h, W * 0.62) + 3.2 * fs;
      bottom = H - 3.2 * fs;
      // The legend must fit beside the plot: grow the figure if it does not.
      const double need = legend_y + static_cast<double>(legend_rows) * 1.5 * fs +
                          (colour_bar ? 9.0 * fs : 0.0) + fs;
      if (need > H) {
        H = need;
        bottom = H - 3.2 * fs;
      }
    } else {
      // Below the plot, in as many columns as fit, the colour bar first.
      right = W - 1.5 * fs;
      bottom = top + std::min(0.7 * W, plot_h + 0.15 * W);
      legend_x = left;
      legend_y = bottom + 3.6 * fs;
      legend_column_w = legend_w;
      legend_columns = std::max(1, static_cast<int>((W - left) / legend_w));
      const double rows = std::ceil(static_cast<double>(legend_rows) / legend_columns);
      H = legend_y + (colour_bar ? 9.0 * fs : 0.0) + rows * 1.5 * fs + fs;
    }
  }
};

/// Cell geometry: centres at the axis values, edges halfway between.
struct Axis {
  std::vector<double> v;
  double lo, hi;  // outer edges (data units)
  double px0, px1;
  Axis(std::vector<double> values, double p0, double p1) : v(std::move(values)), px0(p0), px1(p1) {
    const double step = v.size() > 1 ? v[1] - v[0] : 1.0;
    const double step_hi = v.size() > 1 ? v[v.size() - 1] - v[v.size() - 2] : 1.0;
    lo = v.front() - 0.5 * step;
    hi = v.back() + 0.5 * step_hi;
  }
  double Px(double d) const { return px0 + (d - lo) / (hi - lo) * (px1 - px0); }
  double Edge(std::size_t i, bool upper) const {
    if (upper) return i + 1 < v.size() ? 0.5 * (v[i] + v[i + 1]) : hi;
    return i > 0 ? 0.5 * (v[i - 1] + v[i]) : lo;
  }
};

std::vector<std::string> Labels(const std::vector<double>& v) {
  std::vector<std::string> out;
  for (double x : v) out.push_back(Tick(x));
  return out;
}

/// Where an axis gets its ticks: at every grid value when their labels fit, else at as many
/// round values over the grid's range as fit (thinning a fine grid's own values would label
/// 62.35, 64.7, ...).
std::vector<double> TickValues(const Axis& a, std::size_t label_chars, double font_px) {
  const std::vector<std::size_t> fit =
      ThinTicks(a.v.size(), std::abs(a.Px(a.v.back()) - a.Px(a.v.front())), label_chars, font_px);
  if (fit.size() == a.v.size()) return a.v;
  return NiceTicks(a.v.front(), a.v.back(), std::max<int>(2, static_cast<int>(fit.size())));
}

/// The plot rectangle and font size the axes are drawn in (px).
struct Frame {
  double left, right, top, bottom, fs;
};

/// The axes box, a tick at each axis value (thinned when labels would overlap) and both labels.
void Axes(std::ostringstream& os, const Frame& L, const Axis& x, const Axis& y,
          const std::string& xl, const std::string& yl) {
  os << "<rect class='axes' x='" << Num(L.left) << "' y='" << Num(L.top) << "' width='"
     << Num(L.right - L.left) << "' height='" << Num(L.bottom - L.top)
     << "' fill='none' stroke='black'/>\n";
  for (double t : TickValues(x, MaxChars(Labels(x.v)), L.fs)) {
    const double px = x.Px(t);
    os << "<line class='tick' x1='" << Num(px) << "' y1='" << Num(L.bottom) << "' x2='" << Num(px)
       << "' y2='" << Num(L.bottom + 0.4 * L.fs) << "' stroke='black'/><text class='xtick' x='"
       << Num(px) << "' y='" << Num(L.bottom + 1.4 * L.fs) << "' font-size='" << Num(L.fs)
       << "' text-anchor='middle'>" << Tick(t) << "</text>\n";
  }
  // Vertical labels need only their height apart: one line of text.
  for (double t : TickValues(y, 1, L.fs / kCharWidth)) {
    const double py = y.Px(t);
    os << "<line class='tick' x1='" << Num(L.left - 0.4 * L.fs) << "' y1='" << Num(py) << "' x2='"
       << Num(L.left) << "' y2='" << Num(py) << "' stroke='black'/><text class='ytick' x='"
       << Num(L.left - 0.6 * L.fs) << "' y='" << Num(py + 0.35 * L.fs) << "' font-size='"
       << Num(L.fs) << "' text-anchor='end'>" << Tick(t) << "</text>\n";
  }
  os << "<text class='xlabel' x='" << Num(0.5 * (L.left + L.right)) << "' y='"
     << Num(L.bottom + 2.7 * L.fs) << "' font-size='" << Num(L.fs) << "' text-anchor='middle'>"
     << Escape(xl) << "</text>\n";
  const double yc = 0.5 * (L.top + L.bottom), xlab = 0.9 * L.fs;
  os << "<text class='ylabel' x='" << Num(xlab) << "' y='" << Num(yc) << "' font-size='"
     << Num(L.fs) << "' text-anchor='middle' transform='rotate(-90 " << Num(xlab) << " " << Num(yc)
     << ")'>" << Escape(yl) << "</text>\n";
}
void Axes(std::ostringstream& os, const Layout& L, const Axis& x, const Axis& y,
          const std::string& xl, const std::string& yl) {
  Axes(os, Frame{L.left, L.right, L.top, L.bottom, L.fs}, x, y, xl, yl);
}

/// The document's opening: its size (px at 96 per inch), a white page and the title's lines.
std::string Header(double W, double H, double fs, const std::vector<std::string>& title) {
  std::ostringstream os;
  const double w_in = W / kPxPerIn, h_in = H / kPxPerIn;
  os << "<?xml version='1.0' encoding='UTF-8'?>\n<svg xmlns='http://www.w3.org/2000/svg' width='"
     << Num(w_in) << "in' height='" << Num(h_in) << "in' viewBox='0 0 " << Num(W) << " " << Num(H)
     << "' font-family='DejaVu Sans, sans-serif'>\n";
  os << "<rect width='100%' height='100%' fill='white'/>\n";
  for (std::size_t i = 0; i < title.size(); ++i) {
    os << "<text class='title' x='" << Num(0.5 * W) << "' y='"
       << Num((1.4 + 1.35 * static_cast<double>(i)) * fs) << "' font-size='" << Num(1.1 * fs)
       << "' text-anchor='middle'>" << Escape(title[i]) << "</text>\n";
  }
  return os.str();
}
std::string Header(const Layout& L) { return Header(L.W, L.H, L.fs, L.title); }

/// A vertical colour bar at (x, y) with round ticks; `colour(v)` paints value v (display units).
template <typename ColourFn>
void ColourBar(std::ostringstream& os, const Layout& L, double x, double y, double lo, double hi,
               const std::string& label, const ColourFn& colour) {
  os << "<text class='colourbar-label' x='" << Num(x) << "' y='" << Num(y + 0.8 * L.fs)
     << "' font-size='" << Num(L.fs) << "'>" << Escape(label) << "</text>\n";
  const double y0 = y + 1.4 * L.fs, h = 6.5 * L.fs, bw = 1.2 * L.fs;
  const int steps = 40;
  for (int i = 0; i < steps; ++i) {
    const double v = hi - (hi - lo) * (i + 0.5) / steps;
    os << "<rect x='" << Num(x) << "' y='" << Num(y0 + h * i / steps) << "' width='" << Num(bw)
       << "' height='" << Num(h / steps + 0.3) << "' fill='" << colour(v) << "'/>";
  }
  os << "\n<rect x='" << Num(x) << "' y='" << Num(y0) << "' width='" << Num(bw) << "' height='"
     << Num(h) << "' fill='none' stroke='black' stroke-width='0.5'/>\n";
  for (double t : NiceTicks(lo, hi, std::max(2, static_cast<int>(std::lround(h / (1.3 * L.fs)))))) {
    const double py = y0 + (hi - t) / (hi - lo) * h;
    os << "<line x1='" << Num(x + bw) << "' y1='" << Num(py) << "' x2='" << Num(x + bw + 0.3 * L.fs)
       << "' y2='" << Num(py)
       << "' stroke='black' stroke-width='0.5'/><text class='colourbar-tick' x='"
       << Num(x + bw + 0.5 * L.fs) << "' y='" << Num(py + 0.35 * L.fs) << "' font-size='"
       << Num(0.9 * L.fs) << "'>" << Tick(t) << "</text>";
  }
  os << "\n";
}

void MarkerShape(std::ostringstream& os, const std::string& shape, double cx, double cy, double r,
                 bool filled, const char* cls) {
  const std::string fill = filled ? "black" : "white";
  if (shape == "square") {
    os << "<rect class='" << cls << "' x='" << Num(cx - 0.85 * r) << "' y='" << Num(cy - 0.85 * r)
       << "' width='" << Num(1.7 * r) << "' height='" << Num(1.7 * r)
       << "' stroke='black' stroke-width='1.2' fill='" << fill << "'/>";
  } else if (shape == "diamond") {
    os << "<polygon class='" << cls << "' points='" << Num(cx) << "," << Num(cy - r) << " "
       << Num(cx + r) << "," << Num(cy) << " " << Num(cx) << "," << Num(cy + r) << " "
       << Num(cx - r) << "," << Num(cy) << "' stroke='black' stroke-width='1.2' fill='" << fill
       << "'/>";
  } else {
    os << "<circle class='" << cls << "' cx='" << Num(cx) << "' cy='" << Num(cy) << "' r='"
       << Num(r) << "' stroke='black' stroke-width='1.2' fill='" << fill << "'/>";
  }
}

bool Drawable(const BoundaryLine& b) {
  for (const auto& p : b.points) {
    if (p.kind == "crossing") return true;
  }
  return false;
}

}  // namespace

std::vector<double> NiceTicks(double lo, double hi, int max_ticks) {
  std::vector<double> out;
  if (!(hi > lo) || max_ticks < 2) return {lo};
  // The smallest round step whose ticks inside [lo, hi] number at most max_ticks: counting the
  // ticks themselves, not the intervals, so that a range of +-41 gets -40, -20, 0, 20, 40 rather
  // than the one tick a step of 50 leaves (2.5 between 2 and 5: +-41 in four ticks is -25, 0, 25).
  const double raw = (hi - lo) / (max_ticks - 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const auto count = [&](double step) {
    return std::floor(hi / step + 1e-9) - std::ceil(lo / step - 1e-9) + 1;
  };
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0, 20.0}) {
    step = m * mag;
    if (count(step) <= max_ticks) break;
  }
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step)
    out.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  return out;
}

std::vector<std::size_t> ThinTicks(std::size_t count, double span_px, std::size_t max_chars,
                                   double font_px) {
  std::vector<std::size_t> out;
  if (count == 0) return out;
  const double spacing = count > 1 ? span_px / static_cast<double>(count - 1) : span_px;
  const double need = (static_cast<double>(max_chars) * kCharWidth + 1.0) * font_px;
  const std::size_t stride =
      spacing >= need || count == 1
          ? 1
          : static_cast<std::size_t>(std::ceil(need / std::max(spacing, 1e-9)));
  for (std::size_t i = 0; i < count; i += stride) out.push_back(i);
  return out;
}

namespace {

/// Whether the axis values are evenly spaced (a raster's pixels are).
bool Uniform(const std::vector<double>& v) {
  if (v.size() < 3) return true;
  const double step = (v.back() - v.front()) / static_cast<double>(v.size() - 1);
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (std::abs(v[i] - v[i - 1] - step) > 1e-6 * std::abs(step)) return false;
  }
  return true;
}

/// "#rrggbb" as three bytes.
void PushHex(std::vector<std::uint8_t>& px, const std::string& hex) {
  for (std::size_t i = 0; i < 3; ++i)
    px.push_back(static_cast<std::uint8_t>(std::stoi(hex.substr(1 + 2 * i, 2), nullptr, 16)));
}

/// A map too fine for one rect per cell: one pixel per cell in a PNG inside the SVG, stretched
/// over the plot area; uncertain cells are the margin's colour mixed half with grey.
void RasterCells(std::ostringstream& os, const OverlaySpec& sp, const Axis& x, const Axis& y,
                 double vmax) {
  const std::size_t nx = sp.wing_deg.size(), ny = sp.leg_deg.size();
  std::vector<std::uint8_t> px;
  px.reserve(nx * ny * 3);
  for (std::size_t r = 0; r < ny; ++r) {
    const std::size_t l = ny - 1 - r;  // image rows top to bottom: the largest leg amplitude first
    for (std::size_t w = 0; w < nx; ++w) {
      PushHex(px, sp.has_heat ? Diverging(sp.heat[l][w], vmax) : std::string("#ffffff"));
      if (!sp.uncertain.empty() && sp.uncertain[l][w]) {
        for (std::size_t c = px.size() - 3; c < px.size(); ++c)
          px[c] = static_cast<std::uint8_t>((px[c] + 0x80) / 2);
      }
    }
  }
  const double x0 = x.Px(x.lo), x1 = x.Px(x.hi), y0 = y.Px(y.hi), y1 = y.Px(y.lo);
  os << "<image class='raster' x='" << Num(x0) << "' y='" << Num(y0) << "' width='" << Num(x1 - x0)
     << "' height='" << Num(y1 - y0)
     << "' preserveAspectRatio='none' style='image-rendering:pixelated' "
        "href='data:image/png;base64,"
     << Base64(EncodePng(nx, ny, px)) << "'/>\n";
}

/// The map's cells: white, or the margin's diverging colour, with uncertain cells hatched.
void OverlayCells(std::ostringstream& os, const OverlaySpec& sp, const Axis& x, const Axis& y,
                  double vmax) {
  for (std::size_t l = 0; l < sp.leg_deg.size(); ++l) {
    for (std::size_t w = 0; w < sp.wing_deg.size(); ++w) {
      const double x0 = x.Px(x.Edge(w, false)), x1 = x.Px(x.Edge(w, true));
      const double y0 = y.Px(y.Edge(l, true)), y1 = y.Px(y.Edge(l, false));
      const double v = sp.has_heat ? sp.heat[l][w] : kNaN;
      os << "<rect class='cell' data-wing='" << Tick(sp.wing_deg[w]) << "' data-leg='"
         << Tick(sp.leg_deg[l]) << "' x='" << Num(x0) << "' y='" << Num(y0) << "' width='"
         << Num(x1 - x0) << "' height='" << Num(y1 - y0) << "' fill='"
         << (sp.has_heat ? Diverging(v, vmax) : std::string("white"))
         << "' stroke='#dddddd' stroke-width='0.4'><title>" << Tick(sp.wing_deg[w]) << " deg, "
         << Tick(sp.leg_deg[l]) << " deg"
         << (sp.has_heat
                 ? (std::isnan(v) ? std::string(": no margin") : ": margin " + Num(v * 1e3) + " mJ")
                 : std::string())
         << "</title></rect>\n";
      if (!sp.uncertain.empty() && sp.uncertain[l][w]) {
        os << "<rect class='uncertain' x='" << Num(x0) << "' y='" << Num(y0) << "' width='"
           << Num(x1 - x0) << "' height='" << Num(y1 - y0)
           << "' fill='url(#hatch)' fill-opacity='0.55'/>\n";
      }
    }
  }
}

/// Each marker set's outcomes, the sets side by side in each cell.
void OverlayMarkers(std::ostringstream& os, const OverlaySpec& sp, const Axis& x, const Axis& y,
                    double fs) {
  const double cell_w = std::abs(x.Px(x.Edge(0, true)) - x.Px(x.Edge(0, false)));
  const double cell_h = std::abs(y.Px(y.Edge(0, true)) - y.Px(y.Edge(0, false)));
  const double n_sets = static_cast<double>(std::max<std::size_t>(1, sp.markers.size()));
  const double r = std::min({0.35 * cell_w / n_sets, 0.28 * cell_h, 0.55 * fs});
  for (std::size_t s = 0; s < sp.markers.size(); ++s) {
    const MarkerSet& m = sp.markers[s];
    const double dx =
        (static_cast<double>(s) - 0.5 * static_cast<double>(sp.markers.size() - 1)) * 2.6 * r;
    for (std::size_t l = 0; l < m.map.leg_deg.size() && l < sp.leg_deg.size(); ++l) {
      for (std::size_t w = 0; w < m.map.wing_deg.size() && w < sp.wing_deg.size(); ++w) {
        const int o = m.map.at(l, w);
        const double cx = x.Px(sp.wing_deg[w]) + dx, cy = y.Px(sp.leg_deg[l]);
        if (o < 0) {
          os << "<text class='marker' x='" << Num(cx) << "' y='" << Num(cy + 0.35 * fs)
             << "' font-size='" << Num(fs) << "' text-anchor='middle'>?</text>\n";
        } else {
          MarkerShape(os, m.shape, cx, cy, r, o == 1, "marker");
          os << "\n";
        }
      }
    }
  }
}

/// Stroke width of the i-th of n boundary lines: the first widest, each later one narrower, so
/// that lines on the same cells stay visible as nested stripes instead of hiding each other.
double LineWidth(std::size_t i, std::size_t n, double fs) {
  const double widest = 0.5 * fs, narrowest = 0.16 * fs;
  return n <= 1
             ? 0.25 * fs
             : widest - (widest - narrowest) * static_cast<double>(i) / static_cast<double>(n - 1);
}

/// The boundary lines through the crossings of each row.
void OverlayLines(std::ostringstream& os, const std::vector<const BoundaryLine*>& lines,
                  const OverlaySpec& sp, const Axis& x, const Axis& y, double fs) {
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const BoundaryLine* b = lines[i];
    std::ostringstream pts;
    int n = 0;
    for (std::size_t l = 0; l < b->points.size() && l < sp.leg_deg.size(); ++l) {
      if (b->points[l].kind != "crossing") continue;
      pts << Num(x.Px(b->points[l].wing_deg)) << "," << Num(y.Px(sp.leg_deg[l])) << " ";
      ++n;
    }
    if (n == 1) {
      // A boundary on one row only: a vertical mark across that row, so that it shows.
      for (std::size_t l = 0; l < b->points.size() && l < sp.leg_deg.size(); ++l) {
        if (b->points[l].kind != "crossing") continue;
        const double px = x.Px(b->points[l].wing_deg);
        pts.str("");
        pts << Num(px) << "," << Num(y.Px(y.Edge(l, false))) << " " << Num(px) << ","
            << Num(y.Px(y.Edge(l, true)));
      }
    }
    os << "<polyline class='boundary' points='" << pts.str() << "' fill='none' stroke='"
       << b->colour << "' stroke-width='" << Num(LineWidth(i, lines.size(), fs)) << "'"
       << (b->dashed ? " stroke-dasharray='6,4'" : "") << "><title>" << Escape(b->label)
       << "</title></polyline>\n";
  }
}

/// The legend's word on a raster map: its markers are not drawn.
std::string RasterNote(const OverlaySpec& sp) {
  return std::to_string(sp.wing_deg.size() * sp.leg_deg.size()) +
         " cells, drawn as an image: no outcome markers (results.csv has them)";
}

/// Where the overlay's parts go: the plot, a colour bar to its right, the legend below it in as
/// many columns as fit. Both sit outside the axes.
struct OverlayLayout {
  std::vector<std::string> title;
  double W = 0, H = 0, fs = 0;
  double left = 0, right = 0, top = 0, bottom = 0;  ///< plot area
  double bar_x = 0;                                 ///< colour bar's left edge
  double legend_y = 0, column_w = 0;
  std::size_t columns = 1;
  double EntryX(std::size_t i) const { return left + static_cast<double>(i % columns) * column_w; }
  double EntryY(std::size_t i) const {
    return legend_y + static_cast<double>(i / columns) * 1.5 * fs;
  }
  OverlayLayout(const FigureStyle& st, const std::string& title_text, std::size_t y_tick_chars,
                std::size_t bar_tick_chars, bool colour_bar, std::size_t nx, std::size_t ny,
                std::size_t legend_chars, std::size_t legend_entries) {
    W = std::clamp(st.width_in, 1.0, 20.0) * kPxPerIn;
    fs = std::clamp(st.font_pt, 4.0, 24.0) * kPxPerPt;
    title =
        Wrap(title_text,
             static_cast<std::size_t>(std::max(10.0, (W - 2.0 * fs) / (kCharWidth * 1.1 * fs))));
    left = fs * (2.2 + kCharWidth * static_cast<double>(std::max<std::size_t>(y_tick_chars, 2)));
    top = (1.1 + 1.35 * static_cast<double>(title.size())) * fs;
    // The colour bar: the bar, its tick labels and its title turned along it.
    const double bar_w =
        colour_bar ? 1.2 * fs + 0.8 * fs +
                         kCharWidth * 0.9 * fs * static_cast<double>(bar_tick_chars) + 2.2 * fs
                   : 0.0;
    right = W - 1.2 * fs - bar_w;
    bar_x = right + 1.2 * fs;
    // Cells as near square as the width allows, the plot between 0.3 and 0.62 of the width tall.
    const double cell = (right - left) / static_cast<double>(std::max<std::size_t>(nx, 1));
    const double plot_h =
        std::clamp(cell * static_cast<double>(std::max<std::size_t>(ny, 1)), 0.3 * W, 0.62 * W);
    bottom = top + plot_h;
    legend_y = bottom + 4.0 * fs;
    column_w = static_cast<double>(legend_chars) * kCharWidth * fs + 3.0 * fs;
    columns = std::max<std::size_t>(
        1, std::min<std::size_t>(3, static_cast<std::size_t>((W - left) / column_w)));
    const double rows =
        std::ceil(static_cast<double>(legend_entries) / static_cast<double>(columns));
    H = legend_y + rows * 1.5 * fs + 0.5 * fs;
  }
};

/// The colour bar beside the plot: as tall as the plot, round ticks with their values, its title
/// (with the unit) turned along it.
void OverlayColourBar(std::ostringstream& os, const OverlayLayout& L, double vmax_display,
                      const std::string& label) {
  const double x = L.bar_x, y0 = L.top, h = L.bottom - L.top, bw = 1.2 * L.fs;
  const double lo = -vmax_display, hi = vmax_display;
  const int steps = 60;
  for (int i = 0; i < steps; ++i) {
    const double v = hi - (hi - lo) * (i + 0.5) / steps;
    os << "<rect x='" << Num(x) << "' y='" << Num(y0 + h * i / steps) << "' width='" << Num(bw)
       << "' height='" << Num(h / steps + 0.3) << "' fill='" << Diverging(v, vmax_display) << "'/>";
  }
  os << "\n<rect x='" << Num(x) << "' y='" << Num(y0) << "' width='" << Num(bw) << "' height='"
     << Num(h) << "' fill='none' stroke='black' stroke-width='0.5'/>\n";
  std::size_t widest = 1;
  const int max_ticks = std::max(3, static_cast<int>(h / (2.0 * L.fs)));
  for (double t : NiceTicks(lo, hi, max_ticks)) {
    const double py = y0 + (hi - t) / (hi - lo) * h;
    widest = std::max(widest, Tick(t).size());
    os << "<line x1='" << Num(x + bw) << "' y1='" << Num(py) << "' x2='" << Num(x + bw + 0.3 * L.fs)
       << "' y2='" << Num(py)
       << "' stroke='black' stroke-width='0.5'/><text class='colourbar-tick' x='"
       << Num(x + bw + 0.5 * L.fs) << "' y='" << Num(py + 0.32 * L.fs) << "' font-size='"
       << Num(0.9 * L.fs) << "'>" << Tick(t) << "</text>";
  }
  const double lx = x + bw + 0.8 * L.fs + kCharWidth * 0.9 * L.fs * static_cast<double>(widest) +
                    1.0 * L.fs,
               ly = y0 + 0.5 * h;
  os << "\n<text class='colourbar-label' x='" << Num(lx) << "' y='" << Num(ly) << "' font-size='"
     << Num(0.9 * L.fs) << "' text-anchor='middle' transform='rotate(90 " << Num(lx) << " "
     << Num(ly) << ")'>" << Escape(label) << "</text>\n";
}

/// The legend below the plot: one entry per marker set (its shape), one saying what filled and
/// open mean, one per drawn line, and the hatch.
void OverlayLegend(std::ostringstream& os, const OverlaySpec& sp,
                   const std::vector<const BoundaryLine*>& lines, const OverlayLayout& L,
                   bool any_uncertain, bool raster) {
  std::size_t item = 0;
  const auto entry = [&](const std::string& text) {
    os << "<text class='legend' x='" << Num(L.EntryX(item) + 2.2 * L.fs) << "' y='"
       << Num(L.EntryY(item) + 0.35 * L.fs) << "' font-size='" << Num(L.fs) << "'>" << Escape(text)
       << "</text>\n";
    ++item;
  };
  if (raster && !sp.markers.empty()) entry(RasterNote(sp));
  for (const MarkerSet& m : raster ? std::vector<MarkerSet>{} : sp.markers) {
    MarkerShape(os, m.shape, L.EntryX(item) + 0.8 * L.fs, L.EntryY(item), 0.45 * L.fs, true,
                "legend-marker");
    entry(m.label);
  }
  if (!raster && !sp.markers.empty()) {
    MarkerShape(os, "circle", L.EntryX(item) + 0.3 * L.fs, L.EntryY(item), 0.4 * L.fs, true,
                "legend-marker");
    MarkerShape(os, "circle", L.EntryX(item) + 1.3 * L.fs, L.EntryY(item), 0.4 * L.fs, false,
                "legend-marker");
    entry("filled: success, open: failure");
  }
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const BoundaryLine* b = lines[i];
    const double ex = L.EntryX(item), ey = L.EntryY(item);
    os << "<line x1='" << Num(ex) << "' y1='" << Num(ey) << "' x2='" << Num(ex + 1.7 * L.fs)
       << "' y2='" << Num(ey) << "' stroke='" << b->colour << "' stroke-width='"
       << Num(LineWidth(i, lines.size(), L.fs)) << "'"
       << (b->dashed ? " stroke-dasharray='6,4'" : "") << "/>";
    entry(b->label);
  }
  if (any_uncertain) {
    const double ex = L.EntryX(item), ey = L.EntryY(item);
    os << "<rect x='" << Num(ex) << "' y='" << Num(ey - 0.5 * L.fs) << "' width='"
       << Num(1.7 * L.fs) << "' height='" << Num(L.fs) << "' fill='"
       << (raster ? "#bfbfbf" : "url(#hatch)") << "' stroke='#555555' stroke-width='0.5'/>";
    entry(sp.uncertain_label + (raster ? " (greyed)" : ""));
  }
}

}  // namespace

std::string OverlaySvg(const OverlaySpec& sp, const FigureStyle& style) {
  const bool raster = sp.wing_deg.size() * sp.leg_deg.size() > kVectorCellCap &&
                      Uniform(sp.wing_deg) && Uniform(sp.leg_deg);
  // Legend entries (what is drawn, and nothing else).
  std::vector<std::string> legend;
  if (!raster) {
    for (const MarkerSet& m : sp.markers) legend.push_back(m.label);
    if (!sp.markers.empty()) legend.push_back("filled: success, open: failure");
  } else if (!sp.markers.empty()) {
    legend.push_back(RasterNote(sp));
  }
  std::vector<const BoundaryLine*> lines;
  for (const BoundaryLine& b : sp.lines) {
    if (Drawable(b)) {
      lines.push_back(&b);
      legend.push_back(b.label);
    }
  }
  bool any_uncertain = false;
  for (const auto& row : sp.uncertain) {
    for (bool u : row) any_uncertain = any_uncertain || u;
  }
  if (any_uncertain) legend.push_back(sp.uncertain_label + (raster ? " (greyed)" : ""));
  double vmax = 0;
  if (sp.has_heat) {
    for (const auto& row : sp.heat) {
      for (double v : row) {
        if (!std::isnan(v)) vmax = std::max(vmax, std::abs(v));
      }
    }
  }
  if (vmax <= 0) vmax = 1e-3;
  const OverlayLayout L(style, sp.title, MaxChars(Labels(sp.leg_deg)),
                        Tick(-std::floor(vmax * 1e3)).size() + 1, sp.has_heat, sp.wing_deg.size(),
                        sp.leg_deg.size(), MaxChars(legend), legend.size());
  std::ostringstream os;
  os << Header(L.W, L.H, L.fs, L.title);
  os << "<defs><pattern id='hatch' width='6' height='6' patternUnits='userSpaceOnUse' "
        "patternTransform='rotate(45)'>"
        "<line x1='0' y1='0' x2='0' y2='6' stroke='#555555' "
        "stroke-width='1.2'/></pattern></defs>\n";
  const Axis x(sp.wing_deg, L.left, L.right), y(sp.leg_deg, L.bottom, L.top);
  if (raster) {
    RasterCells(os, sp, x, y, vmax);
    OverlayLines(os, lines, sp, x, y, L.fs);
  } else {
    OverlayCells(os, sp, x, y, vmax);
    OverlayLines(os, lines, sp, x, y, L.fs);
    OverlayMarkers(os, sp, x, y, L.fs);
  }
  Axes(os, Frame{L.left, L.right, L.top, L.bottom, L.fs}, x, y, "wing opening amplitude (deg)",
       "leg oscillation amplitude (deg)");
  if (sp.has_heat) OverlayColourBar(os, L, vmax * 1e3, sp.heat_label);
  OverlayLegend(os, sp, lines, L, any_uncertain, raster);
  os << "</svg>\n";
  return os.str();
}

std::string OutcomeGridSvg(const std::string& title, const std::string& x_label,
                           const std::vector<double>& xv, const std::string& y_label,
                           const std::vector<double>& yv,
                           const std::vector<std::vector<int>>& outcome, const FigureStyle& style) {
  const Layout L(style, title, MaxChars(Labels(yv)), 8, 2, false);
  std::ostringstream os;
  os << Header(L);
  const Axis x(xv, L.left, L.right), y(yv, L.bottom, L.top);
  for (std::size_t l = 0; l < yv.size(); ++l) {
    for (std::size_t i = 0; i < xv.size(); ++i) {
      const double x0 = x.Px(x.Edge(i, false)), x1 = x.Px(x.Edge(i, true));
      const double y0 = y.Px(y.Edge(l, true)), y1 = y.Px(y.Edge(l, false));
      const int o = outcome[l][i];
      os << "<rect class='cell' x='" << Num(x0) << "' y='" << Num(y0) << "' width='" << Num(x1 - x0)
         << "' height='" << Num(y1 - y0) << "' fill='"
         << (o == 1   ? "white"
             : o == 0 ? "black"
                      : "#bbbbbb")
         << "' stroke='#888888' stroke-width='0.3'/>\n";
    }
  }
  Axes(os, L, x, y, x_label, y_label);
  const double lx = L.legend_x, ly = L.legend_y;
  os << "<rect x='" << Num(lx) << "' y='" << Num(ly) << "' width='" << Num(L.fs) << "' height='"
     << Num(L.fs) << "' fill='white' stroke='black'/><text class='legend' x='"
     << Num(lx + 1.5 * L.fs) << "' y='" << Num(ly + 0.85 * L.fs) << "' font-size='" << Num(L.fs)
     << "'>success</text>\n";
  os << "<rect x='" << Num(lx) << "' y='" << Num(ly + 1.5 * L.fs) << "' width='" << Num(L.fs)
     << "' height='" << Num(L.fs) << "' fill='black'/><text class='legend' x='"
     << Num(lx + 1.5 * L.fs) << "' y='" << Num(ly + 2.35 * L.fs) << "' font-size='" << Num(L.fs)
     << "'>failure</text>\n";
  os << "</svg>\n";
  return os.str();
}

std::string HeatmapSvg(const std::string& title, const std::string& x_label,
                       const std::vector<double>& xv, const std::string& y_label,
                       const std::vector<double>& yv,
                       const std::vector<std::vector<double>>& values, const std::string& unit,
                       double scale, bool signed_scale, const FigureStyle& style) {
  const Layout L(style, title, MaxChars(Labels(yv)), std::max<std::size_t>(unit.size(), 8), 0,
                 true);
  std::ostringstream os;
  os << Header(L);
  const Axis x(xv, L.left, L.right), y(yv, L.bottom, L.top);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, amax = 0;
  for (const auto& row : values) {
    for (double v : row) {
      if (std::isnan(v)) continue;
      lo = std::min(lo, v * scale);
      hi = std::max(hi, v * scale);
      amax = std::max(amax, std::abs(v * scale));
    }
  }
  if (!(hi >= lo)) lo = hi = 0;
  if (amax <= 0) amax = 1;
  if (!(hi > lo)) hi = lo + 1;
  const double span = hi - lo;
  const auto colour = [&](double v) {
    if (std::isnan(v)) return std::string("#bbbbbb");
    return signed_scale ? Diverging(v, amax) : Sequential((v - lo) / span);
  };
  for (std::size_t l = 0; l < yv.size(); ++l) {
    for (std::size_t i = 0; i < xv.size(); ++i) {
      const double x0 = x.Px(x.Edge(i, false)), x1 = x.Px(x.Edge(i, true));
      const double y0 = y.Px(y.Edge(l, true)), y1 = y.Px(y.Edge(l, false));
      const double v = values[l][i] * scale;
      os << "<rect class='cell' x='" << Num(x0) << "' y='" << Num(y0) << "' width='" << Num(x1 - x0)
         << "' height='" << Num(y1 - y0) << "' fill='" << colour(v) << "'><title>"
         << Escape(std::isnan(v) ? std::string("no data") : Num(v) + " " + unit)
         << "</title></rect>\n";
    }
  }
  Axes(os, L, x, y, x_label, y_label);
  if (signed_scale)
    ColourBar(os, L, L.legend_x, L.legend_y, -amax, amax, unit, colour);
  else
    ColourBar(os, L, L.legend_x, L.legend_y, lo, hi, unit, colour);
  os << "</svg>\n";
  return os.str();
}

namespace {

/// The range of the curves' points, their uncertainty bars and the dots (infinite when empty).
void DataRange(const std::vector<Curve>& curves, const std::vector<Dot>& dots, double& x_lo,
               double& x_hi, double& y_lo, double& y_hi) {
  x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  const auto take = [&](double px, double py) {
    if (!std::isfinite(px) || !std::isfinite(py)) return;
    x_lo = std::min(x_lo, px), x_hi = std::max(x_hi, px), y_lo = std::min(y_lo, py),
    y_hi = std::max(y_hi, py);
  };
  for (const Curve& c : curves) {
    for (std::size_t i = 0; i < c.points.size(); ++i) {
      const auto [px, py] = c.points[i];
      take(px, py);
      if (i < c.error.size() && std::isfinite(c.error[i]))
        take(px, py - c.error[i]), take(px, py + c.error[i]);
    }
  }
  for (const Dot& d : dots) take(d.x, d.y);
}

/// A curve's uncertainty bars, with caps, at the figure's mapping (x_of, y_of) and font size fs.
template <class MapX, class MapY>
void ErrorBars(std::ostringstream& os, const Curve& c, const MapX& x_of, const MapY& y_of,
               double fs) {
  for (std::size_t i = 0; i < c.points.size() && i < c.error.size(); ++i) {
    const auto [px, py] = c.points[i];
    const double e = c.error[i], eh = i < c.error_hi.size() ? c.error_hi[i] : e;
    if (!std::isfinite(px) || !std::isfinite(py) || !std::isfinite(e) || !std::isfinite(eh))
      continue;
    const double x = x_of(px), cap = 0.3 * fs;
    os << "<path class='errorbar' d='M" << Num(x) << "," << Num(y_of(py - e)) << " V"
       << Num(y_of(py + eh)) << " M" << Num(x - cap) << "," << Num(y_of(py - e)) << " H"
       << Num(x + cap) << " M" << Num(x - cap) << "," << Num(y_of(py + eh)) << " H" << Num(x + cap)
       << "' stroke='" << c.colour << "' stroke-width='" << Num(0.1 * fs) << "' fill='none'/>\n";
  }
}

/// A curve's legend entry at (lx, ly): its line (a dot for measurements) and its label.
void CurveLegend(std::ostringstream& os, const Curve& c, double lx, double ly, double fs) {
  if (c.points_only)
    os << "<circle cx='" << Num(lx + 0.7 * fs) << "' cy='" << Num(ly) << "' r='" << Num(0.35 * fs)
       << "' fill='" << c.colour << "'/>";
  else
    os << "<line x1='" << Num(lx) << "' y1='" << Num(ly) << "' x2='" << Num(lx + 1.5 * fs)
       << "' y2='" << Num(ly) << "' stroke='" << c.colour << "' stroke-width='" << Num(0.2 * fs)
       << "'" << (c.dashed ? " stroke-dasharray='6,4'" : "") << "/>";
  os << "<text class='legend' x='" << Num(lx + 2.0 * fs) << "' y='" << Num(ly + 0.35 * fs)
     << "' font-size='" << Num(fs) << "'>" << Escape(c.label) << "</text>\n";
}

}  // namespace

std::string CurvesSvg(const std::string& title, const std::string& x_label,
                      const std::string& y_label, const std::vector<Curve>& curves,
                      const std::vector<Dot>& dots, double y_min, double y_max,
                      const FigureStyle& style) {
  std::vector<std::string> legend;
  for (const Curve& c : curves) {
    if (!c.label.empty()) legend.push_back(c.label);
  }
  for (const Dot& d : dots) legend.push_back(d.label);
  double x_lo, x_hi, y_lo, y_hi;
  DataRange(curves, dots, x_lo, x_hi, y_lo, y_hi);
  if (!(x_hi > x_lo)) x_lo -= 1, x_hi += 1;
  if (!(y_hi > y_lo)) y_lo -= 1, y_hi += 1;
  const double pad = 0.05 * (y_hi - y_lo);
  y_lo -= pad, y_hi += pad;
  if (!std::isnan(y_min)) y_lo = y_min;
  if (!std::isnan(y_max)) y_hi = y_max;
  const std::vector<double> yt = NiceTicks(y_lo, y_hi, 6), xt = NiceTicks(x_lo, x_hi, 8);
  const Layout L(style, title, MaxChars(Labels(yt)), MaxChars(legend), legend.size(), false);
  std::ostringstream os;
  os << Header(L);
  const double X0 = L.left, X1 = L.right, Y0 = L.bottom, Y1 = L.top;
  const auto PX = [&](double v) { return X0 + (v - x_lo) / (x_hi - x_lo) * (X1 - X0); };
  const auto PY = [&](double v) {
    return Y0 + (std::clamp(v, y_lo, y_hi) - y_lo) / (y_hi - y_lo) * (Y1 - Y0);
  };
  os << "<rect x='" << Num(X0) << "' y='" << Num(Y1) << "' width='" << Num(X1 - X0) << "' height='"
     << Num(Y0 - Y1) << "' fill='none' stroke='black'/>\n";
  const auto xl = Labels(xt);
  for (std::size_t i : ThinTicks(xt.size(), X1 - X0, MaxChars(xl), L.fs)) {
    os << "<text class='xtick' x='" << Num(PX(xt[i])) << "' y='" << Num(Y0 + 1.4 * L.fs)
       << "' font-size='" << Num(L.fs) << "' text-anchor='middle'>" << xl[i] << "</text>";
  }
  for (double t : yt) {
    os << "<text class='ytick' x='" << Num(X0 - 0.6 * L.fs) << "' y='" << Num(PY(t) + 0.35 * L.fs)
       << "' font-size='" << Num(L.fs) << "' text-anchor='end'>" << Tick(t) << "</text>";
  }
  os << "\n<text x='" << Num(0.5 * (X0 + X1)) << "' y='" << Num(Y0 + 2.7 * L.fs) << "' font-size='"
     << Num(L.fs) << "' text-anchor='middle'>" << Escape(x_label) << "</text>\n<text x='"
     << Num(0.9 * L.fs) << "' y='" << Num(0.5 * (Y0 + Y1)) << "' font-size='" << Num(L.fs)
     << "' text-anchor='middle' transform='rotate(-90 " << Num(0.9 * L.fs) << " "
     << Num(0.5 * (Y0 + Y1)) << ")'>" << Escape(y_label) << "</text>\n";
  double ly = L.legend_y;
  const double lx = L.legend_x;
  for (const Curve& c : curves) {
    std::ostringstream pts;
    for (const auto& [px, py] : c.points) {
      if (!std::isfinite(px) || !std::isfinite(py)) continue;
      pts << Num(PX(px)) << "," << Num(PY(py)) << " ";
      if (c.points_only)
        os << "<circle class='point' cx='" << Num(PX(px)) << "' cy='" << Num(PY(py)) << "' r='"
           << Num(0.35 * L.fs) << "' fill='" << c.colour << "'/>\n";
    }
    if (!c.points_only)
      os << "<polyline class='curve' points='" << pts.str() << "' fill='none' stroke='" << c.colour
         << "' stroke-width='" << Num(0.18 * L.fs) << "'"
         << (c.dashed ? " stroke-dasharray='6,4'" : "") << "/>\n";
    ErrorBars(os, c, PX, PY, L.fs);
    if (c.label.empty()) continue;  // a second line of a labelled pair (an interval's other end)
    CurveLegend(os, c, lx, ly, L.fs);
    ly += 1.5 * L.fs;
  }
  for (const Dot& d : dots) {
    os << "<circle class='dot' cx='" << Num(PX(d.x)) << "' cy='" << Num(PY(d.y)) << "' r='"
       << Num(0.4 * L.fs) << "' fill='" << d.colour << "' stroke='black'/>\n";
    os << "<circle cx='" << Num(lx + 0.7 * L.fs) << "' cy='" << Num(ly) << "' r='"
       << Num(0.4 * L.fs) << "' fill='" << d.colour << "' stroke='black'/><text class='legend' x='"
       << Num(lx + 2.0 * L.fs) << "' y='" << Num(ly + 0.35 * L.fs) << "' font-size='" << Num(L.fs)
       << "'>" << Escape(d.label) << "</text>\n";
    ly += 1.5 * L.fs;
  }
  os << "</svg>\n";
  return os.str();
}

}  // namespace selfright::compare
