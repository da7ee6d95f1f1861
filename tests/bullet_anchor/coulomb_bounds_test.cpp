// Coulomb-consistent friction bounds on small MLCPs with known solutions: a normal row and a
// friction row whose impulses are coupled, as at a tip driven by its hinge.
#include "bullet_anchor/coulomb_bounds.h"

#include <gtest/gtest.h>

#include <cmath>

#include "bullet_anchor/serialized_dantzig.h"

namespace selfright::bullet_anchor {
namespace {

/// The step's problem A x = b + w with row 0 a contact's normal (x >= 0) and row 1 its friction
/// row (|x| <= mu x_0, Bullet's limit dependency); A couples the two.
struct TwoRowStep {
  btMatrixXu A;
  btVectorXu b, x, lo, hi, warm;
  btAlignedObjectArray<int> deps;
  double mu = 1.0;

  TwoRowStep(double a01, double b0, double b1) {
    A.resize(2, 2);
    A.setElem(0, 0, 1.0);
    A.setElem(0, 1, a01);
    A.setElem(1, 0, a01);
    A.setElem(1, 1, 1.0);
    b.resize(2);
    b[0] = b0;
    b[1] = b1;
    x.resize(2);
    x[0] = x[1] = 0;
    lo.resize(2);
    hi.resize(2);
    lo[0] = 0;
    hi[0] = 1e30;
    lo[1] = -mu;  // Bullet's friction rows hold the coefficient; the bounds are it times x_0
    hi[1] = mu;
    warm.resize(2);
    warm[0] = warm[1] = 0;
    deps.push_back(-1);
    deps.push_back(0);
  }
  /// w = A x - b, row r.
  double Residual(int r) const { return A(r, 0) * x[0] + A(r, 1) * x[1] - b[r]; }
};

// The tangential push is more than friction can hold: the tip slides, its friction impulse sits
// at mu times the normal impulse of the same solution (not of a frictionless pre-solve, which
// gives x_0 = 1 and a bound 50 % too large), and the normal row is complementary.
TEST(CoulombBounds, ASlidingTipsFrictionIsMuTimesItsOwnNormal) {
  TwoRowStep s(0.5, 1.0, 2.0);
  SerializedDantzigSolver lcp;
  CoulombBounds bounds(/*warm_bounds=*/true);
  ASSERT_TRUE(bounds.Settle(lcp, s.A, s.b, s.x, s.lo, s.hi, s.deps, 100, s.warm));
  // x_1 = mu x_0 and x_0 + 0.5 x_1 = 1: x_0 = x_1 = 2 / 3.
  EXPECT_NEAR(s.x[0], 2.0 / 3.0, 1e-9);
  EXPECT_NEAR(s.x[1], s.mu * s.x[0], 1e-9);
  EXPECT_NEAR(s.Residual(0), 0.0, 1e-9);
  EXPECT_LT(s.Residual(1), 0.0);  // it would push further: the friction is at its bound
  EXPECT_EQ(bounds.unsettled(), 0);
}

// A push friction can hold: the tip sticks, its impulse inside the cone, both rows solved.
TEST(CoulombBounds, AStuckTipStaysInsideTheCone) {
  TwoRowStep s(0.5, 1.0, 0.3);
  SerializedDantzigSolver lcp;
  CoulombBounds bounds(/*warm_bounds=*/true);
  ASSERT_TRUE(bounds.Settle(lcp, s.A, s.b, s.x, s.lo, s.hi, s.deps, 100, s.warm));
  EXPECT_NEAR(s.Residual(0), 0.0, 1e-9);
  EXPECT_NEAR(s.Residual(1), 0.0, 1e-9);
  EXPECT_LT(std::abs(s.x[1]), s.mu * s.x[0]);
  EXPECT_GT(s.x[0], 0.0);
}

// Without friction rows there is nothing to settle: Bullet's own solution is kept.
TEST(CoulombBounds, AStepWithoutFrictionRowsIsLeftAlone) {
  TwoRowStep s(0.5, 1.0, 2.0);
  s.deps[1] = -1;
  s.x[0] = 0.25;
  s.x[1] = -0.5;
  SerializedDantzigSolver lcp;
  CoulombBounds bounds(/*warm_bounds=*/true);
  EXPECT_TRUE(bounds.Settle(lcp, s.A, s.b, s.x, s.lo, s.hi, s.deps, 100, s.warm));
  EXPECT_EQ(s.x[0], 0.25);
  EXPECT_EQ(s.x[1], -0.5);
}

}  // namespace
}  // namespace selfright::bullet_anchor
