// Anchor variants: one place that knows how each engine's solve is refined.
#include "variants.h"

#include <algorithm>

#include "experiment/config.h"
#include "model/errors.h"

namespace selfright::app {

const std::vector<AnchorVariant>& AllAnchorVariants() {
  static const std::vector<AnchorVariant> all{{"time_step/2", VariantKind::kNumerical},
                                              {"time_step/4", VariantKind::kNumerical},
                                              {"solver", VariantKind::kNumerical},
                                              {"ramp/2", VariantKind::kPhysical},
                                              {"ramp*2", VariantKind::kPhysical}};
  return all;
}

AnchorVariant FindAnchorVariant(const std::string& name, const std::string& key) {
  std::string allowed;
  for (const AnchorVariant& v : AllAnchorVariants()) {
    if (v.name == name) return v;
    allowed += (allowed.empty() ? "" : ", ") + v.name;
  }
  throw model::InputError({model::InputProblem{"<command line>", 0, 0, key, name,
                                               "unknown variant (allowed: " + allowed + ")"}});
}

model::ExperimentSpec ApplyAnchorVariant(const model::ExperimentSpec& e_in, model::Engine engine,
                                         const std::string& variant) {
  model::ExperimentSpec e = e_in;
  const auto scale_step = [&](double f) {
    if (engine == model::Engine::kBullet) e.bullet.time_step *= f;
    if (engine == model::Engine::kMujoco) e.mujoco.time_step *= f;
  };
  if (variant == "time_step/2") {
    scale_step(0.5);
  } else if (variant == "time_step/4") {
    scale_step(0.25);
  } else if (variant == "solver") {
    if (engine == model::Engine::kBullet) {
      if (e.bullet.solver != model::BulletSolver::kSequentialImpulse)
        e.bullet.cfm *= 0.01;
      else
        e.bullet.solver_iterations *= 10;
      // Impacts resolved four times finer (bounded by the key's range).
      e.bullet.impact_substeps = std::min(4 * e.bullet.impact_substeps, 1024);
    }
    if (engine == model::Engine::kMujoco) {
      e.mujoco.tolerance *= 0.01;
      e.mujoco.iterations *= 10;
    }
  } else if (variant == "ramp/2") {
    e.anchor.motor_ramp *= 0.5;
  } else if (variant == "ramp*2") {
    e.anchor.motor_ramp *= 2.0;
  }
  return e;
}

std::string DescribeAnchorVariant(const model::ExperimentSpec& e_in, model::Engine engine,
                                  const std::string& variant) {
  const model::ExperimentSpec e = ApplyAnchorVariant(e_in, engine, variant);
  using model::FormatDouble;
  if (variant == "time_step/2" || variant == "time_step/4") {
    return "time step " +
           FormatDouble(engine == model::Engine::kMujoco ? e.mujoco.time_step
                                                         : e.bullet.time_step) +
           " s";
  }
  if (variant == "solver") {
    if (engine == model::Engine::kMujoco) {
      return "tolerance " + FormatDouble(e.mujoco.tolerance) + ", " +
             std::to_string(e.mujoco.iterations) + " iterations";
    }
    const std::string impacts = ", impact substeps " + std::to_string(e.bullet.impact_substeps);
    if (e.bullet.solver != model::BulletSolver::kSequentialImpulse)
      return "cfm " + FormatDouble(e.bullet.cfm) + impacts;
    return std::to_string(e.bullet.solver_iterations) + " iterations" + impacts;
  }
  if (variant == "ramp/2" || variant == "ramp*2")
    return "motor ramp " + FormatDouble(e.anchor.motor_ramp) + " s";
  return "baseline";
}

}  // namespace selfright::app
