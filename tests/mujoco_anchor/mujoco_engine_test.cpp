// What only the MuJoCo anchor shows: the energy at wing stop against the template's (issue 14's
// diagnostic) and the generated model. What every anchor shows is in
// tests/model/anchor_protocol_test.cpp.
#include "mujoco_anchor/mujoco_engine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <thread>

#include "model/actuation.h"
#include "model/anchor_protocol.h"
#include "model/config.h"
#include "model/frames.h"
#include "dynamics/simulator.h"

namespace selfright::mujoco_anchor {
namespace {

using model::DegToRad;

model::TrialPoint Point(double wing_deg, double leg_deg, double phase) {
  return model::TrialPoint{DegToRad(wing_deg), DegToRad(leg_deg), phase};
}












TEST(MujocoTrial, EnergyAtWingStopIsTheTemplates) {
  // Issue 14's bar: the mechanical energy when wing opening stops (the anchor's at the end of the
  // stop's ramp), within 1 mJ of the template's at (76, 40, 0.5). Measured 0.67 mJ above.
  const model::ExperimentSpec e = model::LoadPaperConfig();
  const model::TrialResult r = RunMujocoTrial(e, Point(76, 40, 0.5));
  const double template_e0 = tmpl::RunTemplateTrial(tmpl::MakeTrialSpec(e, Point(76, 40, 0.5))).budget.E0;
  std::printf("E0: MuJoCo %.4f J, template %.4f J\n", r.budget.E0, template_e0);
  EXPECT_NEAR(r.budget.E0, template_e0, 1e-3);
}

TEST(MujocoModel, TheGeneratedModelLoadsInMujoco) {
  const model::ExperimentSpec e = model::LoadPaperConfig();
  const model::AnchorTrialSpec s = model::MakeAnchorTrialSpec(e, Point(76, 40, 0.5));
  const std::string xml = ModelXml(s, e.mujoco);
  EXPECT_NE(xml.find("<mujoco model=\"selfright_robot\">"), std::string::npos);
  EXPECT_NE(xml.find("timestep=\"" + model::FormatDouble(e.mujoco.time_step) + "\""), std::string::npos);
  const auto engine = MujocoFactory(s, e.mujoco)(model::AnchorPose{DegToRad(30), 0, 0}, {0, -9.81});
  // The keyframe puts the tips on the ground: the wing-tip centres at the tip radius.
  EXPECT_NEAR(engine->observation().contact_centre[model::kAnchorLeftWing].z, e.anchor.tip_radius, 1e-12);
  EXPECT_NEAR(engine->observation().joint_angle[model::kAnchorRightWing], DegToRad(30), 1e-12);
}




}  // namespace
}  // namespace selfright::mujoco_anchor
