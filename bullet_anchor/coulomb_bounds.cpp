#include "coulomb_bounds.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

namespace selfright::bullet_anchor {

namespace {

/// Anderson acceleration (type II): with differences dF, dB of the last residuals and
/// iterates, gamma = argmin |f - dF gamma| and b+ = b + f - (dB + dF) gamma; bounds kept >= 0.
std::vector<double> AndersonStep(const std::vector<std::vector<double>>& B,
                                 const std::vector<std::vector<double>>& F) {
  const std::size_t m = B.size() - 1, k = B.back().size();
  const std::vector<double>& b = B.back();
  const std::vector<double>& f = F.back();
  std::vector<double> out(k);
  std::vector<double> gamma(m, 0.0);
  if (m > 0) {
    // Normal equations (dF^T dF + eps I) gamma = dF^T f, m <= kDepth, by Gaussian elimination.
    std::vector<std::vector<double>> M(m, std::vector<double>(m + 1, 0.0));
    double diag = 0;
    for (std::size_t a = 0; a < m; ++a) {
      for (std::size_t c = 0; c < m; ++c) {
        for (std::size_t r = 0; r < k; ++r)
          M[a][c] += (F[a + 1][r] - F[a][r]) * (F[c + 1][r] - F[c][r]);
      }
      for (std::size_t r = 0; r < k; ++r) M[a][m] += (F[a + 1][r] - F[a][r]) * f[r];
      diag = std::max(diag, M[a][a]);
    }
    for (std::size_t a = 0; a < m; ++a)
      M[a][a] += 1e-14 * diag + 1e-300;  // rank-deficient histories
    for (std::size_t p = 0; p < m; ++p) {
      std::size_t piv = p;
      for (std::size_t a = p + 1; a < m; ++a) {
        if (std::abs(M[a][p]) > std::abs(M[piv][p])) piv = a;
      }
      std::swap(M[p], M[piv]);
      for (std::size_t a = p + 1; a < m; ++a) {
        const double q = M[a][p] / M[p][p];
        for (std::size_t c = p; c <= m; ++c) M[a][c] -= q * M[p][c];
      }
    }
    for (std::size_t p = m; p-- > 0;) {
      double v = M[p][m];
      for (std::size_t c = p + 1; c < m; ++c) v -= M[p][c] * gamma[c];
      gamma[p] = v / M[p][p];
    }
  }
  for (std::size_t r = 0; r < k; ++r) {
    double v = b[r] + f[r];
    for (std::size_t a = 0; a < m; ++a)
      v -= ((B[a + 1][r] - B[a][r]) + (F[a + 1][r] - F[a][r])) * gamma[a];
    out[r] = std::max(0.0, v);
  }
  return out;
}

}  // namespace

/// One step's friction rows and the solves that settle their bounds: Settle's working state.
struct CoulombBounds::Step {
  CoulombBounds& owner;
  btMLCPSolverInterface& lcp;
  const btMatrixXu& A;
  const btVectorXu& rhs;
  btVectorXu& x;
  const btVectorXu& hi0;
  const btAlignedObjectArray<int>& deps;
  int iterations;
  std::vector<int> rows;  ///< friction rows
  std::size_t k = 0;
  btVectorXu lo, hi;
  btAlignedObjectArray<int> none;

