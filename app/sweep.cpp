// Sweep orchestration with a deterministic, worker-count-independent result order.
#include "sweep.h"

#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <boost/version.hpp>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <new>
#include <stdexcept>
#include <thread>

#include "compare/render.h"
#include "engine_registry.h"
#include "experiment/config.h"
#include "model/grid.h"
#include "selfright/version.h"

namespace selfright::app {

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

namespace {

/// Threads of this process now (/proc/self/status), 0 where it cannot be read.
int ThreadsOfThisProcess() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("Threads:", 0) == 0) return std::atoi(line.c_str() + 8);
  }
  return 0;
}

/// What the workers share: the next index to take and the stop flag, in a MAP_SHARED page.
struct SharedQueue {
  std::atomic<std::uint64_t> next{0};
  std::atomic<bool> stop{false};
};
static_assert(std::atomic<std::uint64_t>::is_always_lock_free &&
                  std::atomic<bool>::is_always_lock_free,
              "the queue is shared between processes, so its atomics must not hide a lock");

/// One answer on a worker's pipe: this header, then `size` bytes (the answer, or the message of
/// the exception body threw).
struct AnswerHeader {
  std::uint64_t index = 0;
  double seconds = 0;
  std::uint64_t size = 0;
  std::uint32_t ok = 1;
};

