// cluster.h without MPI: always a world of one.
#include <stdexcept>

#include "cluster.h"

namespace selfright::app::cluster {

namespace {
const World kOne{};
}

bool Built() { return false; }
World Start(int*, char***) { return kOne; }
const World& Current() { return kOne; }
void Finish() {}
std::string ShareConfig(const std::string& text) { return text; }
void HandOut(const std::vector<Job>&, const std::function<void(std::size_t, const std::string&)>&) {
  throw std::logic_error("cluster::HandOut needs an MPI build started by mpirun");
}
void Serve(const std::function<std::string(const Job&)>&) {
  throw std::logic_error("cluster::Serve needs an MPI build started by mpirun");
}

}  // namespace selfright::app::cluster
