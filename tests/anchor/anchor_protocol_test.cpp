// What every anchor must show, checked the same way for each engine: rest,
// drop, incline, the symmetric trial, joint tracking, determinism across threads, the ledger, a
// zero ramp, the paper's good-phase cell and the Sec. VI control. Engine-specific checks live in
// tests/bullet_anchor/ and tests/mujoco_anchor/. Each bound is stated beside what the engine
// measures with its default settings (docs/anchor.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <utility>

#include "anchor/anchor_probes.h"
#include "bullet_anchor/bullet_engine.h"
#include "experiment/config.h"
#include "model/actuation.h"
#include "model/frames.h"
#include "mujoco_anchor/mujoco_engine.h"

namespace selfright::anchor {
namespace {

using namespace model;
using namespace experiment;
using namespace bullet_anchor;
using namespace mujoco_anchor;

/// One engine and the bounds its soft or hard contacts allow.
struct EngineCase {
  std::string name;
  AnchorEngineFactory (*factory)(const AnchorTrialSpec&, const ExperimentSpec&);
  TrialResult (*run)(const ExperimentSpec&, const TrialPoint&, std::vector<TrajectorySample>*,
                     double);
  double drop_rise_m;  ///< CoM rise after the 2 cm drop: Bullet's rigid contact ~1e-11 m, MuJoCo's
                       ///< soft one 0.12 mm
  double penetration_m;  ///< deepest tip: Bullet ~1e-11 m, MuJoCo 0.12 mm at the drop's impact
  double tracking_deg;   ///< joint tracking: Bullet's direct solve ~1e-11 deg, MuJoCo's soft drives
                         ///< 0.004 deg
};

AnchorEngineFactory BulletOf(const AnchorTrialSpec& s, const ExperimentSpec& e) {
  return bullet_anchor::BulletFactory(s, e.bullet);
}
/// The Bullet anchor in reduced coordinates (one btMultiBody, `bullet.coordinates = "reduced"`).
ExperimentSpec Reduced(ExperimentSpec e) {
  e.bullet.coordinates = BulletCoordinates::kReduced;
  return e;
}
AnchorEngineFactory BulletReducedOf(const AnchorTrialSpec& s, const ExperimentSpec& e) {
  return bullet_anchor::BulletFactory(s, Reduced(e).bullet);
}
TrialResult RunBulletReduced(const ExperimentSpec& e, const TrialPoint& p,
                             std::vector<TrajectorySample>* t, double dt) {
  return bullet_anchor::RunBulletTrial(Reduced(e), p, t, dt);
}
AnchorEngineFactory MujocoOf(const AnchorTrialSpec& s, const ExperimentSpec& e) {
  return mujoco_anchor::MujocoFactory(s, e.mujoco);
}

const EngineCase kEngines[] = {
    {"bullet", &BulletOf, &bullet_anchor::RunBulletTrial, 1e-5, 1e-4, 0.01},
    {"bullet_reduced", &BulletReducedOf, &RunBulletReduced, 1e-5, 1e-4, 0.01},
    {"mujoco", &MujocoOf, &mujoco_anchor::RunMujocoTrial, 2e-4, 2e-4, 0.05},
};

TrialPoint Point(double wing_deg, double leg_deg, double phase) {
  return TrialPoint{DegToRad(wing_deg), DegToRad(leg_deg), phase};
}

class AnchorConformance : public ::testing::TestWithParam<EngineCase> {
 protected:
  ExperimentSpec e = LoadPaperConfig();
  AnchorTrialSpec spec = MakeAnchorTrialSpec(e, Point(70, 0, 0));
  AnchorEngineFactory make() const { return GetParam().factory(spec, e); }
  TrialResult Run(const TrialPoint& p, std::vector<TrajectorySample>* traj = nullptr,
                  double dt = 1e-3) const {
    return GetParam().run(e, p, traj, dt);
  }
};

TEST_P(AnchorConformance, RestsOnBothTipsWithoutDrift) {
  const SceneProbe p = ProbeRest(spec, make(), DegToRad(70), 1.0);
  std::printf("%s rest: drift %.3g m, penetration %.3g m\n", GetParam().name.c_str(), p.max_drift,
              p.max_penetration);
  EXPECT_LT(p.max_drift, 1e-5);  // the issues' 0.01 mm in 1 s
  EXPECT_LT(p.max_penetration, 1e-4);
}

TEST_P(AnchorConformance, ATipTouchesWithinTenMicrometresOfTheGround) {
  // Contact events mean the same in every engine: a part touches while its contact sphere is
  // within kAnchorTouchDistance of the ground, whether or not the engine's contact acts yet.
  // MuJoCo lists a sphere-plane contact only once it penetrates unless the geoms have a margin;
  // without one this test's 5 um lift reads as off the ground there.
  for (const auto& [lift, touching] : {std::pair<double, bool>{0.0, true},
                                       {0.5 * kAnchorTouchDistance, true},
                                       {2 * kAnchorTouchDistance, false}}) {
    const std::unique_ptr<AnchorEngine> engine =
        make()(AnchorPose{DegToRad(70), 0, lift}, PlanarVector{0, -9.81});
    AnchorDrive hold;
    hold.angle = {0.0, DegToRad(70), DegToRad(70), 0.0};
    hold.angle_end = hold.angle;
    engine->Drive(hold);
    engine->Step();  // one step falls 5e-8 m: the lift stays what it was
    for (int tip : {kAnchorLeftWing, kAnchorRightWing}) {
      EXPECT_EQ(engine->observation().touching[static_cast<std::size_t>(tip)], touching)
          << GetParam().name << ", " << AnchorPartName(tip) << " tip lifted " << lift << " m";
    }
  }
}

TEST_P(AnchorConformance, DropOntoTheTipsIsPlastic) {
  // A 2 cm drop (0.63 m/s impact) with restitution 0: effective restitution <= 0.02 (the anchors'
  // bar). Measured: Bullet 4e-8, MuJoCo 0.0096.
  const SceneProbe p = ProbeDrop(spec, make(), DegToRad(70), 0.02, 0.5);
  std::printf("%s drop: restitution %.3g, CoM rise %.3g m, penetration %.3g m\n",
              GetParam().name.c_str(), p.restitution, p.max_rebound, p.max_penetration);
  EXPECT_LE(p.restitution, 0.02);
  EXPECT_LT(p.max_rebound, GetParam().drop_rise_m);
  EXPECT_LT(p.max_penetration, GetParam().penetration_m);
}

TEST_P(AnchorConformance, FrictionOneSticksAt44AndSlidesAt46Degrees) {
  // Held on both tips on a slope: at 44 deg it stays (MuJoCo's regularized friction creeps
  // 0.02 mm in 0.5 s at impratio 10), at 46 deg it slides at g (sin - mu cos) within 2 %.
  spec = MakeAnchorTrialSpec(e, Point(30, 0, 0));
  const SlopeProbe stick = ProbeIncline(spec, make(), DegToRad(30), DegToRad(44), 0.5);
  EXPECT_LT(std::abs(stick.displacement), 1e-4);
  const double incline = DegToRad(46);
  const SlopeProbe slide = ProbeIncline(spec, make(), DegToRad(30), incline, 0.5);
  const double expected = 9.81 * (std::sin(incline) - std::cos(incline));
  std::printf("%s incline: 44 deg moves %.3g m; 46 deg slides at %.5f m/s^2 against %.5f\n",
              GetParam().name.c_str(), stick.displacement, slide.acceleration, expected);
  EXPECT_NEAR(slide.acceleration, expected, 0.02 * expected);
}

TEST_P(AnchorConformance, SymmetricTrialStaysSymmetricUntilTheWingsClose) {
  // Leg still: nothing breaks the mirror symmetry, so the body must not roll while the wings
  // open and hold (bar: roll <= 0.01 deg; measured ~1e-11 deg in both engines).
  std::vector<TrajectorySample> traj;
  const TrialPoint p = Point(74, 0, 0.5);
  const TrialResult r = Run(p, &traj);
  const ActuationProfile prof(e.actuation, p, false, false);
  double worst = 0;
  for (const auto& x : traj) {
    if (x.t < prof.t_close_start()) worst = std::max(worst, std::abs(x.roll));
  }
  std::printf("%s symmetric trial: roll <= %.3g deg before closing\n", GetParam().name.c_str(),
              RadToDeg(worst));
  EXPECT_LE(worst, DegToRad(0.01));
  EXPECT_TRUE(r.side.empty());
}

TEST_P(AnchorConformance, JointsTrackTheProfiles) {
  // The bar is 0.5 deg; each engine is held to what it does (EngineCase::tracking_deg).
  for (double leg : {20.0, 60.0}) {
    for (double phase : {0.25, 0.5}) {
      const TrialResult r = Run(Point(80, leg, phase));
      std::printf("%s tracking (80, %g, %g): wing %.3g deg, leg %.3g deg\n",
                  GetParam().name.c_str(), leg, phase, RadToDeg(r.anchor.max_tracking_error_wing),
                  RadToDeg(r.anchor.max_tracking_error_leg));
      EXPECT_LT(r.anchor.max_tracking_error_wing, DegToRad(GetParam().tracking_deg));
      EXPECT_LT(r.anchor.max_tracking_error_leg, DegToRad(GetParam().tracking_deg));
    }
  }
}

TEST_P(AnchorConformance, SameTrialTwiceAndInTwoThreadsIsBitIdentical) {
  const TrialResult a = Run(Point(76, 40, 0.25)), b = Run(Point(76, 40, 0.25));
  TrialResult c, d;
  const TrialResult& cc = c;
  std::thread t1([&] { c = Run(Point(76, 40, 0.25)); });
  std::thread t2([&] { d = Run(Point(70, 30, 0.5)); });
  t1.join();
  t2.join();
  for (const TrialResult* x : {&b, &cc}) {
    EXPECT_EQ(a.t_end, x->t_end);
    EXPECT_EQ(a.ledger.E_final, x->ledger.E_final);
    EXPECT_EQ(a.budget.E_cum, x->budget.E_cum);
    EXPECT_EQ(a.events.size(), x->events.size());
  }
}

TEST_P(AnchorConformance, LedgerClosesWithinAMillijoule) {
  // E(end) - E(0) against the drives' and the ground's work, each from the engine's own forces
  // or impulses at mean step velocities (first order in dt). Measured: Bullet 1.2e-4 J, MuJoCo
  // 2e-5 J, of ~0.5 J of motor work.
  for (double leg : {20.0, 40.0, 60.0}) {
    const TrialResult r = Run(Point(76, leg, 0.5));
    std::printf("%s ledger (76, %g, 0.5): residual %.3g J\n", GetParam().name.c_str(), leg,
                r.ledger.residual);
    EXPECT_LT(std::abs(r.ledger.residual), 1e-3) << "leg " << leg;
    // The ground only takes, in all. Its split depends on the engine's contact: MuJoCo's convex
    // soft contact lifts a sliding tip, so its normal forces alone do net positive work (+0.3 to
    // +1.8 mJ here), paid for by friction.
    EXPECT_LT(r.ledger.impact_work + r.ledger.friction_work, 0) << "leg " << leg;
    // The tips slide while the wings open (docs/anchor.md): friction takes energy.
    EXPECT_LT(r.ledger.friction_work, -0.01) << "leg " << leg;
  }
}

TEST_P(AnchorConformance, ZeroRampRunsAndIsLabelled) {
  e.anchor.motor_ramp = 0;
  const TrialResult r = Run(Point(76, 40, 0.5));
  EXPECT_EQ(r.anchor.ramp, 0.0);
  EXPECT_NE(r.outcome, Outcome::kNumericalFault) << r.reason;
}

TEST_P(AnchorConformance, AgreesWithTheTemplateOnAGoodPhaseCell) {
  // The template rolls left at 0.792 s in its first stroke at (76, 40, 0.5). Measured: Bullet
  // 0.783 s, MuJoCo 0.780 s (the anchors' motors take 10 ms to stop; the template's stop at once).
  const TrialResult r = Run(Point(76, 40, 0.5));
  std::printf("%s (76, 40, 0.5): %s %s at %.4f s\n", GetParam().name.c_str(),
              OutcomeName(r.outcome), r.side.c_str(), r.t_success);
  EXPECT_EQ(r.outcome, Outcome::kSuccess);
  EXPECT_EQ(r.side, "left");
  EXPECT_NEAR(r.t_success, 0.792, 0.02);
}

double LegAngleAt(const std::vector<TrajectorySample>& traj, double t) {
  for (const auto& s : traj) {
    if (s.t >= t - 1e-9) return s.theta_L;
  }
  return traj.back().theta_L;
}

// Sec. VI control: after wing stop the leg holds until the first wing-tip contact onset, then
// strokes at once (its ramp starts on the step after the contact). Without control the same
// trial's leg is still holding then.
TEST_P(AnchorConformance, ControlStartsTheLegStrokeAtTheFirstCollisionAfterWingStop) {
  const TrialPoint p = Point(72, 40, 0.5);
  std::vector<TrajectorySample> free_traj, ctl_traj;
  const TrialResult free_run = Run(p, &free_traj, 1e-4);
  e.control.strategy = ControlStrategy::kLegAfterCollision;
  const TrialResult ctl = Run(p, &ctl_traj, 1e-4);
  const ActuationProfile prof(e.actuation, p, false, true);
  const double ramp = e.anchor.motor_ramp, t_stop = prof.t_wing_stop() + 0.5 * ramp;
  double t_c = -1;
  for (const auto& ev : ctl.events) {
    if (ev.t > t_stop && ev.kind == model::EventKind::kContactOnset && model::IsWingTip(ev.tip)) {
      t_c = ev.t;
      break;
    }
  }
  ASSERT_GT(t_c, 0) << "no wing-tip collision after wing stop";
  EXPECT_EQ(ctl.counts.count("control_deferred"), 0u);  // the leg was holding: no deferral
  const double before = LegAngleAt(ctl_traj, t_c - 0.005), at = LegAngleAt(ctl_traj, t_c);
  const double after = LegAngleAt(ctl_traj, t_c + ramp + 0.02);
  EXPECT_LT(std::abs(at - before), DegToRad(0.5)) << "the leg moved before the collision";
  EXPECT_GT(std::abs(after - at), DegToRad(3.0)) << "the leg did not stroke after the collision";
  // Without control the leg is still holding over the same interval.
  EXPECT_LT(std::abs(LegAngleAt(free_traj, t_c + ramp + 0.02) - LegAngleAt(free_traj, t_c)),
            DegToRad(0.5));
  EXPECT_NE(free_run.budget.W_start, ctl.budget.W_start);
}

// Repeated attempts: the robot goes on from the state its failed cycle left; the first cycle is
// the single attempt itself (same profiles until the wings close), so its budget is that trial's.
TEST_P(AnchorConformance, RepeatedAttemptsRunOnFromTheFirstCycle) {
  const TrialPoint p = Point(66, 30, 0.25);
  const TrialResult single = Run(p), good = Run(Point(76, 40, 0.5));
  ASSERT_EQ(single.outcome, Outcome::kFailure);
  e.control.wing_cycle_periods = {2.0, 2.0};
  const TrialResult r = Run(p);
  EXPECT_EQ(r.budget.E_cum, single.budget.E_cum);
  EXPECT_EQ(r.budget.W_wing, single.budget.W_wing);
  EXPECT_GT(r.t_end, 2 * 2.0 + single.t_end - 0.2) << "all three cycles ran";
  ASSERT_EQ(r.attempts.size(),
            IsRighted(r.outcome) ? static_cast<std::size_t>(r.success_attempt) : 3u);
  EXPECT_NEAR(r.attempts[0].phase, 0.25, 1e-12);
  if (r.attempts.size() > 1) {
    EXPECT_NEAR(r.attempts[1].phase, 0.75, 1e-9);
  }
  for (const model::AttemptRecord& a : r.attempts) EXPECT_TRUE(std::isnan(a.E_cum));
  std::printf("%s repeated (66, 30, 0.25): %s, success attempt %d, t_end %.3f s\n",
              GetParam().name.c_str(), OutcomeName(r.outcome), r.success_attempt, r.t_end);
  // A first-cycle success ends the trial where the single attempt's does.
  const TrialResult good_repeated = Run(Point(76, 40, 0.5));
  EXPECT_EQ(good_repeated.success_attempt, 1);
  EXPECT_EQ(good_repeated.t_success, good.t_success);
}

INSTANTIATE_TEST_SUITE_P(Engines, AnchorConformance, ::testing::ValuesIn(kEngines),
                         [](const ::testing::TestParamInfo<EngineCase>& i) {
                           return i.param.name;
                         });

}  // namespace
}  // namespace selfright::anchor
