// The physical-validity checks: each refuses what it names on made-up inputs and lets a clean
// trial through; on the engines, the two trials found to make energy are refused, a trial of the
// paper's grid is not, and the refusal never counts as an outcome.
#include "anchor/physical_validity.h"

#include <gtest/gtest.h>

#include <string>

#include "bullet_anchor/bullet_engine.h"
#include "experiment/config.h"
#include "model/frames.h"
#include "mujoco_anchor/mujoco_engine.h"

namespace selfright::anchor {
namespace {

using model::InvalidCheckOf;

TEST(WorkTrace, KeepsThePeakAndTheLargestRiseAfterALow) {
  WorkTrace w(0.0);
  w.Add(0.1, -0.5);  // sum -0.5: the low
  w.Add(0.2, 0.3);   // -0.2
  w.Add(0.3, -1.0);  // -1.2: a lower low
  w.Add(0.4, 0.9);   // -0.3: a rise of 0.9 from 0.3 s
  w.Add(0.5, -0.1);  // -0.4
  EXPECT_DOUBLE_EQ(w.total(), -0.4);
  EXPECT_DOUBLE_EQ(w.peak(), 0.0);  // never above the start
  EXPECT_NEAR(w.rise(), 0.9, 1e-15);
  EXPECT_DOUBLE_EQ(w.rise_from(), 0.3);
  EXPECT_DOUBLE_EQ(w.rise_to(), 0.4);
}

ValidityInput Clean() {
  ValidityInput in;
  in.ground.Add(0.1, -0.2);
  in.friction.Add(0.1, -0.15);
  in.e0_taken = true;
  in.t_wing_stop = 0.65;
  in.E0 = 0.33;
  in.E_rest = 0.32;
  in.stroke_stopped = true;
  in.W_stop = -0.01;
  return in;
}

TEST(PhysicalValidity, ACleanTrialPasses) { EXPECT_EQ(PhysicalValidityReason(Clean()), ""); }

TEST(PhysicalValidity, EachCheckRefusesWhatItNames) {
  ValidityInput rise = Clean();
  rise.ground.Add(0.2, 0.05);  // 50 mJ back from a rigid ground
  EXPECT_EQ(InvalidCheckOf(PhysicalValidityReason(rise)), "contacts_make_energy")
      << PhysicalValidityReason(rise);
  // The same rise within what a compliant contact could have stored passes.
  rise.contact_store = 0.06;
  EXPECT_EQ(PhysicalValidityReason(rise), "");

  ValidityInput friction;
  friction.friction.Add(0.3, 0.002);
  friction.ground.Add(0.3, -0.1);
  const std::string why = PhysicalValidityReason(friction);
  EXPECT_EQ(InvalidCheckOf(why), "friction_makes_energy") << why;
  EXPECT_NE(why.find("+2.000 mJ at 0.3000 s"), std::string::npos) << why;

  ValidityInput below = Clean();
  below.E0 = below.E_rest - 0.291;  // the 1e-15 s ramp's -291 mJ
  EXPECT_EQ(InvalidCheckOf(PhysicalValidityReason(below)), "energy_below_rest");
  below.e0_taken = false;  // the wings never stopped: nothing to check
  EXPECT_EQ(PhysicalValidityReason(below), "");

  ValidityInput stop = Clean();
  stop.W_stop = 0.002;
  stop.W_stop_bound = 0.0015;
  EXPECT_EQ(InvalidCheckOf(PhysicalValidityReason(stop)), "stopping_motor_makes_energy");
  stop.W_stop_bound = 0.0025;  // the leg's weight accounts for it
  EXPECT_EQ(PhysicalValidityReason(stop), "");
}

model::TrialPoint Point(double wing_deg, double leg_deg, double phase) {
  return {model::DegToRad(wing_deg), model::DegToRad(leg_deg), phase};
}

TEST(PhysicalValidity, BulletsStiffWingSpringTrialIsRefusedNotASuccess) {
  // The validity config's stiff spring at (70, 30, 0.25) single stroke: Bullet's tips give the
  // robot 274 mJ by friction (measured), and the robot would have rolled over on it.
  experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  e.anchor.wing_spring_stiffness = 30;
  e.anchor.wing_spring_damping = 0.02;
  e.control.single_stroke = true;
  const model::TrialResult r = bullet_anchor::RunBulletTrial(e, Point(70, 30, 0.25), nullptr, 1e-3);
  EXPECT_EQ(r.outcome, model::Outcome::kInvalid) << r.reason;
  EXPECT_FALSE(model::IsValidOutcome(r.outcome));
  EXPECT_EQ(InvalidCheckOf(r.reason), "friction_makes_energy") << r.reason;
  EXPECT_GT(r.ledger.friction_work, 0.1);
}

TEST(PhysicalValidity, ATinyMotorRampIsNeverAnOutcomeWithNegativeWingWork) {
  // A 1e-15 s ramp makes the drives' acceleration feed-forward 1e15 times the rate step: Bullet's
  // trial comes out with W_wing = -326 mJ, MuJoCo's faults. Neither is an outcome.
  experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  e.anchor.motor_ramp = 1e-15;
  const model::TrialPoint p = Point(76, 40, 0.5);
  for (const model::TrialResult& r : {bullet_anchor::RunBulletTrial(e, p, nullptr, 1e-3),
                                      mujoco_anchor::RunMujocoTrial(e, p, nullptr, 1e-3)}) {
    EXPECT_FALSE(model::IsValidOutcome(r.outcome) && r.budget.W_wing < 0)
        << r.engine << ": " << model::OutcomeName(r.outcome) << ", W_wing " << r.budget.W_wing;
    EXPECT_FALSE(model::IsValidOutcome(r.outcome)) << r.engine << ": " << r.reason;
  }
}

TEST(PhysicalValidity, ThePaperGridsTrialsPass) {
  // Both engines' default contacts on a good- and a bad-phase cell: well within the checks
  // (Bullet's rigid contact rises by 0.04 mJ at most on the grid, MuJoCo's soft one by 0.37 mJ
  // against the 1.7 mJ or more its contacts could hold).
  const experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  for (const model::TrialPoint& p : {Point(76, 40, 0.5), Point(72, 50, 0.25)}) {
    for (const model::TrialResult& r : {bullet_anchor::RunBulletTrial(e, p, nullptr, 1e-3),
                                        mujoco_anchor::RunMujocoTrial(e, p, nullptr, 1e-3)}) {
      EXPECT_TRUE(model::IsValidOutcome(r.outcome)) << r.engine << ": " << r.reason;
      EXPECT_LE(r.anchor.ground_work_peak, kValidityEnergyTolerance) << r.engine;
      EXPECT_LT(r.ledger.friction_work, 0) << r.engine;
    }
  }
}

}  // namespace
}  // namespace selfright::anchor
