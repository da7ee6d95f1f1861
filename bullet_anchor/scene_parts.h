// What the Bullet anchor's two scenes (maximal coordinates, bullet_engine.cpp; reduced,
// multibody_engine.cpp) build the same way: the solver settings, the ground, the contact shapes
// and the choice of constraint solver.
#pragma once

#include <btBulletDynamicsCommon.h>

#include <array>
#include <memory>

#include "anchor/anchor_protocol.h"
#include "experiment/spec.h"
#include "serialized_dantzig.h"

namespace selfright::bullet_anchor {

/// Collision groups: the robot's parts touch the ground only.
inline constexpr int kGroundGroup = 1, kRobotGroup = 2;

/// The step's solver settings from `[bullet]`, the same for both scenes.
void ConfigureSolverInfo(btContactSolverInfo& info, const bullet_anchor::BulletSettings& bullet);

/// The ground: a static plane z = 0, friction 1, restitution 0 (Bullet multiplies each pair's
/// values).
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
  /// `leg_offset`: the leg sphere's centre from the leg's centre of mass along the leg (0: the
  /// sphere carries the leg's mass alone).
  PartShapes(double tip_radius, double wing_length, double leg_offset = 0.0);
  btCollisionShape* of(int part) const;

 private:
  std::unique_ptr<btSphereShape> sphere_;
  std::array<std::unique_ptr<btCompoundShape>, 2> wing_;
  std::unique_ptr<btCompoundShape> leg_;  ///< with a leg link's mass only
};

/// Where a part's contact sphere is against the ground at the start of a step.
struct ContactApproach {
  double gap = 0;  ///< m, lowest point of the sphere above the ground
  double normal_speed =
      0;                  ///< m/s, vertical velocity of the sphere's centre (negative: approaching)
  bool touching = false;  ///< a contact by the protocol's rule (kAnchorTouchDistance)
};

/// Substeps for the next step of length dt (`bullet.impact_substeps` where a part lands in it,
/// 1 otherwise). A part lands when it is off the ground and, at its current speed, within the
/// touch distance by the end of the step after next (Bullet's contact points stop a sphere
/// exactly at the ground in the step in which its gap closes; two steps cover the step before it,
/// as gravity moves a sphere by g dt^2 ~ 1e-7 m per step beyond that), or when it touches and
/// still approaches faster than one step of gravity, g dt: a resting or sliding contact leaves
/// every solve with a normal speed of ~1e-13 m/s, so a faster approach is an impact in progress.
int ImpactSubsteps(const std::array<ContactApproach, anchor::kAnchorParts>& parts, double dt,
                   double gravity, int substeps);

/// The joint references at the end of substep s of n (1-based) of the step `drive` describes:
/// interpolated linearly between its references at t and t1, the one at t1 at the last substep.
std::array<double, anchor::kAnchorParts> SubstepTarget(const anchor::AnchorDrive& drive, int s,
                                                       int n);

/// Rescales the warm-start impulses Bullet keeps in the contact points by `ratio` (the new step
/// over the last): an impulse scales with its step, and the Coulomb bounds start from the last
/// step's normal impulses, which a step of another length would read as 1/ratio times too strong
/// or weak (a substepped landing without this took another solution branch; measured on the
/// (72, 30, 0.25) rocking cell, docs/anchor.md).
void RescaleWarmImpulses(btDispatcher& dispatcher, double ratio);

/// A scene's landing steps: how each protocol step is split (ImpactSubsteps, the split ones
/// counted for `impact_steps`) and Bullet's warm-start impulses kept consistent with the length
/// of every Bullet step (RescaleWarmImpulses).
class LandingSteps {
 public:
  int Split(const std::array<ContactApproach, anchor::kAnchorParts>& parts, double dt,
            double gravity, int substeps) {
    const int n = ImpactSubsteps(parts, dt, gravity, substeps);
    if (n > 1) ++split_;
    return n;
  }
  /// Before each Bullet step of length h (s).
  void BeforeBulletStep(btDispatcher& dispatcher, double h) {
    if (last_h_ > 0 && h != last_h_) RescaleWarmImpulses(dispatcher, h / last_h_);
    last_h_ = h;
  }
  long split() const { return split_; }

 private:
  double last_h_ = 0;  ///< s, the length of the last Bullet step (0 before the first)
  long split_ = 0;
};

/// The constraint solver `bullet.solver` names, for a scene whose iterative, MLCP and
/// Coulomb-consistent MLCP solvers are these types (rigid bodies or a multibody).
template <class Solver, class Iterative, class Mlcp, class Coulomb>
struct SolverBox {
  explicit SolverBox(const bullet_anchor::BulletSettings& bullet) {
    switch (bullet.solver) {
      case bullet_anchor::BulletSolver::kSequentialImpulse:
        solver = std::make_unique<Iterative>();
        return;
      case bullet_anchor::BulletSolver::kMlcpDantzig: {
        lcp = std::make_unique<SerializedDantzigSolver>();
        auto m = std::make_unique<Mlcp>(lcp.get());
        mlcp = m.get();
        solver = std::move(m);
        return;
      }
      case bullet_anchor::BulletSolver::kMlcpCoulomb: {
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

/// The work of the ground on the robot over a step, J: in all and of its normal impulses alone
/// (the rest is friction's: total - normal, so the total keeps its own rounding).
/// The normal impulse (N s) comes with it: what the contact's stored energy is bounded by.
struct GroundWorkParts {
  double total = 0, normal = 0, normal_impulse = 0;
  GroundWorkParts& operator+=(const GroundWorkParts& o) {
    total += o.total;
    normal += o.normal;
    normal_impulse += o.normal_impulse;
    return *this;
  }
};

/// The work of one manifold point's normal and friction impulses on the robot part it acts on, at
/// the mean of the point's velocity before and after the step: `on_a` when that part is the
/// manifold's body A (the impulse on A is along the normal on B, pointing to A, and the friction
/// directions); `com` the part's centre of mass, (v0, w0) its velocity before the step and
/// (v1, w1) after. Both Bullet scenes book their ground work with it.
inline GroundWorkParts ContactPointWork(const btManifoldPoint& cp, bool on_a, const btVector3& com,
                                        const btVector3& v0, const btVector3& w0,
                                        const btVector3& v1, const btVector3& w1) {
  btVector3 Jn = cp.m_normalWorldOnB * cp.getAppliedImpulse();
  btVector3 J = Jn + cp.m_lateralFrictionDir1 * cp.m_appliedImpulseLateral1 +
                cp.m_lateralFrictionDir2 * cp.m_appliedImpulseLateral2;
  if (!on_a) {
    J = -J;
    Jn = -Jn;
  }
  const btVector3 arm = (on_a ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB()) - com;
  const btVector3 v_pre = v0 + w0.cross(arm), v_post = v1 + w1.cross(arm);
  const btVector3 v_mean = 0.5 * (v_pre + v_post);
  return {J.dot(v_mean), Jn.dot(v_mean), cp.getAppliedImpulse()};
}

}  // namespace selfright::bullet_anchor