bool WriteAll(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

/// A worker's loop: take the next index, answer it, until none is left or the parent says stop.
[[noreturn]] void WorkerLoop(SharedQueue* q, std::size_t n, int fd,
                             const std::function<std::string(std::size_t)>& body) {
  for (;;) {
    if (q->stop.load()) break;
    const std::uint64_t i = q->next.fetch_add(1);
    if (i >= n) break;
    const auto t0 = std::chrono::steady_clock::now();
    AnswerHeader h;
    h.index = i;
    std::string answer;
    try {
      answer = body(static_cast<std::size_t>(i));
    } catch (const std::exception& e) {
      answer = e.what();
      h.ok = 0;
    } catch (...) {
      answer = "an exception that is not a std::exception";
      h.ok = 0;
    }
    h.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    h.size = answer.size();
    if (!WriteAll(fd, reinterpret_cast<const char*>(&h), sizeof h) ||
        !WriteAll(fd, answer.data(), answer.size()))
      ::_exit(3);
    if (!h.ok) break;
  }
  // _exit: no atexit handlers, no stdio buffers flushed twice, no leak check of the parent's heap.
  ::_exit(0);
}

/// The forked workers of one ParallelMap call; whatever happens, none outlives it.
class WorkerProcesses {
 public:
  struct Worker {
    pid_t pid = -1;
    int fd = -1;
    std::string buffer;
  };
  ~WorkerProcesses() {
    for (Worker& w : workers_) {
      if (w.fd >= 0) ::close(w.fd);
      if (w.pid > 0) {
        ::kill(w.pid, SIGKILL);
        ::waitpid(w.pid, nullptr, 0);
      }
    }
    if (queue_) ::munmap(queue_, sizeof(SharedQueue));
  }
  SharedQueue* queue_ = nullptr;
  std::vector<Worker> workers_;
};

void ParallelMapOnThreads(
    std::size_t n, int threads, const std::function<std::string(std::size_t)>& body,
    const std::function<bool(std::size_t, const std::string&, double)>& done) {
  std::mutex mu;
  std::atomic<bool> go{true};
  ParallelFor(n, threads, [&](std::size_t i) {
    if (!go) return;
    const auto t0 = std::chrono::steady_clock::now();
    const std::string answer = body(i);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::lock_guard<std::mutex> lock(mu);
    if (go && !done(i, answer, seconds)) go = false;
  });
}

/// What the parent has collected from its workers.
struct Collected {
  std::size_t answered = 0;
  bool stopping = false;
  std::string failure;
};

/// Forks `count` workers that take trials from the shared queue; false when none could start
/// (the caller then runs the trials on threads).
bool StartWorkers(WorkerProcesses& procs, int count, std::size_t n,
                  const std::function<std::string(std::size_t)>& body) {
  const pid_t parent = ::getpid();
  for (int k = 0; k < count; ++k) {
    int fds[2];
    if (::pipe(fds) != 0)
      throw std::runtime_error(std::string("cannot open a pipe to a worker process: ") +
                               std::strerror(errno));
    const pid_t pid = ::fork();
    if (pid < 0) {
      const int e = errno;
      ::close(fds[0]);
      ::close(fds[1]);
      if (procs.workers_.empty()) return false;
      std::fprintf(stderr, "note: %d of %d worker processes started (fork: %s)\n", k, count,
                   std::strerror(e));
      break;
    }
    if (pid == 0) {
      // A worker dies with the run: killed, the run must not leave workers behind that hold its
      // files and the results folder's lock (flock, shared with every forked copy of its fd).
      if (::prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || ::getppid() != parent) ::_exit(4);
      ::close(fds[0]);
      for (const auto& w : procs.workers_) ::close(w.fd);
      WorkerLoop(procs.queue_, n, fds[1], body);
    }
    ::close(fds[1]);
    procs.workers_.push_back({pid, fds[0], {}});
  }
  return true;
}

/// The whole answers at the front of a worker's buffer, handed to `done` in arrival order; `at`
/// receives how much of the buffer they took.
void DrainAnswers(const std::string& buffer, std::size_t* at_out, Collected& st,
                  const std::function<bool(std::size_t, const std::string&, double)>& done,
                  WorkerProcesses& procs) {
  std::size_t at = 0;
  AnswerHeader h;
  while (buffer.size() - at >= sizeof h) {
    std::memcpy(&h, buffer.data() + at, sizeof h);
    if (buffer.size() - at - sizeof h < h.size) break;
    const std::string answer = buffer.substr(at + sizeof h, h.size);
    at += sizeof h + h.size;
    if (!h.ok) {
      if (st.failure.empty())
        st.failure = "trial " + std::to_string(h.index) + " failed in a worker process: " + answer;
      st.stopping = true;
      procs.queue_->stop = true;
    } else if (!st.stopping) {
      ++st.answered;
      if (!done(static_cast<std::size_t>(h.index), answer, h.seconds)) {
        st.stopping = true;
        procs.queue_->stop = true;
      }
    }
  }
  *at_out = at;
}

/// Reads every worker's answers until each has closed its pipe.
void CollectAnswers(WorkerProcesses& procs, Collected& st,
                    const std::function<bool(std::size_t, const std::string&, double)>& done) {
  // One pollfd per worker, in worker order; a closed pipe's entry gets fd -1, which poll skips.
  std::vector<pollfd> fds;
  for (const auto& w : procs.workers_) fds.push_back({w.fd, POLLIN, 0});
  std::size_t open = fds.size();
  char chunk[1 << 16];
  while (open > 0) {
    if (::poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("cannot wait for the worker processes: ") +
                               std::strerror(errno));
    }
    for (std::size_t k = 0; k < fds.size(); ++k) {
      if (fds[k].fd < 0 || !(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      auto& w = procs.workers_[k];
      const ssize_t got = ::read(w.fd, chunk, sizeof chunk);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) {
        ::close(w.fd);
        w.fd = fds[k].fd = -1;
        --open;
        continue;
      }
      w.buffer.append(chunk, static_cast<std::size_t>(got));
      std::size_t at = 0;
      DrainAnswers(w.buffer, &at, st, done, procs);
      w.buffer.erase(0, at);
    }
  }
}

/// Waits for every worker; what went wrong with the last one that did not exit cleanly.
std::string ReapWorkers(WorkerProcesses& procs) {
  std::string died;
  for (auto& w : procs.workers_) {
    int status = 0;
    if (::waitpid(w.pid, &status, 0) == w.pid) {
      w.pid = -1;
      if (WIFSIGNALED(status)) {
        died = "a worker process was killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
               strsignal(WTERMSIG(status)) + ")";
      } else if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
        died = "a worker process exited with status " + std::to_string(WEXITSTATUS(status));
      }
    }
  }
  return died;
}

}  // namespace

