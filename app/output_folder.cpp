// The results folder a run writes: its name, its lock, and what it refuses.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <tuple>

#include "cluster.h"
#include "compare/render.h"
#include "compare/report.h"
#include "compare/report_html.h"
#include "compare/results.h"
#include "engine_registry.h"
#include "experiment/config.h"
#include "explain_stage.h"
#include "model/errors.h"
#include "model/grid.h"
#include "run_job.h"
#include "run_parts.h"
#include "sweep.h"
#include "variants.h"

namespace selfright::app {

namespace fs = std::filesystem;

std::string OutFolder(const std::string& out, const experiment::ExperimentSpec& spec,
                      const std::string& started_utc, const std::string& suffix) {
  if (!out.empty()) return out;
  std::string stamp = started_utc;
  stamp.erase(
      std::remove_if(stamp.begin(), stamp.end(), [](char c) { return c == ':' || c == '-'; }),
      stamp.end());
  return "results/" + spec.name + "-" + stamp + suffix;
}

namespace {

/// A name this process or an earlier one wrote while making a file (WriteFileAtomic's
/// NAME.tmp-PID), or the folder lock: neither is a user's file.
bool IsOurScratch(const fs::path& p) {
  const std::string name = p.filename().string();
  if (name == OutputFolder::kLockName) return true;
  const std::size_t at = name.rfind(".tmp-");
  return at != std::string::npos && at + 5 < name.size() &&
         name.find_first_not_of("0123456789", at + 5) == std::string::npos;
}

}  // namespace

std::runtime_error FolderEnvironmentError(const fs::path& p, const std::string& what, int err) {
  return std::runtime_error(what + " " + p.string() + ": " + std::strerror(err));
}

OutputFolder::OutputFolder(const std::string& dir, Use use) : dir_(dir) {
  if (dir.empty()) {
    throw FolderError(
        dir, "is empty (allowed: a folder path; leave --out out for results/NAME-UTCSTAMP)");
  }
  std::error_code ec;
  const fs::file_status st = fs::status(dir_, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    throw FolderError(dir, "is a file, not a folder (allowed: a new folder)");
  // Nothing is created for a resume: a folder that is not there holds nothing to resume.
  if (use == Use::kResume && !fs::exists(st)) {
    throw FolderError(dir,
                      "does not exist, so there is nothing to resume (allowed: the --out "
                      "folder of an interrupted run)");
  }
  if (fs::is_directory(st)) {
    const bool finished = fs::exists(dir_ / "manifest.json"),
               interrupted = fs::exists(dir_ / "run.json");
    if (finished) throw FolderError(dir, "already holds a finished run (allowed: a new folder)");
    if (use == Use::kResume && !interrupted) {
      throw FolderError(dir, "holds no interrupted run to resume (no run.json)");
    }
    if (use != Use::kResume && interrupted) {
      throw FolderError(
          dir,
          use == Use::kRun
              ? "holds an interrupted run (allowed: --resume with the same config, or a new folder)"
              : "holds an interrupted run (allowed: a new folder)");
    }
    if (use != Use::kResume) {
      // A user's own files are never overwritten: only an empty folder (or our scratch) is new.
      for (const auto& entry : fs::directory_iterator(dir_, ec)) {
        if (IsOurScratch(entry.path())) continue;
        throw FolderError(dir, "holds files that are not a selfright run (" +
                                   entry.path().filename().string() +
                                   "; allowed: a new or empty folder)");
      }
    }
  }
  fs::create_directories(dir_, ec);
  if (ec) throw FolderEnvironmentError(dir_, "cannot create the results folder", ec.value());
  // One writer per folder: an advisory lock held until this object goes (the process's exit
  // releases it too, so a killed run never leaves the folder locked).
  const fs::path lock = dir_ / kLockName;
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw FolderEnvironmentError(lock, "cannot create the folder lock", errno);
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK) {
      throw std::runtime_error(dir_.string() +
                               " is being written by another selfright process (it holds " +
                               lock.string() + "); wait for it to finish or choose another --out");
    }
    throw FolderEnvironmentError(lock, "cannot lock", err);
  }
  // Scratch files of an earlier, interrupted process: the lock says no one else writes here.
  for (const fs::path& sub : {dir_, dir_ / "figures"}) {
    for (const auto& entry : fs::directory_iterator(sub, ec)) {
      if (entry.path().filename() != kLockName && IsOurScratch(entry.path()))
        fs::remove(entry.path(), ec);
    }
  }
}

OutputFolder::~OutputFolder() {
  if (fd_ < 0) return;
  std::error_code ec;
  fs::remove(dir_ / kLockName, ec);
  ::close(fd_);
}

}  // namespace selfright::app
