// The engine registry: one entry per engine of the model's list, with the hooks its role needs,
// and the variants applied through it change exactly that engine's settings.
#include "app/engine_registry.h"

#include <gtest/gtest.h>

#include <string>

#include "app/variants.h"
#include "experiment/config.h"
#include "experiment/engine_rules.h"
#include "model/number_format.h"

namespace selfright::app {
namespace {

TEST(EngineRegistry, EveryEngineHasTheHooksItsRoleNeeds) {
  ASSERT_EQ(EngineRegistry().size(), model::kEngines.size());
  const experiment::ExperimentSpec spec = experiment::LoadPaperConfig();
  for (std::size_t i = 0; i < model::kEngines.size(); ++i) {
    const model::EngineInfo& info = model::kEngines[i];
    const EngineEntry& e = RegistryEntry(info.engine);
    SCOPED_TRACE(info.name);
    EXPECT_EQ(e.info, &info);
    EXPECT_EQ(&EngineRegistry()[i], &e);  // in the model list's order
    EXPECT_NE(e.run, nullptr);
    EXPECT_FALSE(e.describe_run(spec).empty());
    EXPECT_FALSE(e.settings_text(spec).empty());
    EXPECT_NE(e.library_version, nullptr);
    // An anchor has a time step to divide and a solve to tighten; the template has neither.
    EXPECT_EQ(e.time_step != nullptr, info.anchor);
    EXPECT_EQ(e.tighten_solver != nullptr, info.anchor);
    EXPECT_EQ(e.describe_solver != nullptr, info.anchor);
    // The config's rules know the same time step.
    const experiment::EngineRules& rules = experiment::RulesOf(info.engine);
    EXPECT_EQ(rules.time_step != nullptr, info.anchor);
    if (info.anchor) {
      experiment::ExperimentSpec copy = spec;
      EXPECT_EQ(*e.time_step(copy), rules.time_step(spec));
    }
  }
  // Bullet's Dantzig solver keeps an error flag in a global: its trials run on processes.
  EXPECT_EQ(RegistryEntry(model::Engine::kBullet).workers, Workers::kProcesses);
  EXPECT_EQ(RegistryEntry(model::Engine::kTemplate).workers, Workers::kThreads);
}

TEST(EngineRegistry, AVariantChangesOnlyItsEnginesSettings) {
  const experiment::ExperimentSpec spec = experiment::LoadPaperConfig();
  for (const model::EngineInfo& info : model::kEngines) {
    if (!info.anchor) continue;
    SCOPED_TRACE(info.name);
    const experiment::ExperimentSpec half = ApplyAnchorVariant(spec, info.engine, "time_step/2");
    for (const model::EngineInfo& other : model::kEngines) {
      if (!other.anchor) continue;
      const double before = experiment::RulesOf(other.engine).time_step(spec);
      const double after = experiment::RulesOf(other.engine).time_step(half);
      EXPECT_EQ(after, other.engine == info.engine ? 0.5 * before : before) << other.name;
    }
    EXPECT_EQ(DescribeAnchorVariant(spec, info.engine, "time_step/2"),
              "time step " +
                  model::FormatDouble(0.5 * experiment::RulesOf(info.engine).time_step(spec)) +
                  " s");
    // The solver variant tightens this engine's solve and says how.
    EXPECT_NE(DescribeAnchorVariant(spec, info.engine, "solver"), "baseline");
  }
  // The MuJoCo model file, and no other, is written beside a run.
  for (const EngineEntry& e : EngineRegistry())
    EXPECT_EQ(e.write_model != nullptr, e.info->engine == model::Engine::kMujoco) << e.info->name;
}

}  // namespace
}  // namespace selfright::app
