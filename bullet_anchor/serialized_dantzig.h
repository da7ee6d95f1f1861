// Bullet's Dantzig LCP with its solves taken in turn, shared by both Bullet scenes.
#pragma once

#include <BulletDynamics/MLCPSolvers/btDantzigSolver.h>

namespace selfright::bullet_anchor {

/// btDantzigSolver with each solve holding one process-wide lock. Bullet's Dantzig LCP keeps its
/// error flag in a global variable (`s_error` in btDantzigLCP.cpp, reset and read during every
/// solve): two solves at once in two threads would read each other's flag, so a failure in one
/// could be missed or invented in the other, and a sweep would no longer be bit-identical across
/// thread counts. Bullet trials on threads of one process therefore take turns; selfright's
/// sweeps run their trials in worker processes (app::ParallelMap), each with its own flag and lock.
class SerializedDantzigSolver : public btDantzigSolver {
 public:
  bool solveMLCP(const btMatrixXu& A, const btVectorXu& b, btVectorXu& x, const btVectorXu& lo,
                 const btVectorXu& hi, const btAlignedObjectArray<int>& limitDependency,
                 int numIterations, bool useSparsity) override;
};

}  // namespace selfright::bullet_anchor
