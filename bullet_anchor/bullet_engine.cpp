// The Bullet anchor's scene and step: planar rigid bodies, hinge motors, contact manifolds, and
// the work of the joints and of the ground from Bullet's own impulses. Decisions and measured
// settings are in docs/anchor.md.
#include "bullet_engine.h"

#include <BulletDynamics/MLCPSolvers/btDantzigSolver.h>
#include <BulletDynamics/MLCPSolvers/btMLCPSolver.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "model/actuation.h"
#include "model/frames.h"

namespace selfright::bullet_anchor {

namespace {

constexpr int kGroundGroup = 1, kRobotGroup = 2;
constexpr int kBody = model::kAnchorBody, kLeftWing = model::kAnchorLeftWing, kRightWing = model::kAnchorRightWing,
              kLeg = model::kAnchorLeg, kParts = model::kAnchorParts;
/// A manifold point within this distance is a contact (the protocol's rule).
constexpr double kTouchDistance = model::kAnchorTouchDistance;

/// Rotation about +y of a body (clockwise as drawn, frames.h), from its basis.
double AngleOf(const btRigidBody& b) {
  const btVector3 x = b.getWorldTransform().getBasis().getColumn(0);
  return std::atan2(-x.z(), x.x());
}

/// Continuous (unwrapped) angle from a wrapped reading and the previous unwrapped value.
double Unwrap(double wrapped, double previous) {
  return previous + model::WrapToPi(wrapped - previous);
}

/// Bullet's Dantzig LCP keeps its error flag in a global variable (`s_error` in
/// btDantzigLCP.cpp, reset and read during every solve): two solves at once in two threads would
/// read each other's flag, so a failure in one could be missed or invented in the other, and a
/// sweep would no longer be bit-identical across thread counts. Each solve holds this lock, so
/// Bullet trials on threads of one process take turns; selfright's sweeps therefore run their
/// trials in worker processes (cli::ParallelMap), each with its own flag and its own lock.
std::mutex& DantzigMutex() {
  static std::mutex m;
  return m;
}

/// btDantzigSolver with its solve serialized (see DantzigMutex).
class SerializedDantzigSolver : public btDantzigSolver {
 public:
  bool solveMLCP(const btMatrixXu& A, const btVectorXu& b, btVectorXu& x, const btVectorXu& lo, const btVectorXu& hi,
                 const btAlignedObjectArray<int>& limitDependency, int numIterations, bool useSparsity) override {
    std::lock_guard<std::mutex> lock(DantzigMutex());
    return btDantzigSolver::solveMLCP(A, b, x, lo, hi, limitDependency, numIterations, useSparsity);
  }
};

/// btMLCPSolver whose friction bounds are made consistent with the solution's own normal
/// impulses (issue 13). Bullet's Dantzig solve fixes each friction row's bound at mu times the
/// normal impulse of the frictionless sub-problem (the normals are solved first), which is not
/// Coulomb's law where friction changes the normal impulses (a sliding wing tip pushed by its
/// hinge): measured 1-5 % off on sliding tips, 10 mJ of less dissipation by wing stop. This
/// solver finds the fixed point b = mu |lambda_n(b)| of the friction bounds b, re-solving the
/// same MLCP with the bounds fixed, with Anderson acceleration (the map is affine while the
/// active set holds, so a few passes settle it). A step whose passes stall is solved jammed or,
/// failing that, by bracketing the stalled bound (counted `solver_jams`, `solver_bracketed`); one
/// that still does not settle within kMaxPasses is handed to Bullet's iterative solver (counted
/// as unsettled and as a fallback).
class CoulombMlcpSolver : public btMLCPSolver {
 public:
  CoulombMlcpSolver(btMLCPSolverInterface* lcp, bool warm_bounds) : btMLCPSolver(lcp), warm_bounds_(warm_bounds) {}
  long unsettled() const { return unsettled_; }
  long jams() const { return jams_; }
  long bracketed() const { return bracketed_; }

