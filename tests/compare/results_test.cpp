// Results folders: atomic files, units in headers, deterministic sweeps whatever the threads.
#include "compare/results.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "compare/report.h"
#include "experiment/config.h"
#include "model/errors.h"
#include "model/grid.h"

namespace selfright::compare {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(ResultsFolder, AtomicWriteLeavesNoTemporary) {
  const fs::path dir = fs::temp_directory_path() / "selfright_atomic_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  WriteFileAtomic((dir / "a.csv").string(), "x_m\n1\n");
  EXPECT_EQ(Slurp((dir / "a.csv").string()), "x_m\n1\n");
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  EXPECT_THROW(WriteFileAtomic((dir / "missing" / "b.csv").string(), "x"), std::runtime_error);
  fs::remove_all(dir);
}

TEST(ResultsFolder, NumericColumnsCarryUnits) {
  std::stringstream ss(ResultsCsvHeader());
  std::string col;
  const std::set<std::string> unitless{
      "cell_index",
      "engine",
      "attempt",
      "variant",
      "phase",
      "setting",
      "outcome",
      "reason",
      "side",
      "success",
      "success_stroke",
      "predicted_outcome",
      "budget_complete",
      "events",
      "steps",
      "wing_tip_liftoffs_before_wing_stop",
      "replicate",
      "success_attempt",
      "attempt_phases"};  // counts, indices and phases carry no unit
  while (std::getline(ss, col, ',')) {
    if (!col.empty() && col.back() == '\n') col.pop_back();
    if (unitless.count(col) || col.find("ambiguous") == 0 || col.find("no_") == 0 ||
        col.find("impulse") == 0 || col.find("pivot") == 0 || col.find("airborne") == 0 ||
        col.find("rest") == 0 || col.find("control") == 0 || col.find("painleve") == 0) {
      continue;
    }
    const bool has_unit =
        col.size() > 2 && (col.rfind("_J") == col.size() - 2 || col.rfind("_s") == col.size() - 2 ||
                           col.rfind("_deg") == col.size() - 4);
    EXPECT_TRUE(has_unit) << col;
  }
}

std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  std::string x;
  while (std::getline(ss, x, ',')) f.push_back(x);
  if (!line.empty() && line.back() == ',') f.push_back("");
  return f;
}

TEST(ResultsFolder, RowsNameTheDefaultsAndSayYesOrNoExplicitly) {
  // What pandas and str.startswith read: the default variant and setting by name, a boolean
  // success that is false for a success while closing and empty without a valid outcome, no
  // stroke or time for a robot that did not roll over, and 30 deg echoed as 30.
  const std::string header = ResultsCsvHeader();
  const auto names = Fields(header.substr(0, header.size() - 1));
  const auto col = [&](const std::string& n) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin());
  };
  ASSERT_EQ(names.size(), ResultsCsvColumns().size());
  const std::pair<model::Outcome, const char*> cases[] = {
      {model::Outcome::kSuccess, "true"},
      {model::Outcome::kSuccessWhileClosing, "false"},
      {model::Outcome::kFailure, "false"},
      {model::Outcome::kNumericalFault, ""}};
  std::string csv = header;
  for (const auto& [outcome, success] : cases) {
    model::TrialResult r;
    r.engine = "template";
    r.outcome = outcome;
    const bool rolled =
        outcome == model::Outcome::kSuccess || outcome == model::Outcome::kSuccessWhileClosing;
    r.t_success = rolled ? 1.25 : -1;
    r.success_stroke = rolled ? 2 : 0;
    RowContext at;
    at.attempt = "whole";
    at.point = model::TrialPoint{model::DegToRad(30), model::DegToRad(70), 0.5};
    const std::string row = ResultsCsvRow(at, r);
    csv += row;
    const auto f = Fields(row.substr(0, row.size() - 1));
    ASSERT_EQ(f.size(), names.size()) << row;
    EXPECT_EQ(f[col("success")], success) << model::OutcomeName(outcome);
    EXPECT_EQ(f[col("variant")], "default");
    EXPECT_EQ(f[col("setting")], "default");
    EXPECT_EQ(f[col("wing_amplitude_deg")], "30");
    EXPECT_EQ(f[col("success_stroke")], rolled ? "2" : "");
    EXPECT_EQ(f[col("t_success_s")], rolled ? "1.25" : "");
  }
  // Read back, the defaults are the empty names the report and resume use inside.
  for (const ResultRow& r : ParseResultsCsv(csv)) {
    EXPECT_EQ(r.variant, "");
    EXPECT_EQ(r.setting, "");
  }
  model::TrialResult r;
  r.engine = "template";
  EXPECT_EQ(TrialJson(model::TrialPoint{model::DegToRad(30), model::DegToRad(70), 0.5}, r)
                .at("wing_amplitude_deg")
                .get<double>(),
            30.0);
}

