// cluster.h over MPI (Debian's OpenMPI). Protocol, all on MPI_COMM_WORLD:
//   one MPI_Bcast of the effective config text from rank 0 (length, then bytes; 0 = stop);
//   worker -> 0: kReady (empty) or kRow (the finished row's bytes), then waits;
//   0 -> worker: kJob {cell, sweep} or kStop.
// Rank 0 polls with MPI_Iprobe and a short sleep instead of a blocking receive, so a coordinator
// sharing a core with a worker (mpirun --oversubscribe) does not spin it away.
#include <mpi.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <thread>

#include "cluster.h"

namespace selfright::app::cluster {

namespace {

enum Tag : int { kReady = 1, kRow = 2, kJob = 3, kStop = 4 };

World g_world{};
bool g_started = false;
bool g_shared = false;
std::vector<bool> g_stopped;  // rank 0: workers already told to stop

// Waiting rank 0 sleeps this long between probes: far below one trial (~10 ms), far above
// the cost of a probe.
constexpr std::chrono::microseconds kPollInterval{200};

/// Rank 0: the next message from `source` (or any worker), whole.
std::pair<MPI_Status, std::string> ReceiveFrom(int source) {
  MPI_Status st{};
  int flag = 0;
  while (true) {
    MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (flag) break;
    std::this_thread::sleep_for(kPollInterval);
  }
  int len = 0;
  MPI_Get_count(&st, MPI_CHAR, &len);
  std::string buf(static_cast<std::size_t>(len), '\0');
  MPI_Recv(buf.data(), len, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return {st, buf};
}

void SendStop(int worker) {
  std::uint64_t none[2] = {0, 0};
  MPI_Send(none, 2, MPI_UINT64_T, worker, kStop, MPI_COMM_WORLD);
  g_stopped[static_cast<std::size_t>(worker)] = true;
}

/// Rank 0: every worker not yet stopped gets its pending message drained and a stop.
void ReleaseWorkers() {
  for (int w = 1; w < g_world.size; ++w) {
    if (g_stopped[static_cast<std::size_t>(w)]) continue;
    ReceiveFrom(w);
    SendStop(w);
  }
}

}  // namespace

bool Built() { return true; }

World Start(int* argc, char*** argv) {
  const bool launched =
      std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
  if (!launched) return g_world;
  MPI_Init(argc, argv);
  g_started = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &g_world.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_world.size);
  g_stopped.assign(static_cast<std::size_t>(g_world.size), false);
  return g_world;
}

const World& Current() { return g_world; }

void Finish() {
  if (!g_started) return;
  if (!g_shared) ShareConfig("");
  if (g_world.rank == 0) ReleaseWorkers();
  MPI_Finalize();
  g_started = false;
}

std::string ShareConfig(const std::string& text) {
  if (!g_started) return text;
  if (g_shared) throw std::logic_error("cluster::ShareConfig called twice");
  g_shared = true;
  std::uint64_t len = g_world.rank == 0 ? text.size() : 0;
  MPI_Bcast(&len, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  std::string buf = g_world.rank == 0 ? text : std::string(static_cast<std::size_t>(len), '\0');
  if (len > 0) MPI_Bcast(buf.data(), static_cast<int>(len), MPI_CHAR, 0, MPI_COMM_WORLD);
  if (g_world.rank == 0 && len == 0) {
    // Nothing to hand out: the workers return from Serve's caller without asking.
    for (int w = 1; w < g_world.size; ++w) g_stopped[static_cast<std::size_t>(w)] = true;
  }
  return buf;
}

void HandOut(const std::vector<Job>& jobs,
             const std::function<void(std::size_t, const std::string&)>& record) {
  if (!g_started || g_world.rank != 0 || g_world.size < 2 || !g_shared) {
    throw std::logic_error("cluster::HandOut: rank 0 of two or more, after ShareConfig");
  }
  std::vector<std::size_t> holding(static_cast<std::size_t>(g_world.size), 0);
  std::size_t next = 0;
  int active = g_world.size - 1;
  while (active > 0) {
    const auto [st, text] = ReceiveFrom(MPI_ANY_SOURCE);
    const int w = st.MPI_SOURCE;
    if (st.MPI_TAG == kRow) record(holding[static_cast<std::size_t>(w)], text);
    if (next < jobs.size()) {
      std::uint64_t job[2] = {jobs[next].first, jobs[next].second};
      MPI_Send(job, 2, MPI_UINT64_T, w, kJob, MPI_COMM_WORLD);
      holding[static_cast<std::size_t>(w)] = next++;
    } else {
      SendStop(w);
      --active;
    }
  }
}

void Serve(const std::function<std::string(const Job&)>& run) {
  MPI_Send(nullptr, 0, MPI_CHAR, 0, kReady, MPI_COMM_WORLD);
  while (true) {
    std::uint64_t job[2] = {0, 0};
    MPI_Status st{};
    MPI_Recv(job, 2, MPI_UINT64_T, 0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
    if (st.MPI_TAG == kStop) return;
    const std::string row =
        run({static_cast<std::size_t>(job[0]), static_cast<std::size_t>(job[1])});
    MPI_Send(row.data(), static_cast<int>(row.size()), MPI_CHAR, 0, kRow, MPI_COMM_WORLD);
  }
}

}  // namespace selfright::app::cluster