 protected:
  bool solveMLCP(const btContactSolverInfo& info) override {
    if (m_A.rows() == 0) return true;
    // The previous step's impulses (Bullet's warm start, scaled by its warmstarting factor 0.85;
    // only a first guess, the fixed point below settles the bounds), kept only when used.
    btVectorXu warm;
    if (warm_bounds_) warm = m_x;
    if (!btMLCPSolver::solveMLCP(info)) return false;
    const int n = m_A.rows();
    std::vector<int> rows;  // friction rows
    for (int i = 0; i < n; ++i) {
      if (m_limitDependencies[i] >= 0) rows.push_back(i);
    }
    if (rows.empty()) return true;
    const std::size_t k = rows.size();
    btVectorXu lo = m_lo, hi = m_hi;
    btAlignedObjectArray<int> none;
    none.resize(n, -1);
    // g(b): the bounds that the solution under bounds b asks for, mu |lambda_n|. m_hi holds a
    // friction row's coefficient (btSolverConstraint's upper limit).
    const auto target = [&] {
      std::vector<double> g(k);
      for (std::size_t r = 0; r < k; ++r) {
        const int i = rows[r];
        g[r] = std::abs(static_cast<double>(m_hi[i])) * std::max(0.0, static_cast<double>(m_x[m_limitDependencies[i]]));
      }
      return g;
    };
    // No sliding solution: raising a friction bound raises the normal impulse faster than the
    // bound (mu = 1 under a hinge-driven tip: Painleve's inconsistent case), so the fixed point
    // would need a negative bound. A velocity-level step then has the jammed solution: the tips
    // stuck with impulses inside the cone (the template's Painleve jam, docs/template.md).
    const auto jammed = [&] {
      btVectorXu jlo = lo, jhi = hi;
      for (std::size_t r = 0; r < k; ++r) {
        jlo[rows[r]] = -kUnbounded;
        jhi[rows[r]] = kUnbounded;
      }
      btVectorXu x = m_x;
      if (!m_solver->solveMLCP(m_A, m_b, x, jlo, jhi, none, info.m_numIterations)) return false;
      for (std::size_t r = 0; r < k; ++r) {
        const int i = rows[r];
        const double bound = std::abs(static_cast<double>(m_hi[i])) * std::max(0.0, static_cast<double>(x[m_limitDependencies[i]]));
        if (std::abs(static_cast<double>(x[i])) > bound * (1.0 + kSettled)) return false;
      }
      m_x = x;
      ++jams_;
      return true;
    };
    // Consistent with Coulomb's law when every friction impulse is within mu |lambda_n| and
    // every one at its bound (sliding) has the bound mu |lambda_n|; a sticking row's bound
    // does not matter as long as it admits the row's impulse. Returns the worst violation
    // relative to the largest bound asked for.
    const auto inconsistency = [&](const std::vector<double>& bb, const std::vector<double>& g) {
      double violation = 0, scale = 0;
      for (std::size_t r = 0; r < k; ++r) {
        const double xf = std::abs(static_cast<double>(m_x[rows[r]]));
        const bool at_bound = xf >= bb[r] * (1.0 - 1e-12) - 1e-300;
        violation = std::max(violation, std::max(0.0, xf - g[r]));
        if (at_bound) violation = std::max(violation, std::abs(g[r] - bb[r]));
        scale = std::max(scale, g[r]);
      }
      return violation / std::max(scale, 1e-300);
    };
    const auto solve_with = [&](const std::vector<double>& bb) {
      for (std::size_t r = 0; r < k; ++r) {
        lo[rows[r]] = -bb[r];
        hi[rows[r]] = bb[r];
      }
      return m_solver->solveMLCP(m_A, m_b, m_x, lo, hi, none, info.m_numIterations);
    };
    // Where the fixed-point passes stall at a zero bound (the bound's consequence grows faster
    // than the bound on the sliding branch, g(b) = c + s b with s > 1) and the stuck solution is
    // outside the cone, a consistent bound still lies between: h(b) = g(b) - b is continuous
    // (the box LCP's solution is unique for a positive definite A), positive at 0 and negative
    // once the bound admits the stuck impulse. Measured on the resting paper-grid cell
    // (66, 20, 0.5): 299 steps stalled so and went to the iterative solver (1.6x the cost of
    // the whole trial under the legacy solver). This brackets the row that is off the most (the
    // others take the bounds their last solve asked for) and closes the bracket by the Illinois
    // false-position method; the result is accepted only when every row is consistent, and a
    // bracket that does not close leaves the step to the passes below.
    const auto bracketed = [&](std::vector<double> bb) {
      if (!solve_with(bb)) return false;
      std::vector<double> g = target();
      std::size_t off = 0;
      for (std::size_t r = 1; r < k; ++r) {
        if (std::abs(g[r] - bb[r]) > std::abs(g[off] - bb[off])) off = r;
      }
      const auto h_at = [&](double v) -> std::optional<double> {
        for (std::size_t r = 0; r < k; ++r) bb[r] = r == off ? v : g[r];
        if (!solve_with(bb)) return std::nullopt;
        g = target();
        return g[off] - v;
      };
      std::optional<double> h = h_at(0.0);
      if (!h) return false;
      if (inconsistency(bb, g) <= kSettled) return true;
      if (*h <= 0) return false;  // not the stall this is for
      double a = 0, ha = *h, c = g[off], hc = 0;
      for (int grow = 0;; ++grow) {  // an upper end: double the bound until h < 0
        h = h_at(c);
        if (!h) return false;
        if (inconsistency(bb, g) <= kSettled) return true;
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
        if (inconsistency(bb, g) <= kSettled) return true;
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
    };
    std::vector<double> b = target();  // Bullet's own bounds' consequence as the first guess
    // Which solution: the MLCP with friction can have several (a pivot held by friction, or the
    // same pivot lifting off with no friction at all, b = 0, a fixed point too). Starting from the
    // previous step's normal impulses follows the branch the motion is on; starting from Bullet's
    // frictionless normals found the lift-off where the converged sequential-impulse solver and
    // MuJoCo hold the pivot (docs/anchor.md, "Which Coulomb solution").
    if (warm_bounds_) {
      for (std::size_t r = 0; r < k; ++r) {
        const int i = rows[r];
        const double wn = static_cast<double>(warm[m_limitDependencies[i]]);
        if (wn > 0) b[r] = std::abs(static_cast<double>(m_hi[i])) * wn;
      }
    }
    std::vector<std::vector<double>> hist_b, hist_f;  // Anderson history: iterates and residuals
    for (int pass = 0; pass < kMaxPasses; ++pass) {
      if (!solve_with(b)) return false;
      const std::vector<double> g = target();
      if (inconsistency(b, g) <= kSettled) return true;
      std::vector<double> f(k);
      for (std::size_t r = 0; r < k; ++r) f[r] = g[r] - b[r];
      if (pass == kJamPass && jammed()) return true;
      if (pass == kJamPass && bracketed(b)) {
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

 private:
  /// Anderson acceleration (type II): with differences dF, dB of the last residuals and
  /// iterates, gamma = argmin |f - dF gamma| and b+ = b + f - (dB + dF) gamma; bounds kept >= 0.
  static std::vector<double> AndersonStep(const std::vector<std::vector<double>>& B, const std::vector<std::vector<double>>& F) {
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
          for (std::size_t r = 0; r < k; ++r) M[a][c] += (F[a + 1][r] - F[a][r]) * (F[c + 1][r] - F[c][r]);
        }
        for (std::size_t r = 0; r < k; ++r) M[a][m] += (F[a + 1][r] - F[a][r]) * f[r];
        diag = std::max(diag, M[a][a]);
      }
      for (std::size_t a = 0; a < m; ++a) M[a][a] += 1e-14 * diag + 1e-300;  // rank-deficient histories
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
      for (std::size_t a = 0; a < m; ++a) v -= ((B[a + 1][r] - B[a][r]) + (F[a + 1][r] - F[a][r])) * gamma[a];
      out[r] = std::max(0.0, v);
    }
    return out;
  }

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

/// The step's constraint solver: the iterative sequential-impulse solver or the direct MLCP
/// (btMLCPSolver, which falls back to sequential impulse on a step whose LCP fails; counted).
struct SolverBox {
  explicit SolverBox(const model::BulletSettings& bullet) {
    switch (bullet.solver) {
      case model::BulletSolver::kSequentialImpulse:
        solver = std::make_unique<btSequentialImpulseConstraintSolver>();
        return;
      case model::BulletSolver::kMlcpDantzig: {
        mlcp_interface = std::make_unique<SerializedDantzigSolver>();
        auto m = std::make_unique<btMLCPSolver>(mlcp_interface.get());
        mlcp = m.get();
        solver = std::move(m);
        return;
      }
      case model::BulletSolver::kMlcpCoulomb: {
        mlcp_interface = std::make_unique<SerializedDantzigSolver>();
        auto m = std::make_unique<CoulombMlcpSolver>(mlcp_interface.get(), bullet.coulomb_warm_bounds);
        mlcp = m.get();
        coulomb = m.get();
        solver = std::move(m);
        return;
      }
    }
  }
  std::unique_ptr<btMLCPSolverInterface> mlcp_interface;
  std::unique_ptr<btConstraintSolver> solver;
  btMLCPSolver* mlcp = nullptr;         ///< set for the MLCP solvers (their fallback count)
  CoulombMlcpSolver* coulomb = nullptr; ///< set for the Coulomb-consistent MLCP
};

/// One robot in one world. Everything lives here so a trial owns a fresh world.
class Scene {
 public:
  Scene(const model::AnchorTrialSpec& spec, const model::BulletSettings& bullet, double wing_angle, double leg_angle,
        double lift, const btVector3& gravity)
      : spec_(spec),
        bullet_(bullet),
        dispatcher_(&config_),
        solver_(bullet),
        world_(&dispatcher_, &broadphase_, solver_.solver.get(), &config_) {
    const auto& bs = bullet;
    world_.setGravity(gravity);
    btContactSolverInfo& info = world_.getSolverInfo();
    info.m_numIterations = bs.solver_iterations;
    info.m_leastSquaresResidualThreshold = bs.solver_residual_threshold;
    info.m_erp = bs.erp;
    info.m_erp2 = bs.erp;
    info.m_globalCfm = bs.cfm;
    info.m_splitImpulse = bs.split_impulse ? 1 : 0;
    info.m_splitImpulsePenetrationThreshold = bs.split_penetration_threshold;
    // Warm starting stays on: Bullet writes the solved contact impulses back into the manifold
    // points (which the energy ledger reads) only when it is (off: ledger residual -0.3 to -0.6 J).
    info.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_SIMD;
    info.m_restitution = 0;

    // Ground: a static plane z = 0, friction 1, restitution 0 (Bullet multiplies the two values).
    ground_shape_ = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0);
    ground_shape_->setMargin(bs.ground_margin);
    ground_ = std::make_unique<btRigidBody>(btRigidBody::btRigidBodyConstructionInfo(0, nullptr, ground_shape_.get()));
    ground_->setFriction(1.0);
    ground_->setRestitution(0.0);
    world_.addRigidBody(ground_.get(), kGroundGroup, kRobotGroup);

    // Parts. Body and leg: spheres of radius a carrying the point masses M and m. Wings: thin
    // uniform rods of mass m_w from B to a sphere of radius a at the tip, the body frame at the
    // rod's middle (x along B -> tip for the right wing, tip -> B for the left), I = m_w R^2 / 12.
    // A wing whose mass sat in its tip sphere would have an inertia ~1e-9 kg m^2: its effective
    // mass at the hinge (I / R^2) would be 1e-7 of the body's and the solver could not lift the
    // body through it (the hinges stretch by millimetres and the ERP correction then adds energy).
    const double a = spec.anchor.tip_radius, R = spec.robot.wing_length, r = spec.robot.leg_length;
    sphere_ = std::make_unique<btSphereShape>(a);
    for (int w = 0; w < 2; ++w) {
      wing_shape_[static_cast<std::size_t>(w)] = std::make_unique<btCompoundShape>();
      btTransform child = btTransform::getIdentity();
      child.setOrigin(btVector3(w == 0 ? -0.5 * R : 0.5 * R, 0, 0));  // left frame points tip -> B
      wing_shape_[static_cast<std::size_t>(w)]->addChildShape(child, sphere_.get());
    }
    const double z_B = a + R * std::sin(wing_angle) + lift;
    const btVector3 pB(0, 0, z_B);
    masses_ = {spec.robot.body_mass, spec.anchor.wing_mass, spec.anchor.wing_mass, spec.robot.leg_mass};
    // Frames (frames.h): right wing rotated by +theta_W, left by -theta_W, leg by theta_L.
    const std::array<double, kParts> angle{0.0, -wing_angle, wing_angle, leg_angle};
    const std::array<btVector3, kParts> pos{
        pB, pB + btVector3(-0.5 * R * std::cos(wing_angle), 0, -0.5 * R * std::sin(wing_angle)),
        pB + btVector3(0.5 * R * std::cos(wing_angle), 0, -0.5 * R * std::sin(wing_angle)),
        pB + btVector3(r * std::sin(leg_angle), 0, r * std::cos(leg_angle))};
    for (int i = 0; i < kParts; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      btVector3 inertia(0, 0, 0);
      btCollisionShape* shape = sphere_.get();
      if (i == kLeftWing || i == kRightWing) {
        const double I = masses_[ui] * R * R / 12.0;
        inertia = btVector3(I, I, I);
        shape = wing_shape_[i == kLeftWing ? 0 : 1].get();
      } else {
        sphere_->calculateLocalInertia(masses_[ui], inertia);
      }
      btTransform tr(btQuaternion(btVector3(0, 1, 0), angle[ui]), pos[ui]);
      motion_[ui] = std::make_unique<btDefaultMotionState>(tr);
      auto body = std::make_unique<btRigidBody>(
          btRigidBody::btRigidBodyConstructionInfo(masses_[ui], motion_[ui].get(), shape, inertia));
      body->setFriction(spec.robot.friction);
      body->setRestitution(0.0);
      body->setRollingFriction(0.0);
      body->setDamping(0.0, 0.0);
      body->setSleepingThresholds(0.0, 0.0);
      body->setActivationState(DISABLE_DEACTIVATION);
      body->setLinearFactor(btVector3(1, 0, 1));   // planar: x-z
      body->setAngularFactor(btVector3(0, 1, 0));  // rotation about y only
      world_.addRigidBody(body.get(), kRobotGroup, kGroundGroup);
      parts_[static_cast<std::size_t>(i)] = std::move(body);
    }
    // Hinges at B, axis y; pivots in each part's frame.
    const std::array<btVector3, kParts> pivot{btVector3(0, 0, 0), btVector3(0.5 * R, 0, 0), btVector3(-0.5 * R, 0, 0),
                                              btVector3(0, 0, -r)};
    btVector3 axis(0, 1, 0);
    for (int j = 1; j < kParts; ++j) {
      auto h = std::make_unique<btHingeConstraint>(*parts_[kBody], *parts_[static_cast<std::size_t>(j)], btVector3(0, 0, 0),
                                                   pivot[static_cast<std::size_t>(j)], axis, axis);
      h->setJointFeedback(&feedback_[static_cast<std::size_t>(j)]);
      world_.addConstraint(h.get(), true);
      hinges_[static_cast<std::size_t>(j)] = std::move(h);
    }
    for (int i = 0; i < kParts; ++i) unwrapped_[static_cast<std::size_t>(i)] = angle[static_cast<std::size_t>(i)];
  }

  ~Scene() {
    for (int j = 1; j < kParts; ++j) world_.removeConstraint(hinges_[static_cast<std::size_t>(j)].get());
    for (int i = 0; i < kParts; ++i) world_.removeRigidBody(parts_[static_cast<std::size_t>(i)].get());
    world_.removeRigidBody(ground_.get());
  }

  btRigidBody& part(int i) { return *parts_[static_cast<std::size_t>(i)]; }
  /// Steps on which the MLCP failed and Bullet fell back to sequential impulse (0 otherwise).
  long SolverFallbacks() const { return solver_.mlcp ? solver_.mlcp->getNumFallbacks() : 0; }
  /// Steps whose friction bounds did not settle (Coulomb MLCP only).
  long SolverUnsettled() const { return solver_.coulomb ? solver_.coulomb->unsettled() : 0; }
  /// Steps solved as Painleve jams (Coulomb MLCP only).
  long SolverJams() const { return solver_.coulomb ? solver_.coulomb->jams() : 0; }
  /// Steps whose stalled friction bound was bracketed to consistency (Coulomb MLCP only).
  long SolverBracketed() const { return solver_.coulomb ? solver_.coulomb->bracketed() : 0; }
  double mass(int i) const { return masses_[static_cast<std::size_t>(i)]; }
  double BodyRoll() const { return unwrapped_[kBody]; }
  /// Centre of the contact sphere of part i (wing tips at the rod's far end).
  btVector3 ContactCentre(int i) const {
    const btRigidBody& b = *parts_[static_cast<std::size_t>(i)];
    if (i != kLeftWing && i != kRightWing) return b.getCenterOfMassPosition();
    const double half = 0.5 * spec_.robot.wing_length * (i == kLeftWing ? -1.0 : 1.0);
    return b.getWorldTransform() * btVector3(half, 0, 0);
  }

  /// Joint angles in the template's convention: wing angle of each wing and leg angle.
  double JointAngle(int j) const {
    const double b = unwrapped_[kBody], p = unwrapped_[static_cast<std::size_t>(j)];
    return j == kLeftWing ? b - p : p - b;
  }
  /// Sign that turns a template joint rate into the hinge's relative rate (part minus body).
  static double RelSign(int j) { return j == kLeftWing ? -1.0 : 1.0; }

  /// Sets each motor to the reference rate plus a correction of `motor_position_gain` of the
  /// position error per step (gain 1: the joint reaches its reference at the end of the step).
  void DriveMotors(const std::array<double, kParts>& q_next, const std::array<double, kParts>& rate, double dt) {
    const double cap = bullet_.motor_torque_cap * dt, gain = bullet_.motor_position_gain;
    for (int j = 1; j < kParts; ++j) {
      const auto uj = static_cast<std::size_t>(j);
      // Error against the reference at the end of the step, less what the reference rate covers.
      const double err = q_next[uj] - (JointAngle(j) + rate[uj] * dt);
      const double rel_rate = RelSign(j) * (rate[uj] + gain * err / dt);
      // btHingeConstraint drives (omega_A - omega_B) . axis to the target: the opposite sign of
      // our part-minus-body rate (checked by the tracking test).
      hinges_[static_cast<std::size_t>(j)]->enableAngularMotor(true, -rel_rate, cap);
    }
  }

  void Step(double dt) {
    world_.stepSimulation(dt, 0, dt);
    for (int i = 0; i < kParts; ++i) {
      unwrapped_[static_cast<std::size_t>(i)] = Unwrap(AngleOf(*parts_[static_cast<std::size_t>(i)]), unwrapped_[static_cast<std::size_t>(i)]);
    }
  }

  double Kinetic() const {
    double k = 0;
    for (int i = 0; i < kParts; ++i) {
      const btRigidBody& b = *parts_[static_cast<std::size_t>(i)];
      const double w = b.getAngularVelocity().y();
      const double I = 1.0 / std::max(b.getInvInertiaDiagLocal().y(), 1e-300);
      k += 0.5 * masses_[static_cast<std::size_t>(i)] * b.getLinearVelocity().length2() + 0.5 * I * w * w;
    }
    return k;
  }
  double Potential() const {
    double v = 0;
    const double g = -world_.getGravity().z();
    const double gx = -world_.getGravity().x();
    for (int i = 0; i < kParts; ++i) {
      const btVector3 p = parts_[static_cast<std::size_t>(i)]->getCenterOfMassPosition();
      v += masses_[static_cast<std::size_t>(i)] * (g * p.z() + gx * p.x());
    }
    return v;
  }
  btVector3 CoM() const { return MassWeighted([](const btRigidBody& b) { return b.getCenterOfMassPosition(); }); }
  btVector3 CoMVelocity() const { return MassWeighted([](const btRigidBody& b) { return b.getLinearVelocity(); }); }
  template <typename Fn>
  btVector3 MassWeighted(const Fn& f) const {
    btVector3 c(0, 0, 0);
    double mt = 0;
    for (int i = 0; i < kParts; ++i) {
      c += masses_[static_cast<std::size_t>(i)] * f(*parts_[static_cast<std::size_t>(i)]);
      mt += masses_[static_cast<std::size_t>(i)];
    }
    return c / mt;
  }
  /// Power of joint j over the last step: sum of F.v + T.w on both bodies (mean velocities).
  double JointPower(int j, const std::array<btVector3, kParts>& v0, const std::array<btVector3, kParts>& w0) const {
    const btJointFeedback& f = feedback_[static_cast<std::size_t>(j)];
    const btRigidBody& A = *parts_[kBody];
    const btRigidBody& B = *parts_[static_cast<std::size_t>(j)];
    const btVector3 vA = 0.5 * (v0[kBody] + A.getLinearVelocity()), wA = 0.5 * (w0[kBody] + A.getAngularVelocity());
    const btVector3 vB = 0.5 * (v0[static_cast<std::size_t>(j)] + B.getLinearVelocity());
    const btVector3 wB = 0.5 * (w0[static_cast<std::size_t>(j)] + B.getAngularVelocity());
    return f.m_appliedForceBodyA.dot(vA) + f.m_appliedTorqueBodyA.dot(wA) + f.m_appliedForceBodyB.dot(vB) +
           f.m_appliedTorqueBodyB.dot(wB);
  }
  /// Work of the ground's impulses on the robot over the last step: each manifold point's normal
  /// and friction impulses times the mean (pre/post) velocity of the robot point it acts on.
  double GroundWork(const std::array<btVector3, kParts>& v0, const std::array<btVector3, kParts>& w0) {
    double work = 0;
    const int n = dispatcher_.getNumManifolds();
    for (int k = 0; k < n; ++k) {
      const btPersistentManifold* m = dispatcher_.getManifoldByIndexInternal(k);
      for (int i = 0; i < kParts; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        const btCollisionObject* o = parts_[ui].get();
        const bool is_a = m->getBody0() == o;
        if (!is_a && m->getBody1() != o) continue;
        const btRigidBody& b = *parts_[ui];
        for (int c = 0; c < m->getNumContacts(); ++c) {
          const btManifoldPoint& cp = m->getContactPoint(c);
          // Impulse on body A is along the normal on B (pointing to A) and the friction directions.
          btVector3 J = cp.m_normalWorldOnB * cp.getAppliedImpulse() + cp.m_lateralFrictionDir1 * cp.m_appliedImpulseLateral1 +
                        cp.m_lateralFrictionDir2 * cp.m_appliedImpulseLateral2;
          if (!is_a) J = -J;
          const btVector3 p = is_a ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB();
          const btVector3 arm = p - b.getCenterOfMassPosition();
          const btVector3 v_pre = v0[ui] + w0[ui].cross(arm), v_post = b.getLinearVelocity() + b.getAngularVelocity().cross(arm);
          work += J.dot(0.5 * (v_pre + v_post));
        }
      }
    }
    return work;
  }

  /// Which parts touch the ground (a manifold point within 1e-5 m, a hundredth of a tip radius).
  std::array<bool, kParts> Touching() {
    std::array<bool, kParts> t{};
    const int n = dispatcher_.getNumManifolds();
    for (int k = 0; k < n; ++k) {
      const btPersistentManifold* m = dispatcher_.getManifoldByIndexInternal(k);
      for (int c = 0; c < m->getNumContacts(); ++c) {
        if (m->getContactPoint(c).getDistance() > kTouchDistance) continue;
        for (int i = 0; i < kParts; ++i) {
          const btCollisionObject* o = parts_[static_cast<std::size_t>(i)].get();
          if (m->getBody0() == o || m->getBody1() == o) t[static_cast<std::size_t>(i)] = true;
        }
      }
    }
    return t;
  }

 private:
  const model::AnchorTrialSpec& spec_;
  const model::BulletSettings& bullet_;
  btDefaultCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  SolverBox solver_;
  btDiscreteDynamicsWorld world_;
  std::unique_ptr<btStaticPlaneShape> ground_shape_;
  std::unique_ptr<btRigidBody> ground_;
  std::unique_ptr<btSphereShape> sphere_;
  std::array<std::unique_ptr<btCompoundShape>, 2> wing_shape_;
  std::array<double, kParts> masses_{};
  std::array<std::unique_ptr<btDefaultMotionState>, kParts> motion_;
  std::array<std::unique_ptr<btRigidBody>, kParts> parts_;
  std::array<std::unique_ptr<btHingeConstraint>, kParts> hinges_;
  std::array<btJointFeedback, kParts> feedback_{};
  std::array<double, kParts> unwrapped_{};
};

/// The protocol's view of a Scene: drive, step, and what it measures after each step.
class BulletEngine final : public model::AnchorEngine {
 public:
  BulletEngine(const model::AnchorTrialSpec& spec, const model::BulletSettings& bullet, const model::AnchorPose& pose,
               model::PlanarVector gravity)
      : spec_(spec),
        bullet_(bullet),
        scene_(spec_, bullet_, pose.wing_angle, pose.leg_angle, pose.lift, btVector3(gravity.x, 0, gravity.z)) {
    Observe();
  }

