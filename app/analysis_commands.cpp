// Folder-to-folder agreement.
#include "analysis_commands.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "compare/agreement.h"
#include "compare/format.h"
#include "compare/report.h"
#include "compare/results.h"
#include "experiment/config.h"
#include "model/engines.h"
#include "model/errors.h"
#include "model/grid.h"
#include "sweep.h"

namespace selfright::app {

namespace fs = std::filesystem;

namespace {

using compare::Fmt;

std::vector<compare::ResultRow> LoadRows(const std::string& dir, const char* flag) {
  const fs::path p = fs::path(dir) / "results.csv";
  std::ifstream in(p, std::ios::binary);
  if (!in || !fs::exists(fs::path(dir) / "manifest.json")) {
    throw model::InputError({model::InputProblem{
        "<command line>", 0, 0, flag, dir,
        "is not a finished results folder (needs results.csv and manifest.json)"}});
  }
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return compare::ParseResultsCsv(ss.str());
  } catch (const std::runtime_error& e) {
    throw model::InputError({model::InputProblem{p.string(), 0, 0, "", "", e.what()}});
  }
}

nlohmann::json AgreementJson(double phase, const compare::Agreement& g) {
  nlohmann::json offs = nlohmann::json::array();
  for (double o : g.boundary_offset_deg)
    offs.push_back(std::isnan(o) ? nlohmann::json(nullptr) : nlohmann::json(o));
  return {{"phase", phase},
          {"cells", g.cells},
          {"agree", g.both_succeed + g.both_fail},
          {"agreement",
           std::isnan(g.agreement) ? nlohmann::json(nullptr) : nlohmann::json(g.agreement)},
          {"kappa", std::isnan(g.kappa) ? nlohmann::json(nullptr) : nlohmann::json(g.kappa)},
          {"a_only", g.a_only},
          {"b_only", g.b_only},
          {"boundary_offset_deg", offs},
          {"mean_abs_boundary_offset_deg", std::isnan(g.mean_abs_offset_deg)
                                               ? nlohmann::json(nullptr)
                                               : nlohmann::json(g.mean_abs_offset_deg)}};
}

}  // namespace

namespace {

/// A side's boundary the way the run's own report draws it: the margin's zero contour for the
/// Eq. 22 prediction, the outcome boundary otherwise.
std::vector<compare::BoundaryPoint> BoundaryOf(const compare::OutcomeMap& m,
                                               const std::string& attempt) {
  return attempt == model::kPredictionAttempt ? compare::MarginBoundary(m)
                                              : compare::OutcomeBoundary(m);
}

bool PhaseWanted(const std::vector<double>& phases, double phase) {
  return phases.empty() || std::any_of(phases.begin(), phases.end(), [&](double p) {
           return std::abs(p - phase) <= compare::kAxisMatchDeg;
         });
}

std::string MapName(const compare::MapKey& k) {
  return "phase " + model::FormatDouble(k.second) + (k.first.empty() ? "" : " (" + k.first + ")");
}

nlohmann::json ShiftRowsJson(const std::vector<compare::BoundaryShiftRow>& shifts) {
  const auto num = [](double x) {
    return std::isnan(x) ? nlohmann::json(nullptr) : nlohmann::json(x);
  };
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : shifts) {
    rows.push_back({{"leg_amplitude_deg", r.leg_deg},
                    {"a_boundary_deg", num(r.a.wing_deg)},
                    {"a_boundary", r.a.kind},
                    {"b_boundary_deg", num(r.b.wing_deg)},
                    {"b_boundary", r.b.kind},
                    {"shift_deg", num(r.shift_deg)},
                    {"gained", r.gained},
                    {"lost", r.lost}});
  }
  return rows;
}

}  // namespace

std::string CompareAttemptOfB(const CompareOptions& opt) {
  return !opt.attempt_b.empty()                     ? opt.attempt_b
         : opt.attempt == model::kPredictionAttempt ? std::string(model::kSingleStrokeAttempt)
                                                    : opt.attempt;
}

