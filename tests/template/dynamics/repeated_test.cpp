// Repeated attempts: the noise each replicate draws, the wing cycles it gives, the Wilson interval,
// and the template's repeated trial against its single attempts at the same leg phases.
#include "model/repeated.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "dynamics/simulator.h"
#include "experiment/config.h"
#include "model/actuation.h"
#include "model/frames.h"

namespace selfright::tmpl {
namespace {

using model::DegToRad;

TrialSpec Spec(double wing_deg, double leg_deg, double phase) {
  const experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  return TrialSpec{e.robot,
                   e.actuation,
                   {DegToRad(wing_deg), DegToRad(leg_deg), phase},
                   e.template_settings,
                   e.control};
}

model::RepeatedSettings Noise(model::PeriodNoise kind, double sd) {
  model::RepeatedSettings r;
  r.noise = kind;
  r.wing_period_noise_sd = sd;
  return r;
}

TEST(WingCyclePeriods, APureFunctionOfSeedPointAndReplicate) {
  const model::ActuationParams act;
  const model::TrialPoint p{DegToRad(72), DegToRad(30), 0.25};
  const auto r = Noise(model::PeriodNoise::kNormal, 0.1);
  const auto a = model::WingCyclePeriods(r, act, p, 3), b = model::WingCyclePeriods(r, act, p, 3);
  ASSERT_EQ(a.size(), 4u);  // before attempts 2..5
  EXPECT_EQ(a, b);
  EXPECT_NE(a, model::WingCyclePeriods(r, act, p, 4));
  model::TrialPoint q = p;
  q.phase = 0.5;
  EXPECT_NE(a, model::WingCyclePeriods(r, act, q, 3));
  auto other_seed = r;
  other_seed.seed = 2;
  EXPECT_NE(a, model::WingCyclePeriods(other_seed, act, p, 3));
}

TEST(WingCyclePeriods, NoNoiseIsThePeriodAndEachKindHasItsSpread) {
  const model::ActuationParams act;
  const model::TrialPoint p{DegToRad(72), DegToRad(30), 0.25};
  for (double T : model::WingCyclePeriods(model::RepeatedSettings{}, act, p, 0))
    EXPECT_EQ(T, act.wing_period);
  // Many replicates: the draws' mean and standard deviation, and the uniform one's bounds.
  for (const auto kind : {model::PeriodNoise::kNormal, model::PeriodNoise::kUniform}) {
    const double sd = 0.1;
    double sum = 0, sq = 0, lo = 1e9, hi = -1e9;
    const int n = 4000;
    for (int rep = 0; rep < n; ++rep) {
      const double d = model::WingCyclePeriods(Noise(kind, sd), act, p, rep)[0] - act.wing_period;
      sum += d;
      sq += d * d;
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    const double mean = sum / n, s = std::sqrt(sq / n - mean * mean);
    EXPECT_NEAR(mean, 0.0, 4 * sd / std::sqrt(n));  // four standard errors
    EXPECT_NEAR(s, sd, 0.05 * sd);
    if (kind == model::PeriodNoise::kUniform) {
      EXPECT_GE(lo, -std::sqrt(3.0) * sd);
      EXPECT_LE(hi, std::sqrt(3.0) * sd);
      EXPECT_LT(lo, -0.95 * std::sqrt(3.0) * sd);
    }
  }
}

TEST(WingCyclePeriods, ADrawShorterThanTheWingsNeedIsRaisedAndCounted) {
  const model::ActuationParams act;
  const model::TrialPoint p{DegToRad(80), DegToRad(30), 0.25};
  const double shortest = model::MinWingCycle(act, p.wing_amplitude);
  int raised_total = 0;
  for (int rep = 0; rep < 200; ++rep) {
    int raised = 0;
    for (double T :
         model::WingCyclePeriods(Noise(model::PeriodNoise::kNormal, 0.5), act, p, rep, &raised))
      EXPECT_GE(T, shortest);
    raised_total += raised;
  }
  EXPECT_GT(raised_total, 0);
}

TEST(WingCycleStarts, ThePapersPeriodsMoveThePhaseByHalfALegPeriod) {
  const model::ActuationParams act;
  const auto starts = model::WingCycleStarts(act, 0.25, {2.0, 2.0, 2.0});
  ASSERT_EQ(starts.size(), 4u);
  const double want[] = {0.25, 0.75, 0.25, 0.75};
  for (std::size_t k = 0; k < starts.size(); ++k)
    EXPECT_NEAR(model::LegPhaseAt(act, starts[k]), want[k], 1e-12);
}

TEST(Wilson95, KnownIntervals) {
  const model::Interval half = model::Wilson95(5, 10), none = model::Wilson95(0, 10);
  EXPECT_NEAR(half.lo, 0.2366, 1e-4);
  EXPECT_NEAR(half.hi, 0.7634, 1e-4);
  EXPECT_EQ(none.lo, 0.0);
  EXPECT_NEAR(none.hi, 0.2775, 1e-4);
  EXPECT_EQ(model::Wilson95(10, 10).hi, 1.0);
  EXPECT_EQ(model::Wilson95(0, 0).lo, 0.0);
  EXPECT_EQ(model::Wilson95(0, 0).hi, 1.0);
}

TEST(ActuationProfile, RepeatedCyclesCloseBeforeTheNextOpensAndTheLegRunsThroughout) {
  const model::ActuationParams act;
  const model::TrialPoint p{DegToRad(72), DegToRad(30), 0.25};
  const model::ActuationProfile prof(act, p, false, false, {2.1, 1.9});
  ASSERT_EQ(prof.cycles().size(), 3u);
  EXPECT_DOUBLE_EQ(prof.cycles()[1].t_start, 0.2 + 2.1);
  EXPECT_DOUBLE_EQ(prof.cycles()[2].t_start, 0.2 + 2.1 + 1.9);
  EXPECT_DOUBLE_EQ(prof.t_end(), prof.cycles()[2].t_close_end);
  EXPECT_DOUBLE_EQ(prof.t_close_end(), prof.cycles()[0].t_close_end);  // the budget's cycle
  for (const model::WingCycle& c : prof.cycles()) {
    EXPECT_NEAR(prof.wing().Angle(c.t_start - 1e-3), 0.0, 1e-12);
    EXPECT_NEAR(prof.wing().Angle(0.5 * (c.t_stop + c.t_close_start)), p.wing_amplitude, 1e-12);
  }
  EXPECT_EQ(prof.CycleAt(0.0), 0);
  EXPECT_EQ(prof.CycleAt(prof.cycles()[1].t_start), 1);
  EXPECT_GT(prof.strokes().back().t_start, prof.cycles()[2].t_start);  // the leg still strokes
}

/// A repeated template trial at the paper's periods without noise.
model::TrialResult Repeated(double wing, double leg, double phase, int attempts) {
  TrialSpec s = Spec(wing, leg, phase);
  model::RepeatedSettings r;
  r.attempts = attempts;
  s.control.wing_cycle_periods = model::WingCyclePeriods(r, s.actuation, s.point, 0);
  return RunTemplateTrial(s);
}

TEST(TemplateRepeated, WithoutNoiseAFailedFirstAttemptFailsEveryAttempt) {
  // (66, 30, 0.25) fails its single attempt; the next cycles open at phases 0.75, 0.25, ...,
  // the mirror and the same, and the template settles on its back between them.
  ASSERT_EQ(RunTemplateTrial(Spec(66, 30, 0.25)).outcome, model::Outcome::kFailure);
  const model::TrialResult r = Repeated(66, 30, 0.25, 5);
  EXPECT_EQ(r.outcome, model::Outcome::kFailure);
  EXPECT_EQ(r.success_attempt, 0);
  ASSERT_EQ(r.attempts.size(), 5u);
  for (std::size_t k = 0; k < r.attempts.size(); ++k) {
    EXPECT_EQ(r.attempts[k].outcome, model::Outcome::kFailure) << k;
    EXPECT_NEAR(r.attempts[k].phase, k % 2 ? 0.75 : 0.25, 1e-12);
    EXPECT_NEAR(r.attempts[k].margin, r.attempts[0].margin, 1e-9) << "the mirror's budget";
  }
}

TEST(TemplateRepeated, EachAttemptIsTheSingleAttemptAtItsPhase) {
  TrialSpec s = Spec(72, 30, 0.3);
  model::RepeatedSettings r;
  r.noise = model::PeriodNoise::kUniform;
  r.wing_period_noise_sd = 0.23;
  for (long rep = 0; rep < 4; ++rep) {
    s.control.wing_cycle_periods = model::WingCyclePeriods(r, s.actuation, s.point, rep);
    const model::TrialResult all = RunTemplateTrial(s);
    ASSERT_FALSE(all.attempts.empty());
    for (const model::AttemptRecord& a : all.attempts) {
      TrialSpec one = Spec(72, 30, a.phase);
      const model::TrialResult single = RunTemplateTrial(one);
      EXPECT_EQ(single.outcome, a.outcome) << rep << " at phase " << a.phase;
      EXPECT_EQ(single.budget.E_cum, a.E_cum);
    }
    // The trial ends at its first success, and only there.
    const model::AttemptRecord& last = all.attempts.back();
    EXPECT_EQ(all.success_attempt > 0, model::IsRighted(last.outcome));
    if (all.success_attempt > 0) {
      EXPECT_EQ(static_cast<std::size_t>(all.success_attempt), all.attempts.size());
      EXPECT_GE(all.t_success, last.t_start);
    }
    // The row's budget is the first attempt's.
    EXPECT_EQ(all.budget.E_cum, all.attempts.front().E_cum);
  }
}

TEST(TemplateRepeated, TheLedgerClosesOverAllAttempts) {
  const model::TrialResult r = Repeated(66, 30, 0.25, 3);
  const model::Ledger& L = r.ledger;
  const double booked =
      L.wing_motor_work + L.leg_motor_work + L.friction_work + L.impact_work + L.residual;
  EXPECT_NEAR(L.E_final - L.E_initial, booked, 1e-12);
  EXPECT_LT(std::abs(L.residual), 1e-6);
}

}  // namespace
}  // namespace selfright::tmpl
