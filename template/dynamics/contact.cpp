// Wing-tip contact problems by enumeration of tip modes; see contact.h and docs/template.md.
#include "contact.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace selfright::tmpl {

namespace {

using MatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 7, 7>;
using VecX = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 7, 1>;

constexpr std::array<TipMode, 4> kAllModes{TipMode::kStick, TipMode::kSlideNeg, TipMode::kSlidePos,
                                           TipMode::kOff};

/// Solves A x = b; both-stick systems are redundant (rank 6 of 7), so they take the minimum-norm
/// least-squares solution and are accepted only when the residual vanishes.
bool SolveSmall(const MatX& A, const VecX& b, bool redundant, VecX* x) {
  // Consistency of the linear system itself (relative residual; 1e-9 is far above round-off of a
  // 7x7 solve and far below any physical effect).
  auto consistent = [&] {
    const double res = (A * *x - b).norm();
    return std::isfinite(res) && res <= 1e-9 * (1.0 + b.norm() + A.norm() * x->norm());
  };
  if (!redundant) {
    // Partial pivoting is enough for these small, well-scaled systems; a singular or badly
    // conditioned one fails the residual check and goes to full pivoting.
    *x = Eigen::PartialPivLU<MatX>(A).solve(b);
    if (consistent()) return true;
    Eigen::FullPivLU<MatX> lu(A);
    if (!lu.isInvertible()) return false;
    *x = lu.solve(b);
    return consistent();
  }
  Eigen::CompleteOrthogonalDecomposition<MatX> cod(A);
  *x = cod.solve(b);
  return consistent();
}

bool BothStick(const TipModes& m) { return m[0] == TipMode::kStick && m[1] == TipMode::kStick; }

/// Statically indeterminate split of the tangential force (or impulse) between two stuck tips:
/// the total is determined, its split is not. Taken proportional to the normal components.
void SplitTangential(std::array<Vec2, 2>& lam) {
  const double n = lam[0].y() + lam[1].y();
  const double t = lam[0].x() + lam[1].x();
  if (n > 0) {
    lam[0].x() = t * lam[0].y() / n;
    lam[1].x() = t * lam[1].y() / n;
  }
}

/// Assembles the rows and columns of the tip modes into [A; b], given the first 3 rows already
/// hold the momentum or force balance. `v_rhs(i)` is the right-hand side of tip i's constraint.
template <typename RhsFn>
int AssembleTips(const Kinematics& k, const TipModes& modes, double mu, MatX& A, VecX& b,
                 RhsFn rhs) {
  int col = 3, row = 3;
  for (std::size_t i = 0; i < 2; ++i) {
    const TipKinematics& t = k.tip[i];
    const Vec2 r = rhs(i);
    switch (modes[i]) {
      case TipMode::kOff:
        break;
      case TipMode::kStick:
        A.block<3, 2>(0, col) = -t.J.transpose();
        A.block<2, 3>(row, 0) = t.J;
        b.segment<2>(row) = r;
        col += 2;
        row += 2;
        break;
      case TipMode::kSlideNeg:
      case TipMode::kSlidePos: {
        const Vec2 dir(-SlideSign(modes[i]) * mu, 1.0);  // f = -s mu F (eqs. 11-12)
        A.block<3, 1>(0, col) = -t.J.transpose() * dir;
        A.block<1, 3>(row, 0) = t.J.row(1);
        b(row) = r.y();
        col += 1;
        row += 1;
        break;
      }
    }
  }
  return col;
}

/// Reads the tip forces (or impulses) back from the solution vector.
std::array<Vec2, 2> ReadTips(const TipModes& modes, double mu, const VecX& x) {
  std::array<Vec2, 2> lam{Vec2::Zero(), Vec2::Zero()};
  int col = 3;
  for (std::size_t i = 0; i < 2; ++i) {
    switch (modes[i]) {
      case TipMode::kOff:
        break;
      case TipMode::kStick:
        lam[i] = x.segment<2>(col);
        col += 2;
        break;
      case TipMode::kSlideNeg:
      case TipMode::kSlidePos:
        lam[i] = Vec2(-SlideSign(modes[i]) * mu * x(col), x(col));
        col += 1;
        break;
    }
  }
  return lam;
}

int Unknowns(const TipModes& modes) {
  int n = 3;
  for (TipMode m : modes) n += m == TipMode::kStick ? 2 : (m == TipMode::kOff ? 0 : 1);
  return n;
}

}  // namespace