  double time_step() const override { return bullet_.time_step; }

  void Drive(const model::AnchorDrive& d) override {
    // The motor rate over the step is the reference's mean rate; its target the reference at t1.
    scene_.DriveMotors(d.angle_end, d.mean_rate, bullet_.time_step);
  }

  void Step() override {
    std::array<btVector3, kParts> v0, w0;
    for (int i = 0; i < kParts; ++i) {
      v0[static_cast<std::size_t>(i)] = scene_.part(i).getLinearVelocity();
      w0[static_cast<std::size_t>(i)] = scene_.part(i).getAngularVelocity();
    }
    scene_.Step(bullet_.time_step);
    for (int j = 1; j < kParts; ++j) work_.joint[static_cast<std::size_t>(j)] = scene_.JointPower(j, v0, w0) * bullet_.time_step;
    work_.ground = scene_.GroundWork(v0, w0);  // from the contact impulses themselves
    Observe();
  }

  const model::AnchorObservation& observation() const override { return obs_; }
  const model::AnchorStepWork& last_work() const override { return work_; }
  void AddDiagnostics(model::AnchorDiagnostics& d) const override {
    d.solver_fallbacks = scene_.SolverFallbacks();
    d.solver_unsettled = scene_.SolverUnsettled();
    d.solver_jams = scene_.SolverJams();
    d.solver_bracketed = scene_.SolverBracketed();
  }

