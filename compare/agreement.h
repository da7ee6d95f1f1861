// Success/failure maps, their boundaries and the agreement between two maps (pure: tables in,
// tables out). Units: degrees of wing and leg amplitude, J for margins.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace selfright::compare {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The middle value (the mean of the two middle ones for an even count); NaN when empty.
inline double Median(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  if (x.empty()) return kNaN;
  return x.size() % 2 ? x[x.size() / 2] : 0.5 * (x[x.size() / 2 - 1] + x[x.size() / 2]);
}

/// One map: outcomes (1 success, 0 failure, -1 no valid result) and optional margins on a
/// (leg amplitude x wing amplitude) grid at one fixed setting (a phase).
struct OutcomeMap {
  double phase = 0;
  std::vector<double> wing_deg;             ///< strictly increasing
  std::vector<double> leg_deg;              ///< strictly increasing
  std::vector<std::vector<int>> outcome;    ///< [leg][wing]
  std::vector<std::vector<double>> margin;  ///< [leg][wing], J, NaN when absent
  int at(std::size_t leg, std::size_t wing) const { return outcome[leg][wing]; }
};

/// Where success begins along wing amplitude at one leg amplitude.
struct BoundaryPoint {
  double wing_deg = kNaN;  ///< boundary position; NaN when the row has no boundary on the grid
  std::string kind;        ///< "crossing", "all_success", "all_failure", "no_data"
};

/// Boundary from outcomes: the midpoint between the largest failing wing amplitude and the next
/// grid value (success begins above the last failure; a ragged row takes its last transition).
std::vector<BoundaryPoint> OutcomeBoundary(const OutcomeMap& m);

/// Boundary from the margin's zero contour: linear interpolation of the last sign change from
/// negative to positive along wing amplitude.
std::vector<BoundaryPoint> MarginBoundary(const OutcomeMap& m);

/// The values two strictly increasing axes share (equal within kAxisMatchDeg).
std::vector<double> SharedValues(const std::vector<double>& a, const std::vector<double>& b);
/// Two results folders' grid values count as the same when this close: the CSV keeps 12 digits
/// of each degree value and of the phase.
inline constexpr double kAxisMatchDeg = 1e-6;
/// The map on a sub-grid of its own (`wing` and `leg` values it has, within kAxisMatchDeg).
OutcomeMap OnGrid(const OutcomeMap& m, const std::vector<double>& wing,
                  const std::vector<double>& leg);

/// Agreement of two maps on the same grid (cells where either is invalid are left out).
struct Agreement {
  std::size_t cells = 0, both_succeed = 0, both_fail = 0, a_only = 0, b_only = 0;
  double agreement = kNaN;  ///< (both_succeed + both_fail) / cells
  double kappa = kNaN;      ///< Cohen's kappa; NaN when undefined (chance agreement 1)
  std::vector<double> boundary_offset_deg;  ///< per leg amplitude: b boundary - a boundary
  double mean_abs_offset_deg = kNaN;        ///< over legs where both have a crossing
  struct Disagreement {
    double wing_deg, leg_deg;
    bool a_success;
    double distance_deg;  ///< wing amplitude minus a's boundary at that leg (NaN if none)
  };
  std::vector<Disagreement> disagreements;
};

Agreement Compare(const OutcomeMap& a, const OutcomeMap& b,
                  const std::vector<BoundaryPoint>& a_boundary,
                  const std::vector<BoundaryPoint>& b_boundary);

/// Cohen's kappa from the four counts; NaN when undefined.
double CohensKappa(std::size_t both_succeed, std::size_t both_fail, std::size_t a_only,
                   std::size_t b_only);

}  // namespace selfright::compare
