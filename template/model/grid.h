// Sweep grid: a pure mapping from a cell index to a trial point (phase slowest, then leg
// amplitude, then wing amplitude fastest), so both runners' tables join on the cell index.
#pragma once

#include <cstddef>
#include <vector>

#include "experiment.h"

namespace selfright::model {

/// Cells of the (wing x leg x phase) part of the grid.
inline std::size_t BaseCellCount(const GridSpec& g) {
  return g.phase.size() * g.leg_amplitude.size() * g.wing_amplitude.size();
}

inline std::size_t CellCount(const GridSpec& g) {
  std::size_t n = BaseCellCount(g);
  for (const auto& s : g.sweep) n *= s.values.size();
  return n;
}

/// Cell index -> point. Index = ((sweep_i * n_phase + phase_i) * n_leg + leg_i) * n_wing + wing_i,
/// the [grid.sweep] parameters slowest (the first listed slowest of all).
inline TrialPoint CellPoint(const GridSpec& g, std::size_t cell) {
  const std::size_t nw = g.wing_amplitude.size(), nl = g.leg_amplitude.size(), np = g.phase.size();
  TrialPoint p;
  p.wing_amplitude = g.wing_amplitude[cell % nw];
  p.leg_amplitude = g.leg_amplitude[(cell / nw) % nl];
  p.phase = g.phase[(cell / (nw * nl)) % np];
  return p;
}

/// Values of the [grid.sweep] parameters at a cell, in the order listed.
inline std::vector<double> CellSweepValues(const GridSpec& g, std::size_t cell) {
  std::size_t rest = cell / BaseCellCount(g);
  std::vector<double> v(g.sweep.size());
  for (std::size_t i = g.sweep.size(); i-- > 0;) {
    v[i] = g.sweep[i].values[rest % g.sweep[i].values.size()];
    rest /= g.sweep[i].values.size();
  }
  return v;
}

}  // namespace selfright::model
