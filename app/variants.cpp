// Anchor variants: one place that knows how each engine's solve is refined.
#include "variants.h"

#include <algorithm>

#include "engine_registry.h"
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

experiment::ExperimentSpec ApplyAnchorVariant(const experiment::ExperimentSpec& e_in,
                                              model::Engine engine, const std::string& variant) {
  experiment::ExperimentSpec e = e_in;
  const EngineEntry& entry = RegistryEntry(engine);
  const auto scale_step = [&](double f) {
    if (entry.time_step) *entry.time_step(e) *= f;
  };
  if (variant == "time_step/2") {
    scale_step(0.5);
  } else if (variant == "time_step/4") {
    scale_step(0.25);
  } else if (variant == "solver") {
    if (entry.tighten_solver) entry.tighten_solver(e);
  } else if (variant == "ramp/2") {
    e.anchor.motor_ramp *= 0.5;
  } else if (variant == "ramp*2") {
    e.anchor.motor_ramp *= 2.0;
  }
  return e;
}

std::string DescribeAnchorVariant(const experiment::ExperimentSpec& e_in, model::Engine engine,
                                  const std::string& variant) {
  experiment::ExperimentSpec e = ApplyAnchorVariant(e_in, engine, variant);
  const EngineEntry& entry = RegistryEntry(engine);
  using model::FormatDouble;
  if ((variant == "time_step/2" || variant == "time_step/4") && entry.time_step)
    return "time step " + FormatDouble(*entry.time_step(e)) + " s";
  if (variant == "solver" && entry.describe_solver) return entry.describe_solver(e);
  if (variant == "ramp/2" || variant == "ramp*2")
    return "motor ramp " + FormatDouble(e.anchor.motor_ramp) + " s";
  return "baseline";
}

}  // namespace selfright::app
