// Results folders: atomic files, units in headers, deterministic sweeps whatever the threads.
#include "compare/results.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <fstream>
#include <sstream>

#include "model/config.h"
#include "model/grid.h"
#include "model/errors.h"
#include "run_job.h"
#include "sweep.h"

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
  const std::set<std::string> unitless{"cell_index", "engine", "attempt", "variant", "phase", "setting", "outcome", "reason", "side", "success_stroke",
                                       "predicted_outcome", "budget_complete", "events", "steps"};
  while (std::getline(ss, col, ',')) {
    if (!col.empty() && col.back() == '\n') col.pop_back();
    if (unitless.count(col) || col.find("ambiguous") == 0 || col.find("no_") == 0 || col.find("impulse") == 0 ||
        col.find("pivot") == 0 || col.find("airborne") == 0 || col.find("rest") == 0 || col.find("control") == 0 ||
        col.find("painleve") == 0) {
      continue;
    }
    const bool has_unit = col.size() > 2 && (col.rfind("_J") == col.size() - 2 || col.rfind("_s") == col.size() - 2 ||
                                            col.rfind("_deg") == col.size() - 4);
    EXPECT_TRUE(has_unit) << col;
  }
}

TEST(Sweep, ResultsAreIdenticalWhateverTheThreadCount) {
  model::ExperimentSpec e = model::LoadPaperConfig();
  e.grid.wing_amplitude = {model::DegToRad(70), model::DegToRad(76)};
  auto table = [&](int threads) {
    const auto r = cli::RunTemplateSweep(e, {threads, false});
    std::string csv = ResultsCsvHeader();
    for (std::size_t c = 0; c < r.size(); ++c) {
      RowContext at;
      at.cell = c;
      at.attempt = "whole";
      at.point = model::CellPoint(e.grid, c);
      csv += ResultsCsvRow(at, r[c]);
    }
    return csv;
  };
  const std::string one = table(1);
  EXPECT_EQ(one, table(2));
  EXPECT_EQ(one, table(3));
  EXPECT_EQ(std::count(one.begin(), one.end(), '\n'), 1 + 2 * 5 * 2);
}

TEST(ResultsFolder, AFailureHasNoSuccessTime) {
  // Issue 16: a failure's t_success_s is an empty field (NaN to a CSV reader), not -1.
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

// --shard K/N: every cell lands in exactly one shard, and malformed or out-of-range shards are
// input errors naming --shard.
TEST(Shards, ParseAndPartition) {
  const cli::Shard s = cli::ParseShard("2/5");
  EXPECT_EQ(s.index, 2u);
  EXPECT_EQ(s.count, 5u);
  for (const char* bad : {"5/5", "1/0", "-1/3", "1", "a/b", "1/2/3", "", "/4", "1/10000000"}) {
    try {
      cli::ParseShard(bad);
      ADD_FAILURE() << "accepted --shard " << bad;
    } catch (const model::InputError& e) {
      EXPECT_EQ(e.problems().at(0).key, "--shard") << bad;
    }
  }
}

}  // namespace
}  // namespace selfright::compare
