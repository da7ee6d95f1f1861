// Engine dispatch: the only place that knows every runner.
#include "engines.h"

#include "bullet_anchor/bullet_engine.h"
#include "dynamics/simulator.h"
#include "mujoco_anchor/mujoco_engine.h"

namespace selfright::app {

model::TrialResult RunEngineTrial(model::Engine engine, const model::ExperimentSpec& e,
                                  const model::TrialPoint& point,
                                  std::vector<model::TrajectorySample>* trajectory,
                                  double sample_interval) {
  switch (engine) {
    case model::Engine::kTemplate:
      return tmpl::RunTemplateTrial(tmpl::MakeTrialSpec(e, point), trajectory);
    case model::Engine::kBullet:
      return bullet_anchor::RunBulletTrial(e, point, trajectory, sample_interval);
    case model::Engine::kMujoco:
      return mujoco_anchor::RunMujocoTrial(e, point, trajectory, sample_interval);
  }
  return {};
}

}  // namespace selfright::app
