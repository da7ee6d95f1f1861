// Coulomb-consistent friction bounds for Bullet's MLCP, shared by the maximal- and
// reduced-coordinate scenes: each hands its step's MLCP (A, b, bounds, friction dependencies) here.
#pragma once

#include <BulletDynamics/MLCPSolvers/btMLCPSolverInterface.h>

#include <cstddef>

namespace selfright::bullet_anchor {

/// Bullet's Dantzig solve fixes each friction row's bound at mu times the normal impulse of the
/// frictionless sub-problem (the normals are solved first), which is not Coulomb's law where
/// friction changes the normal impulses (a sliding wing tip pushed by its hinge): measured 1-5 %
/// off on sliding tips, 10 mJ of less dissipation by wing stop. Settle() finds the fixed point
/// b = mu |lambda_n(b)| of the friction bounds b, re-solving the same MLCP with the bounds fixed,
/// with Anderson acceleration (the map is affine while the active set holds, so a few passes
/// settle it). A step whose passes stall is solved jammed or, failing that, by bracketing the
/// stalled bound (counted `solver_jams`, `solver_bracketed`); one that still does not settle
/// within kMaxPasses returns false, and the scene's solver hands the step to Bullet's iterative
/// solver (counted as unsettled and as a fallback).
class CoulombBounds {
 public:
  explicit CoulombBounds(bool warm_bounds) : warm_bounds_(warm_bounds) {}
  /// Called after Bullet's own solve left `x` (rows `deps[i] >= 0` are friction rows bounded by
  /// `hi0[i]` times the normal impulse of row deps[i]); `warm` holds the previous step's impulses.
  /// Rewrites `x` with a Coulomb-consistent solution; false when the step did not settle.
  bool Settle(btMLCPSolverInterface& lcp, const btMatrixXu& A, const btVectorXu& rhs, btVectorXu& x,
              const btVectorXu& lo0, const btVectorXu& hi0, const btAlignedObjectArray<int>& deps,
              int iterations, const btVectorXu& warm);
  long unsettled() const { return unsettled_; }
  long jams() const { return jams_; }
  long bracketed() const { return bracketed_; }

 private:
  struct Step;  ///< one step's friction rows and their solves (coulomb_bounds.cpp)
  /// Relative change of the friction bounds below which they are consistent with the normals
  /// (the LCP solves to ~1e-14 relative; 1e-9 leaves room for its round-off).
  static constexpr double kSettled = 1e-9;
  /// Passes per step before the step goes to the iterative solver; the jammed solution, then the
  /// bracketing, is tried after kJamPass of them (a settling step takes 2-4, measured on the
  /// paper grid).
  static constexpr int kMaxPasses = 30;
  static constexpr int kJamPass = 6;
  /// Solves allowed for each half of the bracketing (doubling to an upper end, then false
  /// position); a piecewise-affine h closes in a few.
  static constexpr int kBracketSteps = 60;
  /// Anderson history depth (a step has at most a few sliding contacts).
  static constexpr std::size_t kDepth = 4;
  /// A friction bound that never binds (N s): far above any impulse of this robot in a step.
  static constexpr double kUnbounded = 1e6;
  bool warm_bounds_ = true;
  long unsettled_ = 0, jams_ = 0, bracketed_ = 0;
};

}  // namespace selfright::bullet_anchor