namespace {

/// A's maps kept by --phase (each value must be a phase of A's maps).
void FilterPhases(const std::vector<double>& phases,
                  std::map<compare::MapKey, compare::OutcomeMap>& am) {
  for (double p : phases) {
    if (std::none_of(am.begin(), am.end(), [&](const auto& kv) {
          return std::abs(kv.first.second - p) <= compare::kAxisMatchDeg;
        })) {
      std::string have;
      for (const auto& [k, m] : am)
        have += (have.empty() ? "" : ", ") + model::FormatDouble(k.second);
      throw model::InputError(
          {model::InputProblem{"<command line>", 0, 0, "--phase", model::FormatDouble(p),
                               "not a phase of DIR_A (allowed: " + have + ")"}});
    }
  }
  for (auto it = am.begin(); it != am.end();) {
    it = PhaseWanted(phases, it->first.second) ? std::next(it) : am.erase(it);
  }
}

/// One map both folders have, on the cells both grids have: its line and shift table (appended
/// to `table`), its agreement.json entry, and a note when the grids differ (appended to
/// `notes`). False when the grids share no cell.
bool CompareMap(const CompareOptions& opt, const std::string& att_b, const compare::MapKey& where,
                const compare::OutcomeMap& a_full, const compare::OutcomeMap& b_full,
                std::string& notes, std::ostringstream& table, nlohmann::json& maps) {
  const auto wing = compare::SharedValues(a_full.wing_deg, b_full.wing_deg);
  const auto leg = compare::SharedValues(a_full.leg_deg, b_full.leg_deg);
  const std::size_t a_cells = a_full.wing_deg.size() * a_full.leg_deg.size(),
                    b_cells = b_full.wing_deg.size() * b_full.leg_deg.size(),
                    shared = wing.size() * leg.size();
  if (shared == 0) {
    notes += MapName(where) + ": the grids share no cell, not compared\n";
    return false;
  }
  if (shared != a_cells || shared != b_cells) {
    notes += MapName(where) + ": compared on the " + std::to_string(shared) +
             " cells both grids have (A " + std::to_string(a_cells) + ", B " +
             std::to_string(b_cells) + "): wing " + model::FormatDouble(wing.front()) + " to " +
             model::FormatDouble(wing.back()) + " deg (" + std::to_string(wing.size()) +
             " values), leg " + model::FormatDouble(leg.front()) + " to " +
             model::FormatDouble(leg.back()) + " deg (" + std::to_string(leg.size()) + " values)\n";
  }
  const compare::OutcomeMap a = compare::OnGrid(a_full, wing, leg),
                            b = compare::OnGrid(b_full, wing, leg);
  const compare::Agreement g =
      compare::Compare(a, b, BoundaryOf(a, opt.attempt), BoundaryOf(b, att_b));
  char line[256];
  std::snprintf(line, sizeof line, "%-8g %6zu %10s %7s %6zu %6zu %12s %s\n", where.second, g.cells,
                Fmt(g.agreement, 3).c_str(), Fmt(g.kappa, 3).c_str(), g.a_only, g.b_only,
                Fmt(g.mean_abs_offset_deg, 2).c_str(), where.first.c_str());
  table << line;
  // The signed boundary shift per leg amplitude, B against A.
  const auto shifts = compare::BoundaryShifts(a, b, opt.attempt == model::kPredictionAttempt,
                                              att_b == model::kPredictionAttempt);
  table << compare::BoundaryShiftTable(shifts, opt.dir_a, opt.dir_b);
  nlohmann::json j = AgreementJson(where.second, g);
  j["setting"] = where.first;
  j["a_cells"] = a_cells;
  j["b_cells"] = b_cells;
  j["rows"] = ShiftRowsJson(shifts);
  maps.push_back(j);
  return true;
}

}  // namespace

