// Repeated attempts as probabilities: ensembles and their Wilson intervals, the independence
// prediction, engines compared, and measured trials read strictly and scored.
#include "compare/probabilities.h"

#include <gtest/gtest.h>

#include <cmath>

#include "experiment/measured.h"
#include "model/errors.h"
#include "model/number_format.h"

namespace selfright::compare {
namespace {

ResultRow Row(const std::string& engine, const std::string& attempt, std::size_t cell, double wing,
              double phase, const std::string& outcome, int success_attempt = 0,
              std::vector<double> phases = {}) {
  ResultRow r;
  r.engine = engine;
  r.attempt = attempt;
  r.cell = cell;
  r.wing_deg = wing;
  r.leg_deg = 30;
  r.phase = phase;
  r.outcome = outcome;
  r.success_attempt = success_attempt;
  std::string text;
  for (std::size_t i = 0; i < phases.size(); ++i)
    text += (i ? ";" : "") + model::FormatDouble(phases[i]);
  r.attempt_phases = text;
  return r;
}

TEST(Probabilities, CountsRightedByEachAttemptAndLeavesInvalidReplicatesOut) {
  std::vector<ResultRow> rows;
  const std::vector<double> ph{0.3, 0.8, 0.3};
  rows.push_back(Row("template", "repeated", 0, 72, 0.3, "success", 1, ph));
  rows.push_back(Row("template", "repeated", 0, 72, 0.3, "success_while_closing", 3, ph));
  rows.push_back(Row("template", "repeated", 0, 72, 0.3, "failure", 0, ph));
  rows.push_back(Row("template", "repeated", 0, 72, 0.3, "numerical_fault", 0, ph));
  const auto p = Probabilities(rows);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].trials, 3);
  EXPECT_EQ(p[0].not_valid, 1);
  EXPECT_EQ(p[0].righted_by, (std::vector<long>{1, 1, 2}));
  EXPECT_DOUBLE_EQ(p[0].P(3), 2.0 / 3.0);
  EXPECT_TRUE(p[0].independent.empty()) << "no single-attempt phase map in these rows";
  const std::string csv = ProbabilitiesCsv(p);
  EXPECT_NE(csv.find("template,default,default,0,72,30,0.3,3,3,1,2,0.6666666666666666,"),
            std::string::npos)
      << csv;
}

TEST(Probabilities, TheIndependencePredictionReadsTheSingleAttemptPhaseMap) {
  std::vector<ResultRow> rows;
  // The whole attempt succeeds at phases 0 and 0.5 only.
  for (int i = 0; i < 4; ++i) {
    const double phase = 0.25 * i;
    rows.push_back(Row("bullet", "whole", 10 + static_cast<std::size_t>(i), 72, phase,
                       i % 2 ? "failure" : "success"));
  }
  // Two replicates from phase 0.25: one visits 0.26 then 0.49 (righted at 2 if independent), one
  // stays near 0.25 / 0.75 (never).
  rows.push_back(Row("bullet", "repeated", 11, 72, 0.25, "failure", 0, {0.25, 0.49, 0.74}));
  rows.push_back(Row("bullet", "repeated", 11, 72, 0.25, "failure", 0, {0.25, 0.76, 0.24}));
  const auto p = Probabilities(rows);
  ASSERT_EQ(p.size(), 1u);
  ASSERT_EQ(p[0].independent.size(), 3u);
  EXPECT_DOUBLE_EQ(p[0].independent[0], 0.0);
  EXPECT_DOUBLE_EQ(p[0].independent[1], 0.5);
  EXPECT_DOUBLE_EQ(p[0].independent[2], 0.5);
  EXPECT_DOUBLE_EQ(p[0].P(3), 0.0)
      << "the ensemble itself was never righted: attempts not independent";
}

