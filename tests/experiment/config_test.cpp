// Config loader: the paper's values, and one test per kind of bad input (key and line named).
#include "experiment/config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "model/errors.h"
#include "model/frames.h"
#include "model/grid.h"

namespace selfright::experiment {
namespace {

using namespace model;
using namespace anchor;
using namespace bullet_anchor;
using namespace mujoco_anchor;

std::vector<InputProblem> ProblemsOf(const std::string& text) {
  try {
    LoadConfigText(text, "t.toml");
  } catch (const InputError& e) {
    return e.problems();
  }
  return {};
}

TEST(ConfigLoader, PaperConfigHasPaperValues) {
  const ExperimentSpec s = LoadConfigFile(SELFRIGHT_SOURCE_DIR "/configs/paper.toml");
  EXPECT_DOUBLE_EQ(s.robot.body_mass, 0.21);
  EXPECT_DOUBLE_EQ(s.robot.leg_mass, 0.05);
  EXPECT_DOUBLE_EQ(s.robot.wing_length, 0.12);
  EXPECT_DOUBLE_EQ(s.robot.leg_length, 0.07);
  EXPECT_DOUBLE_EQ(s.robot.friction, 1.0);
  EXPECT_NEAR(s.actuation.wing_opening_speed, DegToRad(300), 1e-15);
  EXPECT_NEAR(s.actuation.wing_closing_speed, DegToRad(250), 1e-15);
  EXPECT_DOUBLE_EQ(s.actuation.leg_stroke_duration, 0.15);
  EXPECT_DOUBLE_EQ(s.actuation.leg_period, 0.8);
  EXPECT_DOUBLE_EQ(s.actuation.wing_period, 2.0);
  ASSERT_EQ(s.grid.wing_amplitude.size(), 8u);  // 66..80 step 2 (Sec. III)
  EXPECT_NEAR(s.grid.wing_amplitude.front(), DegToRad(66), 1e-15);
  EXPECT_NEAR(s.grid.wing_amplitude.back(), DegToRad(80), 1e-15);
  ASSERT_EQ(s.grid.leg_amplitude.size(), 5u);  // 20..60 step 10
  EXPECT_EQ(CellCount(s.grid), 80u);
}

TEST(ConfigLoader, EmbeddedDefaultIsTheFileVerbatim) {
  std::ifstream in(SELFRIGHT_SOURCE_DIR "/configs/paper.toml", std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(std::string(PaperConfigText()), ss.str());
}

TEST(ConfigLoader, EffectiveConfigRoundTrips) {
  const ExperimentSpec s = LoadPaperConfig();
  const std::string text = FormatEffectiveConfig(s);
  const ExperimentSpec back = LoadConfigText(text, "effective.toml");
  EXPECT_EQ(FormatEffectiveConfig(back), text);
  EXPECT_EQ(ConfigHash(back), ConfigHash(s));
}

TEST(ConfigLoader, UnknownKeyNamesLineAndNearestKey) {
  const auto p = ProblemsOf("[robot]\nbody_mass_kg = 0.2\nleg_mas_kg = 0.05\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].line, 3);
  EXPECT_EQ(p[0].key, "robot.leg_mas_kg");
  EXPECT_NE(p[0].message.find("robot.leg_mass_kg"), std::string::npos);
}

TEST(ConfigLoader, WrongTypeIsReported) {
  const auto p = ProblemsOf("[robot]\nwing_length_m = \"long\"\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].line, 2);
  EXPECT_EQ(p[0].key, "robot.wing_length_m");
  EXPECT_NE(p[0].message.find("wrong type"), std::string::npos);
}

TEST(ConfigLoader, OutOfRangeNamesTheAllowedRange) {
  const auto p = ProblemsOf("[trial]\nwing_amplitude_deg = 90\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].key, "trial.wing_amplitude_deg");
  EXPECT_EQ(p[0].value, "90");
  EXPECT_NE(p[0].message.find("(0, 90)"), std::string::npos);
  EXPECT_EQ(
      p[0].Format(),
      "t.toml:2:22: trial.wing_amplitude_deg = 90: outside the allowed range (allowed: (0, 90))");
}

TEST(ConfigLoader, NegativeMassAndPhaseOfOneAreRejected) {
  const auto p = ProblemsOf("[robot]\nbody_mass_kg = -0.1\n[trial]\nphase = 1.0\n");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].key, "robot.body_mass_kg");
  EXPECT_EQ(p[1].key, "trial.phase");
  EXPECT_EQ(p[1].line, 4);
}

TEST(ConfigLoader, EveryProblemIsListedNotJustTheFirst) {
  const auto p = ProblemsOf(
      "[robot]\nbody_mass_kg = 0\nleg_mass_kg = 0\n[template]\nintegrator = \"rk4\"\n[nope]\n");
  EXPECT_EQ(p.size(), 4u);
}

TEST(ConfigLoader, CrossFieldLegPeriodMustMatchStrokeAndHold) {
  const auto p = ProblemsOf("[actuation]\nleg_period_s = 0.9\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].key, "actuation.leg_period_s");
  EXPECT_EQ(p[0].line, 2);
}

TEST(ConfigLoader, CrossFieldWingMotionMustFitInItsPeriod) {
  const auto p = ProblemsOf("[actuation]\nwing_hold_s = 1.9\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].key, "actuation.wing_period_s");
}

TEST(ConfigLoader, RepeatedAttemptsRefuseWhatTheyCannotBeCombinedWith) {
  const std::string repeated = "[engines]\nattempts = [\"repeated\"]\n";
  // Noise that would be ignored.
  auto p = ProblemsOf("[repeated]\nwing_period_noise_sd_s = 0.1\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].key, "repeated.wing_period_noise_sd_s");
  EXPECT_EQ(p[0].line, 2);
  // The Sec. VI control, and an analysis other than a sweep.
  p = ProblemsOf(repeated + "[control]\nstrategy = \"leg_after_collision\"\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].key, "engines.attempts");
  p = ProblemsOf(repeated + "[analysis]\nkind = \"design\"\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].message.find("a sweep's"), std::string::npos);
  // Measured trials need repeated attempts to be compared with.
  p = ProblemsOf("[measured]\nfile = \"trials.csv\"\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].key, "measured.file");
  // A measured file that cannot be read, named.
  p = ProblemsOf(repeated + "[measured]\nfile = \"no_such_trials.csv\"\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].message.find("cannot open"), std::string::npos);
  // And the attempt kind itself is accepted with its keys.
  EXPECT_TRUE(ProblemsOf(repeated + "[repeated]\nnoise = \"normal\"\nwing_period_noise_sd_s = "
                                    "0.1\nreplicates = 10\n")
                  .empty());
}

TEST(ConfigLoader, RangeAxesExpandFromAnIntegerCount) {
  const ExperimentSpec s =
      LoadConfigText("[grid]\nphase = { start = 0.0, stop = 0.99, step = 0.01 }\n", "t.toml");
  ASSERT_EQ(s.grid.phase.size(), 100u);
  EXPECT_DOUBLE_EQ(s.grid.phase[37], 0.37);
  const auto p = ProblemsOf("[grid]\nphase = { start = 0.0, stop = 0.5, step = 0.3 }\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].key, "grid.phase.step");
}

TEST(ConfigLoader, SyntaxErrorGivesLineAndColumn) {
  const auto p = ProblemsOf("[robot]\nbody_mass_kg = = 1\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].line, 2);
  EXPECT_NE(p[0].message.find("TOML syntax error"), std::string::npos);
}

TEST(ConfigLoader, CommandLineOverridesAreValidatedAndNamed) {
  try {
    LoadPaperConfig({{"trial.phase", "1.5", "--phase"}});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].file, "<command line>");
    EXPECT_NE(e.problems()[0].key.find("--phase"), std::string::npos);
  }
  const ExperimentSpec s = LoadPaperConfig({{"trial.phase", "0.3", "--phase"}});
  EXPECT_DOUBLE_EQ(s.point.phase, 0.3);
}

TEST(ConfigLoader, MissingFileIsAnInputError) {
  EXPECT_THROW(LoadConfigFile("/nonexistent/x.toml"), InputError);
}

}  // namespace
}  // namespace selfright::experiment

namespace selfright::experiment {
namespace {

using namespace model;
using namespace anchor;
using namespace bullet_anchor;
using namespace mujoco_anchor;

TEST(ConfigLoader, StructDefaultsAreThePaperConfig) {
  // A key left out of a config takes the struct default; those must be the paper's values.
  EXPECT_EQ(FormatEffectiveConfig(LoadConfigText("", "empty.toml")),
            FormatEffectiveConfig(LoadPaperConfig()));
}

}  // namespace
}  // namespace selfright::experiment

namespace selfright::experiment {
namespace {

using namespace model;
using namespace anchor;
using namespace bullet_anchor;
using namespace mujoco_anchor;

TEST(GridSweep, AnyNumericKeyCanBeSweptAndVariesSlowest) {
  const std::string text =
      "[grid]\nwing_amplitude_deg = [70.0, 76.0]\nleg_amplitude_deg = [40.0]\nphase = [0.5]\n"
      "[grid.sweep]\n\"robot.friction_coefficient\" = [0.6, "
      "1.0]\n\"actuation.wing_opening_speed_deg_per_s\" = [250.0, 300.0, 350.0]\n";
  const ExperimentSpec s = LoadConfigText(text, "t.toml");
  ASSERT_EQ(s.grid.sweep.size(), 2u);
  EXPECT_EQ(CellCount(s.grid), 2u * 2u * 3u);
  // Cell 7 = sweep combination 3 (friction index 1, speed index 0), wing index 1.
  EXPECT_DOUBLE_EQ(CellPoint(s.grid, 7).wing_amplitude, DegToRad(76.0));
  const ExperimentSpec c7 = SpecForCell(s, 7);
  EXPECT_DOUBLE_EQ(c7.robot.friction, 1.0);
  EXPECT_NEAR(c7.actuation.wing_opening_speed, DegToRad(250.0), 1e-15);  // degrees converted once
  EXPECT_EQ(CellSetting(s, 7),
            "robot.friction_coefficient=1;actuation.wing_opening_speed_deg_per_s=250");
  EXPECT_EQ(CellSetting(LoadPaperConfig(), 3), "");
  // The effective config keeps the sweep and reads back to the same experiment.
  EXPECT_EQ(ConfigHash(LoadConfigText(FormatEffectiveConfig(s), "e.toml")), ConfigHash(s));
}

TEST(GridSweep, CrossFieldRulesHoldForEverySweptSetting) {
  // Wing hold 1.5 s fits at 300 deg/s (0.27 + 1.5 + 0.32 s <= 2 s at 80 deg) only barely;
  // at 150 deg/s opening it does not.
  const auto text =
      "[actuation]\nwing_hold_s = 1.3\n[grid.sweep]\n\"actuation.wing_opening_speed_deg_per_s\" = "
      "[150.0, 300.0]\n";
  try {
    LoadConfigText(text, "t.toml");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].key, "actuation.wing_period_s");
  }
}

TEST(GridSweep, ChoiceKeysCanBeSweptByName) {
  const std::string text =
      "[grid]\nwing_amplitude_deg = [76.0]\nleg_amplitude_deg = [40.0]\nphase = [0.5]\n"
      "[grid.sweep]\n\"control.strategy\" = [\"none\", \"leg_after_collision\"]\n";
  const ExperimentSpec s = LoadConfigText(text, "t.toml");
  ASSERT_EQ(CellCount(s.grid), 2u);
  EXPECT_EQ(SpecForCell(s, 0).control.strategy, ControlStrategy::kNone);
  EXPECT_EQ(SpecForCell(s, 1).control.strategy, ControlStrategy::kLegAfterCollision);
  EXPECT_EQ(CellSetting(s, 1), "control.strategy=leg_after_collision");
  EXPECT_EQ(ConfigHash(LoadConfigText(FormatEffectiveConfig(s), "e.toml")), ConfigHash(s));
  // A value that is not a choice, a repeated value, and a free-text key are each refused.
  for (const std::string bad :
       {"\"control.strategy\" = [\"none\", \"sometimes\"]",
        "\"control.strategy\" = [\"none\", \"none\"]", "\"experiment.name\" = [\"a\", \"b\"]"}) {
    try {
      LoadConfigText("[grid.sweep]\n" + bad + "\n", "t.toml");
      ADD_FAILURE() << "accepted " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.problems().size(), 1u) << bad;
      EXPECT_EQ(e.problems()[0].key.rfind("grid.sweep.", 0), 0u) << bad;
    }
  }
}

// analysis.kind = "validity": each swept key alone, with the config's own value of it as the base,
// added in order when the list leaves it out (an infinite one too), or found in the list.
TEST(Validity, EachKeyAloneWithTheConfigsValueAsItsBase) {
  const std::string text =
      "[anchor]\nmotor_ramp_s = 0.01\n[grid.sweep]\n\"anchor.motor_ramp_s\" = [0.002, 0.01, 0.02]\n"
      "\"anchor.wing_spring_stiffness_n_m_per_rad\" = [3.0, 30.0]\n"
      "\"anchor.body_shape\" = [\"shell\"]\n[analysis]\nkind = \"validity\"\n";
  const ExperimentSpec s = LoadConfigText(text, "t.toml");
  const OneKey ramp = OneAtATime(s, 0), spring = OneAtATime(s, 1), shape = OneAtATime(s, 2);
  EXPECT_EQ(ramp.sweep.values, (std::vector<double>{0.002, 0.01, 0.02}));
  EXPECT_EQ(ramp.base, 1u);
  ASSERT_EQ(spring.sweep.values.size(), 3u);  // the rigid drive, inf, joins at the end
  EXPECT_TRUE(std::isinf(spring.sweep.values[2]));
  EXPECT_EQ(spring.base, 2u);
  EXPECT_EQ(shape.sweep.choices, (std::vector<std::string>{"shell", "point"}));
  EXPECT_EQ(shape.base, 1u);
  // Each key's sweep is that key alone; the cross-field rules are checked per key and value.
  EXPECT_EQ(ValiditySpec(s, 1).grid.sweep.size(), 1u);
  EXPECT_EQ(ValiditySpec(s, 1).analysis.kind, AnalysisKind::kSweep);
  try {
    LoadConfigText(
        "[grid.sweep]\n\"anchor.contact_model\" = [\"hertz\"]\n[analysis]\n"
        "kind = \"validity\"\n",
        "t.toml");
    FAIL() << "the 3 mm sphere's compliant contact (5 mm deep) with the 5 mm fault bound was "
              "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.problems()[0].key, "anchor.max_penetration_m");
  }
  EXPECT_THROW(LoadConfigText("[analysis]\nkind = \"validity\"\n", "t.toml"), InputError);
}

}  // namespace
}  // namespace selfright::experiment
