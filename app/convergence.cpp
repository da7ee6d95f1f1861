// The anchors' numerical convergence: variant maps against the default's, boundary shifts,
// flipped cells tested for sensitivity, a verdict per map.
#include "convergence.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <tuple>

#include "compare/agreement.h"
#include "compare/format.h"
#include "compare/report.h"
#include "compare/results.h"
#include "engine_registry.h"
#include "experiment/config.h"
#include "model/errors.h"
#include "model/grid.h"
#include "sweep.h"
#include "variants.h"

namespace selfright::app {

namespace fs = std::filesystem;

namespace {

/// The config's attempts as results.csv spells them.
std::vector<std::string> AttemptNames(const experiment::ExperimentSpec& spec) {
  std::vector<std::string> names;
  for (const model::Attempt a : spec.attempts) {
    if (a != model::Attempt::kRepeated) names.emplace_back(model::Name(a));  // maps of one attempt
  }
  return names;
}

using compare::Fmt;

/// One trial to run: an anchor under a variant ("" = its default), an attempt, a cell, and an
/// optional amplitude perturbation (deg) for the sensitivity test.
struct Job {
  model::Engine engine;
  std::string variant;
  std::string attempt;
  std::size_t cell;
  double d_wing_deg = 0, d_leg_deg = 0;
};

int OutcomeCode(const model::TrialResult& r) {
  if (r.outcome == model::Outcome::kSuccess) return 1;
  if (r.outcome == model::Outcome::kFailure || r.outcome == model::Outcome::kSuccessWhileClosing)
    return 0;
  return -1;
}

model::TrialResult RunJob(const experiment::ExperimentSpec& spec, const Job& j) {
  experiment::ExperimentSpec e = experiment::SpecForCell(spec, j.cell);
  if (!j.variant.empty()) e = ApplyAnchorVariant(e, j.engine, j.variant);
  e.control.single_stroke = j.attempt == model::Name(model::Attempt::kSingleStroke);
  model::TrialPoint p = model::CellPoint(spec.grid, j.cell);
  p.wing_amplitude += model::DegToRad(j.d_wing_deg);
  p.leg_amplitude += model::DegToRad(j.d_leg_deg);
  return RunEngineTrial(j.engine, e, p);
}

/// Worst joint tracking error of a trial (rad): how far its drives gave way. A variant whose
/// drives yield simulates another robot, not a finer solve of the same one (docs/anchor.md, "A
/// drive that yields at fine steps"), so it is reported beside each variant.
double WorstTracking(const model::TrialResult& r) {
  return std::max(r.anchor.max_tracking_error_wing, r.anchor.max_tracking_error_leg);
}

/// Runs the jobs on the pool with progress; outcome codes in job order, and each job's worst
/// tracking error into `tracking` when given.
std::vector<int> RunJobs(const experiment::ExperimentSpec& spec, const std::vector<Job>& jobs,
                         int threads, bool quiet, const std::string& what,
                         std::vector<double>* tracking = nullptr) {
  std::map<std::string, std::size_t> totals;
  const auto kind = [](const Job& j) {
    return std::string(model::EngineName(j.engine)) + " " + j.variant;
  };
  for (const Job& j : jobs) ++totals[kind(j)];
  Progress progress(what + ": " + std::to_string(jobs.size()) + " trials on " +
                        std::to_string(threads) + " workers",
                    totals, threads, !quiet);
  std::vector<int> out(jobs.size(), -1);
  if (tracking) tracking->assign(jobs.size(), 0.0);
  // Each answer: the outcome code and the worst tracking error, exactly.
  ParallelMap(
      jobs.size(), threads,
      [&](std::size_t i) {
        const model::TrialResult r = RunJob(spec, jobs[i]);
        return std::to_string(OutcomeCode(r)) + " " + ExactDouble(WorstTracking(r));
      },
      [&](std::size_t i, const std::string& answer, double seconds) {
        const std::size_t space = answer.find(' ');
        out[i] = std::stoi(answer.substr(0, space));
        if (tracking) (*tracking)[i] = ReadExactDouble(answer.substr(space + 1));
        progress.Done(kind(jobs[i]), seconds);
        return true;
      });
  progress.Finish();
  return out;
}

/// Maps per (setting, phase) from outcome codes of every cell.
std::map<compare::MapKey, compare::OutcomeMap> MapsFromCodes(const experiment::ExperimentSpec& spec,
                                                             const std::vector<int>& codes) {
  std::vector<compare::ResultRow> rows;
  for (std::size_t c = 0; c < codes.size(); ++c) {
    const model::TrialPoint p = model::CellPoint(spec.grid, c);
    compare::ResultRow r;
    r.cell = c;
    r.engine = "anchor";
    r.attempt = model::Name(model::Attempt::kWhole);
    r.wing_deg = compare::EchoDeg(p.wing_amplitude);
    r.leg_deg = compare::EchoDeg(p.leg_amplitude);
    r.phase = p.phase;
    r.setting = experiment::CellSetting(spec, c);
    r.outcome = codes[c] == 1 ? "success" : codes[c] == 0 ? "failure" : "numerical_fault";
    rows.push_back(r);
  }
  return compare::MapsOf(rows, "anchor", model::kWholeAttempt);
}

/// The first cell of the grid at a map's setting and phase (where its cell indices start).
std::size_t FirstCellOf(const experiment::ExperimentSpec& spec, const compare::MapKey& where) {
  const std::size_t n = model::CellCount(spec.grid);
  for (std::size_t c = 0; c < n; ++c) {
    if (experiment::CellSetting(spec, c) == where.first &&
        model::CellPoint(spec.grid, c).phase == where.second)
      return c;
  }
  return 0;
}

/// Bisection of a map's boundary along wing amplitude at each leg amplitude: from the grid's
/// last failure and the next amplitude, halved `steps` times with fresh trials.
std::vector<compare::BoundaryPoint> RefineBoundary(const experiment::ExperimentSpec& spec,
                                                   const Job& like, const compare::OutcomeMap& m,
                                                   int steps, int threads) {
  const std::size_t nw = m.wing_deg.size();
  return BisectBoundary(m, steps, threads, [&](std::size_t l, std::size_t w_lo, double wing_deg) {
    Job j = like;
    j.cell = like.cell + l * nw + w_lo;
    j.d_wing_deg = wing_deg - m.wing_deg[w_lo];
    return OutcomeCode(RunJob(spec, j)) == 1;
  });
}

/// Mean |b - a| over the leg amplitudes where both rows cross (NaN when none).
double MeanAbsShift(const std::vector<compare::BoundaryPoint>& a,
                    const std::vector<compare::BoundaryPoint>& b) {
  double sum = 0;
  int n = 0;
  for (std::size_t l = 0; l < a.size() && l < b.size(); ++l) {
    if (a[l].kind == "crossing" && b[l].kind == "crossing") {
      sum += std::abs(b[l].wing_deg - a[l].wing_deg);
      ++n;
    }
  }
  return n ? sum / n : compare::kNaN;
}

/// A copy of `m` with the given cells (offsets from the map's first cell: leg * wings + wing) left
/// out, as an invalid trial is: boundaries are then taken from the other cells.
compare::OutcomeMap WithoutCells(compare::OutcomeMap m, const std::vector<std::size_t>& offsets) {
  const std::size_t nw = m.wing_deg.size();
  for (std::size_t o : offsets) m.outcome[o / nw][o % nw] = -1;
  return m;
}

/// One row of the convergence table: a map of `engine`'s `attempt` at `where` against another.
void PrintRow(model::Engine engine, const std::string& attempt, const compare::MapKey& where,
              const std::string& variant, const char* kind, const std::string& settings,
              const compare::Agreement& g, double refined_shift, double refined_without_sensitive,
              const std::string& verdict) {
  std::printf("%-7s %-13s %-6g %-12s %-10s %-30s %4zu/%-4zu %7s %10s %10s %10s  %s%s\n",
              model::EngineName(engine), attempt.c_str(), where.second, variant.c_str(), kind,
              settings.c_str(), g.both_succeed + g.both_fail, g.cells, Fmt(g.kappa, 3).c_str(),
              Fmt(g.mean_abs_offset_deg, 2).c_str(), Fmt(refined_shift, 2).c_str(),
              Fmt(refined_without_sensitive, 2).c_str(), verdict.c_str(),
              where.first.empty() ? "" : ("  [" + where.first + "]").c_str());
}

}  // namespace

namespace {

/// The flips of one map under one variant: counted, the sensitive ones marked.
struct MapFlips {
  std::size_t flips = 0, sensitive = 0;
  std::vector<std::size_t> sensitive_offsets;  ///< this map's sensitive flips, from its first cell
  nlohmann::json json = nlohmann::json::array();
};

/// One convergence study: every (anchor, variant, attempt) over every cell, the flipped cells
/// probed for sensitivity, then per map a row with its verdict. One method per stage.
struct ConvergenceStudy {
  ConvergenceStudy(const experiment::ExperimentSpec& spec_in, const ConvergenceOptions& opt_in);
  void RunAll();
  void FindFlips();
  void ProbeSensitivity();
  nlohmann::json EngineRows(model::Engine e);
  void VariantMap(model::Engine e, const std::string& a, const AnchorVariant& v,
                  const compare::MapKey& where, const compare::OutcomeMap& bm,
                  const std::map<compare::MapKey, compare::OutcomeMap>& var_maps,
                  std::map<compare::MapKey, std::vector<compare::BoundaryPoint>>& base_refined,
                  nlohmann::json& jvars);
  MapFlips FlipsOfMap(model::Engine e, const std::string& a, const std::string& variant,
                      std::size_t first, const compare::OutcomeMap& bm) const;
  nlohmann::json RefinementRows(model::Engine e) const;
  nlohmann::json TrackingLine(model::Engine e) const;
  void Summary() const;
  void WriteJson(const nlohmann::json& jeng) const;

