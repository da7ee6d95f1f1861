// Sweep grid: a pure mapping from a cell index to a trial point (phase slowest, then leg
// amplitude, then wing amplitude fastest), so both runners' tables join on the cell index.
#pragma once

#include <cstddef>

#include "experiment.h"

namespace selfright::model {

inline std::size_t CellCount(const GridSpec& g) {
  return g.phase.size() * g.leg_amplitude.size() * g.wing_amplitude.size();
}

/// Cell index -> point. Index = (phase_i * n_leg + leg_i) * n_wing + wing_i.
inline TrialPoint CellPoint(const GridSpec& g, std::size_t cell) {
  const std::size_t nw = g.wing_amplitude.size(), nl = g.leg_amplitude.size();
  TrialPoint p;
  p.wing_amplitude = g.wing_amplitude[cell % nw];
  p.leg_amplitude = g.leg_amplitude[(cell / nw) % nl];
  p.phase = g.phase[cell / (nw * nl)];
  return p;
}

}  // namespace selfright::model
