#include "serialized_dantzig.h"

#include <mutex>

namespace selfright::bullet_anchor {

namespace {
std::mutex& DantzigMutex() {
  static std::mutex m;
  return m;
}
}  // namespace

bool SerializedDantzigSolver::solveMLCP(const btMatrixXu& A, const btVectorXu& b, btVectorXu& x,
                                        const btVectorXu& lo, const btVectorXu& hi,
                                        const btAlignedObjectArray<int>& limitDependency,
                                        int numIterations, bool useSparsity) {
  std::lock_guard<std::mutex> lock(DantzigMutex());
  return btDantzigSolver::solveMLCP(A, b, x, lo, hi, limitDependency, numIterations, useSparsity);
}

}  // namespace selfright::bullet_anchor
