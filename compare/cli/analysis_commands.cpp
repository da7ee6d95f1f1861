// Folder-to-folder agreement.
#include "analysis_commands.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "compare/agreement.h"
#include "compare/format.h"
#include "compare/report.h"
#include "compare/results.h"
#include "experiment/config.h"
#include "model/errors.h"
#include "model/grid.h"
#include "sweep.h"

namespace selfright::cli {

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

int CmdCompare(const CompareOptions& opt) {
  const auto a_rows = LoadRows(opt.dir_a, "DIR_A"), b_rows = LoadRows(opt.dir_b, "DIR_B");
  const std::string att_b = !opt.attempt_b.empty()        ? opt.attempt_b
                            : opt.attempt == "prediction" ? "single_stroke"
                                                          : opt.attempt;
  const auto am = compare::MapsOf(a_rows, opt.engine_a, opt.attempt),
             bm = compare::MapsOf(b_rows, opt.engine_b, att_b);
  if (am.empty() || bm.empty()) {
    throw model::InputError({model::InputProblem{
        "<command line>", 0, 0, am.empty() ? "--engine-a" : "--engine-b",
        am.empty() ? opt.engine_a + "/" + opt.attempt : opt.engine_b + "/" + att_b,
        "no rows of that engine and attempt in the folder"}});
  }
  nlohmann::json maps = nlohmann::json::array();
  std::printf("A = %s %s (%s), B = %s %s (%s)\n%-8s %6s %10s %7s %6s %6s %12s\n",
              opt.engine_a.c_str(), opt.attempt.c_str(), opt.dir_a.c_str(), opt.engine_b.c_str(),
              att_b.c_str(), opt.dir_b.c_str(), "phase", "cells", "agreement", "kappa", "A_only",
              "B_only", "offset_deg");
  for (const auto& [where, a] : am) {
    const double phase = where.second;
    auto it = bm.find(where);
    if (it == bm.end() || it->second.wing_deg != a.wing_deg || it->second.leg_deg != a.leg_deg) {
      throw model::InputError({model::InputProblem{
          "<command line>", 0, 0, "DIR_B", opt.dir_b,
          "its grid differs from DIR_A's at phase " + model::FormatDouble(phase)}});
    }
    const bool a_margin = opt.attempt == "prediction";
    const auto ab = a_margin ? compare::MarginBoundary(a) : compare::OutcomeBoundary(a);
    const compare::Agreement g =
        compare::Compare(a, it->second, ab, compare::OutcomeBoundary(it->second));
    std::printf("%-8g %6zu %10s %7s %6zu %6zu %12s %s\n", phase, g.cells,
                Fmt(g.agreement, 3).c_str(), Fmt(g.kappa, 3).c_str(), g.a_only, g.b_only,
                Fmt(g.mean_abs_offset_deg, 2).c_str(), where.first.c_str());
    // The signed boundary shift per leg amplitude, B against A.
    const auto shifts = compare::BoundaryShifts(a, it->second, a_margin, false);
    std::printf("%s", compare::BoundaryShiftTable(shifts, opt.dir_a, opt.dir_b).c_str());
    nlohmann::json j = AgreementJson(phase, g);
    j["setting"] = where.first;
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& r : shifts) {
      rows.push_back({{"leg_amplitude_deg", r.leg_deg},
                      {"a_boundary_deg", std::isnan(r.a.wing_deg) ? nlohmann::json(nullptr)
                                                                  : nlohmann::json(r.a.wing_deg)},
                      {"a_boundary", r.a.kind},
                      {"b_boundary_deg", std::isnan(r.b.wing_deg) ? nlohmann::json(nullptr)
                                                                  : nlohmann::json(r.b.wing_deg)},
                      {"b_boundary", r.b.kind},
                      {"shift_deg", std::isnan(r.shift_deg) ? nlohmann::json(nullptr)
                                                            : nlohmann::json(r.shift_deg)},
                      {"gained", r.gained},
                      {"lost", r.lost}});
    }
    j["rows"] = rows;
    maps.push_back(j);
  }
  if (!opt.out.empty()) {
    compare::CreateFolder(opt.out);
    const nlohmann::json j{
        {"a", {{"dir", opt.dir_a}, {"engine", opt.engine_a}, {"attempt", opt.attempt}}},
        {"b", {{"dir", opt.dir_b}, {"engine", opt.engine_b}, {"attempt", att_b}}},
        {"maps", maps}};
    compare::WriteFileAtomic((fs::path(opt.out) / "agreement.json").string(), j.dump(2) + "\n");
  }
  return 0;
}

}  // namespace selfright::cli
