// Repeated attempts: the noise of each wing cycle's period, the wing starts and leg phases, and
// the Wilson interval.
#include "repeated.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace selfright::model {

std::uint64_t SplitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

namespace {

std::uint64_t Bits(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

/// A uniform double in (0, 1): 53 random bits, never 0 (Box-Muller takes its logarithm).
double Uniform01(std::uint64_t& state) {
  return (static_cast<double>(SplitMix64(state) >> 11) + 0.5) * 0x1.0p-53;
}

/// The replicate's stream: the seed, the point's three coordinates and the replicate mixed in
/// turn, so neighbouring cells and replicates get unrelated streams. The engine is not mixed in:
/// every engine sees the same periods (common random numbers, so engines differ by their physics,
/// not their draws).
std::uint64_t StreamOf(long seed, const TrialPoint& p, long replicate) {
  std::uint64_t state = static_cast<std::uint64_t>(seed);
  for (const std::uint64_t word : {Bits(p.wing_amplitude), Bits(p.leg_amplitude), Bits(p.phase),
                                   static_cast<std::uint64_t>(replicate)}) {
    state = SplitMix64(state) ^ word;
  }
  return state;
}

}  // namespace

double MinWingCycle(const ActuationParams& act, double wing_amplitude) {
  return wing_amplitude / act.wing_opening_speed + act.wing_hold +
         wing_amplitude / act.wing_closing_speed;
}

std::vector<double> WingCyclePeriods(const RepeatedSettings& s, const ActuationParams& act,
                                     const TrialPoint& point, long replicate, int* raised) {
  std::uint64_t state = StreamOf(s.seed, point, replicate);
  const double shortest = MinWingCycle(act, point.wing_amplitude);
  std::vector<double> periods;
  if (raised) *raised = 0;
  for (long k = 1; k < s.attempts; ++k) {
    double noise = 0;
    if (s.noise == PeriodNoise::kNormal) {
      // Box-Muller, one of its pair: the draw sequence stays one value per cycle.
      const double u1 = Uniform01(state), u2 = Uniform01(state);
      noise = s.wing_period_noise_sd * std::sqrt(-2.0 * std::log(u1)) *
              std::cos(2.0 * 3.14159265358979323846 * u2);
    } else if (s.noise == PeriodNoise::kUniform) {
      noise = s.wing_period_noise_sd * std::sqrt(3.0) * (2.0 * Uniform01(state) - 1.0);
    }
    double period = act.wing_period + noise;
    if (period < shortest) {
      period = shortest;
      if (raised) ++*raised;
    }
    periods.push_back(period);
  }
  return periods;
}

std::vector<double> WingCycleStarts(const ActuationParams& act, double phase,
                                    const std::vector<double>& periods) {
  std::vector<double> starts{phase * act.leg_period};
  for (const double T : periods) starts.push_back(starts.back() + T);
  return starts;
}

double LegPhaseAt(const ActuationParams& act, double t) {
  const double u = t / act.leg_period;
  const double f = u - std::floor(u);
  return f >= 1.0 ? 0.0 : f;
}

Interval Wilson95(long successes, long trials) {
  if (trials <= 0) return {};
  constexpr double z = 1.959963984540054;  // the 97.5 % quantile of the standard normal
  const double n = static_cast<double>(trials), p = static_cast<double>(successes) / n;
  const double denom = 1.0 + z * z / n;
  const double centre = (p + z * z / (2.0 * n)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / denom;
  // At 0 or all successes one end is exactly 0 or 1 (the formula reaches it only to round-off).
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half),
          successes == trials ? 1.0 : std::min(1.0, centre + half)};
}

}  // namespace selfright::model
