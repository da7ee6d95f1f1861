// Actuation profiles: the paper's breakpoints, continuity of angle, stroke bookkeeping.
#include "model/actuation.h"

#include <gtest/gtest.h>

#include <cmath>

namespace selfright::model {
namespace {

TEST(ActuationProfile, LegScheduleMatchesFig2B) {
  TrialPoint p;
  p.leg_amplitude = DegToRad(40);
  p.phase = 0.5;
  const ActuationProfile prof(ActuationParams{}, p, false, false);
  const double wl = 2 * p.leg_amplitude / 0.15;
  EXPECT_NEAR(prof.leg().Rate(0.0), wl, 1e-12);  // middle of the first stroke, toward +A_L
  EXPECT_NEAR(prof.leg().Angle(0.075), p.leg_amplitude, 1e-15);
  EXPECT_EQ(prof.leg().Rate(0.2), 0.0);           // hold to 0.325 s
  EXPECT_NEAR(prof.leg().Rate(0.4), -wl, 1e-12);  // stroke to -A_L by 0.475 s
  EXPECT_NEAR(prof.leg().Angle(0.475), -p.leg_amplitude, 1e-15);
  EXPECT_NEAR(prof.leg().NextBreakpoint(0.475), 0.725, 1e-15);
  EXPECT_NEAR(prof.t_wing_start(), 0.4, 1e-15);
  EXPECT_NEAR(prof.t_wing_stop(), 0.4 + DegToRad(76) / DegToRad(300), 1e-15);
}

TEST(ActuationProfile, AnglesAreContinuousAtEveryBreakpoint) {
  TrialPoint p;
  p.phase = 0.37;
  const ActuationProfile prof(ActuationParams{}, p, false, false);
  for (const AngleSchedule* s : {&prof.wing(), &prof.leg()}) {
    for (const ProfileSegment& seg : s->segments()) {
      if (!std::isfinite(seg.t1)) continue;
      EXPECT_NEAR(s->Angle(seg.t1 - 1e-12), s->Angle(seg.t1), 1e-9);
      EXPECT_DOUBLE_EQ(s->Angle(seg.t1), seg.angle1);
    }
  }
  EXPECT_NEAR(prof.wing().Angle(prof.t_close_end()), 0.0, 1e-15);
}

TEST(ActuationProfile, FirstStrokeIsTheOneRunningAtWingStopElseTheNext) {
  TrialPoint p;
  p.wing_amplitude = DegToRad(76);
  p.phase = 0.5;  // wing stop at 0.653 s, leg holding (0.475-0.725): next stroke
  const ActuationProfile good(ActuationParams{}, p, false, false);
  EXPECT_NEAR(good.strokes()[static_cast<std::size_t>(good.first_stroke())].t_start, 0.725, 1e-12);
  p.phase = 0.2;  // wing stop at 0.413 s, inside the 0.325-0.475 stroke
  const ActuationProfile bad(ActuationParams{}, p, false, false);
  EXPECT_NEAR(bad.strokes()[static_cast<std::size_t>(bad.first_stroke())].t_start, 0.325, 1e-12);
}

TEST(ActuationProfile, SingleStrokeHoldsAfterTheFirstStroke) {
  TrialPoint p;
  p.phase = 0.5;
  const ActuationProfile prof(ActuationParams{}, p, true, false);
  const auto& s = prof.strokes()[static_cast<std::size_t>(prof.first_stroke())];
  EXPECT_EQ(prof.leg().Rate(s.t_stop + 0.3), 0.0);
  EXPECT_EQ(prof.leg().Rate(s.t_stop + 0.7), 0.0);
  EXPECT_EQ(static_cast<int>(prof.strokes().size()), prof.first_stroke() + 1);
}

TEST(ActuationProfile, MirroredDirectionMirrorsTheLeg) {
  TrialPoint p;
  ActuationParams a;
  const ActuationProfile plus(a, p, false, false);
  a.leg_first_direction = -1;
  const ActuationProfile minus(a, p, false, false);
  for (double t = 0; t < 2.0; t += 0.0173)
    EXPECT_DOUBLE_EQ(plus.leg().Angle(t), -minus.leg().Angle(t));
}

}  // namespace
}  // namespace selfright::model