 private:
  void Observe() {
    const std::array<bool, kParts> touching = scene_.Touching();
    double out_of_plane = 0;
    for (int i = 0; i < kParts; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const btVector3 p = scene_.ContactCentre(i), v = scene_.part(i).getLinearVelocity();
      obs_.contact_centre[u] = {p.x(), p.z()};
      obs_.velocity[u] = {v.x(), v.z()};
      obs_.touching[u] = touching[u];
      out_of_plane = std::max(out_of_plane, std::abs(scene_.part(i).getCenterOfMassPosition().y()));
      if (i != kBody) obs_.joint_angle[u] = scene_.JointAngle(i);
    }
    const btVector3 b = scene_.part(kBody).getCenterOfMassPosition(), c = scene_.CoM(), cv = scene_.CoMVelocity();
    obs_.body = {b.x(), b.z()};
    obs_.com = {c.x(), c.z()};
    obs_.com_velocity = {cv.x(), cv.z()};
    obs_.body_roll = scene_.BodyRoll();
    obs_.kinetic = scene_.Kinetic();
    obs_.potential = scene_.Potential();
    obs_.out_of_plane = out_of_plane;
  }

  model::AnchorTrialSpec spec_;
  model::BulletSettings bullet_;
  Scene scene_;
  model::AnchorObservation obs_;
  model::AnchorStepWork work_;
};

}  // namespace

model::AnchorEngineFactory BulletFactory(const model::AnchorTrialSpec& spec, const model::BulletSettings& bullet) {
  return [spec, bullet](const model::AnchorPose& pose, model::PlanarVector gravity) -> std::unique_ptr<model::AnchorEngine> {
    return std::make_unique<BulletEngine>(spec, bullet, pose, gravity);
  };
}

model::TrialResult RunBulletTrial(const model::ExperimentSpec& e, const model::TrialPoint& point,
                                  std::vector<model::TrajectorySample>* trajectory, double sample_interval) {
  const model::AnchorTrialSpec spec = model::MakeAnchorTrialSpec(e, point);
  return model::RunAnchorTrial(spec, "bullet", BulletFactory(spec, e.bullet), trajectory, sample_interval);
}

}  // namespace selfright::bullet_anchor