std::string ModesName(const TipModes& modes) {
  return std::string(TipModeName(modes[0])) + "/" + TipModeName(modes[1]);
}

ContactTolerances ContactTolerances::For(const model::RobotParams& robot) {
  const double weight = (robot.body_mass + robot.leg_mass) * robot.gravity;
  const double speed = std::sqrt(robot.gravity * robot.wing_length);
  return ContactTolerances{1e-9 * weight, 1e-9 * robot.gravity, 1e-9 * speed,
                           1e-9 * robot.wing_length,
                           1e-12 * (robot.body_mass + robot.leg_mass) * speed};
}

bool Touching(const ContactTolerances& tol, const TipKinematics& t) {
  return t.p.y() <= tol.height && t.v.y() <= tol.speed;
}

namespace {

/// Solves the contact system of non-redundant modes by its Schur complement: with constraint
/// columns G (A's upper right block is -G) and rows H, qdd = M^-1 (h + G lambda) and
/// (H M^-1 G) lambda = r - H M^-1 h. M is the 3x3 SPD mass matrix and H M^-1 G has at
/// most 3 rows here, so everything is fixed-size: the same solution as the full LU of A at a
/// fraction of the cost (about half of a trial's time went into that LU). The same residual
/// test as SolveSmall guards it; false sends the caller to the full system. The same system,
/// with other right-hand sides, is the impulse balance of an event: `top` is the first three
/// rows' right-hand side (k.h, or the momentum), `rhs(i)` tip i's constraint right-hand side.
template <typename RhsFn>
bool SolveBySchur(const Kinematics& k, const TipModes& modes, double mu, const Vec3& top, RhsFn rhs,
                  VecX* x) {
  Eigen::Matrix<double, 3, 3> G = Eigen::Matrix<double, 3, 3>::Zero();
  Eigen::Matrix<double, 3, 3> H = Eigen::Matrix<double, 3, 3>::Zero();
  Vec3 r = Vec3::Zero();
  int nc = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    const TipKinematics& t = k.tip[i];
    switch (modes[i]) {
      case TipMode::kOff:
        break;
      case TipMode::kStick:
        if (nc + 2 > 3) return false;
        G.block<3, 2>(0, nc) = t.J.transpose();
        H.block<2, 3>(nc, 0) = t.J;
        r.segment<2>(nc) = rhs(i);
        nc += 2;
        break;
      case TipMode::kSlideNeg:
      case TipMode::kSlidePos: {
        const Vec2 dir(-SlideSign(modes[i]) * mu, 1.0);
        G.col(nc) = t.J.transpose() * dir;
        H.row(nc) = t.J.row(1);
        r(nc) = rhs(i).y();
        nc += 1;
        break;
      }
    }
  }
  // M^-1 in closed form (Eigen's 3x3 cofactor inverse): cheaper than a Cholesky with a matrix
  // right-hand side, and M is SPD with a determinant far from zero (masses and inertia > 0).
  Mat3 minv;
  double det = 0;
  bool invertible = false;
  k.mass.computeInverseAndDetWithCheck(minv, det, invertible, 1e-300);
  if (!invertible || !(det > 0)) return false;
  const Vec3 minv_h = minv * top;
  const Mat3 minv_g = minv * G;
  Vec3 lam = Vec3::Zero();
  switch (nc) {
    case 0:
      break;
    case 1: {
      const double s11 = H.row(0).dot(minv_g.col(0));
      lam(0) = (r(0) - H.row(0).dot(minv_h)) / s11;
      break;
    }
    case 2: {
      const Eigen::Matrix2d S = H.topRows<2>() * minv_g.leftCols<2>();
      lam.head<2>() = S.partialPivLu().solve(r.head<2>() - H.topRows<2>() * minv_h);
      break;
    }
    default: {
      const Mat3 S = H * minv_g;
      lam = S.partialPivLu().solve(r - H * minv_h);
      break;
    }
  }
  const Vec3 qdd = minv_h + minv_g.leftCols(nc) * lam.head(nc);
  // Residual of the full system A x = b, with A's norm from its blocks (as SolveSmall).
  const double res = std::sqrt((k.mass * qdd - G.leftCols(nc) * lam.head(nc) - top).squaredNorm() +
                               (H.topRows(nc) * qdd - r.head(nc)).squaredNorm());
  const double a_norm =
      std::sqrt(k.mass.squaredNorm() + G.leftCols(nc).squaredNorm() + H.topRows(nc).squaredNorm());
  const double b_norm = std::sqrt(top.squaredNorm() + r.head(nc).squaredNorm());
  const double x_norm = std::sqrt(qdd.squaredNorm() + lam.head(nc).squaredNorm());
  if (!(std::isfinite(res) && res <= 1e-9 * (1.0 + b_norm + a_norm * x_norm))) return false;
  x->resize(3 + nc);
  x->head<3>() = qdd;
  x->tail(nc) = lam.head(nc);
  return true;
}

