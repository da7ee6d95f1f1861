// The Bullet anchor: scene checks (rest, drop, incline), symmetric trial, tracking, determinism,
// ledger. Tolerances are stated beside each check with the measured value.
#include "bullet_anchor/anchor_trial.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <thread>

#include "model/actuation.h"
#include "model/config.h"
#include "model/frames.h"

namespace selfright::anchor {
namespace {

using model::DegToRad;

AnchorTrialSpec Spec(double wing_deg, double leg_deg, double phase) {
  const model::ExperimentSpec e = model::LoadPaperConfig();
  return MakeAnchorTrialSpec(e, model::TrialPoint{DegToRad(wing_deg), DegToRad(leg_deg), phase});
}

TEST(AnchorScene, RestsOnBothTipsWithoutDrift) {
  const SceneProbe p = ProbeRest(Spec(70, 0, 0), DegToRad(70), 1.0);
  EXPECT_LT(p.max_drift, 1e-5);  // the 0.01 mm in 1 s
  EXPECT_LT(p.max_penetration, 1e-4);
}

TEST(AnchorScene, DropReboundShrinksWithSolverIterations) {
  // A 2 cm drop (0.63 m/s impact) with restitution 0. At the default 100 iterations the
  // sequential-impulse solver does not converge the momentum transfer through the light wings,
  // and the stretched hinges push the body back up: measured effective restitution 0.20 and a
  // CoM rise of 0.8 mm. At 1000 iterations: 0.018 and 7 um (docs/anchor.md). Both bounds are
  // set just above the measured values, so a change in either direction shows.
  AnchorTrialSpec s = Spec(70, 0, 0);
  const SceneProbe p100 = ProbeDrop(s, DegToRad(70), 0.02, 0.5);
  s.bullet.solver_iterations = 1000;
  const SceneProbe p1000 = ProbeDrop(s, DegToRad(70), 0.02, 0.5);
  std::printf("drop: restitution %.4f / %.4f, CoM rise %.2e / %.2e m (100 / 1000 iterations)\n", p100.restitution,
              p1000.restitution, p100.max_rebound, p1000.max_rebound);
  EXPECT_LT(p100.restitution, 0.25);
  EXPECT_LT(p100.max_rebound, 1e-3);
  EXPECT_LT(p1000.restitution, 0.03);
  EXPECT_LT(p1000.max_rebound, 2e-5);
  EXPECT_LT(p1000.restitution, 0.5 * p100.restitution);
  EXPECT_LT(p100.max_penetration, 1e-4);
}

TEST(AnchorScene, FrictionOneSticksAt44AndSlidesAt46Degrees) {
  const AnchorTrialSpec s = Spec(30, 0, 0);
  const SlopeProbe stick = ProbeIncline(s, DegToRad(30), DegToRad(44), 0.5);
  EXPECT_LT(std::abs(stick.displacement), 1e-4);
  const double T = 0.5, incline = DegToRad(46);
  const SlopeProbe slide = ProbeIncline(s, DegToRad(30), incline, T);
  const double expected = 9.81 * (std::sin(incline) - std::cos(incline));
  EXPECT_NEAR(slide.acceleration, expected, 0.01 * expected);
}

TEST(AnchorTrial, SymmetricTrialDoesNotRoll) {
  // Leg still. The sequential-impulse solver treats the two tips in order, so the wing start and
  // the landing leave a small asymmetry: measured 0.09 deg of roll before the wings close at 100
  // iterations (0.004 deg at 1000). While the wings close the robot tips over by ~10 deg
  // (docs/anchor.md), so the bound applies before closing.
  const AnchorTrialSpec s = Spec(74, 0, 0.5);
  std::vector<model::TrajectorySample> traj;
  const model::TrialResult r = RunAnchorTrial(s, &traj, 10);
  const double t_close = 0.4 + DegToRad(74) / s.actuation.wing_opening_speed + s.actuation.wing_hold;
  double worst = 0;
  for (const auto& x : traj) {
    if (x.t < t_close) worst = std::max(worst, std::abs(x.roll));
  }
  EXPECT_LT(worst, DegToRad(0.2));
  EXPECT_TRUE(r.side.empty());
}

TEST(AnchorTrial, JointsTrackTheProfilesWithinHalfADegree) {
  for (double leg : {20.0, 60.0}) {
    for (double phase : {0.25, 0.5}) {
      const model::TrialResult r = RunAnchorTrial(Spec(80, leg, phase));
      EXPECT_LT(r.anchor.max_tracking_error_wing, DegToRad(0.5));
      EXPECT_LT(r.anchor.max_tracking_error_leg, DegToRad(0.5));
      EXPECT_LT(r.anchor.max_out_of_plane, 1e-12);
    }
  }
}

TEST(AnchorTrial, SameTrialTwiceAndInTwoThreadsIsBitIdentical) {
  const AnchorTrialSpec s = Spec(76, 40, 0.25);
  const model::TrialResult a = RunAnchorTrial(s), b = RunAnchorTrial(s);
  model::TrialResult c, d;
  const model::TrialResult& cc = c;
  std::thread t1([&] { c = RunAnchorTrial(s); });
  std::thread t2([&] { d = RunAnchorTrial(Spec(70, 30, 0.5)); });
  t1.join();
  t2.join();
  for (const model::TrialResult* x : {&b, &cc}) {
    EXPECT_EQ(a.t_end, x->t_end);
    EXPECT_EQ(a.ledger.E_final, x->ledger.E_final);
    EXPECT_EQ(a.budget.E_cum, x->budget.E_cum);
    EXPECT_EQ(a.events.size(), x->events.size());
  }
}

TEST(AnchorTrial, LedgerClosesWithinAMillijoule) {
  // E(end) - E(0) against the joints' feedback work plus the contact impulses' work, each at
  // mean step velocities. Measured on these cells: |residual| <= 1.1e-4 J of ~0.5 J of work.
  for (double leg : {20.0, 40.0, 60.0}) {
    const model::TrialResult r = RunAnchorTrial(Spec(76, leg, 0.5));
    EXPECT_LT(std::abs(r.ledger.residual), 1e-3) << "leg " << leg;
    EXPECT_LT(r.ledger.impact_work, 0);  // the ground only takes
  }
}

TEST(AnchorTrial, ZeroRampRunsAndIsLabelled) {
  AnchorTrialSpec s = Spec(76, 40, 0.5);
  s.bullet.motor_ramp = 0;
  const model::TrialResult r = RunAnchorTrial(s);
  EXPECT_EQ(r.anchor.ramp, 0.0);
  EXPECT_NE(r.outcome, model::Outcome::kNumericalFault) << r.reason;
}

TEST(AnchorTrial, AgreesWithTheTemplateOnAGoodPhaseCell) {
  // The template rolls left at 0.792 s in its first stroke at (76, 40, 0.5); so does the anchor.
  const model::TrialResult r = RunAnchorTrial(Spec(76, 40, 0.5));
  EXPECT_EQ(r.outcome, model::Outcome::kSuccess);
  EXPECT_EQ(r.side, "left");
  EXPECT_NEAR(r.t_success, 0.792, 0.02);
}

}  // namespace
}  // namespace selfright::anchor