TEST(Probabilities, EnginesComparedByDeltaPBrierAndTheHalfContour) {
  std::vector<ResultRow> rows;
  const std::vector<double> ph{0.3};
  // P along wing 70, 72, 74: template 0, 1, 1 (crosses 0.5 at 71); bullet 0, 0, 1 (at 73).
  const int tpl[] = {0, 1, 1}, bul[] = {0, 0, 1};
  for (std::size_t i = 0; i < 3; ++i) {
    const double w = 70 + 2.0 * static_cast<double>(i);
    rows.push_back(
        Row("template", "repeated", i, w, 0.3, tpl[i] ? "success" : "failure", tpl[i], ph));
    rows.push_back(
        Row("bullet", "repeated", i, w, 0.3, bul[i] ? "success" : "failure", bul[i], ph));
  }
  const auto cmp = CompareProbabilities(Probabilities(rows));
  ASSERT_EQ(cmp.size(), 1u);
  EXPECT_EQ(cmp[0].cells, 3u);
  EXPECT_DOUBLE_EQ(cmp[0].mean_abs_dP, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(cmp[0].brier, 1.0 / 3.0);
  EXPECT_EQ(cmp[0].contour_rows, 1u);
  EXPECT_DOUBLE_EQ(cmp[0].mean_abs_contour_offset_deg, 2.0);
  EXPECT_EQ(cmp[0].certain, 0u) << "one anchor: no cell is certain";
  ASSERT_EQ(cmp[0].per_cell.size(), 3u);
  EXPECT_DOUBLE_EQ(cmp[0].per_cell[1].dP, -1.0) << "P_B - P_A at wing 72";
  EXPECT_DOUBLE_EQ(cmp[0].per_cell[0].dP, 0.0);
}

const char* kTrials =
    "# made up for this test\n"
    "wing_amplitude_deg,leg_amplitude_deg,trial,attempt,outcome\n"
    "72,30,a,1,failure\n72,30,a,2,success\n"
    "72,30,b,1,failure\n72,30,b,2,failure\n";

TEST(Measured, AFileIsReadAndScoredAgainstAnEngine) {
  const auto m = experiment::ParseMeasured(kTrials, "trials.csv");
  ASSERT_EQ(m.size(), 4u);
  EXPECT_EQ(m[1].line, 4);
  EXPECT_TRUE(m[1].righted);
  EXPECT_EQ(m[0].phase, -1);
  std::vector<ResultRow> rows;
  // The engine: righted by attempt 2 in half its replicates, at two starting phases pooled.
  rows.push_back(Row("bullet", "repeated", 0, 72, 0.25, "success", 2, {0.25, 0.75}));
  rows.push_back(Row("bullet", "repeated", 0, 72, 0.25, "failure", 0, {0.25, 0.75}));
  rows.push_back(Row("bullet", "repeated", 1, 72, 0.5, "success", 1, {0.5, 0.0}));
  rows.push_back(Row("bullet", "repeated", 1, 72, 0.5, "failure", 0, {0.5, 0.0}));
  const auto p = Probabilities(rows);
  const MeasuredComparison c = CompareMeasured(p, m);
  ASSERT_EQ(c.cells.size(), 1u);
  EXPECT_EQ(c.cells[0].trials, 2);
  EXPECT_EQ(c.cells[0].righted_by, (std::vector<long>{0, 1}));
  ASSERT_EQ(c.engines.size(), 1u);
  EXPECT_EQ(c.engines[0].cells, 1u);
  // P_engine(by 2) = 0.5 for both trials: Brier (0.5 - 1)^2 and (0.5 - 0)^2, mean 0.25.
  EXPECT_DOUBLE_EQ(c.engines[0].brier, 0.25);
  // Hazards 1/4 then 1/3: a fails then succeeds, b fails twice.
  const double ll = std::log(0.75) + std::log(1.0 / 3.0) + std::log(0.75) + std::log(2.0 / 3.0);
  EXPECT_NEAR(c.engines[0].log_likelihood, ll, 1e-12);
  EXPECT_TRUE(c.engines[0].outside.empty());
  EXPECT_NE(MeasuredCsv(c, p).find("measured,72,30,,2,2,1,0.5,"), std::string::npos);
}

/// The one problem ParseMeasured reports for `text`, formatted.
std::string ProblemOf(const std::string& text) {
  try {
    experiment::ParseMeasured(text, "trials.csv");
  } catch (const model::InputError& e) {
    return e.problems().at(0).Format();
  }
  return "";
}

TEST(Measured, AMalformedFileIsRefusedWithItsLineAndColumn) {
  const std::string head = "wing_amplitude_deg,leg_amplitude_deg,trial,attempt,outcome\n";
  EXPECT_EQ(ProblemOf(head + "72,30,a,1,maybe\n"),
            "trials.csv:2:5: outcome = maybe: not an outcome (allowed: success or failure)");
  EXPECT_EQ(ProblemOf(head + "95,30,a,1,success\n"),
            "trials.csv:2:1: wing_amplitude_deg = 95: not a wing amplitude (allowed: a number in "
            "(0, 90))");
  EXPECT_NE(ProblemOf(head + "72,30,a,1\n").find("trials.csv:2: "), std::string::npos);
  EXPECT_NE(ProblemOf(head + "72,30,a,2,success\n").find("expects attempt 1"), std::string::npos);
  EXPECT_NE(ProblemOf(head + "72,30,a,1,success\n72,30,a,2,failure\n").find("already succeeded"),
            std::string::npos);
  EXPECT_NE(ProblemOf("wing_amplitude_deg,leg_amplitude_deg,trial,outcome\n")
                .find("trials.csv:1: attempt: required column missing"),
            std::string::npos);
  EXPECT_NE(ProblemOf(head + "72,30,a,1.5,success\n").find("trials.csv:2:4: attempt"),
            std::string::npos);
}

}  // namespace
}  // namespace selfright::compare