/// The mode system [M -G; H 0] x = [top; rhs] of forces or impulses: by the Schur complement,
/// else (both tips stuck, statically indeterminate: minimum-norm solve; or the Schur complement
/// failed its residual test) the full system.
template <typename RhsFn>
bool SolveModeSystem(const Kinematics& k, const TipModes& modes, double mu, const Vec3& top,
                     RhsFn rhs, VecX* x) {
  if (!BothStick(modes) && SolveBySchur(k, modes, mu, top, rhs, x)) return true;
  const int n = Unknowns(modes);
  MatX A = MatX::Zero(n, n);
  VecX b = VecX::Zero(n);
  A.block<3, 3>(0, 0) = k.mass;
  b.head<3>() = top;
  AssembleTips(k, modes, mu, A, b, rhs);
  return SolveSmall(A, b, BothStick(modes), x);
}

}  // namespace

ContactSolution SolveContactModes(const model::RobotParams& robot, const Kinematics& k,
                                  const Drive& drive, const TipModes& modes) {
  ContactSolution sol;
  VecX x;
  // Constraint rows: the tip's acceleration J qdd + c vanishes (stick) or its normal part does.
  auto tip_rhs = [&](std::size_t i) -> Vec2 { return -k.tip[i].c; };
  if (!SolveModeSystem(k, modes, robot.friction, k.h, tip_rhs, &x)) return sol;
  sol.solved = true;
  sol.qdd = x.head<3>();
  sol.force = ReadTips(modes, robot.friction, x);
  if (BothStick(modes)) SplitTangential(sol.force);
  const Vec2 g(0.0, -robot.gravity);
  const Vec2 a_L = k.J_L * sol.qdd + k.c_L;
  sol.leg_torque = CrossY(k.r_BL, robot.leg_mass * (a_L - g));
  sol.leg_power = sol.leg_torque * drive.omega_l;
  for (std::size_t i = 0; i < 2; ++i) {
    const TipKinematics& t = k.tip[i];
    sol.tip_accel[i] = t.J * sol.qdd + t.c;
    // Massless wing: the motor torque balances the ground force's moment about B.
    const double tau_w = -CrossY(t.r_BT, sol.force[i]);
    sol.wing_power += tau_w * model::TipSign(static_cast<model::Tip>(i)) * drive.omega_w;
    sol.friction_power += sol.force[i].x() * t.v.x();
  }
  return sol;
}

