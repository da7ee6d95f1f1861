// Shards of a run (`--shard K/N`) and `selfright merge` of their folders into one whose tables
// equal a single-machine run's.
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

Shard ParseShard(const std::string& text) {
  const auto bad = [&](const std::string& why) {
    return model::InputError({model::InputProblem{"<command line>", 0, 0, "--shard", text, why}});
  };
  const std::size_t slash = text.find('/');
  const std::string k = text.substr(0, slash),
                    n = slash == std::string::npos ? "" : text.substr(slash + 1);
  const std::string max = std::to_string(kMaxShards);
  const auto digits = [&](const std::string& s) {
    return !s.empty() && s.size() <= max.size() &&
           s.find_first_not_of("0123456789") == std::string::npos;
  };
  if (!digits(k) || !digits(n))
    throw bad("not K/N (allowed: K/N with 0 <= K < N, 1 <= N <= " + max + ")");
  const Shard s{std::stoul(k), std::stoul(n)};
  if (s.count < 1 || s.count > kMaxShards)
    throw bad("N outside the allowed range (allowed: 1 <= N <= " + max + ")");
  if (s.index >= s.count)
    throw bad("K outside the allowed range (allowed: 0 <= K < N = " + n + ")");
  return s;
}

namespace {

model::InputError ShardError(const std::string& dir, const std::string& why) {
  return model::InputError({model::InputProblem{"<command line>", 0, 0, "shard folder", dir, why}});
}

/// A finished shard folder and its manifest.
struct ShardFolder {
  std::string dir;
  nlohmann::json manifest;
};

std::vector<ShardFolder> ReadShardFolders(const std::vector<std::string>& shards) {
  const auto bad = ShardError;
  std::vector<ShardFolder> folders;
  for (const std::string& d : shards) {
    const fs::path m = fs::path(d) / "manifest.json";
    if (!fs::exists(m)) {
      throw bad(d, fs::exists(fs::path(d) / "run.json")
                       ? "holds an unfinished shard (finish it with run --resume)"
                       : "holds no finished shard (no manifest.json)");
    }
    auto j = nlohmann::json::parse(Slurp(m), nullptr, false);
    if (j.is_discarded() || JsonString(j, "config_hash").empty() ||
        JsonString(j, "effective_config_toml").empty()) {
      throw bad(d, "manifest.json is unreadable or lacks config_hash / effective_config_toml");
    }
    folders.push_back({d, std::move(j)});
  }
  return folders;
}

/// The config every shard ran, which must be one and the same.
experiment::ExperimentSpec ShardsConfig(const std::vector<ShardFolder>& folders) {
  const auto bad = ShardError;
  const std::string hash = JsonString(folders[0].manifest, "config_hash");
  for (const auto& f : folders) {
    if (JsonString(f.manifest, "config_hash") != hash) {
      throw bad(f.dir, "was run with another config (config_hash " +
                           JsonString(f.manifest, "config_hash") + ", " + folders[0].dir + " has " +
                           hash + "); every shard must come from the same config");
    }
  }
  const experiment::ExperimentSpec spec = experiment::LoadConfigText(
      JsonString(folders[0].manifest, "effective_config_toml"), folders[0].dir + "/manifest.json");
  if (experiment::ConfigHash(spec) != hash) {
    throw bad(folders[0].dir,
              "manifest's effective config does not give its config_hash back (built by another "
              "selfright version?)");
  }
  return spec;
}

/// Every shard's rows by key, with the rows outside the grid and the duplicates as problems.
std::map<RowKey, std::pair<std::string, std::size_t>> ShardRows(
    const experiment::ExperimentSpec& spec, const std::vector<Sweep>& sweeps,
    const std::vector<ShardFolder>& folders, std::vector<model::InputProblem>& problems) {
  const auto bad = ShardError;
  const std::size_t n = model::CellCount(spec.grid);
  std::map<RowKey, std::pair<std::string, std::size_t>> rows;  // row, folder index
  std::map<std::pair<std::size_t, std::size_t>, std::set<std::size_t>>
      duplicates;                                        // (first, second folder) -> cells
  std::map<std::size_t, std::set<std::size_t>> foreign;  // folder -> cells not in the grid
  for (std::size_t i = 0; i < folders.size(); ++i) {
    const fs::path table = fs::path(folders[i].dir) / "results.csv";
    if (!fs::exists(table)) throw bad(folders[i].dir, "has no results.csv");
    const std::vector<std::string> lines = CompleteLines(Slurp(table));
    if (lines.empty() || lines[0] != compare::ResultsCsvHeader(SweptKeys(spec))) {
      throw bad(folders[i].dir, "results.csv does not start with this selfright's header");
    }
    for (std::size_t l = 1; l < lines.size(); ++l) {
      const auto key = KeyOfRow(lines[l]);
      if (!key)
        throw bad(folders[i].dir, "results.csv line " + std::to_string(l + 1) + " is damaged");
      const std::size_t cell = std::get<0>(*key);
      const bool known = cell < n && std::any_of(sweeps.begin(), sweeps.end(), [&](const Sweep& s) {
                           return KeyOf(cell, s) == *key;
                         });
      if (!known) {
        foreign[i].insert(cell);
        continue;
      }
      const auto [it, fresh] = rows.emplace(*key, std::make_pair(lines[l], i));
      if (!fresh) duplicates[{it->second.second, i}].insert(cell);
    }
  }
  for (const auto& [i, cells] : foreign) {
    problems.push_back({"<command line>", 0, 0, "shard folder", folders[i].dir,
                        "rows outside this config's grid or sweeps: cells " +
                            CellList(std::vector<std::size_t>(cells.begin(), cells.end()))});
  }
  for (const auto& [pair, cells] : duplicates) {
    problems.push_back({"<command line>", 0, 0, "shard folder", folders[pair.second].dir,
                        "duplicates cells already in " + folders[pair.first].dir + ": " +
                            CellList(std::vector<std::size_t>(cells.begin(), cells.end()))});
  }
  return rows;
}

}  // namespace

