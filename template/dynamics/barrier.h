// Potential energy barrier of rolling over a wing tip (Sec. V.A, Fig. 4) and the Sec. VII
// design analysis of its partial derivatives.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "model/experiment.h"

namespace selfright::tmpl {

/// The six parameters E_barrier depends on (Sec. VII), SI and radians.
struct BarrierParams {
  double theta_w = 0, theta_l = 0;    ///< rad
  double M = 0, m = 0, R = 0, r = 0;  ///< kg, kg, m, m
};
inline constexpr std::array<const char*, 6> kBarrierParamNames{"theta_W", "theta_L", "M",
                                                               "m",       "R",       "r"};

/// Left and right roll barriers and the lower one, in J.
struct Barrier {
  double left = 0, right = 0, value = 0;
  std::array<double, 6> gradient{};  ///< d value / d (theta_W, theta_L, M, m, R, r), SI per SI
};

/// E_barrier = (M + m) g dh, dh the rise of the CoM from rest on both tips to straight above the
/// tip it rolls over (Fig. 4A); the lower of the two sides. Derivatives by forward-mode dual
/// numbers (exact up to round-off). A side whose tip the CoM already lies beyond has barrier 0.
Barrier CalcBarrier(const BarrierParams& p, double gravity);

/// Potential energy at rest on both tips (the landscape's local minimum, Fig. 5), J.
double CalcRestPotential(const BarrierParams& p, double gravity);

/// True when the CoM projection lies strictly between the two tips (Sec. VII constraint).
bool IsFeasible(const BarrierParams& p);

/// Sampling bounds of the design analysis; the paper gives none (docs/template.md).
struct DesignBounds {
  double theta_w_lo = 1e-3, theta_w_hi = model::DegToRad(90.0) - 1e-3;  ///< rad, open interval
  double theta_l_abs_max = model::DegToRad(90.0);                       ///< rad
  double scale_lo = 0.25, scale_hi = 4.0;  ///< masses and lengths: this range times the paper's
};

struct DesignVerdict {
  std::array<double, 6> min{}, max{};
  std::array<std::string, 6> verdict{};  ///< increasing, decreasing, not monotonic
  long samples = 0, rejected = 0;
};

/// Samples `samples` feasible configurations (log-uniform masses and lengths, uniform angles)
/// with a seeded generator and reports min, max and sign verdict of each partial derivative.
DesignVerdict RunDesignAnalysis(const model::RobotParams& robot, const DesignBounds& bounds,
                                long samples, std::uint64_t seed);

}  // namespace selfright::tmpl
