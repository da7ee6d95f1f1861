// Boundaries of success maps and agreement statistics.
#include "agreement.h"

namespace selfright::compare {

std::vector<BoundaryPoint> OutcomeBoundary(const OutcomeMap& m) {
  std::vector<BoundaryPoint> out(m.leg_deg.size());
  const std::size_t nw = m.wing_deg.size();
  for (std::size_t l = 0; l < m.leg_deg.size(); ++l) {
    long last_fail = -1;
    std::size_t valid = 0, succ = 0;
    for (std::size_t w = 0; w < nw; ++w) {
      if (m.at(l, w) < 0) continue;
      ++valid;
      if (m.at(l, w) == 0)
        last_fail = static_cast<long>(w);
      else
        ++succ;
    }
    BoundaryPoint& b = out[l];
    if (valid == 0) {
      b.kind = "no_data";
    } else if (succ == 0) {
      b.kind = "all_failure";
    } else if (last_fail < 0) {
      b.kind = "all_success";
    } else if (static_cast<std::size_t>(last_fail) + 1 >= nw) {
      b.kind = "all_failure";  // fails at the largest amplitude: no success region above
    } else {
      const auto lf = static_cast<std::size_t>(last_fail);
      b.kind = "crossing";
      b.wing_deg = 0.5 * (m.wing_deg[lf] + m.wing_deg[lf + 1]);
    }
  }
  return out;
}

std::vector<BoundaryPoint> MarginBoundary(const OutcomeMap& m) {
  std::vector<BoundaryPoint> out(m.leg_deg.size());
  for (std::size_t l = 0; l < m.leg_deg.size(); ++l) {
    const auto& row = m.margin[l];
    BoundaryPoint& b = out[l];
    long last_neg = -1;
    bool any = false, any_pos = false;
    for (std::size_t w = 0; w < row.size(); ++w) {
      if (std::isnan(row[w])) continue;
      any = true;
      if (row[w] <= 0)
        last_neg = static_cast<long>(w);
      else
        any_pos = true;
    }
    if (!any) {
      b.kind = "no_data";
    } else if (!any_pos) {
      b.kind = "all_failure";
    } else if (last_neg < 0) {
      b.kind = "all_success";
    } else {
      // Next valid cell above the last non-positive one.
      std::size_t w1 = static_cast<std::size_t>(last_neg) + 1;
      while (w1 < row.size() && std::isnan(row[w1])) ++w1;
      if (w1 >= row.size()) {
        b.kind = "all_failure";
      } else {
        const auto w0 = static_cast<std::size_t>(last_neg);
        const double f0 = row[w0], f1 = row[w1];
        b.kind = "crossing";
        b.wing_deg = m.wing_deg[w0] + (m.wing_deg[w1] - m.wing_deg[w0]) * (0.0 - f0) / (f1 - f0);
      }
    }
  }
  return out;
}

std::vector<double> SharedValues(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> out;
  for (double x : a) {
    if (std::any_of(b.begin(), b.end(), [&](double y) { return std::abs(x - y) <= kAxisMatchDeg; }))
      out.push_back(x);
  }
  return out;
}

OutcomeMap OnGrid(const OutcomeMap& m, const std::vector<double>& wing,
                  const std::vector<double>& leg) {
  const auto index = [](const std::vector<double>& axis, double v) {
    std::size_t i = 0;
    while (i < axis.size() && std::abs(axis[i] - v) > kAxisMatchDeg) ++i;
    return i;
  };
  OutcomeMap out;
  out.phase = m.phase;
  out.wing_deg = wing;
  out.leg_deg = leg;
  for (double l : leg) {
    const std::size_t li = index(m.leg_deg, l);
    std::vector<int> o;
    std::vector<double> g;
    for (double w : wing) {
      const std::size_t wi = index(m.wing_deg, w);
      o.push_back(m.outcome.at(li).at(wi));
      g.push_back(li < m.margin.size() && wi < m.margin[li].size() ? m.margin[li][wi] : kNaN);
    }
    out.outcome.push_back(o);
    out.margin.push_back(g);
  }
  return out;
}

double CohensKappa(std::size_t ss, std::size_t ff, std::size_t a_only, std::size_t b_only) {
  const double n = static_cast<double>(ss + ff + a_only + b_only);
  if (n == 0) return kNaN;
  const double po = static_cast<double>(ss + ff) / n;
  const double pa = static_cast<double>(ss + a_only) / n, pb = static_cast<double>(ss + b_only) / n;
  const double pe = pa * pb + (1 - pa) * (1 - pb);
  if (pe >= 1.0) return kNaN;
  return (po - pe) / (1 - pe);
}

Agreement Compare(const OutcomeMap& a, const OutcomeMap& b, const std::vector<BoundaryPoint>& ab,
                  const std::vector<BoundaryPoint>& bb) {
  Agreement g;
  for (std::size_t l = 0; l < a.leg_deg.size(); ++l) {
    for (std::size_t w = 0; w < a.wing_deg.size(); ++w) {
      const int x = a.at(l, w), y = b.at(l, w);
      if (x < 0 || y < 0) continue;
      ++g.cells;
      if (x == 1 && y == 1)
        ++g.both_succeed;
      else if (x == 0 && y == 0)
        ++g.both_fail;
      else if (x == 1)
        ++g.a_only;
      else
        ++g.b_only;
      if (x != y) {
        const double dist = ab[l].kind == "crossing" ? a.wing_deg[w] - ab[l].wing_deg : kNaN;
        g.disagreements.push_back({a.wing_deg[w], a.leg_deg[l], x == 1, dist});
      }
    }
  }
  if (g.cells > 0)
    g.agreement = static_cast<double>(g.both_succeed + g.both_fail) / static_cast<double>(g.cells);
  g.kappa = CohensKappa(g.both_succeed, g.both_fail, g.a_only, g.b_only);
  double sum = 0;
  int n = 0;
  for (std::size_t l = 0; l < a.leg_deg.size(); ++l) {
    const bool both = ab[l].kind == "crossing" && bb[l].kind == "crossing";
    const double off = both ? bb[l].wing_deg - ab[l].wing_deg : kNaN;
    g.boundary_offset_deg.push_back(off);
    if (both) {
      sum += std::abs(off);
      ++n;
    }
  }
  if (n > 0) g.mean_abs_offset_deg = sum / n;
  return g;
}

}  // namespace selfright::compare
