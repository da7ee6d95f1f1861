#include "engine_rules.h"

#include <array>
#include <cstdlib>

namespace selfright::experiment {

using model::Engine;
using model::EngineRefusal;

namespace {

const std::array<EngineRules, 3> kRules{{
    {Engine::kTemplate, nullptr,
     [](const ExperimentSpec&) { return std::vector<EngineRefusal>{}; }},
    {Engine::kBullet, [](const ExperimentSpec& e) { return e.bullet.time_step; },
     [](const ExperimentSpec& e) {
       return bullet_anchor::BulletRefusals(e.robot, e.anchor, e.bullet);
     }},
    {Engine::kMujoco, [](const ExperimentSpec& e) { return e.mujoco.time_step; },
     [](const ExperimentSpec& e) {
       return mujoco_anchor::MujocoRefusals(e.robot, e.anchor, e.mujoco);
     }},
}};

}  // namespace

const EngineRules& RulesOf(Engine engine) {
  for (const EngineRules& r : kRules) {
    if (r.engine == engine) return r;
  }
  std::abort();  // every engine has its rules above
}

}  // namespace selfright::experiment
