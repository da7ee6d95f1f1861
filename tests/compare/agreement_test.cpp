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

}  // namespace
}  // namespace selfright::compare

#include "compare/analysis.h"

namespace selfright::compare {
namespace {

ResultRow Row(double phase, double wing, bool success, double margin, double w_stop = 0) {
  ResultRow r;
  r.engine = "template";
  r.attempt = "whole";
  r.phase = phase;
  r.wing_deg = wing;
  r.leg_deg = 40;
  r.outcome = success ? "success" : "failure";
  r.predicted = margin > 0 ? "success" : "failure";
  r.margin_J = margin;
  r.W_stop_J = w_stop;
  return r;
}

// Good and bad phases come from the rows; mirror-image phases that tie to round-off go to the
// later phase whichever round-off is larger, so the choice is reproducible.
TEST(PaperAnalyses, PhaseRankingIsRobustToRoundOffTies) {
  for (const double eps : {1e-12, -1e-12}) {
    std::vector<ResultRow> rows;
    for (const double wing : {70.0, 72.0, 74.0, 76.0}) {
      rows.push_back(Row(0.1, wing, wing >= 72, 0.002));   // 3 of 4
      rows.push_back(Row(0.2, wing, true, 0.004));         // 4 of 4
      rows.push_back(Row(0.7, wing, true, 0.004 + eps));   // its mirror image
      rows.push_back(Row(0.3, wing, wing >= 76, -0.001));  // 1 of 4: bad
    }
    const auto rk = RankPhases(rows);
    ASSERT_EQ(rk.size(), 1u);
    EXPECT_EQ(rk[0].good, 0.7) << eps;
    EXPECT_EQ(rk[0].bad, 0.3) << eps;
    EXPECT_EQ(rk[0].phases.size(), 4u);
  }
}

// "good > bad" counts a difference only beyond round-off: 0 against -1e-16 is a tie.
TEST(PaperAnalyses, ContrastIgnoresRoundOffDifferences) {
  std::vector<ResultRow> rows{Row(0.5, 70, true, 0.01, 0.0), Row(0.25, 70, false, -0.01, -1e-16),
                              Row(0.5, 72, true, 0.01, -0.001),
                              Row(0.25, 72, false, -0.01, -0.003)};
  const auto rk = RankPhases(rows);
  ASSERT_EQ(rk.size(), 1u);
  ASSERT_EQ(rk[0].good, 0.5);
  for (const TermContrast& c : ContrastPhases(rows, rk[0])) {
    if (c.term != "W_stop") continue;
    EXPECT_EQ(c.cells, 2u);
    EXPECT_EQ(c.good_greater, 1u);  // only the 72 deg cell, by 2 mJ
  }
  // Success against amplitude: a success followed by a failure further along wing amplitude.
  std::vector<ResultRow> mono{Row(0.5, 70, true, 0.01), Row(0.5, 72, false, -0.01),
                              Row(0.5, 74, true, 0.01)};
  const auto m = CheckMonotonicity(mono);
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m[0].wing_violations, 1u);
}

}  // namespace
}  // namespace selfright::compare
