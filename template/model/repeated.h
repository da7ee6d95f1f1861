// Repeated attempts (the `repeated` attempt kind): the wings cycle with their period, each
// cycle's period with noise, and the leg oscillates throughout. This unit is the pure part every
// engine shares: the settings, the noise each replicate draws (a pure function of the seed, the
// trial point and the replicate, so no result depends on workers, shards or engines), the wing
// starts it gives and the leg phase at each, and the Wilson interval the analysis reports.
#pragma once

#include <cstdint>
#include <vector>

#include "experiment.h"

namespace selfright::model {

/// How each wing cycle's period is perturbed (repeated.noise).
enum class PeriodNoise {
  kNone,     ///< every cycle lasts wing_period_s
  kNormal,   ///< wing_period_s + N(0, sd^2)
  kUniform,  ///< wing_period_s + U(-sqrt(3) sd, sqrt(3) sd): the same standard deviation
};
inline constexpr NameTable<PeriodNoise, 3> kPeriodNoiseNames{{
    {PeriodNoise::kNone, "none"},
    {PeriodNoise::kNormal, "normal"},
    {PeriodNoise::kUniform, "uniform"},
}};

/// The [repeated] table.
struct RepeatedSettings {
  long attempts = 5;  ///< wing cycles at most; the trial ends at the first success
  PeriodNoise noise = PeriodNoise::kNone;
  double wing_period_noise_sd = 0;  ///< s, standard deviation of each cycle's period
  long seed = 1;                    ///< with the point and the replicate, seeds each replicate
  long replicates = 1;              ///< trials per cell (the ensemble P(righted by k) is read from)
};

/// The shortest wing cycle at amplitude `wing_amplitude`: opening, hold and closing. A drawn
/// period below it is raised to it (the next opening cannot start before the wings are closed).
double MinWingCycle(const ActuationParams& act, double wing_amplitude);

/// The periods of the wing cycles that precede attempts 2..attempts of replicate `replicate`
/// (0-based) at `point`: attempts - 1 values, each at least MinWingCycle. `raised`, when given,
/// receives how many draws were raised to that minimum.
std::vector<double> WingCyclePeriods(const RepeatedSettings& s, const ActuationParams& act,
                                     const TrialPoint& point, long replicate,
                                     int* raised = nullptr);

/// The wing-start time of each attempt: phase * T_leg, then each period added.
std::vector<double> WingCycleStarts(const ActuationParams& act, double phase,
                                    const std::vector<double>& periods);

/// The leg's phase at time t (the leg's cycle starts at t = 0), in [0, 1).
double LegPhaseAt(const ActuationParams& act, double t);

/// 95 % Wilson score interval of `successes` in `trials` (z = 1.959963984540054); [0, 1] for no
/// trials.
struct Interval {
  double lo = 0, hi = 1;
};
Interval Wilson95(long successes, long trials);

/// A 64-bit mixing step (splitmix64, Steele, Lea & Flood 2014): the generator of every draw.
std::uint64_t SplitMix64(std::uint64_t& state);

}  // namespace selfright::model
