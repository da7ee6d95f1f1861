// What the Bullet anchor's two scenes (maximal coordinates, bullet_engine.cpp; reduced,
// multibody_engine.cpp) build the same way: the solver settings, the ground, the contact shapes
// and the choice of constraint solver.
#pragma once

#include <btBulletDynamicsCommon.h>

#include <array>
#include <memory>

#include "model/anchor_protocol.h"
#include "model/experiment.h"
#include "serialized_dantzig.h"

namespace selfright::bullet_anchor {

/// Collision groups: the robot's parts touch the ground only.
inline constexpr int kGroundGroup = 1, kRobotGroup = 2;

/// The step's solver settings from `[bullet]`, the same for both scenes.
void ConfigureSolverInfo(btContactSolverInfo& info, const model::BulletSettings& bullet);

/// The ground: a static plane z = 0, friction 1, restitution 0 (Bullet multiplies each pair's values).
struct GroundPlane {
  explicit GroundPlane(double margin);
  std::unique_ptr<btStaticPlaneShape> shape;
  std::unique_ptr<btRigidBody> body;
};

/// The parts' contact shapes: spheres of the tip radius for the body and the leg, and for each
/// wing a sphere at the tip of its rod, in a frame at the rod's middle (x along B -> tip for the
/// right wing, tip -> B for the left).
class PartShapes {
 public:
  PartShapes(double tip_radius, double wing_length);
  btCollisionShape* of(int part) const;

 private:
  std::unique_ptr<btSphereShape> sphere_;
  std::array<std::unique_ptr<btCompoundShape>, 2> wing_;
};

/// The constraint solver `bullet.solver` names, for a scene whose iterative, MLCP and
/// Coulomb-consistent MLCP solvers are these types (rigid bodies or a multibody).
template <class Solver, class Iterative, class Mlcp, class Coulomb>
struct SolverBox {
  explicit SolverBox(const model::BulletSettings& bullet) {
    switch (bullet.solver) {
      case model::BulletSolver::kSequentialImpulse:
        solver = std::make_unique<Iterative>();
        return;
      case model::BulletSolver::kMlcpDantzig: {
        lcp = std::make_unique<SerializedDantzigSolver>();
        auto m = std::make_unique<Mlcp>(lcp.get());
        mlcp = m.get();
        solver = std::move(m);
        return;
      }
      case model::BulletSolver::kMlcpCoulomb: {
        lcp = std::make_unique<SerializedDantzigSolver>();
        auto m = std::make_unique<Coulomb>(lcp.get(), bullet.coulomb_warm_bounds);
        mlcp = m.get();
        coulomb = m.get();
        solver = std::move(m);
        return;
      }
    }
  }
  /// Steps on which the MLCP failed and Bullet fell back to sequential impulse (0 otherwise).
  long fallbacks() const { return mlcp ? mlcp->getNumFallbacks() : 0; }
  /// The Coulomb MLCP's counters (unsettled, jammed, bracketed steps) into `d`.
  void AddDiagnostics(model::AnchorDiagnostics& d) const {
    d.solver_fallbacks = fallbacks();
    if (coulomb == nullptr) return;
    d.solver_unsettled = coulomb->bounds().unsettled();
    d.solver_jams = coulomb->bounds().jams();
    d.solver_bracketed = coulomb->bounds().bracketed();
  }
  std::unique_ptr<btMLCPSolverInterface> lcp;
  std::unique_ptr<Solver> solver;
  Mlcp* mlcp = nullptr;        ///< set for the MLCP solvers (their fallback count)
  Coulomb* coulomb = nullptr;  ///< set for the Coulomb-consistent MLCP
};

}  // namespace selfright::bullet_anchor
