// Sweep orchestration with a deterministic, thread-count-independent result order.
#include "sweep.h"

#include <unistd.h>

#include <sys/utsname.h>

#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <boost/version.hpp>
#include <fstream>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>

#include "bullet_anchor/precision.h"
#include "compare/render.h"
#include "mujoco_anchor/mujoco_engine.h"
#include "model/config.h"
#include "model/grid.h"
#include "selfright/version.h"
#include "engines.h"

namespace selfright::cli {

int ResolveThreads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? static_cast<int>(hw) : 1;
}

void ParallelFor(std::size_t n, int threads, const std::function<void(std::size_t)>& body) {
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i = next++; i < n; i = next++) body(i);
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
}

Progress::Progress(const std::string& start_line, std::map<std::string, std::size_t> totals, int threads, bool enabled,
                   double log_interval_s)
    : totals_(std::move(totals)),
      threads_(std::max(1, threads)),
      enabled_(enabled),
      tty_(::isatty(STDERR_FILENO) != 0),
      log_interval_(log_interval_s),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {
  if (enabled_) std::fprintf(stderr, "%s\n", start_line.c_str());
}

void Progress::Done(const std::string& kind, double seconds) {
  std::lock_guard<std::mutex> lock(mu_);
  ++done_[kind];
  cost_[kind] += seconds;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (since >= (tty_ ? 0.5 : log_interval_)) {
    last_print_ = now;
    Print(false);
  }
}

void Progress::Finish() {
  std::lock_guard<std::mutex> lock(mu_);
  if (enabled_) Print(true);
}

void Progress::Print(bool last) {
  std::size_t done = 0, total = 0;
  double all_cost = 0;
  std::size_t all_done = 0;
  for (const auto& [k, n] : totals_) {
    total += n;
    done += done_[k];
    all_cost += cost_[k];
    all_done += done_[k];
  }
  // Seconds of thread time left: each kind's remaining trials at its own measured mean cost (a
  // kind with none finished yet at the mean of all finished trials).
  const double mean_all = all_done ? all_cost / static_cast<double>(all_done) : 0.0;
  double left = 0;
  for (const auto& [k, n] : totals_) {
    const std::size_t d = done_[k];
    left += static_cast<double>(n - std::min(n, d)) * (d ? cost_[k] / static_cast<double>(d) : mean_all);
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta = left / threads_;
  if (tty_ && !last) {
    std::fprintf(stderr, "\r%zu/%zu trials, %.0f s elapsed, about %.0f s left   ", done, total, elapsed, eta);
  } else if (last) {
    std::fprintf(stderr, "%s%zu/%zu trials in %.1f s\n", tty_ ? "\r" : "", done, total, elapsed);
  } else {
    std::fprintf(stderr, "progress: %zu/%zu trials, %.0f s elapsed, about %.0f s left\n", done, total, elapsed, eta);
  }
}

std::vector<model::TrialResult> RunSweep(const model::ExperimentSpec& spec, model::Engine engine, const SweepOptions& opt) {
  const std::size_t n = model::CellCount(spec.grid);
  std::vector<model::TrialResult> results(n);
  std::atomic<std::size_t> done{0};
  const int threads = ResolveThreads(opt.threads);
  const bool show = opt.progress && ::isatty(STDERR_FILENO);
  const auto t0 = std::chrono::steady_clock::now();
  std::mutex print_mutex;
  // Every trial is a pure function of its cell, so the order in which cells finish cannot change
  // any result.
  ParallelFor(n, threads, [&](std::size_t c) {
    const model::TrialPoint p = model::CellPoint(spec.grid, c);
    const model::ExperimentSpec e = model::SpecForCell(spec, c);
    results[c] = RunEngineTrial(engine, e, p);
    const std::size_t d = ++done;
    if (show && (d % 16 == 0 || d == n)) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double rate = static_cast<double>(d) / std::max(el, 1e-9);
      std::lock_guard<std::mutex> lock(print_mutex);
      std::fprintf(stderr, "\r%s: %zu/%zu cells, %.1f cells/s, %.0f s left   ", model::EngineName(engine), d, n, rate,
                   static_cast<double>(n - d) / rate);
      if (d == n) std::fprintf(stderr, "\n");
    }
  });
  return results;
}

namespace {

/// The first "model name" of /proc/cpuinfo ("unknown" where there is none).
std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "unknown";
}

nlohmann::json HostInfo() {
  utsname u{};
  const bool ok = ::uname(&u) == 0;
  return {{"host", ok ? u.nodename : "unknown"},
          {"os", ok ? std::string(u.sysname) + " " + u.release + " " + u.machine : "unknown"},
          {"cpu", CpuModel()},
          {"hardware_threads", std::thread::hardware_concurrency()}};
}

}  // namespace

nlohmann::json BuildInfo() {
  const std::string commit = kGitCommit;
  const std::string dirty = "-dirty";
  return {{"version", kVersion},
          {"git_commit", kGitCommit},
          {"tree_modified", commit.size() > dirty.size() && commit.compare(commit.size() - dirty.size(), dirty.size(), dirty) == 0},
          {"compiler", kCompiler},
          {"build_type", kBuildType},
          {"machine", HostInfo()},
          {"libraries",
           {{"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                          std::to_string(EIGEN_MINOR_VERSION)},
            {"bullet", std::to_string(bullet_anchor::BulletVersion() / 100) + "." +
                           std::to_string(bullet_anchor::BulletVersion() % 100) + " (double precision)"},
            {"tomlplusplus", model::TomlppVersion()},
            {"mujoco", mujoco_anchor::MujocoVersion()},
            {"boost", std::to_string(BOOST_VERSION / 100000) + "." + std::to_string(BOOST_VERSION / 100 % 1000) + "." +
                          std::to_string(BOOST_VERSION % 100)},
            {"cli11", CLI11_VERSION},
            {"librsvg_cairo", compare::RenderLibraryVersions()},
            {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                                  std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                                  std::to_string(NLOHMANN_JSON_VERSION_PATCH)}}}};
}

}  // namespace selfright::cli