  const experiment::ExperimentSpec& spec;
  const ConvergenceOptions& opt;
  std::vector<model::Engine> anchors;
  int threads = 1;
  std::size_t n = 0;
  const ConvergenceBars bars;
  std::vector<std::string> variant_names{""};
  /// (engine, variant, attempt) -> outcome codes per cell
  std::map<std::tuple<model::Engine, std::string, std::string>, std::vector<int>> by;
  /// (engine, variant) -> worst tracking error (rad) over every map
  std::map<std::pair<model::Engine, std::string>, double> worst_tracking;
  std::set<std::tuple<model::Engine, std::string, std::size_t>> flipped;  // (engine, attempt, cell)
  std::set<std::tuple<model::Engine, std::string, std::size_t, std::string>>
      flipped_under;  // ... and variant
  /// (engine, attempt, cell, variant) whose outcome changes within the probe; variant "" is the
  /// default.
  std::set<std::tuple<model::Engine, std::string, std::size_t, std::string>> sensitive;
  /// Cells with a flip that is sensitive at the default or at the variant it flips under.
  std::set<std::tuple<model::Engine, std::string, std::size_t>> sensitive_flipped;
  int rc = 0;
};

ConvergenceStudy::ConvergenceStudy(const experiment::ExperimentSpec& spec_in,
                                   const ConvergenceOptions& opt_in)
    : spec(spec_in), opt(opt_in) {
  for (model::Engine e : spec.engines) {
    if (IsAnchor(e)) anchors.push_back(e);
  }
  if (anchors.empty()) {
    throw model::InputError({model::InputProblem{"<config>", 0, 0, "engines.run", "",
                                                 "names no anchor engine (allowed: a list with " +
                                                     model::AnchorNames(", ", " and/or ") + ")"}});
  }
  threads = ResolveThreads(opt.threads);
  n = model::CellCount(spec.grid);
  for (const AnchorVariant& v : AllAnchorVariants()) variant_names.push_back(v.name);
}

void ConvergenceStudy::RunAll() {
  // Every (anchor, variant, attempt) over every cell, in one pool.
  std::vector<Job> jobs;
  for (model::Engine e : anchors) {
    for (const std::string& v : variant_names) {
      for (const std::string& a : AttemptNames(spec)) {
        for (std::size_t c = 0; c < n; ++c) jobs.push_back({e, v, a, c});
      }
    }
  }
  std::vector<double> tracking;
  const std::vector<int> codes = RunJobs(spec, jobs, threads, opt.quiet, "convergence", &tracking);
  for (std::size_t i = 0; i < jobs.size(); ++i)
    by[{jobs[i].engine, jobs[i].variant, jobs[i].attempt}].push_back(codes[i]);
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    double& w = worst_tracking[{jobs[i].engine, jobs[i].variant}];
    w = std::max(w, tracking[i]);
  }
}

void ConvergenceStudy::FindFlips() {
  // Cells that flip under a numerical variant: probe the default, and the variant that flipped,
  // at +-0.1 deg of each amplitude. A flip is sensitive when either side of it changes outcome
  // under so small a change: the boundary runs through the cell at the default's settings or at
  // the variant's (docs/compare.md).
  for (model::Engine e : anchors) {
    for (const std::string& a : AttemptNames(spec)) {
      const std::vector<int>& base = by.at({e, "", a});
      for (const AnchorVariant& v : AllAnchorVariants()) {
        if (v.kind != VariantKind::kNumerical) continue;
        const std::vector<int>& var = by.at({e, v.name, a});
        for (std::size_t c = 0; c < n; ++c) {
          if (base[c] >= 0 && var[c] >= 0 && base[c] != var[c]) {
            flipped.insert({e, a, c});
            flipped_under.insert({e, a, c, v.name});
          }
        }
      }
    }
  }
}

void ConvergenceStudy::ProbeSensitivity() {
  std::vector<Job> probes;
  const auto probe = [&](model::Engine e, const std::string& variant, const std::string& a,
                         std::size_t c) {
    const model::TrialPoint p = model::CellPoint(spec.grid, c);
    const double d = kSensitivityProbeDeg;
    for (const auto& [dw, dl] :
         std::vector<std::pair<double, double>>{{d, 0}, {-d, 0}, {0, d}, {0, -d}}) {
      if (p.leg_amplitude + model::DegToRad(dl) < 0) continue;
      probes.push_back({e, variant, a, c, dw, dl});
    }
  };
  for (const auto& [e, a, c] : flipped) probe(e, "", a, c);
  for (const auto& [e, a, c, v] : flipped_under) probe(e, v, a, c);
  const std::vector<int> probe_codes =
      probes.empty() ? std::vector<int>{}
                     : RunJobs(spec, probes, threads, opt.quiet, "sensitivity probes");
  for (std::size_t i = 0; i < probes.size(); ++i) {
    const Job& j = probes[i];
    if (probe_codes[i] >= 0 && probe_codes[i] != by.at({j.engine, j.variant, j.attempt})[j.cell]) {
      sensitive.insert({j.engine, j.attempt, j.cell, j.variant});
    }
  }
  for (const auto& [e, a, c, v] : flipped_under) {
    if (sensitive.count({e, a, c, ""}) || sensitive.count({e, a, c, v}))
      sensitive_flipped.insert({e, a, c});
  }
}

/// Per (attempt, map, variant) of one anchor: flips, agreement, shifts, verdict.
nlohmann::json ConvergenceStudy::EngineRows(model::Engine e) {
  nlohmann::json jvars = nlohmann::json::array();
  for (const std::string& a : AttemptNames(spec)) {
    const auto base_maps = MapsFromCodes(spec, by.at({e, "", a}));
    std::map<compare::MapKey, std::vector<compare::BoundaryPoint>> base_refined;
    for (const AnchorVariant& v : AllAnchorVariants()) {
      const auto var_maps = MapsFromCodes(spec, by.at({e, v.name, a}));
      for (const auto& [where, bm] : base_maps) {
        VariantMap(e, a, v, where, bm, var_maps, base_refined, jvars);
      }
    }
  }
  return jvars;
}

void ConvergenceStudy::VariantMap(
    model::Engine e, const std::string& a, const AnchorVariant& v, const compare::MapKey& where,
    const compare::OutcomeMap& bm, const std::map<compare::MapKey, compare::OutcomeMap>& var_maps,
    std::map<compare::MapKey, std::vector<compare::BoundaryPoint>>& base_refined,
    nlohmann::json& jvars) {
  const compare::OutcomeMap& vm = var_maps.at(where);
  const compare::Agreement g =
      compare::Compare(bm, vm, compare::OutcomeBoundary(bm), compare::OutcomeBoundary(vm));
  const std::size_t first = FirstCellOf(spec, where);
  double refined_shift = compare::kNaN;
  if (opt.refine > 0) {
    if (!base_refined.count(where))
      base_refined[where] = RefineBoundary(spec, Job{e, "", a, first}, bm, opt.refine, threads);
    refined_shift = MeanAbsShift(base_refined[where], RefineBoundary(spec, Job{e, v.name, a, first},
                                                                     vm, opt.refine, threads));
  }
  // Flips of this map, with the sensitive ones marked.
  const MapFlips mf = FlipsOfMap(e, a, v.name, first, bm);
  const std::size_t flips = mf.flips, flips_sensitive = mf.sensitive;
  const std::vector<std::size_t>& sensitive_offsets = mf.sensitive_offsets;
  const nlohmann::json& jflips = mf.json;
  const double allowed = (a == model::kSingleStrokeAttempt ? bars.max_flip_fraction_single_stroke
                                                           : bars.max_flip_fraction_whole) *
                         static_cast<double>(g.cells);
  // The shift bar is on boundaries measured by bisection: on grid boundaries a
  // single flip next to the boundary moves a row by a whole grid step.
  const bool shift_ok =
      opt.refine == 0 || std::isnan(refined_shift) || refined_shift <= bars.max_mean_abs_shift_deg;
  std::string verdict;
  if (v.kind == VariantKind::kPhysical) {
    verdict = "physical (not judged)";
  } else if (static_cast<double>(flips) <= allowed + 1e-9 && shift_ok) {
    // Every flip counts against the bar; the sensitive ones are reported beside it (the count
    // is part of the result, not a way around it).
    verdict = "converged";
  } else {
    verdict = "not converged";
    rc = 1;
  }
  if (flips_sensitive > 0)
    verdict += " (" + std::to_string(flips_sensitive) + " of the flips sensitive)";
  // The same bisection with this variant's sensitive flips left out of both maps: how far
  // the boundary moves on the cells that are not a coin flip by nature. Reported beside the
  // shift, not instead of it: the verdict above is on every cell.
  double shift_without_sensitive = refined_shift;
  if (opt.refine > 0 && !sensitive_offsets.empty()) {
    const compare::OutcomeMap bm_certain = WithoutCells(bm, sensitive_offsets);
    const compare::OutcomeMap vm_certain = WithoutCells(vm, sensitive_offsets);
    shift_without_sensitive = MeanAbsShift(
        RefineBoundary(spec, Job{e, "", a, first}, bm_certain, opt.refine, threads),
        RefineBoundary(spec, Job{e, v.name, a, first}, vm_certain, opt.refine, threads));
  }
  const std::string desc = DescribeAnchorVariant(spec, e, v.name);
  PrintRow(e, a, where, v.name, v.kind == VariantKind::kNumerical ? "numerical" : "physical", desc,
           g, refined_shift, shift_without_sensitive, verdict);
  jvars.push_back({{"attempt", a},
                   {"setting", where.first},
                   {"phase", where.second},
                   {"variant", v.name},
                   {"kind", v.kind == VariantKind::kNumerical ? "numerical" : "physical"},
                   {"settings", desc},
                   {"cells", g.cells},
                   {"equal", g.both_succeed + g.both_fail},
                   {"kappa", compare::JsonNum(g.kappa)},
                   {"mean_abs_boundary_shift_deg", compare::JsonNum(g.mean_abs_offset_deg)},
                   {"refined_mean_abs_boundary_shift_deg", compare::JsonNum(refined_shift)},
                   {"refined_mean_abs_boundary_shift_deg_without_sensitive_flips",
                    compare::JsonNum(shift_without_sensitive)},
                   {"flips", jflips},
                   {"sensitive_flips", flips_sensitive},
                   {"verdict", verdict}});
}

MapFlips ConvergenceStudy::FlipsOfMap(model::Engine e, const std::string& a,
                                      const std::string& variant, std::size_t first,
                                      const compare::OutcomeMap& bm) const {
  MapFlips mf;
  std::size_t& flips = mf.flips;
  std::size_t& flips_sensitive = mf.sensitive;
  std::vector<std::size_t>& sensitive_offsets = mf.sensitive_offsets;
  nlohmann::json& jflips = mf.json;
  const std::size_t per_map = bm.wing_deg.size() * bm.leg_deg.size();
  const std::vector<int>& base = by.at({e, "", a});
  const std::vector<int>& var = by.at({e, variant, a});
  for (std::size_t c = first; c < first + per_map && c < n; ++c) {
    if (base[c] < 0 || var[c] < 0 || base[c] == var[c]) continue;
    ++flips;
    const bool at_default = sensitive.count({e, a, c, ""}) > 0,
               at_variant = sensitive.count({e, a, c, variant}) > 0;
    const bool sens = at_default || at_variant;
    flips_sensitive += sens;
    if (sens) sensitive_offsets.push_back(c - first);
    const model::TrialPoint p = model::CellPoint(spec.grid, c);
    jflips.push_back({{"cell", c},
                      {"wing_amplitude_deg", compare::EchoDeg(p.wing_amplitude)},
                      {"leg_amplitude_deg", compare::EchoDeg(p.leg_amplitude)},
                      {"default", base[c] == 1 ? "success" : "failure"},
                      {"variant", var[c] == 1 ? "success" : "failure"},
                      {"sensitive", sens},
                      {"sensitive_at_default", at_default},
                      {"sensitive_at_variant", at_variant}});
  }
  return mf;
}

/// Refinement: the halved against the quartered time step, each map.
nlohmann::json ConvergenceStudy::RefinementRows(model::Engine e) const {
  // Refinement: the halved against the quartered time step, each map. Whether refining the
  // step settles a map is not the same as whether the default is converged: an anchor whose
  // dt / 2 and dt / 4 maps differ from each other as much as from the default is not
  // approaching a limit (MuJoCo's whole attempts, docs/anchor.md). Reported, not judged.
  nlohmann::json jref = nlohmann::json::array();
  for (const std::string& a : AttemptNames(spec)) {
    if (!by.count({e, "time_step/2", a}) || !by.count({e, "time_step/4", a})) continue;
    const auto half = MapsFromCodes(spec, by.at({e, "time_step/2", a}));
    const auto quarter = MapsFromCodes(spec, by.at({e, "time_step/4", a}));
    for (const auto& [where, hm] : half) {
      const compare::OutcomeMap& qm = quarter.at(where);
      const compare::Agreement g =
          compare::Compare(hm, qm, compare::OutcomeBoundary(hm), compare::OutcomeBoundary(qm));
      PrintRow(e, a, where, "dt/4~dt/2", "refinement", "time step / 4 against / 2", g,
               compare::kNaN, compare::kNaN, "(not judged)");
      jref.push_back({{"attempt", a},
                      {"setting", where.first},
                      {"phase", where.second},
                      {"from", "time_step/2"},
                      {"to", "time_step/4"},
                      {"cells", g.cells},
                      {"equal", g.both_succeed + g.both_fail},
                      {"kappa", compare::JsonNum(g.kappa)},
                      {"mean_abs_boundary_shift_deg", compare::JsonNum(g.mean_abs_offset_deg)}});
    }
  }
  return jref;
}

/// The drives' worst tracking error per variant, over every map and cell.
nlohmann::json ConvergenceStudy::TrackingLine(model::Engine e) const {
  // The drives' worst tracking error per variant, over every map and cell.
  nlohmann::json jtrack = nlohmann::json::object();
  std::printf("%s joint tracking, worst over every map (deg):", model::EngineName(e));
  for (const std::string& v : variant_names) {
    const double deg = model::RadToDeg(worst_tracking.at({e, v}));
    std::printf(" %s %s", v.empty() ? "default" : v.c_str(), Fmt(deg, 2, true).c_str());
    jtrack[v.empty() ? "default" : v] = compare::JsonNum(deg);
  }
  std::printf("\n");
  return jtrack;
}

/// The sensitive cells by name, and the bars.
void ConvergenceStudy::Summary() const {
  std::printf(
      "sensitive cells (outcome flips within +-%g deg of amplitude at the default settings or at "
      "the flipping "
      "variant's): %zu of %zu flipped\n",
      kSensitivityProbeDeg, sensitive_flipped.size(), flipped.size());
  // Each of them by name: a coin flip by nature, uncertain whatever the solver.
  for (const auto& [e, a, c] : sensitive_flipped) {
    const model::TrialPoint p = model::CellPoint(spec.grid, c);
    const std::string setting = experiment::CellSetting(spec, c);
    std::printf("  uncertain (sensitive): %s %s (wing %s, leg %s deg, phase %g)%s\n",
                model::EngineName(e), a.c_str(),
                compare::G(model::RadToDeg(p.wing_amplitude)).c_str(),
                compare::G(model::RadToDeg(p.leg_amplitude)).c_str(), p.phase,
                setting.empty() ? "" : ("  [" + setting + "]").c_str());
  }
  std::printf(
      "bars: <= %g of a single-stroke map's cells and <= %g of a whole-attempt map's flip, mean "
      "|boundary shift| <= %g deg%s\n",
      bars.max_flip_fraction_single_stroke, bars.max_flip_fraction_whole,
      bars.max_mean_abs_shift_deg,
      opt.refine > 0 ? " (refined by bisection)"
                     : " (not judged: --refine K measures it by bisection)");
}

void ConvergenceStudy::WriteJson(const nlohmann::json& jeng) const {
  if (!opt.out.empty()) {
    compare::CreateFolder(opt.out);
    const nlohmann::json j{
        {"config_hash", experiment::ConfigHash(spec)},
        {"effective_config_toml", experiment::FormatEffectiveConfig(spec)},
        {"sensitivity_probe_deg", kSensitivityProbeDeg},
        {"bars",
         {{"max_flip_fraction_single_stroke", bars.max_flip_fraction_single_stroke},
          {"max_flip_fraction_whole", bars.max_flip_fraction_whole},
          {"max_mean_abs_shift_deg", bars.max_mean_abs_shift_deg}}},
        {"refine_steps", opt.refine},
        {"engines", jeng}};
    compare::WriteFileAtomic((fs::path(opt.out) / "convergence.json").string(), j.dump(2) + "\n");
  }
}

}  // namespace

int CmdConvergence(const experiment::ExperimentSpec& spec, const ConvergenceOptions& opt) {
  if (!opt.out.empty()) compare::CreateFolder(opt.out);  // before the sweeps, not after them
  ConvergenceStudy st(spec, opt);
  st.RunAll();
  st.FindFlips();
  st.ProbeSensitivity();
  std::printf("%-7s %-13s %-6s %-12s %-10s %-30s %9s %7s %10s %10s %10s  %s\n", "engine", "attempt",
              "phase", "variant", "kind", "settings", "equal", "kappa", "shift_deg", "refined",
              "w/o_sens", "verdict");
  nlohmann::json jeng = nlohmann::json::array();
  for (model::Engine e : st.anchors) {
    nlohmann::json jvars = st.EngineRows(e);
    nlohmann::json jref = st.RefinementRows(e);
    nlohmann::json jtrack = st.TrackingLine(e);
    jeng.push_back({{"engine", model::EngineName(e)},
                    {"maps", jvars},
                    {"refinement", jref},
                    {"max_tracking_error_deg", jtrack}});
  }
  st.Summary();
  st.WriteJson(jeng);
  return st.rc;
}

}  // namespace selfright::app
