// Results folders: atomic files, units in headers, deterministic sweeps whatever the threads.
#include "compare/results.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <map>
#include <mutex>
#include <thread>
#include <filesystem>
#include <set>
#include <fstream>
#include <sstream>
#include <cstring>

#include "model/config.h"
#include "model/grid.h"
#include "model/errors.h"
#include "compare/report.h"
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
                                       "predicted_outcome", "budget_complete", "events", "steps",
                                       "wing_tip_liftoffs_before_wing_stop"};  // counts carry no unit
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

TEST(ResultsFolder, TheReportSaysHowMuchEachAnchorsTipsHoppedPerMap) {
  // The anchors' wing-tip lift-offs before the wing stop go through results.csv into report.md
  // and agreement.json per map: min, median and max over the map's trials, each anchor apart,
  // nothing for the template (its column is blank).
  std::string csv = ResultsCsvHeader();
  const std::pair<const char*, std::vector<long>> engines[] = {{"template", {}}, {"bullet", {2, 3}}, {"mujoco", {47, 169}}};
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
      at.point = model::TrialPoint{model::DegToRad(70 + 2.0 * static_cast<double>(c)), model::DegToRad(30), 0.5};
      csv += ResultsCsvRow(at, r);
    }
  }
  const std::vector<ResultRow> rows = ParseResultsCsv(csv);
  EXPECT_TRUE(std::isnan(rows[0].tip_liftoffs));
  ReportContext ctx;
  ctx.title = "hops";
  const ReportFiles report = MakeReport(rows, ctx);
  EXPECT_NE(report.markdown.find("Wing-tip lift-offs while the wings open, per trial (min / median / max): bullet 2 / 2.5 / 3; "
                                 "mujoco 47 / 108 / 169."),
            std::string::npos)
      << report.markdown;
  const auto& j = report.agreement.at("wing_tip_liftoffs_before_wing_stop");
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0].at("engines").at("mujoco").at("median").get<double>(), 108);
  EXPECT_FALSE(j[0].at("engines").contains("template"));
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

// Bullet trials in worker processes come back whole: every CSV column and the trial's JSON (events,
// diagnostics, counters) equal those of the same trials run in this process. A field missing from
// the workers' encoding would come back at its default and differ here.
TEST(Sweep, BulletResultsAreIdenticalInWorkerProcesses) {
  model::ExperimentSpec e = model::LoadPaperConfig();
  e.grid.wing_amplitude = {model::DegToRad(70), model::DegToRad(76)};
  e.grid.leg_amplitude = {model::DegToRad(40)};
  e.grid.phase = {0.5};
  e.control.single_stroke = true;
  auto table = [&](int workers) {
    const auto r = cli::RunSweep(e, model::Engine::kBullet, {workers, false});
    std::string out;
    for (std::size_t c = 0; c < r.size(); ++c) {
      RowContext at;
      at.cell = c;
      at.attempt = "single_stroke";
      at.point = model::CellPoint(e.grid, c);
      out += ResultsCsvRow(at, r[c]) + TrialJson(at.point, r[c]).dump() + "\n";
      EXPECT_TRUE(r[c].anchor.present);
      EXPECT_GT(r[c].events.size(), 3u);
    }
    return out;
  };
  EXPECT_EQ(table(1), table(2));
}

// ParallelMap: each index answered once, in worker processes other than this one, and the same
// answers whatever the number of workers.
TEST(ParallelMap, AnswersEveryIndexOnceFromWorkerProcesses) {
  const pid_t here = ::getpid();
  for (int workers : {1, 2, 3}) {
    std::map<std::size_t, std::string> got;
    std::size_t calls = 0, elsewhere = 0;
    cli::ParallelMap(
        50, workers, [&](std::size_t i) { return std::to_string(i * i) + " " + std::to_string(::getpid()); },
        [&](std::size_t i, const std::string& a, double seconds) {
          ++calls;
          EXPECT_GE(seconds, 0.0);
          got[i] = a.substr(0, a.find(' '));
          elsewhere += std::stol(a.substr(a.find(' ') + 1)) != here;
          return true;
        });
    EXPECT_EQ(calls, 50u) << workers;
    ASSERT_EQ(got.size(), 50u) << workers;
    for (std::size_t i = 0; i < 50; ++i) EXPECT_EQ(got[i], std::to_string(i * i));
    EXPECT_EQ(elsewhere, workers == 1 ? 0u : 50u) << workers;
  }
}

// Forking a process that runs other threads would copy the locks they hold: ParallelMap then runs
// on threads of this process, with the same answers.
TEST(ParallelMap, RunsOnThreadsWhereThisProcessHasOtherThreads) {
  std::mutex mu;
  std::condition_variable cv;
  bool release = false;
  std::thread other([&] {
    std::unique_lock<std::mutex> lock(mu);
    cv.wait(lock, [&] { return release; });
  });
  const pid_t here = ::getpid();
  std::size_t same = 0;
  cli::ParallelMap(
      20, 2, [&](std::size_t) { return std::to_string(::getpid()); },
      [&](std::size_t, const std::string& a, double) {
        same += std::stol(a) == here;
        return true;
      });
  {
    std::lock_guard<std::mutex> lock(mu);
    release = true;
  }
  cv.notify_all();
  other.join();
  EXPECT_EQ(same, 20u);
  // Asked for threads outright (work without Bullet), it forks nothing either.
  same = 0;
  cli::ParallelMap(
      20, 2, [&](std::size_t) { return std::to_string(::getpid()); },
      [&](std::size_t, const std::string& a, double) {
        same += std::stol(a) == here;
        return true;
      },
      cli::Workers::kThreads);
  EXPECT_EQ(same, 20u);
}

TEST(ParallelMap, AnExceptionInAWorkerIsRethrownNamingTheTrial) {
  try {
    cli::ParallelMap(
        10, 2,
        [](std::size_t i) {
          if (i == 3) throw std::runtime_error("cell 3 went wrong");
          return std::string("ok");
        },
        [](std::size_t, const std::string&, double) { return true; });
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("trial 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cell 3 went wrong"), std::string::npos) << e.what();
  }
}

// A worker that dies (here killed) is an error naming the signal, never a silently missing answer.
TEST(ParallelMap, AWorkerThatDiesIsAnError) {
  const pid_t here = ::getpid();
  try {
    cli::ParallelMap(
        10, 2,
        [&](std::size_t i) {
          if (i == 2 && ::getpid() != here) ::raise(SIGKILL);
          return std::string("ok");
        },
        [](std::size_t, const std::string&, double) { return true; });
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("signal 9"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unanswered"), std::string::npos) << e.what();
  }
}

// done returning false stops the hand-out: no answer is delivered after it.
TEST(ParallelMap, DoneReturningFalseStopsTheHandOut) {
  std::size_t calls = 0;
  cli::ParallelMap(
      2000, 2,
      [](std::size_t i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        return std::to_string(i);
      },
      [&](std::size_t, const std::string&, double) { return ++calls < 5; });
  EXPECT_EQ(calls, 5u);
}

TEST(ParallelMap, ExactDoubleReadsBackBitForBit) {
  for (double x : {0.1, -0.0, 1e-300, 5e-324, 70.123456789012345, -1.0 / 3.0}) {
    const double y = cli::ReadExactDouble(cli::ExactDouble(x));
    EXPECT_EQ(std::memcmp(&x, &y, sizeof x), 0) << cli::ExactDouble(x);
  }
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
