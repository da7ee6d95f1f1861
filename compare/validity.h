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

/// One anchor map against its base: (value, anchor, attempt, phase).
struct ShiftRow {
  std::string value, anchor, attempt;
  double phase = 0;
  double shift_deg = kNaN;    ///< mean signed shift over the legs where both maps cross
  std::size_t crossings = 0;  ///< legs where both cross
  std::size_t gained = 0, lost = 0;
  double uncertainty_deg = kNaN;       ///< largest shift of the anchor's variants at this setting
  std::size_t certain = 0, agree = 0;  ///< the template against this anchor map, certain cells
};

/// Every (value, anchor, attempt, phase) of one key's sweep rows against its base setting.
std::vector<ShiftRow> ValidityShifts(const ValidityKey& run, const std::vector<ResultRow>& rows);
/// The key's section of the report: what ran, and one row per value, anchor, attempt and phase.
std::string ValiditySection(const ValidityKey& run, const std::vector<ShiftRow>& rows);
/// Shift and agreement against the parameter, per anchor and attempt, over the phases: the key's
/// two figures (relative path -> SVG).
std::vector<std::pair<std::string, std::string>> ValidityFigures(const ValidityKey& run,
                                                                 const std::vector<ShiftRow>& rows);
/// The ranking: each key by the largest boundary shift it causes, with its lowest agreement.
std::string ValidityRanking(const std::vector<ValidityKey>& runs,
                            const std::vector<std::vector<ShiftRow>>& rows);
/// validity.json's entry of one key.
nlohmann::json ValidityJson(const ValidityKey& run, const std::vector<ShiftRow>& rows);

}  // namespace selfright::compare