namespace selfright::anchor {
namespace {

double LegAngleAt(const std::vector<model::TrajectorySample>& traj, double t) {
  for (const auto& s : traj) {
    if (s.t >= t - 1e-9) return s.theta_L;
  }
  return traj.back().theta_L;
}

// Sec. VI control in the anchor: after wing stop the leg holds until the first wing-tip contact
// onset, then strokes at once (its ramp starts on the step after the contact). Without control
// the same trial's leg is still holding then.
TEST(AnchorTrial, ControlStartsTheLegStrokeAtTheFirstCollisionAfterWingStop) {
  AnchorTrialSpec s = MakeAnchorTrialSpec(model::LoadPaperConfig(), model::TrialPoint{DegToRad(72), DegToRad(40), 0.5});
  std::vector<model::TrajectorySample> free_traj, ctl_traj;
  const model::TrialResult free_run = RunAnchorTrial(s, &free_traj, 1);
  s.control.strategy = model::ControlStrategy::kLegAfterCollision;
  const model::TrialResult ctl = RunAnchorTrial(s, &ctl_traj, 1);
  const model::ActuationProfile prof(s.actuation, s.point, false, true);
  const double t_stop = prof.t_wing_stop() + 0.5 * s.bullet.motor_ramp;
  double t_c = -1;
  for (const auto& e : ctl.events) {
    if (e.t > t_stop && e.kind == "contact_onset" && (e.tip == "left" || e.tip == "right")) {
      t_c = e.t;
      break;
    }
  }
  ASSERT_GT(t_c, 0) << "no wing-tip collision after wing stop";
  EXPECT_EQ(ctl.counts.count("control_deferred"), 0u);  // the leg was holding: no deferral
  const double before = LegAngleAt(ctl_traj, t_c - 0.005), at = LegAngleAt(ctl_traj, t_c);
  const double after = LegAngleAt(ctl_traj, t_c + s.bullet.motor_ramp + 0.02);
  EXPECT_LT(std::abs(at - before), DegToRad(0.5)) << "the leg moved before the collision";
  EXPECT_GT(std::abs(after - at), DegToRad(3.0)) << "the leg did not stroke after the collision";
  // Without control the leg is still holding over the same interval.
  EXPECT_LT(std::abs(LegAngleAt(free_traj, t_c + s.bullet.motor_ramp + 0.02) - LegAngleAt(free_traj, t_c)), DegToRad(0.5));
  EXPECT_NE(free_run.budget.W_start, ctl.budget.W_start);
}

}  // namespace
}  // namespace selfright::anchor
