#include "engine_rules.h"

#include <array>
#include <cstdlib>

namespace selfright::experiment {

using namespace model;          // the template's parameters, the engine list, errors
using namespace anchor;         // the [anchor] settings and relaxations the rules read
using namespace bullet_anchor;  // [bullet], [mujoco]: their settings and what they refuse
using namespace mujoco_anchor;

namespace {

const std::array<EngineRules, 3> kRules{{
    {Engine::kTemplate, nullptr,
     [](const ExperimentSpec&) { return std::vector<EngineRefusal>{}; }},
    {Engine::kBullet, [](const ExperimentSpec& e) { return e.bullet.time_step; },
     [](const ExperimentSpec& e) { return BulletRefusals(e.robot, e.anchor, e.bullet); }},
    {Engine::kMujoco, [](const ExperimentSpec& e) { return e.mujoco.time_step; },
     [](const ExperimentSpec& e) { return MujocoRefusals(e.robot, e.anchor, e.mujoco); }},
}};

}  // namespace

const EngineRules& RulesOf(Engine engine) {
  for (const EngineRules& r : kRules) {
    if (r.engine == engine) return r;
  }
  std::abort();  // every engine has its rules above
}

}  // namespace selfright::experiment
