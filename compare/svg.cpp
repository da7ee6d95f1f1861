// SVG overlays: heatmap, markers, boundary polylines, axes, legend.
#include "svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace selfright::compare {

namespace {

constexpr double kW = 760, kH = 520, kLeft = 80, kRight = 240, kTop = 50, kBottom = 60;

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

std::string Tick(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

std::string Escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else o += c;
  }
  return o;
}

/// Diverging colour: blue (negative) - white (0) - red (positive), |v| / vmax clamped to 1.
std::string Diverging(double v, double vmax) {
  if (std::isnan(v)) return "#bbbbbb";
  const double t = std::clamp(v / vmax, -1.0, 1.0);
  const auto mix = [](double a, double b, double u) { return static_cast<int>(std::lround(a + (b - a) * u)); };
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

/// Cell geometry of a regular-ish grid: centres at the axis values, edges halfway between.
struct Axis {
  std::vector<double> v;
  double lo, hi;  // outer edges (data units)
  double px0, px1;
  explicit Axis(std::vector<double> values, double p0, double p1) : v(std::move(values)), px0(p0), px1(p1) {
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

void Axes(std::ostringstream& os, const Axis& x, const Axis& y, const std::string& xl, const std::string& yl) {
  os << "<rect x='" << Num(kLeft) << "' y='" << Num(kTop) << "' width='" << Num(kW - kLeft - kRight) << "' height='"
     << Num(kH - kTop - kBottom) << "' fill='none' stroke='black'/>\n";
  for (double t : x.v) {
    os << "<line x1='" << Num(x.Px(t)) << "' y1='" << Num(kH - kBottom) << "' x2='" << Num(x.Px(t)) << "' y2='"
       << Num(kH - kBottom + 5) << "' stroke='black'/>";
    os << "<text x='" << Num(x.Px(t)) << "' y='" << Num(kH - kBottom + 18) << "' font-size='11' text-anchor='middle'>"
       << Tick(t) << "</text>\n";
  }
  for (double t : y.v) {
    os << "<line x1='" << Num(kLeft - 5) << "' y1='" << Num(y.Px(t)) << "' x2='" << Num(kLeft) << "' y2='" << Num(y.Px(t))
       << "' stroke='black'/>";
    os << "<text x='" << Num(kLeft - 8) << "' y='" << Num(y.Px(t) + 4) << "' font-size='11' text-anchor='end'>" << Tick(t)
       << "</text>\n";
  }
  os << "<text x='" << Num(0.5 * (kLeft + kW - kRight)) << "' y='" << Num(kH - 15)
     << "' font-size='13' text-anchor='middle'>" << Escape(xl) << "</text>\n";
  os << "<text x='20' y='" << Num(0.5 * (kTop + kH - kBottom)) << "' font-size='13' text-anchor='middle' transform='rotate(-90 20 "
     << Num(0.5 * (kTop + kH - kBottom)) << ")'>" << Escape(yl) << "</text>\n";
}

std::string Header(const std::string& title) {
  std::ostringstream os;
  os << "<?xml version='1.0' encoding='UTF-8'?>\n<svg xmlns='http://www.w3.org/2000/svg' width='" << kW << "' height='" << kH
     << "' viewBox='0 0 " << kW << " " << kH << "' font-family='DejaVu Sans, sans-serif'>\n";
  os << "<rect width='100%' height='100%' fill='white'/>\n";
  os << "<text x='" << Num(0.5 * kW) << "' y='28' font-size='15' text-anchor='middle'>" << Escape(title) << "</text>\n";
  return os.str();
}

}  // namespace

std::string OverlaySvg(const std::string& title, const OutcomeMap& heat, const OutcomeMap& markers,
                       const std::string& marker_label, const std::vector<BoundaryLine>& lines) {
  std::ostringstream os;
  os << Header(title);
  // y axis: leg amplitude upward (larger values on top).
  const Axis x(heat.wing_deg, kLeft, kW - kRight), y(heat.leg_deg, kH - kBottom, kTop);
  double vmax = 0;
  for (const auto& row : heat.margin) {
    for (double v : row) {
      if (!std::isnan(v)) vmax = std::max(vmax, std::abs(v));
    }
  }
  if (vmax <= 0) vmax = 1e-3;
  for (std::size_t l = 0; l < heat.leg_deg.size(); ++l) {
    for (std::size_t w = 0; w < heat.wing_deg.size(); ++w) {
      const double x0 = x.Px(x.Edge(w, false)), x1 = x.Px(x.Edge(w, true));
      const double y0 = y.Px(y.Edge(l, true)), y1 = y.Px(y.Edge(l, false));
      os << "<rect class='cell' x='" << Num(x0) << "' y='" << Num(y0) << "' width='" << Num(x1 - x0) << "' height='"
         << Num(y1 - y0) << "' fill='" << Diverging(heat.margin[l][w], vmax) << "'><title>margin "
         << Num(heat.margin[l][w] * 1e3) << " mJ</title></rect>\n";
    }
  }
  for (std::size_t l = 0; l < markers.leg_deg.size() && l < heat.leg_deg.size(); ++l) {
    for (std::size_t w = 0; w < markers.wing_deg.size() && w < heat.wing_deg.size(); ++w) {
      const int o = markers.at(l, w);
      const double cx = x.Px(heat.wing_deg[w]), cy = y.Px(heat.leg_deg[l]);
      if (o < 0) {
        os << "<text class='marker' x='" << Num(cx) << "' y='" << Num(cy + 4) << "' font-size='12' text-anchor='middle'>?</text>\n";
      } else {
        os << "<circle class='marker' cx='" << Num(cx) << "' cy='" << Num(cy) << "' r='6' stroke='black' stroke-width='1.5' fill='"
           << (o == 1 ? "black" : "none") << "'/>\n";
      }
    }
  }
  for (const BoundaryLine& b : lines) {
    std::ostringstream pts;
    int n = 0;
    for (std::size_t l = 0; l < b.points.size() && l < heat.leg_deg.size(); ++l) {
      if (b.points[l].kind != "crossing") continue;
      pts << Num(x.Px(b.points[l].wing_deg)) << "," << Num(y.Px(heat.leg_deg[l])) << " ";
      ++n;
    }
    if (n == 0) continue;
    os << "<polyline class='boundary' points='" << pts.str() << "' fill='none' stroke='" << b.colour
       << "' stroke-width='2.5'" << (b.dashed ? " stroke-dasharray='6,4'" : "") << "/>\n";
  }
  Axes(os, x, y, "wing opening amplitude (deg)", "leg oscillation amplitude (deg)");
  // Legend: colour bar and entries.
  const double lx = kW - kRight + 20;
  os << "<text x='" << Num(lx) << "' y='" << Num(kTop + 10) << "' font-size='12'>E_cum - E_barrier (mJ)</text>\n";
  for (int i = 0; i <= 10; ++i) {
    const double v = vmax * (1.0 - 0.2 * i);
    os << "<rect x='" << Num(lx) << "' y='" << Num(kTop + 20 + 12 * i) << "' width='18' height='12' fill='" << Diverging(v, vmax)
       << "'/>";
    if (i % 5 == 0) {
      os << "<text x='" << Num(lx + 24) << "' y='" << Num(kTop + 30 + 12 * i) << "' font-size='11'>" << Num(v * 1e3)
         << "</text>";
    }
    os << "\n";
  }
  double ly = kTop + 170;
  os << "<circle cx='" << Num(lx + 9) << "' cy='" << Num(ly) << "' r='6' fill='black'/><text x='" << Num(lx + 22) << "' y='"
     << Num(ly + 4) << "' font-size='11'>" << Escape(marker_label) << ": success</text>\n";
  ly += 20;
  os << "<circle cx='" << Num(lx + 9) << "' cy='" << Num(ly) << "' r='6' fill='none' stroke='black' stroke-width='1.5'/><text x='"
     << Num(lx + 22) << "' y='" << Num(ly + 4) << "' font-size='11'>" << Escape(marker_label) << ": failure</text>\n";
  for (const BoundaryLine& b : lines) {
    ly += 20;
    os << "<line x1='" << Num(lx) << "' y1='" << Num(ly) << "' x2='" << Num(lx + 18) << "' y2='" << Num(ly) << "' stroke='"
       << b.colour << "' stroke-width='2.5'" << (b.dashed ? " stroke-dasharray='6,4'" : "") << "/><text x='" << Num(lx + 22)
       << "' y='" << Num(ly + 4) << "' font-size='11'>" << Escape(b.label) << "</text>\n";
  }
  os << "</svg>\n";
  return os.str();
}

std::string OutcomeGridSvg(const std::string& title, const std::string& x_label, const std::vector<double>& xv,
                           const std::string& y_label, const std::vector<double>& yv,
                           const std::vector<std::vector<int>>& outcome) {
  std::ostringstream os;
  os << Header(title);
  const Axis x(xv, kLeft, kW - kRight), y(yv, kH - kBottom, kTop);
  for (std::size_t l = 0; l < yv.size(); ++l) {
    for (std::size_t i = 0; i < xv.size(); ++i) {
      const double x0 = x.Px(x.Edge(i, false)), x1 = x.Px(x.Edge(i, true));
      const double y0 = y.Px(y.Edge(l, true)), y1 = y.Px(y.Edge(l, false));
      const int o = outcome[l][i];
      os << "<rect class='cell' x='" << Num(x0) << "' y='" << Num(y0) << "' width='" << Num(x1 - x0) << "' height='"
         << Num(y1 - y0) << "' fill='" << (o == 1 ? "white" : o == 0 ? "black" : "#bbbbbb") << "' stroke='#888888' stroke-width='0.3'/>\n";
    }
  }
  Axes(os, x, y, x_label, y_label);
  const double lx = kW - kRight + 20;
  os << "<rect x='" << Num(lx) << "' y='" << Num(kTop + 10) << "' width='14' height='14' fill='white' stroke='black'/><text x='"
     << Num(lx + 20) << "' y='" << Num(kTop + 21) << "' font-size='11'>success</text>\n";
  os << "<rect x='" << Num(lx) << "' y='" << Num(kTop + 30) << "' width='14' height='14' fill='black'/><text x='" << Num(lx + 20)
     << "' y='" << Num(kTop + 41) << "' font-size='11'>failure</text>\n";
  os << "</svg>\n";
  return os.str();
}

namespace {

/// Sequential colour: white (t = 0) to dark red (t = 1).
std::string Sequential(double t) {
  if (std::isnan(t)) return "#bbbbbb";
  t = std::clamp(t, 0.0, 1.0);
  const auto mix = [](double a, double b, double u) { return static_cast<int>(std::lround(a + (b - a) * u)); };
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", mix(255, 140, t), mix(255, 20, t), mix(255, 30, t));
  return buf;
}

}  // namespace

std::string HeatmapSvg(const std::string& title, const std::string& x_label, const std::vector<double>& xv,
                       const std::string& y_label, const std::vector<double>& yv,
                       const std::vector<std::vector<double>>& values, const std::string& unit, double scale,
                       bool signed_scale) {
  std::ostringstream os;
  os << Header(title);
  const Axis x(xv, kLeft, kW - kRight), y(yv, kH - kBottom, kTop);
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
  const double span = hi > lo ? hi - lo : 1.0;
  const auto colour = [&](double v) {
    if (std::isnan(v)) return std::string("#bbbbbb");
    return signed_scale ? Diverging(v, amax) : Sequential((v - lo) / span);
  };
  for (std::size_t l = 0; l < yv.size(); ++l) {
    for (std::size_t i = 0; i < xv.size(); ++i) {
      const double x0 = x.Px(x.Edge(i, false)), x1 = x.Px(x.Edge(i, true));
      const double y0 = y.Px(y.Edge(l, true)), y1 = y.Px(y.Edge(l, false));
      const double v = values[l][i] * scale;
      os << "<rect class='cell' x='" << Num(x0) << "' y='" << Num(y0) << "' width='" << Num(x1 - x0) << "' height='"
         << Num(y1 - y0) << "' fill='" << colour(v) << "'><title>" << Escape(std::isnan(v) ? std::string("no data") : Num(v) + " " + unit)
         << "</title></rect>\n";
    }
  }
  Axes(os, x, y, x_label, y_label);
  const double lx = kW - kRight + 20;
  os << "<text x='" << Num(lx) << "' y='" << Num(kTop + 10) << "' font-size='12'>" << Escape(unit) << "</text>\n";
  for (int i = 0; i <= 10; ++i) {
    const double v = signed_scale ? amax * (1.0 - 0.2 * i) : hi - span * 0.1 * i;
    os << "<rect x='" << Num(lx) << "' y='" << Num(kTop + 20 + 12 * i) << "' width='18' height='12' fill='" << colour(v) << "'/>";
    if (i % 5 == 0) os << "<text x='" << Num(lx + 24) << "' y='" << Num(kTop + 30 + 12 * i) << "' font-size='11'>" << Num(v) << "</text>";
    os << "\n";
  }
  os << "</svg>\n";
  return os.str();
}

std::string CurvesSvg(const std::string& title, const std::string& x_label, const std::string& y_label,
                      const std::vector<Curve>& curves, const std::vector<Dot>& dots, double y_min, double y_max) {
  std::ostringstream os;
  os << Header(title);
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  const auto take = [&](double px, double py) {
    if (!std::isfinite(px) || !std::isfinite(py)) return;
    x_lo = std::min(x_lo, px), x_hi = std::max(x_hi, px), y_lo = std::min(y_lo, py), y_hi = std::max(y_hi, py);
  };
  for (const Curve& c : curves) {
    for (const auto& [px, py] : c.points) take(px, py);
  }
  for (const Dot& d : dots) take(d.x, d.y);
  if (!(x_hi > x_lo)) x_lo -= 1, x_hi += 1;
  if (!(y_hi > y_lo)) y_lo -= 1, y_hi += 1;
  const double pad = 0.05 * (y_hi - y_lo);
  y_lo -= pad, y_hi += pad;
  if (!std::isnan(y_min)) y_lo = y_min;
  if (!std::isnan(y_max)) y_hi = y_max;
  const double X0 = kLeft, X1 = kW - kRight, Y0 = kH - kBottom, Y1 = kTop;
  const auto PX = [&](double v) { return X0 + (v - x_lo) / (x_hi - x_lo) * (X1 - X0); };
  const auto PY = [&](double v) { return Y0 + (std::clamp(v, y_lo, y_hi) - y_lo) / (y_hi - y_lo) * (Y1 - Y0); };
  os << "<rect x='" << Num(X0) << "' y='" << Num(Y1) << "' width='" << Num(X1 - X0) << "' height='" << Num(Y0 - Y1)
     << "' fill='none' stroke='black'/>\n";
  for (int i = 0; i <= 5; ++i) {
    const double tx = x_lo + (x_hi - x_lo) * i / 5.0, ty = y_lo + (y_hi - y_lo) * i / 5.0;
    os << "<text x='" << Num(PX(tx)) << "' y='" << Num(Y0 + 18) << "' font-size='11' text-anchor='middle'>" << Tick(std::round(tx * 100) / 100)
       << "</text><text x='" << Num(X0 - 8) << "' y='" << Num(PY(ty) + 4) << "' font-size='11' text-anchor='end'>"
       << Tick(std::round(ty * 100) / 100) << "</text>\n";
  }
  os << "<text x='" << Num(0.5 * (X0 + X1)) << "' y='" << Num(kH - 15) << "' font-size='13' text-anchor='middle'>" << Escape(x_label)
     << "</text>\n<text x='20' y='" << Num(0.5 * (Y0 + Y1)) << "' font-size='13' text-anchor='middle' transform='rotate(-90 20 "
     << Num(0.5 * (Y0 + Y1)) << ")'>" << Escape(y_label) << "</text>\n";
  double ly = kTop + 10;
  const double lx = kW - kRight + 20;
  for (const Curve& c : curves) {
    std::ostringstream pts;
    for (const auto& [px, py] : c.points) {
      if (std::isfinite(px) && std::isfinite(py)) pts << Num(PX(px)) << "," << Num(PY(py)) << " ";
    }
    os << "<polyline class='curve' points='" << pts.str() << "' fill='none' stroke='" << c.colour << "' stroke-width='1.8'"
       << (c.dashed ? " stroke-dasharray='6,4'" : "") << "/>\n";
    os << "<line x1='" << Num(lx) << "' y1='" << Num(ly) << "' x2='" << Num(lx + 18) << "' y2='" << Num(ly) << "' stroke='" << c.colour
       << "' stroke-width='2'" << (c.dashed ? " stroke-dasharray='6,4'" : "") << "/><text x='" << Num(lx + 22) << "' y='"
       << Num(ly + 4) << "' font-size='10'>" << Escape(c.label) << "</text>\n";
    ly += 16;
  }
  for (const Dot& d : dots) {
    os << "<circle class='dot' cx='" << Num(PX(d.x)) << "' cy='" << Num(PY(d.y)) << "' r='4.5' fill='" << d.colour
       << "' stroke='black'/>\n";
    os << "<circle cx='" << Num(lx + 9) << "' cy='" << Num(ly) << "' r='4.5' fill='" << d.colour << "' stroke='black'/><text x='"
       << Num(lx + 22) << "' y='" << Num(ly + 4) << "' font-size='10'>" << Escape(d.label) << "</text>\n";
    ly += 16;
  }
  os << "</svg>\n";
  return os.str();
}

}  // namespace selfright::compare
