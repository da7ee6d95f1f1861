// Which cells of a run's maps the anchors are sure of.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "maps.h"
#include "results.h"

namespace selfright::compare {

/// Whether the anchors are sure of a cell: certain where every anchor has a valid
/// outcome, the anchors agree with each other and each keeps its outcome under every numerical
/// variant in the rows; otherwise uncertain, with the reason.
struct CellCertainty {
  bool certain = false;
  std::string why;  ///< empty when certain
};
/// Per (setting, phase): [leg][wing] of the attempt's maps ("prediction" uses single_stroke).
using CertaintyMaps = std::map<MapKey, std::vector<std::vector<CellCertainty>>>;
CertaintyMaps Certainty(const std::vector<ResultRow>& rows, const std::string& attempt);

/// How two maps' outcomes pair up on the cells both have valid (and, with a mask, only where it
/// is certain); agreement and Cohen's kappa from them. The report's pairing counts and
/// validity's agreement on certain cells are both this.
struct CellCounts {
  std::size_t cells = 0, both_succeed = 0, both_fail = 0, a_only = 0, b_only = 0;
  double agreement() const {
    return cells ? static_cast<double>(both_succeed + both_fail) / static_cast<double>(cells)
                 : kNaN;
  }
  double kappa() const { return CohensKappa(both_succeed, both_fail, a_only, b_only); }
};
CellCounts CountOn(const OutcomeMap& a, const OutcomeMap& b,
                   const std::vector<std::vector<CellCertainty>>* mask);

}  // namespace selfright::compare
