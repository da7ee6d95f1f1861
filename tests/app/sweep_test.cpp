// Sweeps: deterministic whatever the workers, worker processes, exact doubles, shards.
#include "app/sweep.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <set>
#include <thread>

#include "app/run_job.h"
#include "compare/results.h"
#include "experiment/config.h"
#include "model/errors.h"
#include "model/grid.h"

namespace selfright::compare {
namespace {

TEST(Sweep, ResultsAreIdenticalWhateverTheThreadCount) {
  experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  e.grid.wing_amplitude = {model::DegToRad(70), model::DegToRad(76)};
  auto table = [&](int threads) {
    const auto r = app::RunTemplateSweep(e, {threads, false});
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

TEST(Sweep, BulletResultsAreIdenticalInWorkerProcesses) {
  experiment::ExperimentSpec e = experiment::LoadPaperConfig();
  e.grid.wing_amplitude = {model::DegToRad(70), model::DegToRad(76)};
  e.grid.leg_amplitude = {model::DegToRad(40)};
  e.grid.phase = {0.5};
  e.control.single_stroke = true;
  auto table = [&](int workers) {
    const auto r = app::RunSweep(e, model::Engine::kBullet, {workers, false});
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
    app::ParallelMap(
        50, workers,
        [&](std::size_t i) { return std::to_string(i * i) + " " + std::to_string(::getpid()); },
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
  app::ParallelMap(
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
  app::ParallelMap(
      20, 2, [&](std::size_t) { return std::to_string(::getpid()); },
      [&](std::size_t, const std::string& a, double) {
        same += std::stol(a) == here;
        return true;
      },
      app::Workers::kThreads);
  EXPECT_EQ(same, 20u);
}

TEST(ParallelMap, AnExceptionInAWorkerIsRethrownNamingTheTrial) {
  try {
    app::ParallelMap(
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
    app::ParallelMap(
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
  app::ParallelMap(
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
    const double y = app::ReadExactDouble(app::ExactDouble(x));
    EXPECT_EQ(std::memcmp(&x, &y, sizeof x), 0) << app::ExactDouble(x);
  }
}

// --shard K/N: every cell lands in exactly one shard, and malformed or out-of-range shards are
// input errors naming --shard.
TEST(Shards, ParseAndPartition) {
  const app::Shard s = app::ParseShard("2/5");
  EXPECT_EQ(s.index, 2u);
  EXPECT_EQ(s.count, 5u);
  for (const char* bad : {"5/5", "1/0", "-1/3", "1", "a/b", "1/2/3", "", "/4", "1/10000000"}) {
    try {
      app::ParseShard(bad);
      ADD_FAILURE() << "accepted --shard " << bad;
    } catch (const model::InputError& e) {
      EXPECT_EQ(e.problems().at(0).key, "--shard") << bad;
    }
  }
}

}  // namespace
}  // namespace selfright::compare
