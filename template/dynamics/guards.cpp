// Guards: every guard of the template's hybrid modes, each defined once (GuardMargin).
#include <algorithm>

#include "hybrid_simulator.h"

namespace selfright::tmpl::detail {

/// Guard baselines of a phase: a margin that starts slightly negative (inside the tolerance band
/// that let the mode be chosen) is measured from its start value, so a guard is armed from the
/// first instant and a tip that starts to sink at once is still caught.
std::vector<double> Baselines(const std::vector<GuardValue>& g0) {
  std::vector<double> base(g0.size());
  for (std::size_t j = 0; j < g0.size(); ++j) base[j] = std::min(0.0, g0[j].g);
  return base;
}

namespace {

/// Whether a guard's margin reads the contact forces (a solve) or only the kinematics.
bool NeedsForces(GuardKind kind) {
  switch (kind) {
    case GuardKind::kLiftoff:
    case GuardKind::kSlip:
    case GuardKind::kConeTotal:
      return true;
    case GuardKind::kCollision:
    case GuardKind::kSlideStop:
    case GuardKind::kSuccess:
      return false;
  }
  return true;
}

}  // namespace

double Simulator::GuardMargin(GuardKind kind, int tip, const Kinematics& k,
                              const ContactSolution& sol) const {
  const auto ui = static_cast<std::size_t>(std::max(tip, 0));
  switch (kind) {
    case GuardKind::kCollision:  // a flying tip's height above the ground
      return k.tip[ui].p.y();
    case GuardKind::kLiftoff:  // a contact tip's normal force
      return sol.force[ui].y();
    case GuardKind::kSlip:  // a stuck tip inside its own friction cone
      return robot_.friction * sol.force[ui].y() - std::abs(sol.force[ui].x());
    case GuardKind::kSlideStop:  // a sliding tip's velocity along its slide
      return SlideSign(modes_[ui]) * k.tip[ui].v.x();
    case GuardKind::kConeTotal: {  // both tips stuck: the total ground force inside the cone
      const double n = sol.force[0].y() + sol.force[1].y();
      const double tt = sol.force[0].x() + sol.force[1].x();
      return robot_.friction * n - std::abs(tt);
    }
    case GuardKind::kSuccess: {  // the CoM over this contact tip, outward (Sec. V.A, Fig. 4A)
      const double s = model::TipSign(static_cast<model::Tip>(ui));
      return -s * (k.p_C.x() - k.tip[ui].p.x());
    }
  }
  return 0;
}

double Simulator::GuardTolerance(GuardKind kind) const {
  switch (kind) {
    case GuardKind::kCollision:
    case GuardKind::kSuccess:
      return 1e-3 * tol_.height;
    case GuardKind::kLiftoff:
    case GuardKind::kSlip:
    case GuardKind::kConeTotal:
      return 1e-3 * tol_.force;
    case GuardKind::kSlideStop:
      return 1e-3 * tol_.speed;
  }
  return 0;
}

void Simulator::Guards(double t, const StateVec& y, std::vector<GuardValue>* out) const {
  out->clear();
  if (grounded()) return;
  const Kinematics k = KinAt(t, y);
  const ContactSolution sol = Solve(t, y, k);
  const auto add = [&](GuardKind kind, int tip) {
    out->push_back({kind, tip, GuardMargin(kind, tip, k, sol), GuardTolerance(kind)});
  };
  // The modes decide which guards are active.
  const bool both_stick = modes_[0] == TipMode::kStick && modes_[1] == TipMode::kStick;
  for (std::size_t i = 0; i < 2; ++i) {
    const int tip = static_cast<int>(i);
    switch (modes_[i]) {
      case TipMode::kOff:
        add(GuardKind::kCollision, tip);
        break;
      case TipMode::kStick:
        add(GuardKind::kLiftoff, tip);
        if (!both_stick) add(GuardKind::kSlip, tip);
        break;
      case TipMode::kSlideNeg:
      case TipMode::kSlidePos:
        add(GuardKind::kLiftoff, tip);
        add(GuardKind::kSlideStop, tip);
        break;
    }
    if (InContact(modes_[i])) add(GuardKind::kSuccess, tip);
  }
  if (both_stick) add(GuardKind::kConeTotal, -1);
}

double Simulator::GuardValueAt(const GuardValue& which, double t, const StateVec& y) const {
  // Kinematic guards need no contact solve; force guards do (and hit the solve cache when they
  // can).
  const Kinematics k = KinAt(t, y);
  if (!NeedsForces(which.kind)) return GuardMargin(which.kind, which.tip, k, ContactSolution{});
  return GuardMargin(which.kind, which.tip, k, Solve(t, y, k));
}

}  // namespace selfright::tmpl::detail
