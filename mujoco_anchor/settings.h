// The MuJoCo anchor's numerical settings ([mujoco]).
#pragma once

#include <string>
#include <vector>

#include "anchor/relaxations.h"
#include "anchor/settings.h"
#include "model/engines.h"
#include "model/experiment.h"
#include "model/vocabulary.h"

namespace selfright::mujoco_anchor {

/// The MuJoCo anchor's numerical settings. Every value is recorded in the manifest.
enum class MujocoIntegrator { kEuler, kImplicit };
enum class MujocoCone { kPyramidal, kElliptic };
enum class MujocoSolver { kNewton, kCG, kPGS };
inline constexpr model::NameTable<MujocoIntegrator, 2> kMujocoIntegratorNames{
    {{MujocoIntegrator::kImplicit, "implicit"}, {MujocoIntegrator::kEuler, "euler"}}};
inline constexpr model::NameTable<MujocoCone, 2> kMujocoConeNames{
    {{MujocoCone::kElliptic, "elliptic"}, {MujocoCone::kPyramidal, "pyramidal"}}};
inline constexpr model::NameTable<MujocoSolver, 3> kMujocoSolverNames{
    {{MujocoSolver::kNewton, "newton"}, {MujocoSolver::kCG, "cg"}, {MujocoSolver::kPGS, "pgs"}}};
struct MujocoSettings {
  double time_step = 5e-5;  ///< s
  MujocoIntegrator integrator = MujocoIntegrator::kImplicit;
  MujocoCone cone = MujocoCone::kElliptic;
  MujocoSolver solver = MujocoSolver::kNewton;
  double tolerance = 1e-12;   ///< solver tolerance
  int iterations = 100;       ///< solver iteration cap
  double impratio = 10.0;     ///< ratio of friction to normal impedance (MuJoCo's impratio)
  int noslip_iterations = 0;  ///< MuJoCo's no-slip post-pass on friction (0: off)
  double contact_time_constant = 4e-4;  ///< s, solref[0] of the wing-ground contacts (8 dt)
  double contact_damping_ratio = 5.0;   ///< solref[1]
  double contact_impedance_min = 0.99, contact_impedance_max = 0.999;  ///< solimp[0], solimp[1]
  double contact_impedance_width = 0.001;                              ///< m, solimp[2]
  double drive_time_constant = 2e-4;  ///< s, solref[0] of the joint drives (equality constraints)
  double drive_impedance = 0.9999;    ///< solimp[0] = solimp[1] of the joint drives
};

/// What the MuJoCo scene cannot build of the anchor's relaxations (the config refuses it): a
/// force-per-depth contact spring. MuJoCo's soft contact is a spring in acceleration, its
/// regulariser scaled by the contact's own inverse inertia (a wing tip's: the 2 g rod's), not a
/// force per depth (docs/anchor.md).
inline std::vector<model::EngineRefusal> MujocoRefusals(const model::RobotParams& robot,
                                                        const anchor::AnchorSettings& an,
                                                        const MujocoSettings&) {
  if (anchor::AnchorContactSpring(robot, an).stiffness <= 0) return {};
  return {{"anchor", "contact_model",
           model::NameIn(anchor::kAnchorContactModelNames, an.contact_model),
           "MuJoCo cannot build a force-per-depth contact spring (its soft contact scales with "
           "the tip's own inertia; docs/anchor.md), so engines.run must leave \"" +
               std::string(model::EngineName(model::Engine::kMujoco)) +
               "\" out (allowed: contact_model = \"rigid\" with MuJoCo)"}};
}

}  // namespace selfright::mujoco_anchor
