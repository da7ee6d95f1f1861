// The HTML report: every row embedded once as JSON (safe inside a script), each figure inline.
#include "compare/report_html.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "compare/results.h"

namespace selfright {
namespace {

TEST(ReportHtml, EmbedsEveryRowAsOneJsonArrayAndEachFigureInline) {
  // The page's ROWS are the rows, in order, as the JSON array nlohmann would dump for them (the
  // page builds that text row by row to keep memory down), "</" escaped so that a value cannot
  // end the script; each figure the markdown names is inlined once, an unknown one said missing.
  std::vector<compare::ResultRow> rows(3);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    rows[i].engine = i == 2 ? "bullet" : "template";
    rows[i].attempt = "whole";
    rows[i].wing_deg = 70 + 2.0 * static_cast<double>(i);
    rows[i].leg_deg = 40;
    rows[i].phase = 0.5;
    rows[i].outcome = i == 1 ? "failure" : "success";
    rows[i].predicted = "success";
    rows[i].margin_J = 1e-3 * (static_cast<double>(i) - 1.0);
    rows[i].E_collision_J = 0.01;
  }
  rows[1].setting = "a</script>b";
  const std::string svg =
      "<svg xmlns='http://www.w3.org/2000/svg' width='10pt' height='10pt'><rect "
      "class='cell'/></svg>";
  const std::string html = compare::ReportHtml(
      "# title\n\ntext\n\n![map](figures/phase_0.5.svg)\n\n![gone](figures/none.svg)\n",
      {{"figures/phase_0.5.svg", svg}}, rows, "");
  nlohmann::json expected = nlohmann::json::array();
  for (const auto& r : rows)
    expected.push_back({{"engine", r.engine},
                        {"attempt", r.attempt},
                        {"variant", r.variant},
                        {"wing", r.wing_deg},
                        {"leg", r.leg_deg},
                        {"phase", r.phase},
                        {"setting", r.setting},
                        {"outcome", r.outcome},
                        {"predicted", r.predicted},
                        {"margin", r.margin_J},
                        {"collision", r.E_collision_J}});
  std::string text = expected.dump();
  const std::size_t close = text.find("</");
  ASSERT_NE(close, std::string::npos);
  text.replace(close, 2, "<\\/");
  EXPECT_NE(html.find("const ROWS = " + text + ";"), std::string::npos);
  EXPECT_EQ(html.find("a</script>b"), std::string::npos);
  std::size_t cells = 0;
  for (std::size_t p = html.find("class='cell'"); p != std::string::npos;
       p = html.find("class='cell'", p + 1))
    ++cells;
  EXPECT_EQ(cells, 1u);
  EXPECT_NE(html.find("(figure figures/none.svg not found)"), std::string::npos);
  EXPECT_NE(html.find("<h1>title</h1>"), std::string::npos);
  EXPECT_NE(html.find("</html>"), std::string::npos);
}

// A run with more rows than the page embeds says so at the top and points to results.csv; its
// page carries none of them (a 100,000-cell run's page was 55 MB).
TEST(ReportHtml, ARunWithMoreRowsThanTheCapLinksResultsCsvInstead) {
  std::vector<compare::ResultRow> rows(compare::kHtmlRowCap + 1);
  for (auto& r : rows) {
    r.engine = "template";
    r.attempt = "whole";
    r.outcome = "success";
  }
  const std::string html = compare::ReportHtml("# big\n", {}, rows, "");
  EXPECT_NE(html.find("const ROWS = [];"), std::string::npos);
  EXPECT_NE(
      html.find("This run has " + std::to_string(rows.size()) +
                " rows, more than the page embeds (" + std::to_string(compare::kHtmlRowCap) + ")"),
      std::string::npos);
  EXPECT_NE(html.find("<a href=\"results.csv\">results.csv</a>"), std::string::npos);
  EXPECT_LT(html.size(), 10000u);
  rows.pop_back();
  EXPECT_EQ(compare::ReportHtml("# big\n", {}, rows, "").find("const ROWS = [];"),
            std::string::npos);
}

}  // namespace
}  // namespace selfright
