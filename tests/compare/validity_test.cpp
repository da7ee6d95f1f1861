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

/// At the base the template, both anchors and Bullet's halved step succeed from 70 deg; at the
/// heavier wings the template still does, both anchors need 72 deg and Bullet's halved step
/// `variant_from`.
std::vector<ResultRow> HeavierWings(const ValidityKey& k, double variant_from) {
  std::vector<ResultRow> rows;
  AddMap(rows, "template", "", k.settings[0], 70, 0);
  AddMap(rows, "bullet", "", k.settings[0], 70, 0);
  AddMap(rows, "bullet", "time_step/2", k.settings[0], 70, 0);
  AddMap(rows, "mujoco", "", k.settings[0], 70, 0);
  AddMap(rows, "template", "", k.settings[1], 70, 8);
  AddMap(rows, "bullet", "", k.settings[1], 72, 8);
  AddMap(rows, "bullet", "time_step/2", k.settings[1], variant_from, 8);
  AddMap(rows, "mujoco", "", k.settings[1], 72, 8);
  return rows;
}

// At the base both anchors and the template succeed from 70 deg; at the heavier wings both anchors
// need 72 deg, but Bullet's halved step needs 70 there: the two cells at 70 deg, where the +2 deg
// would show, are uncertain at 0.02, so on the certain cells the boundary does not move. The
// template agrees with the anchors on every certain cell.
TEST(Validity, AShiftThatRestsOnUncertainCellsIsNoShift) {
  const ValidityKey k = Key();
  const std::vector<ShiftRow> shifts = ValidityShifts(k, HeavierWings(k, 70));
  // (value, anchor) x phase 0.5, whole attempt only: 2 values x 2 anchors (the template does not
  // read anchor.* keys).
  ASSERT_EQ(shifts.size(), 4u);
  for (const ShiftRow& r : shifts) {
    SCOPED_TRACE(r.anchor + " " + r.value);
    EXPECT_EQ(r.attempt, "whole");
    EXPECT_EQ(r.crossings, 2u);
    const bool base = r.value == "0.002";
    EXPECT_DOUBLE_EQ(r.shift_deg, 0.0);
    EXPECT_EQ(r.cells, base ? 8u : 6u);  // at 0.02 the cells at 70 deg are left out of both maps
    EXPECT_EQ(r.gained + r.lost, 0u);
    if (r.anchor == "bullet") {
      // Its variant's boundary against its own at this setting: 0 at the base, 2 deg beside it.
      EXPECT_DOUBLE_EQ(r.uncertainty_deg, base ? 0.0 : 2.0);
    } else {
      EXPECT_TRUE(std::isnan(r.uncertainty_deg));  // MuJoCo ran no variant
    }
    EXPECT_EQ(r.certain, base ? 8u : 6u);
    EXPECT_EQ(r.agree, base ? 8u : 6u);
  }
}

// The same, Bullet's variant agreeing at 0.02: the +2 deg stands on certain cells, 2 lost, and the
// section, ranking and JSON say so.
TEST(Validity, AShiftOnCertainCellsIsMeasuredAndRanked) {
  const ValidityKey k = Key();
  const std::vector<ShiftRow> shifts = ValidityShifts(k, HeavierWings(k, 72));
  ASSERT_EQ(shifts.size(), 4u);
  for (const ShiftRow& r : shifts) {
    SCOPED_TRACE(r.anchor + " " + r.value);
    const bool base = r.value == "0.002";
    EXPECT_DOUBLE_EQ(r.shift_deg, base ? 0.0 : 2.0);
    EXPECT_EQ(r.cells, 8u);
    EXPECT_EQ(r.lost, base ? 0u : 2u);
    EXPECT_EQ(r.certain, 8u);
    EXPECT_EQ(r.agree, base ? 8u : 6u);  // the template still succeeds at 70 deg
  }
  const std::string md = ValiditySection(k, shifts);
  EXPECT_NE(md.find("| 0.02 | bullet | whole | 0.5 | +2.00 | 2 | 8 | 0 | 2 | 0.00 | yes | 6 of 8 "
                    "(0.750) |"),
            std::string::npos)
      << md;
  const std::string ranking = ValidityRanking({k}, {shifts});
  EXPECT_NE(ranking.find("| 1 | `anchor.wing_mass_kg` | 2 (0 / 2) | 0.02, bullet, whole, 0.5 | "
                         "+2.00 | 0.00 | +2.00 (0.02, bullet, whole, 0.5) | 0 of 2 | does not "
                         "read it | 0.750 (1.000) |"),
            std::string::npos)
      << ranking;
  const nlohmann::json j = ValidityJson(k, shifts);
  EXPECT_EQ(j["rows"][1]["shift_deg"], 2.0);
  EXPECT_EQ(j["rows"][1]["cells_compared"], 8);
}