  /// g(b): the bounds that the solution under bounds b asks for, mu |lambda_n|. hi0 holds a
  /// friction row's coefficient (btSolverConstraint's upper limit).
  std::vector<double> Target() const;
  /// No sliding solution: raising a friction bound raises the normal impulse faster than the
  /// bound (mu = 1 under a hinge-driven tip: Painleve's inconsistent case), so the fixed point
  /// would need a negative bound. A velocity-level step then has the jammed solution: the tips
  /// stuck with impulses inside the cone (the template's Painleve jam, docs/template.md).
  bool Jammed();
  /// Consistent with Coulomb's law when every friction impulse is within mu |lambda_n| and
  /// every one at its bound (sliding) has the bound mu |lambda_n|; a sticking row's bound
  /// does not matter as long as it admits the row's impulse. Returns the worst violation
  /// relative to the largest bound asked for.
  double Inconsistency(const std::vector<double>& bb, const std::vector<double>& g) const;
  bool SolveWith(const std::vector<double>& bb);
  /// Where the fixed-point passes stall at a zero bound (the bound's consequence grows faster
  /// than the bound on the sliding branch, g(b) = c + s b with s > 1) and the stuck solution is
  /// outside the cone, a consistent bound still lies between: h(b) = g(b) - b is continuous
  /// (the box LCP's solution is unique for a positive definite A), positive at 0 and negative
  /// once the bound admits the stuck impulse. Measured on the resting paper-grid cell
  /// (66, 20, 0.5): 299 steps stalled so and went to the iterative solver (1.6x the cost of
  /// the whole trial under the legacy solver). This brackets the row that is off the most (the
  /// others take the bounds their last solve asked for) and closes the bracket by the Illinois
  /// false-position method; the result is accepted only when every row is consistent, and a
  /// bracket that does not close leaves the step to the passes below.
  bool Bracketed(std::vector<double> bb);
};

std::vector<double> CoulombBounds::Step::Target() const {
  std::vector<double> g(k);
  for (std::size_t r = 0; r < k; ++r) {
    const int i = rows[r];
    g[r] = std::abs(static_cast<double>(hi0[i])) * std::max(0.0, static_cast<double>(x[deps[i]]));
  }
  return g;
}

bool CoulombBounds::Step::Jammed() {
  btVectorXu jlo = lo, jhi = hi;
  for (std::size_t r = 0; r < k; ++r) {
    jlo[rows[r]] = -kUnbounded;
    jhi[rows[r]] = kUnbounded;
  }
  btVectorXu xj = x;
  if (!lcp.solveMLCP(A, rhs, xj, jlo, jhi, none, iterations)) return false;
  for (std::size_t r = 0; r < k; ++r) {
    const int i = rows[r];
    const double bound =
        std::abs(static_cast<double>(hi0[i])) * std::max(0.0, static_cast<double>(xj[deps[i]]));
    if (std::abs(static_cast<double>(xj[i])) > bound * (1.0 + kSettled)) return false;
  }
  x = xj;
  ++owner.jams_;
  return true;
}

double CoulombBounds::Step::Inconsistency(const std::vector<double>& bb,
                                          const std::vector<double>& g) const {
  double violation = 0, scale = 0;
  for (std::size_t r = 0; r < k; ++r) {
    const double xf = std::abs(static_cast<double>(x[rows[r]]));
    const bool at_bound = xf >= bb[r] * (1.0 - 1e-12) - 1e-300;
    violation = std::max(violation, std::max(0.0, xf - g[r]));
    if (at_bound) violation = std::max(violation, std::abs(g[r] - bb[r]));
    scale = std::max(scale, g[r]);
  }
  return violation / std::max(scale, 1e-300);
}

bool CoulombBounds::Step::SolveWith(const std::vector<double>& bb) {
  for (std::size_t r = 0; r < k; ++r) {
    lo[rows[r]] = -bb[r];
    hi[rows[r]] = bb[r];
  }
  return lcp.solveMLCP(A, rhs, x, lo, hi, none, iterations);
}

bool CoulombBounds::Step::Bracketed(std::vector<double> bb) {
  if (!SolveWith(bb)) return false;
  std::vector<double> g = Target();
  std::size_t off = 0;
  for (std::size_t r = 1; r < k; ++r) {
    if (std::abs(g[r] - bb[r]) > std::abs(g[off] - bb[off])) off = r;
  }
  const auto h_at = [&](double v) -> std::optional<double> {
    for (std::size_t r = 0; r < k; ++r) bb[r] = r == off ? v : g[r];
    if (!SolveWith(bb)) return std::nullopt;
    g = Target();
    return g[off] - v;
  };
  std::optional<double> h = h_at(0.0);
  if (!h) return false;
  if (Inconsistency(bb, g) <= kSettled) return true;
  if (*h <= 0) return false;  // not the stall this is for
  double a = 0, ha = *h, c = g[off], hc = 0;
  for (int grow = 0;; ++grow) {  // an upper end: double the bound until h < 0
    h = h_at(c);
    if (!h) return false;
    if (Inconsistency(bb, g) <= kSettled) return true;
    if (*h < 0) {
      hc = *h;
      break;
    }
    a = c;
    ha = *h;
    c *= 2;
    if (grow == kBracketSteps || c > kUnbounded) return false;
  }
  int side = 0;
  for (int it = 0; it < kBracketSteps; ++it) {
    const double v = (a * hc - c * ha) / (hc - ha);
    h = h_at(v);
    if (!h) return false;
    if (Inconsistency(bb, g) <= kSettled) return true;
    if (*h > 0) {
      a = v;
      ha = *h;
      if (side == 1) hc *= 0.5;
      side = 1;
    } else {
      c = v;
      hc = *h;
      if (side == -1) ha *= 0.5;
      side = -1;
    }
  }
  return false;
}

bool CoulombBounds::Settle(btMLCPSolverInterface& lcp, const btMatrixXu& A, const btVectorXu& rhs,
                           btVectorXu& x, const btVectorXu& lo0, const btVectorXu& hi0,
                           const btAlignedObjectArray<int>& deps, int iterations,
                           const btVectorXu& warm) {
  const int n = A.rows();
  Step st{*this, lcp, A, rhs, x, hi0, deps, iterations, {}, 0, lo0, hi0, {}};
  for (int i = 0; i < n; ++i) {
    if (deps[i] >= 0) st.rows.push_back(i);
  }
  if (st.rows.empty()) return true;
  st.k = st.rows.size();
  st.none.resize(n, -1);
  const std::vector<int>& rows = st.rows;
  const std::size_t k = st.k;
  std::vector<double> b = st.Target();  // Bullet's own bounds' consequence as the first guess
  // Which solution: the MLCP with friction can have several (a pivot held by friction, or the
  // same pivot lifting off with no friction at all, b = 0, a fixed point too). Starting from the
  // previous step's normal impulses follows the branch the motion is on; starting from Bullet's
  // frictionless normals found the lift-off where the converged sequential-impulse solver and
  // MuJoCo hold the pivot (docs/anchor.md, "Which Coulomb solution").
  if (warm_bounds_) {
    for (std::size_t r = 0; r < k; ++r) {
      const int i = rows[r];
      const double wn = static_cast<double>(warm[deps[i]]);
      if (wn > 0) b[r] = std::abs(static_cast<double>(hi0[i])) * wn;
    }
  }
  std::vector<std::vector<double>> hist_b, hist_f;  // Anderson history: iterates and residuals
  for (int pass = 0; pass < kMaxPasses; ++pass) {
    if (!st.SolveWith(b)) return false;
    const std::vector<double> g = st.Target();
    if (st.Inconsistency(b, g) <= kSettled) return true;
    std::vector<double> f(k);
    for (std::size_t r = 0; r < k; ++r) f[r] = g[r] - b[r];
    if (pass == kJamPass && st.Jammed()) return true;
    if (pass == kJamPass && st.Bracketed(b)) {
      ++bracketed_;
      return true;
    }
    hist_b.push_back(b);
    hist_f.push_back(f);
    if (hist_b.size() > kDepth + 1) {
      hist_b.erase(hist_b.begin());
      hist_f.erase(hist_f.begin());
    }
    b = AndersonStep(hist_b, hist_f);
  }
  ++unsettled_;
  return false;
}

}  // namespace selfright::bullet_anchor