bool IsConsistent(const model::RobotParams& robot, const ContactTolerances& tol,
                  const Kinematics& k, const TipModes& modes, const ContactSolution& sol,
                  double* violation) {
  *violation = sol.solved ? 0.0 : std::numeric_limits<double>::infinity();
  if (!sol.solved) return false;
  double v = 0;
  const double mu = robot.friction;
  if (BothStick(modes)) {
    const double n = sol.force[0].y() + sol.force[1].y();
    const double t = sol.force[0].x() + sol.force[1].x();
    v = std::max(v, (std::abs(t) - mu * n - tol.force) / tol.force);
  }
  for (std::size_t i = 0; i < 2; ++i) {
    const Vec2& f = sol.force[i];
    switch (modes[i]) {
      case TipMode::kOff:
        if (Touching(tol, k.tip[i]))
          v = std::max(v, (-sol.tip_accel[i].y() - tol.accel) / tol.accel);
        break;
      case TipMode::kStick:
        v = std::max(v, (-f.y() - tol.force) / tol.force);
        if (!BothStick(modes))
          v = std::max(v, (std::abs(f.x()) - mu * f.y() - tol.force) / tol.force);
        break;
      case TipMode::kSlideNeg:
      case TipMode::kSlidePos: {
        v = std::max(v, (-f.y() - tol.force) / tol.force);
        const double s = SlideSign(modes[i]);
        const double slip = k.tip[i].v.x();
        if (std::abs(slip) <= tol.speed) {
          v = std::max(v, (-s * sol.tip_accel[i].x() - tol.accel) / tol.accel);
        } else {
          v = std::max(v, (-s * slip - tol.speed) / tol.speed);
        }
        break;
      }
    }
  }
  *violation = std::max(0.0, v);
  return v <= 0.0;
}

ModeChoice ChooseContactModes(const model::RobotParams& robot, const ContactTolerances& tol,
                              const Kinematics& k, const Drive& drive,
                              const std::array<int, 2>& exclude_mask) {
  std::array<std::vector<TipMode>, 2> cand;
  for (std::size_t i = 0; i < 2; ++i) {
    const TipKinematics& t = k.tip[i];
    if (!Touching(tol, t)) {
      cand[i] = {TipMode::kOff};
      continue;
    }
    const double slip = t.v.x();
    for (TipMode m : kAllModes) {
      if (exclude_mask[i] & (1 << static_cast<int>(m))) continue;
      const bool moving = std::abs(slip) > tol.speed;
      if (moving && m == TipMode::kStick) continue;  // a sliding tip cannot be stuck
      // A moving tip slides along its motion only (friction opposes the slip).
      if (moving && m == TipMode::kSlideNeg && slip > 0) continue;
      if (moving && m == TipMode::kSlidePos && slip < 0) continue;
      cand[i].push_back(m);
    }
    if (cand[i].empty()) cand[i] = {TipMode::kOff};
  }
  // Mirror-invariant priority among consistent solutions (Coulomb friction at zero slip can have
  // several): fewest tips lifting, then fewest tips stuck (a stick that is not needed is not
  // taken, so a symmetric problem keeps its symmetric, both-sliding solution), then the stick
  // with the lowest friction use |f| / (mu F).
  ModeChoice best;
  std::tuple<int, int, double> best_key{99, 99, 0.0};
  ModeChoice least_bad;
  double least_violation = std::numeric_limits<double>::infinity();
  for (TipMode ml : cand[0]) {
    for (TipMode mr : cand[1]) {
      const TipModes modes{ml, mr};
      ContactSolution sol = SolveContactModes(robot, k, drive, modes);
      double violation = 0;
      const bool ok = IsConsistent(robot, tol, k, modes, sol, &violation);
      if (!ok) {
        if (violation < least_violation) {
          least_violation = violation;
          least_bad.modes = modes;
          least_bad.solution = sol;
        }
        continue;
      }
      int offs = 0, sticks = 0;
      double use = 0;
      for (std::size_t i = 0; i < 2; ++i) {
        if (modes[i] == TipMode::kOff && cand[i].size() > 1) ++offs;
        if (modes[i] == TipMode::kStick) {
          ++sticks;
          const double cap = robot.friction * sol.force[i].y();
          use = std::max(use, cap > 0 ? std::abs(sol.force[i].x()) / cap : 0.0);
        }
      }
      const std::tuple<int, int, double> key{offs, sticks, use};
      ++best.consistent_count;
      if (best.consistent_count == 1 || key < best_key) {
        best_key = key;
        best.modes = modes;
        best.solution = sol;
      }
    }
  }
  if (best.consistent_count == 0) {
    least_bad.fallback = true;
    return least_bad;
  }
  return best;
}

