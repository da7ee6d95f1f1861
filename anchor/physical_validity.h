// Whether an anchor trial's energy is physically possible (docs/anchor.md, "Physical validity"):
// the ground is passive and its restitution 0, so its contacts never give the robot energy they
// did not take, friction never does positive work, the robot cannot hold less energy than at rest
// when its wings stop opening, and a motor stopping the leg takes energy out. A trial that breaks
// one of these is no outcome: its reason names the check, the time and the energy.
#pragma once

#include <string>

#include "model/trial_result.h"

namespace selfright::anchor {

/// A running sum of one kind of work from the trial's start, added step by step: the most it
/// reached and the largest rise over any interval (from its lowest value so far to a later high),
/// with the times, s.
class WorkTrace {
 public:
  explicit WorkTrace(double t_start = 0) : low_time_(t_start) {}
  /// The work of the step that ended at `t`, J.
  void Add(double t, double work);
  double total() const { return sum_; }
  double peak() const { return peak_; }
  double peak_time() const { return peak_time_; }
  double rise() const { return rise_; }
  double rise_from() const { return rise_from_; }
  double rise_to() const { return rise_to_; }

 private:
  double sum_ = 0, low_ = 0, low_time_ = 0;
  double peak_ = 0, peak_time_ = -1;
  double rise_ = 0, rise_from_ = -1, rise_to_ = -1;
};

/// What the checks read of a finished anchor trial.
struct ValidityInput {
  WorkTrace ground;    ///< the ground's work, normal and friction together
  WorkTrace friction;  ///< friction's work alone
  /// J, the most energy the ground can hand back beyond kValidityEnergyTolerance: a rigid
  /// contact holds none; a compliant one at most the elastic energy of its penetration, which for
  /// any force that grows with depth is below the normal force times the depth, F d (a linear
  /// spring holds F d / 2, Hertz's 2 F d / 5): the trial's largest F d.
  double contact_store = 0;
  bool e0_taken = false;  ///< the wings stopped opening within the trial
  double t_wing_stop = 0, E0 = 0;
  double E_rest = 0;            ///< J, the robot at rest on both tips in its pose at the wing stop
  bool stroke_stopped = false;  ///< the first leg stroke's stop ramp ended within the trial
  double t_leg_stop = 0, W_stop = 0;
  double W_stop_bound = 0;  ///< J, the most the leg's weight can make the stopping motor give
};

/// The checks' allowance for the booking of work as impulse times mean step velocity, J: a tenth of
/// the millijoule the reports print energies to, so what it lets through cannot move a printed
/// margin. On the paper's grid (8 x 5 cells, both phases and attempts) Bullet's rigid contacts
/// rise by at most 0.038 mJ (docs/anchor.md, "Physical validity").
inline constexpr double kValidityEnergyTolerance = 1e-4;

/// The reason of an invalid trial ("<check>: ..." with the time and the energy), or "" when the
/// trial passes every check.
std::string PhysicalValidityReason(const ValidityInput& in);

}  // namespace selfright::anchor
