// Outcome maps per (setting, phase) of result rows, the engines in them, and the boundary shift
// between two maps.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "agreement.h"
#include "results.h"

namespace selfright::compare {

/// Where a map sits: its [grid.sweep] setting and its phase.
using MapKey = std::pair<std::string, double>;

/// Outcome maps per (setting, phase) of the rows of one engine, attempt and variant
/// ("prediction" gives the Eq. 22 prediction from the whole-attempt rows).
std::map<MapKey, OutcomeMap> MapsOf(const std::vector<ResultRow>& rows, const std::string& engine,
                                    const std::string& attempt, const std::string& variant = "");

/// Engines in the rows, in the order template, bullet, mujoco (then any other, sorted).
std::vector<std::string> EnginesOf(const std::vector<ResultRow>& rows);
bool IsAnchorName(const std::string& engine);

/// Whether a row's outcome counts in a map: success or failure (a roll-over while closing counts
/// as a failure here); a numerical fault or event cap has none.
bool CountsAsOutcome(const std::string& outcome);

/// One leg amplitude's boundaries in two maps and what moved between them.
struct BoundaryShiftRow {
  double leg_deg = 0;
  BoundaryPoint a, b;
  double shift_deg = kNaN;           ///< b - a (NaN unless both cross)
  std::size_t gained = 0, lost = 0;  ///< cells that succeed in b but not a, and the other way
};
/// Per leg amplitude of two maps on the same grid (a margin map for "prediction" boundaries).
std::vector<BoundaryShiftRow> BoundaryShifts(const OutcomeMap& a, const OutcomeMap& b,
                                             bool a_from_margin = false,
                                             bool b_from_margin = false);
/// The rows as a fixed-width table (leg, boundary a, boundary b, signed shift, gained, lost).
std::string BoundaryShiftTable(const std::vector<BoundaryShiftRow>& rows, const std::string& a_name,
                               const std::string& b_name);

}  // namespace selfright::compare