namespace {

/// Energy change and its split over the ground and the motors of a solved impulse.
void FinishImpulse(const model::RobotParams& robot, const Kinematics& k, const Drive& before,
                   const Drive& after, ImpulseResult& r) {
  const double m = robot.leg_mass;
  const Kinematics kp = CalcKinematics(robot, k.q, r.qd_plus, after);
  r.dE = CalcKineticEnergy(robot, kp) - CalcKineticEnergy(robot, k);
  if (r.paper_airborne) {
    // The paper's rule needs an impulse no part of the robot supplies; its energy change is
    // booked as leg motor work (docs/template.md).
    r.motor_work_leg = r.dE;
    return;
  }
  r.contact_work = 0;
  for (std::size_t i = 0; i < 2; ++i)
    r.contact_work += r.impulse[i].dot(0.5 * (k.tip[i].v + kp.tip[i].v));
  // Impulsive motor work, linear impulse path: angular impulse times the mean relative rate.
  const double J_leg = CrossY(k.r_BL, m * (kp.v_L - k.v_L));
  r.motor_work_leg = J_leg * 0.5 * (before.omega_l + after.omega_l);
  r.motor_work_wing = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    const double J_w = -CrossY(k.tip[i].r_BT, r.impulse[i]);
    r.motor_work_wing +=
        J_w * model::TipSign(static_cast<model::Tip>(i)) * 0.5 * (before.omega_w + after.omega_w);
  }
}

/// Whether a candidate is consistent: the ground pushes, stays in the cone, slides along the
/// post-event slip, and a free touching tip does not move into the ground. `cone_only` stays
/// true when the cone is the only rule broken.
bool ImpulseConsistent(const TipModes& modes, const ImpulseResult& r,
                       const std::array<Vec2, 2>& v_plus, const std::array<bool, 2>& touching,
                       const ContactTolerances& tol, double mu, bool unbounded_stick,
                       bool* cone_only) {
  bool ok = true;
  *cone_only = true;
  for (std::size_t i = 0; i < 2; ++i) {
    const Vec2& L = r.impulse[i];
    switch (modes[i]) {
      case TipMode::kOff:
        if (touching[i] && v_plus[i].y() < -tol.speed) ok = *cone_only = false;
        break;
      case TipMode::kStick: {
        if (L.y() < -tol.impulse) ok = *cone_only = false;
        const double t =
            BothStick(modes) ? std::abs(r.impulse[0].x() + r.impulse[1].x()) : std::abs(L.x());
        const double nn = BothStick(modes) ? r.impulse[0].y() + r.impulse[1].y() : L.y();
        if (!unbounded_stick && t > mu * nn + tol.impulse) ok = false;
        break;
      }
      case TipMode::kSlideNeg:
      case TipMode::kSlidePos:
        if (L.y() < -tol.impulse) ok = *cone_only = false;
        if (SlideSign(modes[i]) * v_plus[i].x() < -tol.speed) ok = *cone_only = false;
        break;
    }
  }
  return ok;
}

/// Eq. 21's candidate: the striking (or, at a motor event or double collision, every touching)
/// tip fixed and every other tip free.
bool IsPaperRule(const TipModes& modes, ImpulseKind kind, const std::array<bool, 2>& touching,
                 int collider) {
  for (std::size_t i = 0; i < 2; ++i) {
    const bool fixed = kind == ImpulseKind::kActuation || kind == ImpulseKind::kDoubleCollision
                           ? touching[i]
                           : static_cast<int>(i) == collider;
    if (fixed != (modes[i] == TipMode::kStick)) return false;
    if (!fixed && modes[i] != TipMode::kOff) return false;
  }
  return true;
}

using PriorityKey = std::tuple<int, int, int, double>;

/// The priority of a consistent candidate, smallest first (mirror-invariant, see
/// docs/template.md).
PriorityKey ImpulsePriority(const TipModes& modes, const ImpulseResult& r,
                            const std::array<bool, 2>& touching, int collider, ImpulseKind kind,
                            double mu) {
  int k1 = 0, k2 = 0, k3 = 0;
  double use = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    if (!touching[i]) continue;
    const bool is_collider = static_cast<int>(i) == collider;
    const TipMode md = modes[i];
    const int off = md == TipMode::kOff, stick = md == TipMode::kStick;
    if (kind == ImpulseKind::kActuation || kind == ImpulseKind::kDoubleCollision) {
      k1 += off;
      k2 -= stick;
    } else if (is_collider) {
      k1 += off;     // the striking tip keeps contact
      k2 += !stick;  // and is fixed (Eq. 21) when the cone allows
    } else if (kind == ImpulseKind::kRest) {
      k3 += !stick;  // rest: the other tip fixed too
    } else {
      k3 += md == TipMode::kOff ? 0 : (stick ? 1 : 2);  // the old pivot lifts if it can
    }
    if (stick && r.impulse[i].y() > 0)
      use = std::max(use, std::abs(r.impulse[i].x()) / (mu * r.impulse[i].y()));
  }
  return PriorityKey{k1, k2, k3, use};
}

