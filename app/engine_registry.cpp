// The one place in the application that knows each engine's runner and settings.
#include "engine_registry.h"

#include <algorithm>
#include <cstdlib>

#include "bullet_anchor/bullet_engine.h"
#include "bullet_anchor/precision.h"
#include "compare/results.h"
#include "dynamics/simulator.h"
#include "model/errors.h"
#include "model/number_format.h"
#include "model/repeated.h"
#include "mujoco_anchor/mujoco_engine.h"

namespace selfright::app {
namespace {

using experiment::ExperimentSpec;
using model::FormatDouble;

model::TrialResult RunTemplate(const ExperimentSpec& e, const model::TrialPoint& point,
                               std::vector<model::TrajectorySample>* trajectory, double) {
  return tmpl::RunTemplateTrial(TemplateTrialSpec(e, point), trajectory);
}

EngineEntry TemplateEntry() {
  EngineEntry t{};
  t.info = &model::InfoOf(model::Engine::kTemplate);
  t.run = RunTemplate;
  t.describe_run = [](const ExperimentSpec& e) {
    return std::string(model::IntegratorName(e.template_settings.integrator));
  };
  t.settings_text = [](const ExperimentSpec& e) {
    return "template integrator " +
           std::string(model::IntegratorName(e.template_settings.integrator));
  };
  t.workers = Workers::kThreads;
  t.library_version = [] { return std::string(); };
  return t;
}

EngineEntry BulletEntry() {
  EngineEntry b{};
  b.info = &model::InfoOf(model::Engine::kBullet);
  b.run = bullet_anchor::RunBulletTrial;
  b.time_step = [](ExperimentSpec& e) { return &e.bullet.time_step; };
  b.tighten_solver = [](ExperimentSpec& e) {
    if (e.bullet.solver != bullet_anchor::BulletSolver::kSequentialImpulse)
      e.bullet.cfm *= 0.01;
    else
      e.bullet.solver_iterations *= 10;
    // Impacts resolved four times finer (bounded by the key's range).
    e.bullet.impact_substeps = std::min(4 * e.bullet.impact_substeps, 1024);
  };
  b.describe_solver = [](const ExperimentSpec& e) {
    const std::string impacts = ", impact substeps " + std::to_string(e.bullet.impact_substeps);
    if (e.bullet.solver != bullet_anchor::BulletSolver::kSequentialImpulse)
      return "cfm " + FormatDouble(e.bullet.cfm) + impacts;
    return std::to_string(e.bullet.solver_iterations) + " iterations" + impacts;
  };
  b.describe_run = [](const ExperimentSpec& e) {
    return "dt " + FormatDouble(e.bullet.time_step) + " s";
  };
  b.settings_text = [](const ExperimentSpec& e) {
    return "Bullet " + std::string(bullet_anchor::BulletSolverName(e.bullet.solver)) + " in " +
           bullet_anchor::BulletCoordinatesName(e.bullet.coordinates) + " coordinates, time step " +
           FormatDouble(e.bullet.time_step) + " s, landing steps in " +
           std::to_string(e.bullet.impact_substeps) + " substeps";
  };
  // Bullet's Dantzig LCP keeps its error flag in a global: its trials run on processes.
  b.workers = Workers::kProcesses;
  b.library_version = [] {
    return std::to_string(bullet_anchor::BulletVersion() / 100) + "." +
           std::to_string(bullet_anchor::BulletVersion() % 100) + " (double precision)";
  };
  return b;
}

EngineEntry MujocoEntry() {
  EngineEntry m{};
  m.info = &model::InfoOf(model::Engine::kMujoco);
  m.run = mujoco_anchor::RunMujocoTrial;
  m.time_step = [](ExperimentSpec& e) { return &e.mujoco.time_step; };
  m.tighten_solver = [](ExperimentSpec& e) {
    e.mujoco.tolerance *= 0.01;
    e.mujoco.iterations *= 10;
  };
  m.describe_solver = [](const ExperimentSpec& e) {
    return "tolerance " + FormatDouble(e.mujoco.tolerance) + ", " +
           std::to_string(e.mujoco.iterations) + " iterations";
  };
  m.describe_run = [](const ExperimentSpec& e) {
    return "dt " + FormatDouble(e.mujoco.time_step) + " s";
  };
  m.settings_text = [](const ExperimentSpec& e) {
    return "MuJoCo time step " + FormatDouble(e.mujoco.time_step) + " s";
  };
  m.workers = Workers::kThreads;
  m.write_model = [](const ExperimentSpec& e, const std::filesystem::path& dir) {
    compare::WriteFileAtomic(
        (dir / (std::string(model::EngineName(model::Engine::kMujoco)) + "_model.xml")).string(),
        mujoco_anchor::ModelXml(anchor::MakeAnchorTrialSpec(e, e.point), e.mujoco, {},
                                {0.0, -e.robot.gravity}));
  };
  m.library_version = mujoco_anchor::MujocoVersion;
  return m;
}

}  // namespace

tmpl::TrialSpec TemplateTrialSpec(const experiment::ExperimentSpec& e,
                                  const model::TrialPoint& point) {
  return tmpl::TrialSpec{e.robot, e.actuation, point, e.template_settings, e.control};
}

const std::vector<EngineEntry>& EngineRegistry() {
  static const std::vector<EngineEntry> all = [] {
    std::vector<EngineEntry> v;
    for (const model::EngineInfo& i : model::kEngines) {
      switch (i.engine) {
        case model::Engine::kTemplate:
          v.push_back(TemplateEntry());
          break;
        case model::Engine::kBullet:
          v.push_back(BulletEntry());
          break;
        case model::Engine::kMujoco:
          v.push_back(MujocoEntry());
          break;
      }
    }
    return v;
  }();
  return all;
}

const EngineEntry& RegistryEntry(model::Engine engine) {
  for (const EngineEntry& e : EngineRegistry()) {
    if (e.info->engine == engine) return e;
  }
  std::abort();  // every engine has an entry above
}

void UseRepeatedReplicate(experiment::ExperimentSpec& spec, long replicate,
                          const std::string& source, const std::string& what) {
  const auto refuse = [&](const std::string& why) {
    return model::InputError(
        {model::InputProblem{source, 0, 0, what, std::to_string(replicate), why}});
  };
  if (replicate < 0 || replicate >= spec.repeated.replicates) {
    throw refuse("outside the allowed range (allowed: [0, repeated.replicates - 1] = [0, " +
                 std::to_string(spec.repeated.replicates - 1) + "])");
  }
  if (spec.control.single_stroke || spec.control.strategy != model::ControlStrategy::kNone) {
    throw refuse(
        "repeated attempts follow the open-loop profiles (allowed: without the single stroke and "
        "the Sec. VI control)");
  }
  spec.control.wing_cycle_periods =
      model::WingCyclePeriods(spec.repeated, spec.actuation, spec.point, replicate);
}

model::TrialResult RunEngineTrial(model::Engine engine, const experiment::ExperimentSpec& e,
                                  const model::TrialPoint& point,
                                  std::vector<model::TrajectorySample>* trajectory,
                                  double sample_interval) {
  return RegistryEntry(engine).run(e, point, trajectory, sample_interval);
}

}  // namespace selfright::app
