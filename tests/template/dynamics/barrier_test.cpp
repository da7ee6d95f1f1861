// Potential energy barrier: hand computations, exact derivatives, Sec. VII verdicts.
#include "dynamics/barrier.h"

#include <gtest/gtest.h>

#include <cmath>

#include "model/frames.h"

namespace selfright::tmpl {
namespace {

using model::DegToRad;

BarrierParams Paper(double tw_deg, double tl_deg) {
  return BarrierParams{DegToRad(tw_deg), DegToRad(tl_deg), 0.21, 0.05, 0.12, 0.07};
}

// Hand computation (python, printed in docs/template.md): x_c = m r sin(tl)/(M+m),
// z_c = R sin(tw) + m r cos(tl)/(M+m), h = R cos(tw); side barrier (M+m) g (hypot(h -+ x_c, z_c) -
// z_c).
TEST(Barrier, MatchesHandComputationAtThreePoints) {
  struct Case {
    double tw, tl, left, right;
  };
  const Case cases[] = {{76, 40, 0.013985627199236725, 0.004151489846739061},
                        {66, -20, 0.019754309247412172, 0.028456758054020974},
                        {80, 60, 0.010604966337345239, 0.0008592100400367166}};
  for (const Case& c : cases) {
    const Barrier b = CalcBarrier(Paper(c.tw, c.tl), 9.81);
    EXPECT_NEAR(b.left, c.left, 1e-15);
    EXPECT_NEAR(b.right, c.right, 1e-15);
    EXPECT_DOUBLE_EQ(b.value, std::min(c.left, c.right));
  }
}

TEST(Barrier, SymmetricLegGivesEqualSides) {
  const Barrier b = CalcBarrier(Paper(70, 0), 9.81);
  EXPECT_NEAR(b.left, b.right, 1e-16);
}

TEST(Barrier, GradientMatchesCentralDifferences) {
  const BarrierParams p = Paper(72, 30);
  const Barrier b = CalcBarrier(p, 9.81);
  double* fields[6];
  BarrierParams q = p;
  fields[0] = &q.theta_w;
  fields[1] = &q.theta_l;
  fields[2] = &q.M;
  fields[3] = &q.m;
  fields[4] = &q.R;
  fields[5] = &q.r;
  for (std::size_t k = 0; k < 6; ++k) {
    const double x0 = *fields[k], h = 1e-6 * std::max(1.0, std::abs(x0));
    *fields[k] = x0 + h;
    const double up = CalcBarrier(q, 9.81).value;
    *fields[k] = x0 - h;
    const double dn = CalcBarrier(q, 9.81).value;
    *fields[k] = x0;
    // Central difference error ~h^2 f''' ~ 1e-12 relative; 1e-7 absolute covers it.
    EXPECT_NEAR(b.gradient[k], (up - dn) / (2 * h), 1e-7) << kBarrierParamNames[k];
  }
}

TEST(Barrier, RestPotentialIsTheCoMHeightTimesWeight) {
  const BarrierParams p = Paper(76, 40);
  const double zc = 0.12 * std::sin(DegToRad(76)) + 0.05 * 0.07 * std::cos(DegToRad(40)) / 0.26;
  EXPECT_NEAR(CalcRestPotential(p, 9.81), 0.26 * 9.81 * zc, 1e-15);
}

TEST(DesignAnalysis, VerdictsAreThePapersWithDefaultBounds) {
  const DesignVerdict v = RunDesignAnalysis(model::RobotParams{}, DesignBounds{}, 2000, 1);
  EXPECT_EQ(v.samples, 2000);
  EXPECT_EQ(v.verdict[0], "decreasing");     // theta_W (Sec. VII)
  EXPECT_EQ(v.verdict[1], "not monotonic");  // theta_L
  EXPECT_EQ(v.verdict[2], "increasing");     // M
  EXPECT_EQ(v.verdict[3], "not monotonic");  // m
  EXPECT_EQ(v.verdict[4], "increasing");     // R
  EXPECT_EQ(v.verdict[5], "decreasing");     // r
}

TEST(DesignAnalysis, LegBelowTheBodyAxisBreaksMonotonicity) {
  // The warning: allowing |theta_L| up to 180 deg changes the verdicts in M, R and r.
  DesignBounds b;
  b.theta_l_abs_max = DegToRad(180);
  const DesignVerdict v = RunDesignAnalysis(model::RobotParams{}, b, 4000, 1);
  int changed = 0;
  changed += v.verdict[2] != "increasing";
  changed += v.verdict[4] != "increasing";
  changed += v.verdict[5] != "decreasing";
  EXPECT_GE(changed, 1);
}

TEST(DesignAnalysis, SameSeedSameNumbers) {
  const DesignVerdict a = RunDesignAnalysis(model::RobotParams{}, DesignBounds{}, 300, 7);
  const DesignVerdict b = RunDesignAnalysis(model::RobotParams{}, DesignBounds{}, 300, 7);
  EXPECT_EQ(a.min, b.min);
  EXPECT_EQ(a.max, b.max);
}

}  // namespace
}  // namespace selfright::tmpl