/// No tip touches: the paper's rule (Eq. 17 with omega_B unchanged) when the leg's rate jumps
/// under it, else generalized momentum conserved.
ImpulseResult AirborneImpulse(const model::RobotParams& robot, const Kinematics& k,
                              const Kinematics& k_after_rates, const Drive& after,
                              model::AirborneLegRule airborne_rule, bool leg_rate_jumps,
                              const Vec3& momentum_rhs) {
  const double M = robot.body_mass, m = robot.leg_mass;
  ImpulseResult best;
  best.modes = {TipMode::kOff, TipMode::kOff};
  best.consistent_count = 1;
  if (airborne_rule == model::AirborneLegRule::kPaper && leg_rate_jumps) {
    // Eq. 17 with omega_B unchanged: CoM velocity and body roll rate kept, leg rate jumps.
    best.paper_airborne = true;
    const double phid = k.qd.z();
    const Vec2 l1 = k_after_rates.J_L.col(2);
    const Vec2 v_B = k.v_C - (m / (M + m)) * l1 * (phid + after.omega_l);
    best.qd_plus = Vec3(v_B.x(), v_B.y(), phid);
  } else {
    // No external impulse: generalized momentum conserved (linear and angular about the CoM).
    best.qd_plus = k.mass.fullPivLu().solve(momentum_rhs);
  }
  return best;
}

/// One candidate's impulse problem: the momentum balance rows, and the tip velocity after,
/// J qd+ + d+ = 0 (stick) or its normal part = 0 (slide). False when it has no solution.
bool SolveCandidate(const Kinematics& k, const Kinematics& k_after_rates, const TipModes& modes,
                    double mu, const Vec3& top, ImpulseResult* r, std::array<Vec2, 2>* v_plus) {
  auto tip_rhs = [&](std::size_t i) -> Vec2 { return -k_after_rates.tip[i].d; };
  VecX x;
  if (!SolveModeSystem(k, modes, mu, top, tip_rhs, &x)) return false;
  r->modes = modes;
  r->qd_plus = x.head<3>();
  r->impulse = ReadTips(modes, mu, x);
  if (BothStick(modes)) SplitTangential(r->impulse);
  // Tip velocities after (same q and drive as k_after_rates: v = J qd+ + d, no trigonometry).
  for (std::size_t i = 0; i < 2; ++i)
    (*v_plus)[i] = k_after_rates.tip[i].J * r->qd_plus + k_after_rates.tip[i].d;
  return true;
}

/// The modes each tip may take at an impulse: every mode when it touches, else off.
std::array<std::vector<TipMode>, 2> CandidateModes(const std::array<bool, 2>& touching) {
  std::array<std::vector<TipMode>, 2> cand;
  for (std::size_t i = 0; i < 2; ++i) {
    if (!touching[i])
      cand[i] = {TipMode::kOff};
    else
      cand[i] = {kAllModes.begin(), kAllModes.end()};
  }
  return cand;
}

/// Counts a consistent candidate and keeps it when its priority is smaller than the best's (the
/// best's cone-exit flag and the count survive the swap).
void KeepBetter(const ImpulseResult& r, const PriorityKey& key, ImpulseResult* best,
                PriorityKey* best_key) {
  ++best->consistent_count;
  if (best->consistent_count == 1 || key < *best_key) {
    const bool cone_flag = best->cone_exit;
    const int count = best->consistent_count;
    *best = r;
    best->cone_exit = cone_flag;
    best->consistent_count = count;
    *best_key = key;
  }
}