void ParallelMap(std::size_t n, int workers, const std::function<std::string(std::size_t)>& body,
                 const std::function<bool(std::size_t, const std::string&, double)>& done,
                 Workers kind) {
  if (n == 0) return;
  const int count =
      static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::max(1, workers)), n));
  if (kind == Workers::kThreads || count <= 1 || ThreadsOfThisProcess() != 1)
    return ParallelMapOnThreads(n, count, body, done);
  WorkerProcesses procs;
  void* page = ::mmap(nullptr, sizeof(SharedQueue), PROT_READ | PROT_WRITE,
                      MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (page == MAP_FAILED) return ParallelMapOnThreads(n, count, body, done);
  procs.queue_ = new (page) SharedQueue();
  // Nothing buffered may be written twice: a worker leaves by _exit, but flush anyway.
  std::fflush(nullptr);
  if (!StartWorkers(procs, count, n, body)) return ParallelMapOnThreads(n, count, body, done);
  Collected st;
  CollectAnswers(procs, st, done);
  const std::string died = ReapWorkers(procs);
  const std::string& failure = st.failure;
  const bool stopping = st.stopping;
  const std::size_t answered = st.answered;
  if (!failure.empty()) throw std::runtime_error(failure);
  if (!stopping && answered != n) {
    throw std::runtime_error((died.empty() ? std::string("the worker processes stopped") : died) +
                             " with " + std::to_string(n - answered) + " of " + std::to_string(n) +
                             " trials unanswered");
  }
}

std::vector<compare::BoundaryPoint> BisectBoundary(
    const compare::OutcomeMap& m, int steps, int workers,
    const std::function<bool(std::size_t, std::size_t, double)>& succeeds) {
  std::vector<compare::BoundaryPoint> pts = compare::OutcomeBoundary(m);
  ParallelMap(
      pts.size(), workers,
      [&](std::size_t l) {
        if (pts[l].kind != "crossing") return std::string();
        const auto above = std::lower_bound(m.wing_deg.begin(), m.wing_deg.end(), pts[l].wing_deg);
        const double half_step = above != m.wing_deg.end() ? *above - pts[l].wing_deg : 0.0;
        double lo = pts[l].wing_deg - half_step,
               hi = pts[l].wing_deg + half_step;  // fails at lo, succeeds at hi
        const std::size_t w_lo = static_cast<std::size_t>(
            std::lower_bound(m.wing_deg.begin(), m.wing_deg.end(), lo) - m.wing_deg.begin());
        for (int s = 0; s < steps; ++s) {
          const double mid = 0.5 * (lo + hi);
          (succeeds(l, w_lo, mid) ? hi : lo) = mid;
        }
        return ExactDouble(0.5 * (lo + hi));
      },
      [&](std::size_t l, const std::string& wing_deg, double) {
        if (!wing_deg.empty()) pts[l].wing_deg = ReadExactDouble(wing_deg);
        return true;
      });
  return pts;
}

std::string ExactDouble(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", x);
  return buf;
}

double ReadExactDouble(const std::string& text) { return std::strtod(text.c_str(), nullptr); }

Progress::Progress(const std::string& start_line, std::map<std::string, std::size_t> totals,
                   int threads, bool enabled, double log_interval_s)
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
    left += static_cast<double>(n - std::min(n, d)) *
            (d ? cost_[k] / static_cast<double>(d) : mean_all);
  }
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta = left / threads_;
  if (tty_ && !last) {
    std::fprintf(stderr, "\r%zu/%zu trials, %.0f s elapsed, about %.0f s left   ", done, total,
                 elapsed, eta);
  } else if (last) {
    std::fprintf(stderr, "%s%zu/%zu trials in %.1f s\n", tty_ ? "\r" : "", done, total, elapsed);
  } else {
    std::fprintf(stderr, "progress: %zu/%zu trials, %.0f s elapsed, about %.0f s left\n", done,
                 total, elapsed, eta);
  }
}

}  // namespace selfright::app