TEST(ResultsFolder, TheColumnDictionaryNamesEveryColumnWithItsUnit) {
  const std::string md = ResultsCsvColumnsMarkdown();
  for (const CsvColumn& c : ResultsCsvColumns()) {
    EXPECT_NE(md.find("| `" + std::string(c.name) + "` | " + (*c.unit ? c.unit : "-") + " |"),
              std::string::npos)
        << c.name;
    // A column with a unit says it in its name.
    if (*c.unit) {
      const std::string n = c.name, u = std::string("_") + c.unit;
      EXPECT_EQ(n.substr(n.size() - u.size()), u) << n;
    }
  }
}

TEST(ResultsFolder, TheReportSaysHowMuchEachAnchorsTipsHoppedPerMap) {
  // The anchors' wing-tip lift-offs before the wing stop go through results.csv into report.md
  // and agreement.json per map: min, median and max over the map's trials, each anchor apart,
  // nothing for the template (its column is blank).
  std::string csv = ResultsCsvHeader();
  const std::pair<const char*, std::vector<long>> engines[] = {
      {"template", {}}, {"bullet", {2, 3}}, {"mujoco", {47, 169}}};
  for (const auto& [engine, hops] : engines) {
    for (std::size_t c = 0; c < 2; ++c) {
      model::TrialResult r;
      r.engine = engine;
      r.outcome = model::Outcome::kFailure;
      r.anchor.present = !hops.empty();
      if (r.anchor.present) r.anchor.wing_tip_liftoffs_before_wing_stop = hops[c];
      RowContext at;
      at.cell = c;
      at.attempt = "whole";
      at.point = model::TrialPoint{model::DegToRad(70 + 2.0 * static_cast<double>(c)),
                                   model::DegToRad(30), 0.5};
      csv += ResultsCsvRow(at, r);
    }
  }
  const std::vector<ResultRow> rows = ParseResultsCsv(csv);
  EXPECT_TRUE(std::isnan(rows[0].tip_liftoffs));
  ReportContext ctx;
  ctx.title = "hops";
  const ReportFiles report = MakeReport(rows, ctx);
  EXPECT_NE(report.markdown.find("Wing-tip lift-offs while the wings open, per trial (min / median "
                                 "/ max): bullet 2 / 2.5 / 3; "
                                 "mujoco 47 / 108 / 169."),
            std::string::npos)
      << report.markdown;
  const auto& j = report.agreement.at("wing_tip_liftoffs_before_wing_stop");
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0].at("engines").at("mujoco").at("median").get<double>(), 108);
  EXPECT_FALSE(j[0].at("engines").contains("template"));
}

TEST(ResultsFolder, AFailureHasNoSuccessTime) {
  // A failure's t_success_s is an empty field (NaN to a CSV reader), not -1.
  model::TrialResult fail;
  fail.outcome = model::Outcome::kFailure;
  model::TrialResult ok = fail;
  ok.outcome = model::Outcome::kSuccess;
  ok.t_success = 0.75;
  RowContext at;
  at.attempt = "whole";
  const auto field = [&](const model::TrialResult& r) {
    std::stringstream head(ResultsCsvHeader()), row(ResultsCsvRow(at, r));
    std::string h, v;
    while (std::getline(head, h, ',') && std::getline(row, v, ',')) {
      if (h == "t_success_s") return v;
    }
    return std::string("<missing>");
  };
  EXPECT_EQ(field(fail), "");
  EXPECT_EQ(field(ok), "0.75");
}