int MergeJob(const MergeOptions& opt) {
  const std::string started = compare::UtcNow();
  if (opt.shards.empty()) {
    throw ShardError("(none)",
                     "no shard folders given (allowed: one or more finished shard folders)");
  }
  const std::vector<ShardFolder> folders = ReadShardFolders(opt.shards);
  const experiment::ExperimentSpec spec = ShardsConfig(folders);
  const std::vector<Sweep> sweeps = SweepsOf(spec);
  const std::size_t n = model::CellCount(spec.grid);
  std::vector<model::InputProblem> problems;
  const auto rows = ShardRows(spec, sweeps, folders, problems);
  std::vector<std::size_t> missing;
  for (std::size_t c = 0; c < n; ++c) {
    for (const Sweep& s : sweeps) {
      if (!rows.count(KeyOf(c, s))) {
        missing.push_back(c);
        break;
      }
    }
  }
  if (!missing.empty()) {
    problems.push_back({"<command line>", 0, 0, "shard folders",
                        std::to_string(folders.size()) + " given",
                        "cells missing from every shard (a shard not given or not finished?): " +
                            CellList(missing) + " of " + std::to_string(n)});
  }
  if (!problems.empty()) throw model::InputError(problems);

  const fs::path dir(opt.out);
  const OutputFolder folder(opt.out, OutputFolder::Use::kNew);
  std::string csv = compare::ResultsCsvHeader(SweptKeys(spec));
  for (std::size_t c = 0; c < n; ++c) {
    for (const Sweep& s : sweeps) csv += rows.at(KeyOf(c, s)).first;
  }
  nlohmann::json from = nlohmann::json::array();
  for (const auto& f : folders) {
    from.push_back(
        {{"folder", f.dir},
         {"shard", f.manifest.contains("shard") ? f.manifest["shard"] : nlohmann::json()},
         {"git_commit", JsonString(f.manifest, "git_commit")},
         {"started_utc", JsonString(f.manifest, "started_utc")},
         {"finished_utc", JsonString(f.manifest, "finished_utc")}});
  }
  std::vector<std::string> overrides;
  if (folders[0].manifest.contains("overrides") && folders[0].manifest["overrides"].is_array()) {
    for (const auto& o : folders[0].manifest["overrides"]) {
      if (o.is_string()) overrides.push_back(o.get<std::string>());
    }
  }
  compare::WriteFileAtomic((dir / "results.csv").string(), csv);
  std::string().swap(csv);
  return FinishRun(spec, dir, opt.refine, ResolveThreads(opt.threads), started,
                   {{"merged_from", from}},
                   ReportHeader(spec, JsonString(folders[0].manifest, "config"), overrides));
}

}  // namespace selfright::app
