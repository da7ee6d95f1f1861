// The report of a results table, built on small hand-made rows with known answers: certainty,
// pairings, agreement on the certain cells, the energy table, the figures.
#include "compare/report.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace selfright::compare {
namespace {

/// One row of a 2 x 2 map (wing 70, 72 deg; leg 30, 40 deg) at phase 0.5.
ResultRow Row(const std::string& engine, const std::string& attempt, const std::string& variant,
              std::size_t cell, bool success) {
  ResultRow r;
  r.cell = cell;
  r.engine = engine;
  r.attempt = attempt;
  r.variant = variant;
  r.wing_deg = cell % 2 == 0 ? 70 : 72;
  r.leg_deg = cell < 2 ? 30 : 40;
  r.phase = 0.5;
  r.outcome = success ? "success" : "failure";
  r.predicted = r.outcome;
  r.margin_J = success ? 1e-3 : -1e-3;
  r.W_wing_J = 0.01 * static_cast<double>(cell + 1);
  return r;
}

/// The template, two anchors and a variant of one: the template succeeds at 72 deg, the anchors
/// everywhere at 72 deg and at (70, 40) too, except that MuJoCo fails at (70, 40) and Bullet's
/// halved step fails at (70, 30).
std::vector<ResultRow> Rows() {
  std::vector<ResultRow> rows;
  for (std::size_t c = 0; c < 4; ++c) {
    const bool wide = c % 2 == 1;
    rows.push_back(Row("template", "whole", "", c, wide));
    rows.push_back(Row("bullet", "whole", "", c, wide || c == 2));
    rows.push_back(Row("bullet", "whole", "time_step/2", c, wide || c == 2));
    rows.push_back(Row("mujoco", "whole", "", c, wide));
  }
  return rows;
}

const nlohmann::json* FindMap(const nlohmann::json& maps, const std::string& a,
                              const std::string& b) {
  for (const auto& m : maps) {
    if (m["a"]["engine"] == a && m["b"]["engine"] == b && m["pairing"] == "whole_attempt") {
      return &m;
    }
  }
  return nullptr;
}

// A cell where the anchors disagree is uncertain, and the template's agreement on the certain
// cells leaves it out: Bullet and MuJoCo part at (70, 40), so 3 of 4 cells are certain and the
// template agrees with Bullet on all 3 of them, on 3 of 4 cells in all.
TEST(Report, CertainCellsAreThoseTheAnchorsAgreeOn) {
  const ReportFiles rep = MakeReport(Rows(), ReportContext{});
  const nlohmann::json* tb = FindMap(rep.agreement["maps"], "template", "bullet");
  ASSERT_NE(tb, nullptr);
  EXPECT_EQ((*tb)["cells"], 4);
  EXPECT_EQ((*tb)["agree"], 3);
  EXPECT_EQ((*tb)["certain"]["cells"], 3);
  EXPECT_EQ((*tb)["certain"]["agree"], 3);
  EXPECT_EQ((*tb)["uncertain_cells"], 1);
  const nlohmann::json* bm = FindMap(rep.agreement["maps"], "bullet", "mujoco");
  ASSERT_NE(bm, nullptr);
  EXPECT_EQ((*bm)["agree"], 3);
  ASSERT_EQ(rep.agreement["certainty"].size(), 1u);
  const auto& cert = rep.agreement["certainty"][0];
  EXPECT_EQ(cert["certain"], 3);
  ASSERT_EQ(cert["uncertain_cells"].size(), 1u);
  EXPECT_EQ(cert["uncertain_cells"][0]["wing_amplitude_deg"], 70);
  EXPECT_EQ(cert["uncertain_cells"][0]["leg_amplitude_deg"], 40);
  EXPECT_NE(rep.markdown.find("Certain cells, whole attempt: **3 of 4**"), std::string::npos);
}

// A variant that flips a cell makes it uncertain too, even where the anchors agree.
TEST(Report, AVariantThatFlipsACellMakesItUncertain) {
  std::vector<ResultRow> rows = Rows();
  for (ResultRow& r : rows) {
    if (r.variant == "time_step/2" && r.cell == 0) r.outcome = "success";
  }
  const ReportFiles rep = MakeReport(rows, ReportContext{});
  EXPECT_EQ(rep.agreement["certainty"][0]["certain"], 2);
}

// Variant rows decide certainty only: the terminal table and the energy table hold the
// engines' own rows, one line per cell with every engine's terms.
TEST(Report, VariantRowsOnlyDecideCertainty) {
  const ReportFiles rep = MakeReport(Rows(), ReportContext{});
  const nlohmann::json* tb = FindMap(rep.agreement["maps"], "template", "bullet");
  ASSERT_NE(tb, nullptr);
  EXPECT_EQ((*tb)["b_successes"], 3);
  const std::string& csv = rep.energy_csv;
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "cell_index,setting,phase,wing_amplitude_deg,leg_amplitude_deg,template_W_wing_J,"
            "template_W_leg_J,template_E_collision_J,bullet_W_wing_J,bullet_W_leg_J,"
            "bullet_E_collision_J,mujoco_W_wing_J,mujoco_W_leg_J,mujoco_E_collision_J");
  std::size_t lines = 0;
  for (char c : csv) lines += c == '\n';
  EXPECT_EQ(lines, 5u);  // header and 4 cells
}

// One overlay figure per map, with a cell for each grid point and the uncertain cell hatched.
TEST(Report, OneFigurePerMapWithTheUncertainCellHatched) {
  const ReportFiles rep = MakeReport(Rows(), ReportContext{});
  ASSERT_FALSE(rep.figures.empty());
  EXPECT_EQ(rep.figures[0].first, "figures/phase_0.5.svg");
  const std::string& svg = rep.figures[0].second;
  std::size_t cells = 0, hatched = 0;
  for (std::size_t p = svg.find("class='cell'"); p != std::string::npos;
       p = svg.find("class='cell'", p + 1))
    ++cells;
  for (std::size_t p = svg.find("class='uncertain'"); p != std::string::npos;
       p = svg.find("class='uncertain'", p + 1))
    ++hatched;
  EXPECT_EQ(cells, 4u);
  EXPECT_EQ(hatched, 1u);
}

}  // namespace
}  // namespace selfright::compare