// Every field trial --json writes is in the schema (docs/trial_json.md) and every field the schema
// lists is written: a template trial without a roll-over, and an anchor trial with one.
std::set<std::string> JsonPaths(const nlohmann::json& j, const std::string& at = "") {
  std::set<std::string> out;
  // An array's element is not a field of its own; its keys are ("events[].kind").
  const bool element = at.size() >= 2 && at.compare(at.size() - 2, 2, "[]") == 0;
  if (!at.empty() && !element) out.insert(at);
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) {
      const std::string key = at == "counts" ? "*" : k;
      for (const std::string& p : JsonPaths(v, at.empty() ? key : at + "." + key)) out.insert(p);
    }
  } else if (j.is_array()) {
    for (const auto& v : j) {
      for (const std::string& p : JsonPaths(v, at + "[]")) out.insert(p);
    }
  }
  return out;
}

TEST(ResultsFolder, TrialJsonWritesExactlyTheFieldsItsSchemaLists) {
  std::set<std::string> schema, types;
  for (const JsonField& f : TrialJsonSchema()) {
    EXPECT_TRUE(schema.insert(f.path).second) << "listed twice: " << f.path;
    types.insert(f.type);
    const std::string md = TrialJsonSchemaMarkdown();
    EXPECT_NE(md.find("| `" + std::string(f.path) + "` | " + f.type + " |"), std::string::npos);
  }
  for (const std::string& t : types) {
    EXPECT_TRUE(t == "string" || t == "number" || t == "integer" || t == "boolean" ||
                t == "object" || t == "array" || t == "string|null" || t == "number|null")
        << t;
  }
  model::TrialResult plain;
  plain.engine = "template";
  plain.outcome = model::Outcome::kFailure;
  plain.events.push_back(model::EventRecord{});
  plain.counts["pivot_slip"] = 1;
  plain.attempts.push_back(model::AttemptRecord{});
  model::TrialResult anchor = plain;
  anchor.engine = "bullet";
  anchor.outcome = model::Outcome::kSuccess;
  anchor.t_success = 0.7;
  anchor.side = "left";
  anchor.anchor.present = true;
  std::set<std::string> without_anchor;
  for (const std::string& p : schema) {
    if (p.rfind("anchor", 0) != 0) without_anchor.insert(p);
  }
  EXPECT_EQ(JsonPaths(TrialJson(model::TrialPoint{}, plain)), without_anchor);
  EXPECT_EQ(JsonPaths(TrialJson(model::TrialPoint{}, anchor)), schema);
  // A null where the schema allows one, and only there.
  const nlohmann::json j = TrialJson(model::TrialPoint{}, plain);
  for (const JsonField& f : TrialJsonSchema()) {
    const std::string p = f.path;
    if (p.find('.') != std::string::npos || p.find('[') != std::string::npos) continue;
    if (j.contains(p) && j[p].is_null()) {
      EXPECT_NE(std::string(f.type).find("|null"), std::string::npos) << p;
    }
  }
}

TEST(ResultsFolder, EveryColumnHasAType) {
  for (const CsvColumn& c : ResultsCsvColumns()) {
    const std::string t = c.type;
    EXPECT_TRUE(t == "integer" || t == "number" || t == "boolean" || t == "category" ||
                t == "text" || t == "list")
        << c.name << ": " << t;
    if (*c.unit) {
      EXPECT_TRUE(t == "number" || t == "list") << c.name << ": a unit belongs to numbers";
    }
  }
}

// Bullet trials in worker processes come back whole: every CSV column and the trial's JSON (events,
// diagnostics, counters) equal those of the same trials run in this process. A field missing from
// the workers' encoding would come back at its default and differ here.
}  // namespace
}  // namespace selfright::compare
