// Boundary extraction and agreement maths on small hand-made tables with known answers.
#include "compare/agreement.h"

#include <gtest/gtest.h>

namespace selfright::compare {
namespace {

OutcomeMap Map(std::vector<std::vector<int>> o) {
  OutcomeMap m;
  m.wing_deg = {66, 68, 70, 72};
  for (std::size_t l = 0; l < o.size(); ++l)
    m.leg_deg.push_back(20.0 + 10.0 * static_cast<double>(l));
  m.outcome = std::move(o);
  m.margin.assign(m.leg_deg.size(), std::vector<double>(m.wing_deg.size(), kNaN));
  return m;
}

TEST(Boundary, MidpointAboveTheLastFailure) {
  const auto b = OutcomeBoundary(
      Map({{0, 0, 1, 1}, {0, 1, 1, 1}, {1, 1, 1, 1}, {0, 0, 0, 0}, {0, 1, 0, 1}, {1, 1, 1, 0}}));
  EXPECT_EQ(b[0].kind, "crossing");
  EXPECT_DOUBLE_EQ(b[0].wing_deg, 69);
  EXPECT_DOUBLE_EQ(b[1].wing_deg, 67);
  EXPECT_EQ(b[2].kind, "all_success");
  EXPECT_EQ(b[3].kind, "all_failure");
  EXPECT_DOUBLE_EQ(b[4].wing_deg, 71);  // ragged: the last transition
  EXPECT_EQ(b[5].kind, "all_failure");  // fails at the top of the range
}

TEST(Boundary, MarginZeroContourIsInterpolated) {
  OutcomeMap m = Map({{0, 0, 0, 0}, {0, 0, 0, 0}});
  m.margin = {{-3, -1, 1, 3}, {-4, -2, -1, 1}};
  const auto b = MarginBoundary(m);
  EXPECT_DOUBLE_EQ(b[0].wing_deg, 69);
  EXPECT_DOUBLE_EQ(b[1].wing_deg, 71);
  m.margin = {{1, 2, 3, 4}, {-1, -2, -3, -4}};
  const auto c = MarginBoundary(m);
  EXPECT_EQ(c[0].kind, "all_success");
  EXPECT_EQ(c[1].kind, "all_failure");
}

TEST(Agreement, CountsKappaAndOffsets) {
  const OutcomeMap a = Map({{0, 0, 1, 1}, {0, 1, 1, 1}});
  const OutcomeMap b = Map({{0, 0, 0, 1}, {0, 1, 1, 1}});
  const Agreement g = Compare(a, b, OutcomeBoundary(a), OutcomeBoundary(b));
  EXPECT_EQ(g.cells, 8u);
  EXPECT_EQ(g.both_succeed, 4u);
  EXPECT_EQ(g.both_fail, 3u);
  EXPECT_EQ(g.a_only, 1u);
  EXPECT_EQ(g.b_only, 0u);
  EXPECT_DOUBLE_EQ(g.agreement, 7.0 / 8.0);
  // po = 7/8, pa = 5/8, pb = 4/8, pe = 5/16 + 3/16 = 1/2, kappa = (7/8 - 1/2) / (1/2) = 3/4.
  EXPECT_DOUBLE_EQ(g.kappa, 0.75);
  EXPECT_DOUBLE_EQ(g.boundary_offset_deg[0], 2.0);  // b needs 2 deg more
  EXPECT_DOUBLE_EQ(g.boundary_offset_deg[1], 0.0);
  EXPECT_DOUBLE_EQ(g.mean_abs_offset_deg, 1.0);
  ASSERT_EQ(g.disagreements.size(), 1u);
  EXPECT_DOUBLE_EQ(g.disagreements[0].wing_deg, 70);
  EXPECT_DOUBLE_EQ(g.disagreements[0].distance_deg, 1.0);  // 70 - 69
}

TEST(Agreement, AllSuccessAndAllFailureMaps) {
  const OutcomeMap s = Map({{1, 1, 1, 1}}), f = Map({{0, 0, 0, 0}});
  const Agreement same = Compare(s, s, OutcomeBoundary(s), OutcomeBoundary(s));
  EXPECT_DOUBLE_EQ(same.agreement, 1.0);
  EXPECT_TRUE(std::isnan(same.kappa));  // chance agreement is 1: kappa undefined
  EXPECT_TRUE(std::isnan(same.boundary_offset_deg[0]));
  const Agreement opp = Compare(s, f, OutcomeBoundary(s), OutcomeBoundary(f));
  EXPECT_DOUBLE_EQ(opp.agreement, 0.0);
  EXPECT_EQ(opp.a_only, 4u);
}

TEST(Agreement, InvalidCellsAreLeftOut) {
  const OutcomeMap a = Map({{0, -1, 1, 1}}), b = Map({{0, 1, 1, -1}});
  const Agreement g = Compare(a, b, OutcomeBoundary(a), OutcomeBoundary(b));
  EXPECT_EQ(g.cells, 2u);
  EXPECT_DOUBLE_EQ(g.agreement, 1.0);
}

TEST(Agreement, KappaOfPerfectDisagreementIsMinusOne) {
  EXPECT_DOUBLE_EQ(CohensKappa(0, 0, 5, 5), -1.0);
  EXPECT_DOUBLE_EQ(CohensKappa(5, 5, 0, 0), 1.0);
}

TEST(Agreement, TwoGridsAreComparedOnTheCellsTheyShare) {
  // A: wing 66..72 at legs 20, 30; B: wing 68, 70, 74 (as a CSV reads them back, 1e-9 off) at
  // leg 30 only. They share wing 68 and 70 at leg 30, and each sub-map keeps its own outcomes.
  const OutcomeMap a = Map({{0, 0, 1, 1}, {0, 1, 1, 1}});
  OutcomeMap b;
  b.wing_deg = {68 + 1e-9, 70, 74};
  b.leg_deg = {30};
  b.outcome = {{0, 1, 1}};
  b.margin = {{-1e-3, 2e-3, 3e-3}};
  const auto wing = SharedValues(a.wing_deg, b.wing_deg), leg = SharedValues(a.leg_deg, b.leg_deg);
  ASSERT_EQ(wing.size(), 2u);
  EXPECT_DOUBLE_EQ(wing[0], 68);
  ASSERT_EQ(leg, std::vector<double>{30});
  const OutcomeMap as = OnGrid(a, wing, leg), bs = OnGrid(b, wing, leg);
  EXPECT_EQ(as.outcome, (std::vector<std::vector<int>>{{1, 1}}));
  EXPECT_EQ(bs.outcome, (std::vector<std::vector<int>>{{0, 1}}));
  EXPECT_DOUBLE_EQ(bs.margin[0][1], 2e-3);
  const Agreement g = Compare(as, bs, OutcomeBoundary(as), OutcomeBoundary(bs));
  EXPECT_EQ(g.cells, 2u);
  EXPECT_EQ(g.a_only, 1u);
}

}  // namespace
}  // namespace selfright::compare