// A boundary that leaves the grid at a leg is said to, not averaged over the legs that stay; the
// template's own shift is measured where it reads the key.
TEST(Validity, ABoundaryLeavingTheGridIsSaidAndTheTemplatesOwnShiftGiven) {
  ValidityKey k = Key();
  k.key = "robot.friction_coefficient";
  k.settings = {"robot.friction_coefficient=1", "robot.friction_coefficient=0.6"};
  k.values = {"1", "0.6"};
  std::vector<ResultRow> rows;
  AddMap(rows, "template", "", k.settings[0], 70, 0);
  AddMap(rows, "bullet", "", k.settings[0], 70, 0);
  AddMap(rows, "mujoco", "", k.settings[0], 70, 0);
  AddMap(rows, "template", "", k.settings[1], 72, 8);
  AddMap(rows, "bullet", "", k.settings[1], 80, 8);  // fails everywhere: leaves the grid
  AddMap(rows, "mujoco", "", k.settings[1], 80, 8);
  const std::vector<ShiftRow> shifts = ValidityShifts(k, rows);
  ASSERT_EQ(shifts.size(), 6u);  // 2 values x (2 anchors + the template)
  for (const ShiftRow& r : shifts) {
    if (r.value != "0.6") continue;
    SCOPED_TRACE(r.anchor);
    if (r.anchor == "template") {
      EXPECT_DOUBLE_EQ(r.shift_deg, 2.0);
      EXPECT_EQ(r.leaves_grid, 0u);
    } else {
      EXPECT_TRUE(std::isnan(r.shift_deg));
      EXPECT_EQ(r.leaves_grid, 2u);
      EXPECT_EQ(r.lost, 4u);
    }
  }
  const std::string md = ValiditySection(k, shifts);
  EXPECT_NE(md.find("| 0.6 | bullet | whole | 0.5 | the boundary leaves the grid (2 legs) |"),
            std::string::npos)
      << md;
  const std::string ranking = ValidityRanking({k}, {shifts});
  EXPECT_NE(
      ranking.find("| 4 (0 / 4) | 0.6, bullet, whole, 0.5 | the boundary leaves the grid (2 legs) "
                   "| - | - | 2 of 2 | +2.00 (0.6, whole, 0.5; 0 / 2) |"),
      std::string::npos)
      << ranking;
  // Each phase its own curve, with the uncertainty bars where a variant ran.
  const auto figs = ValidityFigures(k, shifts);
  ASSERT_EQ(figs.size(), 2u);
  EXPECT_NE(figs[0].second.find("template whole 0.5"), std::string::npos);
}

// A key at whose values no cell is certain (here: Bullet's trials there all refused as invalid)
// measured nothing: it says so and ranks below a key that changed no cell.
TEST(Validity, AKeyWithNoCertainCellAtItsValuesRanksLastAndSaysSo) {
  const ValidityKey measured = Key();
  ValidityKey refused = Key();
  refused.key = "anchor.wing_spring_stiffness_n_m_per_rad";
  refused.settings = {"anchor.wing_spring_stiffness_n_m_per_rad=inf",
                      "anchor.wing_spring_stiffness_n_m_per_rad=30"};
  refused.values = {"inf", "30"};
  std::vector<ResultRow> rows;
  AddMap(rows, "template", "", refused.settings[0], 70, 0);
  AddMap(rows, "bullet", "", refused.settings[0], 70, 0);
  AddMap(rows, "mujoco", "", refused.settings[0], 70, 0);
  AddMap(rows, "template", "", refused.settings[1], 70, 8);
  AddMap(rows, "bullet", "", refused.settings[1], 66, 8);
  AddMap(rows, "mujoco", "", refused.settings[1], 66, 8);
  for (ResultRow& r : rows) {
    if (r.engine == "bullet" && r.setting == refused.settings[1]) r.outcome = "invalid";
  }
  const std::vector<ShiftRow> none = ValidityShifts(refused, rows);
  for (const ShiftRow& r : none) {
    if (r.value == "30") {
      EXPECT_EQ(r.cells, 0u) << r.anchor;
    }
  }
  // The other key changes no cell: it still ranks above.
  const std::string ranking = ValidityRanking(
      {refused, measured}, {none, ValidityShifts(measured, HeavierWings(measured, 70))});
  const std::size_t first = ranking.find("| 1 | `anchor.wing_mass_kg` | 0 (0 / 0) |");
  const std::size_t second = ranking.find(
      "| 2 | `anchor.wing_spring_stiffness_n_m_per_rad` | none measured: no cell is certain at its "
      "values |");
  EXPECT_NE(first, std::string::npos) << ranking;
  EXPECT_NE(second, std::string::npos) << ranking;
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
