// The MPI layer of `selfright run`: rank 0 hands cells out one at a time to ranks 1..P-1 and
// writes the one results folder; without MPI (or when not started by mpirun) a world of one.
// Everything MPI lives behind this header (cluster_mpi.cpp, or cluster_serial.cpp when the
// SELFRIGHT_MPI option is off), so the run logic has no #ifdef.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace selfright::app::cluster {

struct World {
  int rank = 0;
  int size = 1;
};

/// True when this binary was built with SELFRIGHT_MPI.
bool Built();
/// Starts MPI when built with it and launched by mpirun (OMPI_COMM_WORLD_SIZE, PMI_SIZE or
/// PMIX_RANK in the environment); otherwise a world of one that never touches MPI.
World Start(int* argc, char*** argv);
/// The world Start made.
const World& Current();
/// Ends MPI (after releasing workers still waiting); no-op in a world of one.
void Finish();

/// Called exactly once per rank: rank 0 gives the effective config text ("" = nothing to do),
/// the other ranks get it back.
std::string ShareConfig(const std::string& text);

/// A cell of a sweep: (cell index, sweep index).
using Job = std::pair<std::size_t, std::size_t>;

/// Rank 0: hands `jobs` out dynamically (the next job to whichever worker answers first) and
/// calls `record(job index, row)` on rank 0 for each answer; returns when every worker is
/// stopped. Requires ShareConfig first and a world of two or more.
void HandOut(const std::vector<Job>& jobs,
             const std::function<void(std::size_t, const std::string&)>& record);

/// Ranks > 0: answers each job with `run(job)` until rank 0 says stop.
void Serve(const std::function<std::string(const Job&)>& run);

}  // namespace selfright::app::cluster
