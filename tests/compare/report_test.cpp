// The report of a results table, built on small hand-made rows with known answers: certainty,
// pairings, agreement on the certain cells, the energy table, the figures.
#include "compare/report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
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

// An invalid trial (physical validity) is no outcome: a variant's makes its cell uncertain, an
// anchor's own leaves its map without that cell, and the report counts each refusal by its check.
TEST(Report, InvalidTrialsAreNoOutcomeMakeTheirCellsUncertainAndAreCounted) {
  std::vector<ResultRow> rows = Rows();
  for (ResultRow& r : rows) {
    if ((r.variant == "time_step/2" && r.cell == 1) || (r.engine == "mujoco" && r.cell == 3)) {
      r.outcome = "invalid";
      r.invalid_check = r.cell == 1 ? "contacts_make_energy" : "friction_makes_energy";
    }
  }
  const ReportFiles rep = MakeReport(rows, ReportContext{});
  // Certain before: cells 0, 1, 3; now only 0.
  EXPECT_EQ(rep.agreement["certainty"][0]["certain"], 1);
  const nlohmann::json& inv = rep.agreement["invalid_trials"];
  EXPECT_EQ(inv["anchor_trials"], 12);
  EXPECT_EQ(inv["refused"], 2);
  EXPECT_EQ(inv["by_check"]["contacts_make_energy"]["bullet"], 1);
  EXPECT_EQ(inv["by_check"]["friction_makes_energy"]["mujoco"], 1);
  EXPECT_EQ(inv["by_check"]["energy_below_rest"]["bullet"], 0);
  EXPECT_NE(rep.markdown.find("2 of 12 anchor trials (variants included) were refused"),
            std::string::npos);
  EXPECT_NE(rep.summary.find("refused as invalid: 2 of 12 anchor trials"), std::string::npos);
  const nlohmann::json* tm = FindMap(rep.agreement["maps"], "template", "mujoco");
  ASSERT_NE(tm, nullptr);
  EXPECT_EQ((*tm)["b_successes"], 1);  // the invalid success at cell 3 counts as none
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

std::vector<std::string> LegendOf(const std::string& svg) {
  std::vector<std::string> out;
  const std::string open = "<text class='legend'";
  for (std::size_t p = svg.find(open); p != std::string::npos; p = svg.find(open, p + 1)) {
    const std::size_t b = svg.find('>', p) + 1;
    out.push_back(svg.substr(b, svg.find('<', b) - b));
  }
  return out;
}

// A figure per attempt, each with every engine's outcomes as markers and at most four boundary
// lines: the whole attempt's (one per engine) and the single stroke's (one per engine and the
// template's Eq. 22 boundary, the paper's Fig. 7).
TEST(Report, EachAttemptHasItsFigureWithEveryEnginesMarkersAndAtMostFourLines) {
  std::vector<ResultRow> rows = Rows();
  for (std::size_t c = 0; c < 4; ++c) {
    for (const char* e : {"template", "bullet", "mujoco"})
      rows.push_back(Row(e, "single_stroke", "", c, c % 2 == 1));
  }
  const ReportFiles rep = MakeReport(rows, ReportContext{});
  std::map<std::string, std::string> figs(rep.figures.begin(), rep.figures.end());
  ASSERT_TRUE(figs.count("figures/phase_0.5.svg"));
  ASSERT_TRUE(figs.count("figures/single_stroke_phase_0.5.svg"));
  EXPECT_NE(rep.markdown.find("(figures/single_stroke_phase_0.5.svg)"), std::string::npos);
  for (const auto& [name, lines] : std::map<std::string, std::vector<std::string>>{
           {"figures/phase_0.5.svg", {"template boundary", "bullet boundary", "mujoco boundary"}},
           {"figures/single_stroke_phase_0.5.svg",
            {"template Eq. 22 (margin = 0)", "template boundary", "bullet boundary",
             "mujoco boundary"}}}) {
    const auto legend = LegendOf(figs.at(name));
    for (const char* e : {"template", "bullet", "mujoco"})
      EXPECT_NE(std::find(legend.begin(), legend.end(), e), legend.end()) << name << " " << e;
    std::vector<std::string> drawn;
    for (const auto& l : legend) {
      if (l.find("boundary") != std::string::npos || l.find("Eq. 22") != std::string::npos)
        drawn.push_back(l);
    }
    EXPECT_EQ(drawn, lines) << name;
    EXPECT_LE(drawn.size(), 4u);
  }
}

// The report says at the top of each map what its certainty rests on, and warns when one
// anchor alone defines it: the same outcomes give other "certain" counts with other anchors.
TEST(Report, WhyTheyDifferExplainsEveryCertainCellWhereTheTemplateDiffers) {
  // Cell 0: the template succeeds where both anchors (and Bullet's variant) fail: certain, and
  // the template differs. Cell 2: the anchors disagree, so it is uncertain and not explained.
  std::vector<ResultRow> rows = Rows();
  for (ResultRow& r : rows) {
    if (r.engine == "template" && r.cell == 0) r.outcome = "success";
  }
  // The cells to explain, as the application's explanation stage asks for them.
  const std::vector<CellToExplain> asked = CellsToExplain(rows);
  ASSERT_EQ(asked.size(), 1u);
  EXPECT_EQ(asked[0].cell, 0u);
  EXPECT_EQ(asked[0].attempt, "whole");
  ReportContext ctx;
  ctx.explained = true;
  ctx.explanations = {CellExplanation{asked[0], "later_stroke", "LINE 0",
                                      nlohmann::json{{"cause", "later_stroke"}}}};
  const ReportFiles f = MakeReport(rows, ctx);
  EXPECT_NE(f.markdown.find("## Why they differ"), std::string::npos);
  EXPECT_NE(f.markdown.find("1 cells; causes: later_stroke 1."), std::string::npos) << f.markdown;
  EXPECT_NE(f.markdown.find("- LINE 0\n"), std::string::npos);
  ASSERT_EQ(f.agreement["why_they_differ"].size(), 1u);
  EXPECT_EQ(f.agreement["why_they_differ"][0]["cell"], 0);
  EXPECT_NE(f.summary.find("why they differ: 1 certain cells (later_stroke 1)"), std::string::npos);
  // Without explanations (the analysis alone, as `compare` runs it) there is no section, and
  // explanations that are not of the cells the report lists are refused.
  EXPECT_EQ(MakeReport(rows, ReportContext{}).markdown.find("## Why they differ"),
            std::string::npos);
  ReportContext wrong = ctx;
  wrong.explanations[0].at.cell = 2;
  EXPECT_THROW(MakeReport(rows, wrong), std::logic_error);
  wrong.explanations.clear();
  EXPECT_THROW(MakeReport(rows, wrong), std::logic_error);
}

TEST(Report, TheCertaintyLineNamesItsAnchorsAndVariants) {
  const ReportFiles both = MakeReport(Rows(), ReportContext{});
  EXPECT_NE(both.markdown.find("Certainty on this map rests on bullet (variant time_step/2) and "
                               "mujoco (no variants)."),
            std::string::npos)
      << both.markdown;
  EXPECT_EQ(both.markdown.find("One anchor alone"), std::string::npos);
  std::vector<ResultRow> bullet_only;
  for (const auto& r : Rows()) {
    if (r.engine != "mujoco") bullet_only.push_back(r);
  }
  const ReportFiles one = MakeReport(bullet_only, ReportContext{});
  EXPECT_NE(one.markdown.find("Certainty on this map rests on bullet (variant time_step/2). "
                              "**One anchor alone defines it"),
            std::string::npos)
      << one.markdown;
  EXPECT_NE(one.summary.find("one anchor alone"), std::string::npos) << one.summary;
  const auto& basis = one.agreement.at("certainty").at(0).at("defined_by");
  ASSERT_EQ(basis.size(), 1u);
  EXPECT_EQ(basis[0].at("anchor"), "bullet");
}

}  // namespace
}  // namespace selfright::compare
