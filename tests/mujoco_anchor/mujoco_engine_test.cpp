// What only the MuJoCo anchor shows: the energy at wing stop against the template's (the anchors'
// diagnostic), its sliding tips' hops, and the generated model. What every anchor shows is in
// tests/anchor/anchor_protocol_test.cpp.
#include "mujoco_anchor/mujoco_engine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <thread>

#include "anchor/anchor_protocol.h"
#include "bullet_anchor/bullet_engine.h"
#include "dynamics/simulator.h"
#include "experiment/config.h"
#include "model/actuation.h"
#include "model/frames.h"

namespace selfright::mujoco_anchor {
namespace {

using model::DegToRad;

model::TrialPoint Point(double wing_deg, double leg_deg, double phase) {
  return model::TrialPoint{DegToRad(wing_deg), DegToRad(leg_deg), phase};
}

TEST(MujocoTrial, EnergyAtWingStopIsTheTemplates) {
  // The bar: the mechanical energy when wing opening stops (the anchor's at the end of the
  // stop's ramp), within 1 mJ of the template's at (76, 40, 0.5). The template's E0 here depends
  // on its pivot rule: the leg stops at t = 0.475 s while both tips slide, and Eq. 21
  // holds the stopped tip fixed whatever friction that takes, where Coulomb friction (mu = 1)
  // lets it slip. Measured: MuJoCo 335.66 mJ, template 334.73 mJ (coulomb), 338.49 mJ (paper).
  // The bar is against the Coulomb rule, the friction law both engines simulate; the paper
  // rule's 2.8 mJ is reported in docs/anchor.md, not hidden by a wider tolerance.
  experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  const model::TrialResult r = RunMujocoTrial(e, Point(76, 40, 0.5));
  e.template_settings.pivot_impulse_rule = model::PivotImpulseRule::kCoulomb;
  const double coulomb_e0 =
      tmpl::RunTemplateTrial(
          tmpl::TrialSpec{e.robot, e.actuation, Point(76, 40, 0.5), e.template_settings, e.control})
          .budget.E0;
  e.template_settings.pivot_impulse_rule = model::PivotImpulseRule::kPaper;
  const double paper_e0 =
      tmpl::RunTemplateTrial(
          tmpl::TrialSpec{e.robot, e.actuation, Point(76, 40, 0.5), e.template_settings, e.control})
          .budget.E0;
  std::printf("E0: MuJoCo %.5f J, template %.5f J (coulomb), %.5f J (paper)\n", r.budget.E0,
              coulomb_e0, paper_e0);
  EXPECT_NEAR(r.budget.E0, coulomb_e0, 1e-3);
  // The rule matters at this cell: the anchor sits nearer the Coulomb rule's E0 than the paper's.
  EXPECT_LT(std::abs(r.budget.E0 - coulomb_e0), std::abs(r.budget.E0 - paper_e0));
}

TEST(MujocoTrial, AirborneAtWingStopSoItsE0DoesNotFollowTheWingAmplitude) {
  // docs/anchor.md, "What E0 and W_wing hold in each engine": at leg 30 deg, phase 0.5, MuJoCo's
  // robot leaves the ground on both tips at theta_W = 64.7 deg, before the wing amplitudes 68
  // and 72 deg part, and is still in the air when the wings stop; the last degrees of opening are
  // then the internal motion of a body in flight, whose centre of mass follows the same ballistic
  // path, so E0 is the same (332.41 mJ). Bullet's robot stays on its tips until about 1 deg
  // before the stop, and its E0 rises with the amplitude.
  const experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  std::vector<model::TrajectorySample> t68, t72;
  const model::TrialResult r68 = RunMujocoTrial(e, Point(68, 30, 0.5), &t68, 1e-4);
  const model::TrialResult r72 = RunMujocoTrial(e, Point(72, 30, 0.5), &t72, 1e-4);
  std::printf("MuJoCo E0: %.5f J at 68 deg, %.5f J at 72 deg\n", r68.budget.E0, r72.budget.E0);
  EXPECT_NEAR(r68.budget.E0, r72.budget.E0, 5e-5);
  const double b68 = bullet_anchor::RunBulletTrial(e, Point(68, 30, 0.5)).budget.E0;
  const double b72 = bullet_anchor::RunBulletTrial(e, Point(72, 30, 0.5)).budget.E0;
  std::printf("Bullet E0: %.5f J at 68 deg, %.5f J at 72 deg\n", b68, b72);
  EXPECT_GT(b72 - b68, 4e-3);
  // In the air: no tip in contact from 10 ms before the nominal wing stop to the end of its ramp,
  // where E0 is taken.
  for (const auto& [traj, wing] : {std::pair{&t68, 68.0}, std::pair{&t72, 72.0}}) {
    const double stop =
        model::ActuationProfile(e.actuation, Point(wing, 30, 0.5), false, false).t_wing_stop();
    long samples = 0;
    for (const model::TrajectorySample& s : *traj) {
      if (s.t < stop - 0.01 || s.t > stop + 0.5 * e.anchor.motor_ramp) continue;
      ++samples;
      EXPECT_EQ(s.mode, "off/off") << "wing " << wing << " deg, t = " << s.t;
    }
    EXPECT_GT(samples, 100);
  }
}

/// Wing-tip lift-offs (more than the 10 um touch rule) before the wing opening stops, as the
/// trial's diagnostics count them, checked against its event log.
long WingTipLiftoffsBeforeWingStop(const model::TrialResult& r, const experiment::ExperimentSpec& e,
                                   const model::TrialPoint& p) {
  const model::ActuationProfile prof(e.actuation, p, false, false);
  long n = 0;
  for (const auto& ev : r.events) {
    if (ev.kind == model::EventKind::kLiftoff && model::IsWingTip(ev.tip) &&
        ev.t <= prof.t_wing_stop())
      ++n;
  }
  EXPECT_EQ(r.anchor.wing_tip_liftoffs_before_wing_stop, n) << r.engine;
  return r.anchor.wing_tip_liftoffs_before_wing_stop;
}

TEST(MujocoTrial, SlidingTipsHopWithFrictionAsItsConvexContactModelSays) {
  // docs/anchor.md ("Bullet against MuJoCo"): MuJoCo's sliding tips hop during the opening, and
  // the hops grow with friction. MuJoCo's computation chapter says why: its convex contact
  // model lets normal force and normal velocity be positive together, and slip starts only with
  // some normal motion. Measured at (70, 40, 0.5): frictionless, MuJoCo's tips leave the ground
  // only where Bullet's do (2 lift-offs, both tips at 0.6295 s); at mu = 1, 97 in MuJoCo and
  // still 2 in Bullet. If a MuJoCo setting or version removes the hops, this fails and the
  // docs' account of the phase-0.5 landings must be redone.
  experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  const model::TrialPoint p = Point(70, 40, 0.5);
  e.robot.friction = 0;
  const long frictionless = WingTipLiftoffsBeforeWingStop(RunMujocoTrial(e, p), e, p);
  const long bullet_frictionless =
      WingTipLiftoffsBeforeWingStop(bullet_anchor::RunBulletTrial(e, p), e, p);
  e.robot.friction = 1;
  const long sliding = WingTipLiftoffsBeforeWingStop(RunMujocoTrial(e, p), e, p);
  const long bullet_sliding =
      WingTipLiftoffsBeforeWingStop(bullet_anchor::RunBulletTrial(e, p), e, p);
  std::printf(
      "wing-tip lift-offs before the wing stop: MuJoCo %ld (mu 0), %ld (mu 1); Bullet %ld, %ld\n",
      frictionless, sliding, bullet_frictionless, bullet_sliding);
  EXPECT_EQ(frictionless, bullet_frictionless);
  EXPECT_EQ(bullet_sliding, bullet_frictionless);
  EXPECT_GT(sliding, 10 * bullet_sliding);  // tens of hops, not a few
}

TEST(MujocoModel, TheGeneratedModelLoadsInMujoco) {
  const experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  const anchor::AnchorTrialSpec s = anchor::MakeAnchorTrialSpec(e, Point(76, 40, 0.5));
  const std::string xml = ModelXml(s, e.mujoco);
  EXPECT_NE(xml.find("<mujoco model=\"selfright_robot\">"), std::string::npos);
  EXPECT_NE(xml.find("timestep=\"" + model::FormatDouble(e.mujoco.time_step) + "\""),
            std::string::npos);
  const auto engine =
      MujocoFactory(s, e.mujoco)(anchor::AnchorPose{DegToRad(30), 0, 0}, {0, -9.81});
  // The keyframe puts the tips on the ground: the wing-tip centres at the tip radius.
  EXPECT_NEAR(engine->observation().contact_centre[anchor::kAnchorLeftWing].z, e.anchor.tip_radius,
              1e-12);
  EXPECT_NEAR(engine->observation().joint_angle[anchor::kAnchorRightWing], DegToRad(30), 1e-12);
}

}  // namespace
}  // namespace selfright::mujoco_anchor