CompareResult CompareFolders(const CompareOptions& opt) {
  for (const auto& [flag, v] : {std::pair<const char*, std::string>{"--engine-a", opt.engine_a},
                                {"--engine-b", opt.engine_b}}) {
    if (!model::FindEngine(v)) {
      throw model::InputError(
          {model::InputProblem{"<command line>", 0, 0, flag, v,
                               "unknown engine (allowed: " + model::EngineNames() + ")"}});
    }
  }
  for (const auto& [flag, v] : {std::pair<const char*, std::string>{"--attempt", opt.attempt},
                                {"--attempt-b", CompareAttemptOfB(opt)}}) {
    if (v != model::kWholeAttempt && v != model::kSingleStrokeAttempt &&
        v != model::kPredictionAttempt) {
      throw model::InputError({model::InputProblem{
          "<command line>", 0, 0, flag, v,
          std::string("unknown attempt (allowed: ") + kCompareAttempts + ")"}});
    }
  }
  const auto a_rows = LoadRows(opt.dir_a, "DIR_A"), b_rows = LoadRows(opt.dir_b, "DIR_B");
  const std::string att_b = CompareAttemptOfB(opt);
  auto am = compare::MapsOf(a_rows, opt.engine_a, opt.attempt);
  const auto bm = compare::MapsOf(b_rows, opt.engine_b, att_b);
  if (am.empty() || bm.empty()) {
    throw model::InputError({model::InputProblem{
        "<command line>", 0, 0, am.empty() ? "--engine-a" : "--engine-b",
        am.empty() ? opt.engine_a + "/" + opt.attempt : opt.engine_b + "/" + att_b,
        "no rows of that engine and attempt in the folder"}});
  }
  FilterPhases(opt.phases, am);
  // Maps of A that B lacks, and the other way, are named and left out; shared maps are compared
  // on the cells both grids have. Everything is written once nothing can fail any more.
  std::string notes, only_a, only_b;
  for (const auto& [k, m] : am) {
    if (!bm.count(k)) only_a += (only_a.empty() ? "" : ", ") + MapName(k);
  }
  for (const auto& [k, m] : bm) {
    if (!am.count(k) && PhaseWanted(opt.phases, k.second))
      only_b += (only_b.empty() ? "" : ", ") + MapName(k);
  }
  if (!only_a.empty()) notes += "only in A, not compared: " + only_a + "\n";
  if (!only_b.empty()) notes += "only in B, not compared: " + only_b + "\n";
  nlohmann::json maps = nlohmann::json::array();
  std::ostringstream table;
  std::size_t compared = 0;
  for (const auto& [where, a_full] : am) {
    const auto it = bm.find(where);
    if (it != bm.end() && CompareMap(opt, att_b, where, a_full, it->second, notes, table, maps))
      ++compared;
  }
  if (compared == 0) {
    throw model::InputError({model::InputProblem{
        "<command line>", 0, 0, "DIR_B", opt.dir_b,
        "shares no map and cell with DIR_A" +
            (notes.empty() ? std::string() : " (" + notes.substr(0, notes.size() - 1) + ")")}});
  }
  CompareResult result;
  result.json = {{"a", {{"dir", opt.dir_a}, {"engine", opt.engine_a}, {"attempt", opt.attempt}}},
                 {"b", {{"dir", opt.dir_b}, {"engine", opt.engine_b}, {"attempt", att_b}}},
                 {"not_compared", notes},
                 {"maps", maps}};
  char head[512];
  std::snprintf(head, sizeof head, "A = %s %s (%s), B = %s %s (%s)\n", opt.engine_a.c_str(),
                opt.attempt.c_str(), opt.dir_a.c_str(), opt.engine_b.c_str(), att_b.c_str(),
                opt.dir_b.c_str());
  char columns[128];
  std::snprintf(columns, sizeof columns, "%-8s %6s %10s %7s %6s %6s %12s\n", "phase", "cells",
                "agreement", "kappa", "A_only", "B_only", "offset_deg");
  result.text = head + notes + columns + table.str();
  return result;
}

int CmdCompare(const CompareOptions& opt) {
  const CompareResult r = CompareFolders(opt);
  if (!opt.out.empty()) {
    compare::CreateFolder(opt.out);
    compare::WriteFileAtomic((fs::path(opt.out) / "agreement.json").string(),
                             r.json.dump(2) + "\n");
  }
  std::fputs(r.text.c_str(), stdout);
  return 0;
}

}  // namespace selfright::app