/// Whether a fixed tip takes whatever tangential impulse it needs (Eq. 21 at a motor event).
/// Under kPaperPivot not at a leg start or stop while the wings open (the wing rate, positive, is
/// the same before and after): there the tips slide (Approximation 3) and friction is bounded.
bool UnboundedStick(const Drive& before, const Drive& after, ImpulseKind kind,
                    model::PivotImpulseRule pivot_rule) {
  const bool leg_event_while_opening = before.omega_w > 0 && after.omega_w == before.omega_w;
  return kind == ImpulseKind::kActuation &&
         (pivot_rule == model::PivotImpulseRule::kPaper ||
          (pivot_rule == model::PivotImpulseRule::kPaperPivot && !leg_event_while_opening));
}

}  // namespace

ImpulseResult SolveImpulse(const model::RobotParams& robot, const ContactTolerances& tol,
                           const Kinematics& k, const Drive& before, const Drive& after,
                           ImpulseKind kind, int collider, model::AirborneLegRule airborne_rule,
                           model::PivotImpulseRule pivot_rule) {
  const double mu = robot.friction;
  const bool unbounded_stick = UnboundedStick(before, after, kind, pivot_rule);
  const double m = robot.leg_mass;
  // Generalized momentum before, with the leg's pre-event rate: p- = mass qd- + m J_L^T b_L-.
  const Vec3 p_minus = CalcGeneralizedMomentum(robot, k);
  const Kinematics k_after_rates = CalcKinematics(robot, k.q, k.qd, after);  // same q, new rates
  const Vec3 lhs_bias = m * k_after_rates.J_L.transpose() * k_after_rates.b_L;

  std::array<bool, 2> touching{};
  for (std::size_t i = 0; i < 2; ++i) {
    touching[i] = static_cast<int>(i) == collider || k.tip[i].p.y() <= tol.height;
  }

  ImpulseResult best;
  auto finish = [&](ImpulseResult& r) { FinishImpulse(robot, k, before, after, r); };

  if (!touching[0] && !touching[1]) {
    best = AirborneImpulse(robot, k, k_after_rates, after, airborne_rule,
                           before.omega_l != after.omega_l, p_minus - lhs_bias);
    finish(best);
    return best;
  }

  const std::array<std::vector<TipMode>, 2> cand = CandidateModes(touching);

  using Key = PriorityKey;
  Key best_key{};
  ImpulseResult paper_rule;  // Eq. 21: the striking (or touching) tips fixed, the others free
  bool paper_rule_solved = false;
  const Vec3 top = p_minus - lhs_bias;
  for (TipMode ml : cand[0]) {
    for (TipMode mr : cand[1]) {
      const TipModes modes{ml, mr};
      ImpulseResult r;
      std::array<Vec2, 2> v_plus;
      if (!SolveCandidate(k, k_after_rates, modes, mu, top, &r, &v_plus)) continue;
      bool cone_only = true;
      const bool ok =
          ImpulseConsistent(modes, r, v_plus, touching, tol, mu, unbounded_stick, &cone_only);
      const bool is_paper_rule = IsPaperRule(modes, kind, touching, collider);
      if (kind == ImpulseKind::kRest && BothStick(modes)) {
        // Rest threshold reached (Zeno guard): both tips fixed even if one normal impulse is
        // slightly negative; its size is bounded by (M + m) v_rest (docs/template.md).
        best = r;
        best.consistent_count = 1;
        best.rest_forced = !ok;
        finish(best);
        return best;
      }
      if (is_paper_rule) {
        paper_rule = r;
        paper_rule_solved = true;
        if (!ok && cone_only) best.cone_exit = true;
      }
      if (!ok) continue;
      const Key key = ImpulsePriority(modes, r, touching, collider, kind, mu);
      KeepBetter(r, key, &best, &best_key);
    }
  }
  if (best.consistent_count == 0) {
    if (paper_rule_solved) {
      best = paper_rule;
    } else {
      best.modes = {TipMode::kOff, TipMode::kOff};
      best.qd_plus = k.mass.fullPivLu().solve(p_minus - lhs_bias);
    }
    best.fallback = true;
  }
  finish(best);
  return best;
}

}  // namespace selfright::tmpl
