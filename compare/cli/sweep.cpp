// Sweep orchestration with a deterministic, thread-count-independent result order.
#include "sweep.h"

#include <unistd.h>

#include <Eigen/Core>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>

#include "bullet_anchor/anchor_trial.h"
#include "bullet_anchor/precision.h"
#include "dynamics/simulator.h"
#include "model/config.h"
#include "model/grid.h"
#include "selfright/version.h"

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
    switch (engine) {
      case model::Engine::kTemplate:
        results[c] = tmpl::RunTemplateTrial(tmpl::MakeTrialSpec(e, p));
        break;
      case model::Engine::kBullet:
        results[c] = anchor::RunAnchorTrial(anchor::MakeAnchorTrialSpec(e, p));
        break;
    }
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

nlohmann::json BuildInfo() {
  return {{"version", kVersion},
          {"git_commit", kGitCommit},
          {"compiler", kCompiler},
          {"build_type", kBuildType},
          {"libraries",
           {{"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                          std::to_string(EIGEN_MINOR_VERSION)},
            {"bullet", std::to_string(anchor::BulletVersion() / 100) + "." +
                           std::to_string(anchor::BulletVersion() % 100) + " (double precision)"},
            {"tomlplusplus", model::TomlppVersion()},
            {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                                  std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                                  std::to_string(NLOHMANN_JSON_VERSION_PATCH)}}}};
}

}  // namespace selfright::cli
