// The physical-validity checks of an anchor trial; decisions and measurements in docs/anchor.md.
#include "physical_validity.h"

#include <cstdio>

namespace selfright::anchor {

void WorkTrace::Add(double t, double work) {
  sum_ += work;
  if (sum_ > peak_) {
    peak_ = sum_;
    peak_time_ = t;
  }
  if (sum_ - low_ > rise_) {
    rise_ = sum_ - low_;
    rise_from_ = low_time_;
    rise_to_ = t;
  }
  if (sum_ < low_) {
    low_ = sum_;
    low_time_ = t;
  }
}

namespace {

/// Energies to the microjoule in mJ, times to the tenth of a millisecond: what a reader compares.
std::string MilliJ(double joules) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3f mJ", joules * 1e3);
  return buf;
}
std::string Seconds(double t) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.4f s", t);
  return buf;
}
std::string Refused(model::InvalidCheck c, const std::string& what) {
  return std::string(model::InvalidCheckName(c)) + ": " + what;
}

}  // namespace

std::string PhysicalValidityReason(const ValidityInput& in) {
  using model::InvalidCheck;
  const double ground_allowance = kValidityEnergyTolerance + in.contact_store;
  if (in.friction.peak() > kValidityEnergyTolerance) {
    return Refused(InvalidCheck::kFrictionMakesEnergy,
                   "friction's work summed from the start reached +" + MilliJ(in.friction.peak()) +
                       " at " + Seconds(in.friction.peak_time()) +
                       " (friction on a resting ground only takes energy)");
  }
  if (in.ground.rise() > ground_allowance) {
    return Refused(InvalidCheck::kContactsMakeEnergy,
                   "the ground's work rose by " + MilliJ(in.ground.rise()) + " from " +
                       Seconds(in.ground.rise_from()) + " to " + Seconds(in.ground.rise_to()) +
                       " (a passive contact returns at most the " + MilliJ(ground_allowance) +
                       " it can store)");
  }
  if (in.e0_taken && in.E0 < in.E_rest - kValidityEnergyTolerance) {
    return Refused(InvalidCheck::kEnergyBelowRest,
                   "when the wings stopped at " + Seconds(in.t_wing_stop) + " the robot held " +
                       MilliJ(in.E0) + ", " + MilliJ(in.E_rest - in.E0) +
                       " less than at rest on both tips in that pose: the opening wings did "
                       "negative work");
  }
  if (in.stroke_stopped && in.W_stop > in.W_stop_bound + kValidityEnergyTolerance) {
    return Refused(InvalidCheck::kStoppingMotorMakesEnergy,
                   "the leg motor did W_stop = +" + MilliJ(in.W_stop) +
                       " stopping the first stroke at " + Seconds(in.t_leg_stop) +
                       " (the leg's weight can account for " + MilliJ(in.W_stop_bound) + ")");
  }
  return "";
}

}  // namespace selfright::anchor
