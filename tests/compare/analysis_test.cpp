// The paper's analyses on small hand-made tables: good and bad phases, contrasts, monotonicity.
#include "compare/analysis.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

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

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// Two attempts whose good-vs-bad tables are equal number for number get one table that names
// both and says why; a table that differs in one number is printed on its own.
TEST(PaperAnalyses, EqualContrastTablesArePrintedOnce) {
  std::vector<ResultRow> rows;
  for (const char* attempt : {"single_stroke", "whole"}) {
    for (const double wing : {70.0, 72.0}) {
      for (const double phase : {0.25, 0.5}) {
        ResultRow r = Row(phase, wing, phase == 0.5, phase == 0.5 ? 0.01 : -0.01);
        r.attempt = attempt;
        rows.push_back(r);
      }
    }
  }
  const std::string same = AnalyseRows(rows, false).markdown;
  EXPECT_EQ(Count(same, "### Good phase 0.5 vs bad phase 0.25"), 1u) << same;
  EXPECT_NE(same.find("(template, single_stroke and whole)"), std::string::npos) << same;
  EXPECT_NE(same.find("tables are equal number for number"), std::string::npos);
  rows.back().W_stop_J = -0.002;  // the whole attempt's (72, 0.5) cell now differs
  const std::string differ = AnalyseRows(rows, false).markdown;
  EXPECT_EQ(Count(differ, "### Good phase 0.5 vs bad phase 0.25"), 2u) << differ;
  EXPECT_EQ(differ.find("equal number for number"), std::string::npos);
}

}  // namespace
}  // namespace selfright::compare
