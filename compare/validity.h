// Where the template holds (`[analysis] kind = "validity"`), the analysis half: one assumption's
// sweep rows in, per value, anchor, attempt and phase out: the anchor map's signed boundary shift
// from the base, the cells it gains and loses, the anchor's own numerical uncertainty beside it
// and the template's agreement with it on the certain cells (the report's certainty and counts);
// then the report's sections, figures, ranking and JSON. app/validity runs the sweeps.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "maps.h"
#include "results.h"

namespace selfright::compare {

/// One assumption's sweep: the key, its settings in value order (the base first), the anchors it
/// ran and those left out with the rule that refused them.
struct ValidityKey {
  std::string key, folder, reason;
  std::vector<std::string> settings, values;
  std::vector<std::string> anchors, dropped;
  int exit_code = 0;
};

/// One anchor map against its base: (value, anchor, attempt, phase), measured only on the cells
/// certain at both settings (the report's certainty: both anchors agree and keep their outcomes
/// under their variants), the others left out of both maps. The template's own map against its
/// base too (anchor = "template", every cell) where the template reads the key.
struct ShiftRow {
  std::string value, anchor, attempt;
  double phase = 0;
  /// Mean signed shift over the legs where both maps cross; NaN when none does, or when the
  /// boundary leaves the grid at a leg (one map crosses there, the other does not): no mean is
  /// taken over the legs that stay.
  double shift_deg = kNaN;
  std::size_t crossings = 0;    ///< legs where both cross
  std::size_t leaves_grid = 0;  ///< legs where one map crosses and the other does not
  std::size_t cells = 0;        ///< cells the maps are compared on (certain at both settings)
  std::size_t gained = 0, lost = 0;
  double uncertainty_deg = kNaN;       ///< largest shift of the anchor's variants at this setting
  std::size_t certain = 0, agree = 0;  ///< the template against this anchor map, certain cells
};

/// Every (value, anchor, attempt, phase) of one key's sweep rows against its base setting.
std::vector<ShiftRow> ValidityShifts(const ValidityKey& run, const std::vector<ResultRow>& rows);
/// The key's section of the report: what ran, and one row per value, anchor, attempt and phase.
std::string ValiditySection(const ValidityKey& run, const std::vector<ShiftRow>& rows);
/// Whether the template reads the key (robot.* and template.*): then its own shift is measured.
bool TemplateReads(const std::string& key);
/// Shift and agreement against the parameter, one curve per anchor, attempt and phase (phases
/// are never averaged: their shifts may differ in sign), the shift with the anchor's numerical
/// uncertainty as bars: the key's two figures (relative path -> SVG).
std::vector<std::pair<std::string, std::string>> ValidityFigures(const ValidityKey& run,
                                                                 const std::vector<ShiftRow>& rows);
/// The ranking: each key by the most certain cells one of its values changes in one anchor map
/// (then the shift), with that map's shift or that its boundary leaves the grid, the key's largest
/// shift on the grid, the maps whose boundary leaves it, the template's own shift and its lowest
/// agreement.
std::string ValidityRanking(const std::vector<ValidityKey>& runs,
                            const std::vector<std::vector<ShiftRow>>& rows);
/// validity.json's entry of one key.
nlohmann::json ValidityJson(const ValidityKey& run, const std::vector<ShiftRow>& rows);

}  // namespace selfright::compare
