// Variants of an anchor's settings: the numerical ones that a converged anchor's
// maps must not depend on, and the physical ones (the motor ramp) reported apart from them.
#pragma once

#include <string>
#include <vector>

#include "experiment/spec.h"

namespace selfright::app {

enum class VariantKind {
  kNumerical,  ///< changes only how the engine solves (step, solver tolerance): must not move the
               ///< map
  kPhysical,   ///< changes the robot (the motor ramp, Sec. III: its motors take < 0.04 s)
};

struct AnchorVariant {
  std::string name;  ///< "time_step/2", "time_step/4", "solver", "ramp/2", "ramp*2"
  VariantKind kind;
};

/// Every variant `selfright convergence` runs, numerical first.
const std::vector<AnchorVariant>& AllAnchorVariants();
/// The variant of that name; throws InputError naming `key` for an unknown one.
AnchorVariant FindAnchorVariant(const std::string& name, const std::string& key);

/// The experiment with one anchor engine's settings changed as the variant says:
/// time_step/N divides that engine's step; "solver" tightens its solve (Bullet MLCP: cfm x 0.01;
/// Bullet sequential impulse: iterations x 10; MuJoCo: tolerance x 0.01 and iterations x 10);
/// ramp/2 and ramp*2 change [anchor] motor_ramp_s (shared by every anchor).
experiment::ExperimentSpec ApplyAnchorVariant(const experiment::ExperimentSpec& e,
                                              model::Engine engine, const std::string& variant);

/// What the variant set, in words with values, e.g. "time step 5e-05 s" or "cfm 1e-12".
std::string DescribeAnchorVariant(const experiment::ExperimentSpec& e, model::Engine engine,
                                  const std::string& variant);

}  // namespace selfright::app