// Every field of a trial result, for the answer of a worker process (RunSweep). MessagePack keeps
// each double's bits (NaN, infinities and -0 included), so a result read back equals the one
// computed; a field left out here would come back at its default and break
// Sweep.BulletResultsAreIdenticalInWorkerProcesses.
namespace selfright::model {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(EnergyBudget, W_wing, W_leg, W_start, W_rotation, W_stop,
                                   W_leg_before, E_collision, E_cum, E_barrier, E_barrier_left,
                                   E_barrier_right, margin, E0, E_spring, E_min, theta_L_end,
                                   first_stroke, window_start, window_end, complete)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(EventRecord, t, step, kind, tip, dE, contact_work, motor_work,
                                   modes_before, modes_after)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Ledger, E_initial, E_final, wing_motor_work, leg_motor_work,
                                   friction_work, impact_work, residual)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(AnchorDiagnostics, max_tracking_error_wing,
                                   max_tracking_error_wing_left, max_tracking_error_wing_right,
                                   max_tracking_error_leg, max_penetration, max_out_of_plane,
                                   contact_onsets, liftoffs, wing_tip_liftoffs_before_wing_stop,
                                   wing_motor_work, leg_motor_work, contact_onset_loss, ramp,
                                   max_step_residual, ground_work_peak, ground_work_rise,
                                   friction_work_rise, contact_store, solver_fallbacks,
                                   solver_unsettled, solver_jams, solver_bracketed, impact_steps,
                                   present)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(AttemptRecord, phase, t_start, outcome, E_cum, margin)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(TrialResult, engine, outcome, reason, side, t_success,
                                   success_stroke, predicted_success, budget, ledger, events,
                                   counts, anchor, t_end, steps, attempts, success_attempt)
}  // namespace selfright::model

namespace selfright::app {

std::vector<model::TrialResult> RunSweep(const experiment::ExperimentSpec& spec,
                                         model::Engine engine, const SweepOptions& opt) {
  const std::size_t n = model::CellCount(spec.grid);
  std::vector<model::TrialResult> results(n);
  std::size_t done = 0;
  const int threads = ResolveThreads(opt.threads);
  const bool show = opt.progress && ::isatty(STDERR_FILENO);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t here = ::getpid();
  // Every trial is a pure function of its cell, so the order in which cells finish cannot change
  // any result. A trial run in this process is stored at once; one from a worker process comes
  // back encoded (never empty).
  ParallelMap(
      n, threads,
      [&](std::size_t c) {
        const model::TrialPoint p = model::CellPoint(spec.grid, c);
        const experiment::ExperimentSpec e = experiment::SpecForCell(spec, c);
        model::TrialResult r = RunEngineTrial(engine, e, p);
        if (::getpid() == here) {
          results[c] = std::move(r);
          return std::string();
        }
        const std::vector<std::uint8_t> bytes = nlohmann::json::to_msgpack(nlohmann::json(r));
        return std::string(bytes.begin(), bytes.end());
      },
      [&](std::size_t c, const std::string& answer, double) {
        if (!answer.empty())
          results[c] = nlohmann::json::from_msgpack(answer).get<model::TrialResult>();
        const std::size_t d = ++done;
        if (show && (d % 16 == 0 || d == n)) {
          const double el =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          const double rate = static_cast<double>(d) / std::max(el, 1e-9);
          std::fprintf(stderr, "\r%s: %zu/%zu cells, %.1f cells/s, %.0f s left   ",
                       model::EngineName(engine), d, n, rate, static_cast<double>(n - d) / rate);
          if (d == n) std::fprintf(stderr, "\n");
        }
        return true;
      },
      RegistryEntry(engine).workers);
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
  nlohmann::json libraries{
      {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                    "." + std::to_string(EIGEN_MINOR_VERSION)},
      {"tomlplusplus", experiment::TomlppVersion()},
      {"boost", std::to_string(BOOST_VERSION / 100000) + "." +
                    std::to_string(BOOST_VERSION / 100 % 1000) + "." +
                    std::to_string(BOOST_VERSION % 100)},
      {"cli11", CLI11_VERSION},
      {"librsvg_cairo", compare::RenderLibraryVersions()},
      {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                            std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                            std::to_string(NLOHMANN_JSON_VERSION_PATCH)}};
  for (const EngineEntry& e : EngineRegistry()) {
    if (const std::string v = e.library_version(); !v.empty()) libraries[e.info->name] = v;
  }
  return {
      {"version", kVersion},
      {"git_commit", kGitCommit},
      {"tree_modified", commit.size() > dirty.size() &&
                            commit.compare(commit.size() - dirty.size(), dirty.size(), dirty) == 0},
      {"compiler", kCompiler},
      {"build_type", kBuildType},
      {"machine", HostInfo()},
      {"libraries", libraries}};
}

}  // namespace selfright::app
