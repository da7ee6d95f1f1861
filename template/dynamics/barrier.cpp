// Potential energy barrier (Fig. 4) with forward-mode derivatives, and the Sec. VII sampling.
#include "barrier.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace selfright::tmpl {

namespace {

/// Forward-mode dual number: value and one directional derivative.
struct Dual {
  double v = 0, d = 0;
};
Dual operator+(Dual a, Dual b) { return {a.v + b.v, a.d + b.d}; }
Dual operator-(Dual a, Dual b) { return {a.v - b.v, a.d - b.d}; }
Dual operator*(Dual a, Dual b) { return {a.v * b.v, a.d * b.v + a.v * b.d}; }
Dual operator/(Dual a, Dual b) { return {a.v / b.v, (a.d * b.v - a.v * b.d) / (b.v * b.v)}; }
Dual Sin(Dual a) { return {std::sin(a.v), std::cos(a.v) * a.d}; }
Dual Cos(Dual a) { return {std::cos(a.v), -std::sin(a.v) * a.d}; }
Dual Sqrt(Dual a) {
  const double s = std::sqrt(a.v);
  return {s, s > 0 ? a.d / (2 * s) : 0.0};
}

struct Sides {
  Dual left, right;
};

Sides BarrierSides(Dual tw, Dual tl, Dual M, Dual m, Dual R, Dual r, double g) {
  const Dual mt = M + m;
  // CoM at rest on both tips (frames.h zero pose), relative to the midpoint of the tips.
  const Dual xc = m * r * Sin(tl) / mt;
  const Dual zc = R * Sin(tw) + m * r * Cos(tl) / mt;
  const Dual half = R * Cos(tw);  // tips at x = -half (left) and +half (right)
  const Dual G{g, 0};
  auto side = [&](Dual dx) {
    // dx: horizontal distance from the CoM to the tip, outward. Rolling over that tip lifts the
    // CoM from zc to the distance rho (straight above the tip).
    if (dx.v <= 0) return Dual{0, 0};
    const Dual rho = Sqrt(dx * dx + zc * zc);
    return mt * G * (rho - zc);
  };
  return {side(half + xc), side(half - xc)};
}

}  // namespace

Barrier CalcBarrier(const BarrierParams& p, double gravity) {
  Barrier b;
  const double vals[6] = {p.theta_w, p.theta_l, p.M, p.m, p.R, p.r};
  for (int k = 0; k < 6; ++k) {
    Dual a[6];
    for (int j = 0; j < 6; ++j) a[j] = Dual{vals[j], j == k ? 1.0 : 0.0};
    const Sides s = BarrierSides(a[0], a[1], a[2], a[3], a[4], a[5], gravity);
    b.left = s.left.v;
    b.right = s.right.v;
    // The lower side is the barrier; at a tie the derivative is that of the left side.
    const Dual lower = s.left.v <= s.right.v ? s.left : s.right;
    b.value = lower.v;
    b.gradient[static_cast<std::size_t>(k)] = lower.d;
  }
  return b;
}

double CalcRestPotential(const BarrierParams& p, double gravity) {
  const double z_B = p.R * std::sin(p.theta_w);
  const double z_L = z_B + p.r * std::cos(p.theta_l);
  return gravity * (p.M * z_B + p.m * z_L);
}

bool IsFeasible(const BarrierParams& p) {
  const double xc = p.m * p.r * std::sin(p.theta_l) / (p.M + p.m);
  return std::abs(xc) < p.R * std::cos(p.theta_w);
}

DesignVerdict RunDesignAnalysis(const model::RobotParams& robot, const DesignBounds& bounds,
                                long samples, std::uint64_t seed) {
  DesignVerdict out;
  out.min.fill(std::numeric_limits<double>::infinity());
  out.max.fill(-std::numeric_limits<double>::infinity());
  // Raw 64-bit draws mapped to [0, 1) by hand: std::uniform_real_distribution may differ between
  // standard libraries, this does not.
  std::mt19937_64 gen(seed);
  auto uniform = [&](double lo, double hi) {
    const double u = static_cast<double>(gen() >> 11) * 0x1.0p-53;
    return lo + (hi - lo) * u;
  };
  auto log_uniform = [&](double base) {
    return base * std::exp(uniform(std::log(bounds.scale_lo), std::log(bounds.scale_hi)));
  };
  const long max_tries = 1000 * std::max(1L, samples);
  for (long tries = 0; out.samples < samples && tries < max_tries; ++tries) {
    BarrierParams p;
    p.theta_w = uniform(bounds.theta_w_lo, bounds.theta_w_hi);
    p.theta_l = uniform(-bounds.theta_l_abs_max, bounds.theta_l_abs_max);
    p.M = log_uniform(robot.body_mass);
    p.m = log_uniform(robot.leg_mass);
    p.R = log_uniform(robot.wing_length);
    p.r = log_uniform(robot.leg_length);
    if (!IsFeasible(p)) {
      ++out.rejected;
      continue;
    }
    const Barrier b = CalcBarrier(p, robot.gravity);
    for (std::size_t k = 0; k < 6; ++k) {
      out.min[k] = std::min(out.min[k], b.gradient[k]);
      out.max[k] = std::max(out.max[k], b.gradient[k]);
    }
    ++out.samples;
  }
  for (std::size_t k = 0; k < 6; ++k) {
    out.verdict[k] = out.min[k] >= 0   ? "increasing"
                     : out.max[k] <= 0 ? "decreasing"
                                       : "not monotonic";
  }
  return out;
}

}  // namespace selfright::tmpl
