// Where the template holds, on a made-up table with known answers: the anchor boundary shift of a
// setting against its base, the cells gained and lost, the anchor's numerical uncertainty from its
// variant, and the template's agreement on the certain cells (the report's certainty).
#include "compare/validity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace selfright::compare {
namespace {

constexpr double kWings[] = {66, 68, 70, 72};
constexpr double kLegs[] = {20, 30};

/// The rows of one engine at one setting: success from wing amplitude `from` on.
void AddMap(std::vector<ResultRow>& rows, const std::string& engine, const std::string& variant,
            const std::string& setting, double from, std::size_t first_cell) {
  std::size_t cell = first_cell;
  for (const double leg : kLegs) {
    for (const double wing : kWings) {
      ResultRow r;
      r.cell = cell++;
      r.engine = engine;
      r.attempt = "whole";
      r.variant = variant;
      r.setting = setting;
      r.wing_deg = wing;
      r.leg_deg = leg;
      r.phase = 0.5;
      r.outcome = wing >= from ? "success" : "failure";
      r.predicted = r.outcome;
      rows.push_back(r);
    }
  }
}

ValidityKey Key() {
  ValidityKey k;
  k.key = "anchor.wing_mass_kg";
  k.folder = "anchor_wing_mass_kg";
  k.settings = {"anchor.wing_mass_kg=0.002", "anchor.wing_mass_kg=0.02"};
  k.values = {"0.002", "0.02"};
  k.anchors = {"bullet", "mujoco"};
  return k;
}

// At the base both anchors and the template succeed from 70 deg; at the heavier wings both anchors
// need 72 deg (a shift of +2 deg at each leg, 2 cells lost), Bullet's halved step needs 70 there
// (its numerical uncertainty: 2 deg), and the template still succeeds from 70: certain cells are
// those where Bullet's variant agrees, and the template disagrees with the anchors on none of them.
TEST(Validity, AMadeUpTableGivesItsKnownShiftUncertaintyAndCertainAgreement) {
  const ValidityKey k = Key();
  std::vector<ResultRow> rows;
  AddMap(rows, "template", "", k.settings[0], 70, 0);
  AddMap(rows, "bullet", "", k.settings[0], 70, 0);
  AddMap(rows, "bullet", "time_step/2", k.settings[0], 70, 0);
  AddMap(rows, "mujoco", "", k.settings[0], 70, 0);
  AddMap(rows, "template", "", k.settings[1], 70, 8);
  AddMap(rows, "bullet", "", k.settings[1], 72, 8);
  AddMap(rows, "bullet", "time_step/2", k.settings[1], 70, 8);
  AddMap(rows, "mujoco", "", k.settings[1], 72, 8);
  const std::vector<ShiftRow> shifts = ValidityShifts(k, rows);
  // (value, anchor) x phase 0.5, whole attempt only: 2 values x 2 anchors.
  ASSERT_EQ(shifts.size(), 4u);
  for (const ShiftRow& r : shifts) {
    SCOPED_TRACE(r.anchor + " " + r.value);
    EXPECT_EQ(r.attempt, "whole");
    EXPECT_EQ(r.phase, 0.5);
    EXPECT_EQ(r.crossings, 2u);
    const bool base = r.value == "0.002";
    EXPECT_DOUBLE_EQ(r.shift_deg, base ? 0.0 : 2.0);
    EXPECT_EQ(r.gained, 0u);
    EXPECT_EQ(r.lost, base ? 0u : 2u);
    if (r.anchor == "bullet") {
      // Its variant's boundary against its own at this setting: 0 at the base, 2 deg beside it.
      EXPECT_DOUBLE_EQ(r.uncertainty_deg, base ? 0.0 : 2.0);
    } else {
      EXPECT_TRUE(std::isnan(r.uncertainty_deg));  // MuJoCo ran no variant
    }
    // Certain: every cell at the base; at 0.02 the two cells at 70 deg, where Bullet's variant
    // succeeds and Bullet fails, are not. The template agrees on the 6 certain ones.
    EXPECT_EQ(r.certain, base ? 8u : 6u);
    EXPECT_EQ(r.agree, base ? 8u : 6u);
  }
  // The section prints them, "beyond it" judged against the variant's shift.
  const std::string md = ValiditySection(k, shifts);
  EXPECT_NE(
      md.find("| 0.02 | bullet | whole | 0.5 | +2.00 | 2 | 0 | 2 | 2.00 | no | 6 of 6 (1.000) |"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("| 0.02 | mujoco | whole | 0.5 | +2.00 | 2 | 0 | 2 | - | - | 6 of 6 (1.000) |"),
            std::string::npos)
      << md;
  const std::string ranking = ValidityRanking({k}, {shifts});
  EXPECT_NE(ranking.find("| 1 | `anchor.wing_mass_kg` | +2.00 | 0.02, bullet, whole, 0.5 | 2.00 |"),
            std::string::npos)
      << ranking;
  const nlohmann::json j = ValidityJson(k, shifts);
  EXPECT_EQ(j["rows"].size(), 4u);
  EXPECT_EQ(j["rows"][1]["shift_deg"], 2.0);
}

// The template disagreeing with both anchors on certain cells lowers its agreement there.
TEST(Validity, TheTemplatesAgreementCountsOnlyCertainCells) {
  const ValidityKey k = Key();
  std::vector<ResultRow> rows;
  AddMap(rows, "template", "", k.settings[0], 70, 0);
  AddMap(rows, "bullet", "", k.settings[0], 70, 0);
  AddMap(rows, "mujoco", "", k.settings[0], 68, 0);  // parts from Bullet at 68: uncertain there
  AddMap(rows, "template", "", k.settings[1], 66, 8);
  AddMap(rows, "bullet", "", k.settings[1], 70, 8);
  AddMap(rows, "mujoco", "", k.settings[1], 70, 8);
  const std::vector<ShiftRow> shifts = ValidityShifts(k, rows);
  for (const ShiftRow& r : shifts) {
    SCOPED_TRACE(r.anchor + " " + r.value);
    if (r.value == "0.002") {
      EXPECT_EQ(r.certain, 6u);  // the two cells at 68 deg are uncertain
      EXPECT_EQ(r.agree, 6u);
    } else {
      EXPECT_EQ(r.certain, 8u);
      EXPECT_EQ(r.agree, 4u);  // the template succeeds at 66 and 68 where both anchors fail
    }
  }
}

}  // namespace
}  // namespace selfright::compare
