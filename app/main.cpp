// selfright: the command line. Subcommands check, trial, run, barrier, design.
// Exit codes: 0 success, 1 failure while running, 2 bad input (config, CLI, impossible values).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "analysis_commands.h"
#include "cluster.h"
#include "compare/results.h"
#include "compare/view.h"
#include "convergence.h"
#include "dynamics/barrier.h"
#include "dynamics/simulator.h"
#include "engine_registry.h"
#include "experiment/config.h"
#include "experiments.h"
#include "explain_stage.h"
#include "model/errors.h"
#include "model/grid.h"
#include "run_job.h"
#include "selfright/version.h"
#include "sweep.h"
#include "trial_view.h"

namespace fs = std::filesystem;
using namespace selfright;

namespace {

constexpr int kExitOk = 0, kExitFailure = 1, kExitBadInput = 2;

std::string Mj(double joules) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%+10.3f", joules * 1e3);
  return buf;
}

/// The command as typed, arguments quoted where a shell would need it (the manifest keeps it).
std::string CommandLine(int argc, char** argv) {
  std::string out;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    const bool plain =
        !a.empty() &&
        a.find_first_not_of(
            "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_./=:,+@%") ==
            std::string::npos;
    std::string q = "'";
    for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    out += (i ? " " : "") + (plain ? a : q + "'");
  }
  return out;
}

/// Loads the config (a file, or the embedded paper.toml) with command-line overrides.
experiment::ExperimentSpec LoadSpec(const std::string& path,
                                    const experiment::ConfigOverrides& ov) {
  return path.empty() ? experiment::LoadPaperConfig(ov) : experiment::LoadConfigFile(path, ov);
}

// ---------------------------------------------------------------- check
/// The generated docs pages `check` prints instead of a config.
enum class CheckPage { kNone, kReference, kColumns, kTrialSchema };

int CmdCheck(const std::string& path, const experiment::ConfigOverrides& sets, bool ranges,
             CheckPage page) {
  if (page == CheckPage::kColumns) {
    std::cout << compare::ResultsCsvColumnsMarkdown();
    return kExitOk;
  }
  if (page == CheckPage::kTrialSchema) {
    std::cout << compare::TrialJsonSchemaMarkdown();
    return kExitOk;
  }
  if (page == CheckPage::kReference) {
    // Every key's default is the embedded paper.toml's: the experiment run runs without a config.
    std::cout << experiment::FormatReference(experiment::LoadPaperConfig());
    return kExitOk;
  }
  if (ranges) {
    std::cout << experiment::FormatKeyRanges();
    if (path.empty()) return kExitOk;
    std::cout << "\n";
  } else if (path.empty()) {
    throw model::InputError({model::InputProblem{"<command line>", 0, 0, "CONFIG", "",
                                                 "missing (allowed: a TOML file; or --ranges)"}});
  }
  const experiment::ExperimentSpec spec = LoadSpec(path, sets);
  std::cout << experiment::FormatEffectiveConfig(spec);
  std::cout << "# config_hash = " << experiment::ConfigHash(spec)
            << ", cells = " << model::CellCount(spec.grid) << "\n";
  return kExitOk;
}

// ---------------------------------------------------------------- trial
struct TrialArgs {
  std::string config, engine = "template", trajectory, view;
  std::optional<double> sample_hz;
  std::optional<double> wing_deg, leg_deg, phase;
  std::string control, integrator, airborne;
  bool single_stroke = false, json = false;
  std::optional<long> repeated;   ///< trial --repeated R: replicate R of the repeated attempts
  bool causes = false;            ///< explain --causes: print the cause vocabulary
  std::vector<std::string> sets;  ///< --set TABLE.KEY=VALUE, applied before the flags above
  std::string command_line;       ///< as typed (the view shows it)
};

experiment::ConfigOverrides ParseSets(const std::vector<std::string>& sets);

/// The trial's text summary (one engine).
void PrintTrial(const experiment::ExperimentSpec& spec, const model::TrialResult& r) {
  const model::EnergyBudget& b = r.budget;
  const std::string how =
      app::RegistryEntry(model::FindEngine(r.engine)->engine).describe_run(spec);
  std::printf("%s trial: wing amplitude %g deg, leg amplitude %g deg, phase %g (%s%s%s)\n",
              r.engine.c_str(), model::RadToDeg(spec.point.wing_amplitude),
              model::RadToDeg(spec.point.leg_amplitude), spec.point.phase, how.c_str(),
              spec.control.single_stroke ? ", single stroke" : "",
              spec.control.strategy == model::ControlStrategy::kLegAfterCollision
                  ? ", leg after collision"
                  : "");
  std::printf("outcome:   %s", model::OutcomeName(r.outcome));
  if (r.t_success >= 0)
    std::printf(" (%s, t = %.6f s, leg stroke %d)", r.side.c_str(), r.t_success, r.success_stroke);
  std::printf("\n           %s\n", r.reason.c_str());
  for (std::size_t k = 0; k < r.attempts.size(); ++k) {
    const model::AttemptRecord& at = r.attempts[k];
    std::printf("attempt %zu:  phase %.4f at t = %.4f s: %s%s\n", k + 1, at.phase, at.t_start,
                model::OutcomeName(at.outcome),
                std::isnan(at.margin) ? "" : (", margin " + Mj(at.margin) + " mJ").c_str());
  }
  std::printf("predicted: %s (Eq. 22: E_cum - E_barrier = %s mJ%s)\n",
              r.predicted_success ? "success" : "failure", Mj(b.margin).c_str(),
              b.complete ? "" : ", budget window not complete");
  std::printf("energy budget (mJ)\n");
  std::printf("  W_wing      %s\n  W_leg       %s  (start %s, rotation %s, stop %s)\n",
              Mj(b.W_wing).c_str(), Mj(b.W_leg).c_str(), Mj(b.W_start).c_str(),
              Mj(b.W_rotation).c_str(), Mj(b.W_stop).c_str());
  std::printf("  W_leg_before%s\n  E_collision %s\n  E_cum       %s\n  E_barrier   %s\n",
              Mj(b.W_leg_before).c_str(), Mj(b.E_collision).c_str(), Mj(b.E_cum).c_str(),
              Mj(b.E_barrier).c_str());
  std::printf("ledger residual: %.3e J over %zu events, %ld steps\n", r.ledger.residual,
              r.events.size(), r.steps);
  std::string special;
  for (const auto& [k, v] : r.counts) {
    if (v) special += " " + k + "=" + std::to_string(v);
  }
  std::printf("special cases:%s\n", special.empty() ? " none" : special.c_str());
  if (r.anchor.present) {
    const auto& d = r.anchor;
    std::printf(
        "anchor: max tracking error wing %.4f deg, leg %.4f deg; max penetration %.3f mm; out of "
        "plane %.2e m\n",
        model::RadToDeg(d.max_tracking_error_wing), model::RadToDeg(d.max_tracking_error_leg),
        d.max_penetration * 1e3, d.max_out_of_plane);
    std::printf(
        "        contact onsets %ld, lift-offs %ld (%ld of a wing tip before the wing stop), motor "
        "ramp %g s\n",
        d.contact_onsets, d.liftoffs, d.wing_tip_liftoffs_before_wing_stop, d.ramp);
  }
}

/// The trial's flags as config overrides, after its --set ones.
/// The overrides a trial's flags make. The engines it runs are the config's engines.run (so the
/// config's rules for an engine apply to exactly those: a setting one engine cannot build is
/// refused only when it runs), explain's with the template; --set comes after and wins.
experiment::ConfigOverrides TrialOverrides(const TrialArgs& a, bool with_template) {
  experiment::ConfigOverrides ov;
  if (const model::EngineInfo* i = model::FindEngine(a.engine)) {
    const std::string name = model::EngineName(i->engine);
    const bool both = with_template && i->engine != model::Engine::kTemplate;
    ov.push_back({"engines.run",
                  both ? "[\"" + std::string(model::kTemplateName) + "\", \"" + name + "\"]"
                       : "[\"" + name + "\"]",
                  "--engine"});
  } else if (a.engine == "all") {
    std::string all;
    for (const model::EngineInfo& e : model::kEngines)
      all += (all.empty() ? "\"" : ", \"") + std::string(model::EngineName(e.engine)) + "\"";
    ov.push_back({"engines.run", "[" + all + "]", "--engine"});
  }
  for (auto& o : ParseSets(a.sets)) ov.push_back(std::move(o));
  auto num = [&](const std::optional<double>& v, const char* key, const char* flag) {
    if (v) ov.push_back({key, model::FormatDouble(*v), flag});
  };
  num(a.wing_deg, "trial.wing_amplitude_deg", "--wing-amplitude-deg");
  num(a.leg_deg, "trial.leg_amplitude_deg", "--leg-amplitude-deg");
  num(a.phase, "trial.phase", "--phase");
  if (!a.control.empty()) ov.push_back({"control.strategy", "\"" + a.control + "\"", "--control"});
  if (!a.integrator.empty())
    ov.push_back({"template.integrator", "\"" + a.integrator + "\"", "--integrator"});
  if (!a.airborne.empty())
    ov.push_back({"template.airborne_leg_rule", "\"" + a.airborne + "\"", "--airborne-leg-rule"});
  if (a.single_stroke) ov.push_back({"control.single_stroke", "true", "--single-stroke"});
  return ov;
}

model::InputError TrialFlagError(const char* flag, const std::string& value,
                                 const std::string& why) {
  return model::InputError({model::InputProblem{"<command line>", 0, 0, flag, value, why}});
}

/// The engines --engine names, with every other flag checked before a trial runs (output paths
/// too, so a typo costs nothing).
std::vector<model::Engine> TrialEngines(const TrialArgs& a) {
  const auto bad = TrialFlagError;
  std::vector<model::Engine> engines;
  if (a.engine == "all") {
    for (const model::EngineInfo& i : model::kEngines) engines.push_back(i.engine);
  } else if (const model::EngineInfo* i = model::FindEngine(a.engine)) {
    engines = {i->engine};
  } else {
    throw bad("--engine", a.engine, "unknown engine (allowed: " + model::EngineNames() + ", all)");
  }
  if (a.sample_hz && !(*a.sample_hz >= 1 && *a.sample_hz <= 100000)) {
    throw bad("--sample-hz", model::FormatDouble(*a.sample_hz),
              "outside the allowed range (allowed: [1, 100000])");
  }
  if (engines.size() > 1 && a.trajectory == "-")
    throw bad("--trajectory", "-",
              "one engine only on stdout (allowed with --engine all: a file path)");
  for (const auto& [flag, path] :
       {std::pair<const char*, std::string>{"--trajectory", a.trajectory}, {"--view", a.view}}) {
    if (path.empty() || path == "-") continue;
    const std::filesystem::path tp(path);
    std::error_code ec;
    const std::filesystem::path parent =
        tp.has_parent_path() ? tp.parent_path() : std::filesystem::path(".");
    std::string why;
    if (std::filesystem::is_directory(tp, ec))
      why = "is a folder (allowed: a file path, or - for stdout)";
    else if (!std::filesystem::is_directory(parent, ec))
      why = "is in a folder that does not exist (" + parent.string() + ")";
    if (!why.empty()) throw bad(flag, path, why);
  }
  if (a.view == "-") throw bad("--view", "-", "a file path (allowed: FILE.html)");
  return engines;
}

int CmdTrial(const TrialArgs& a) {
  const experiment::ConfigOverrides ov = TrialOverrides(a, false);
  experiment::ExperimentSpec spec = LoadSpec(a.config, ov);
  if (a.repeated) app::UseRepeatedReplicate(spec, *a.repeated, "<command line>", "--repeated");
  const std::vector<model::Engine> engines = TrialEngines(a);
  // Uniform samples (with velocities) when asked, and always for a view: 1 kHz unless told.
  const double hz = a.sample_hz ? *a.sample_hz : 1000.0;
  const bool uniform = a.sample_hz.has_value() || !a.view.empty();
  compare::ViewInput view;
  view.sample_hz = hz;
  char title[160];
  std::snprintf(title, sizeof title, "wing %g deg, leg %g deg, phase %g%s",
                model::RadToDeg(spec.point.wing_amplitude),
                model::RadToDeg(spec.point.leg_amplitude), spec.point.phase,
                spec.control.single_stroke ? ", single stroke" : "");
  view.title = title;
  view.command = a.command_line;
  nlohmann::json all = nlohmann::json::array();
  std::vector<compare::ExplainRun> explain_runs;  // for the view's "Why they differ"
  for (const model::Engine engine : engines) {
    std::vector<model::TrajectorySample> traj;
    const bool want_traj = !a.trajectory.empty();
    model::TrialResult r;
    if (uniform) {
      explain_runs.push_back({engine, {}, {}});
      compare::ViewEngine v =
          app::ViewOfTrial(engine, spec, hz, &traj, &explain_runs.back().trajectory);
      r = v.result;
      explain_runs.back().result = r;
      view.engines.push_back(std::move(v));
    } else {
      r = app::RunEngineTrial(engine, spec, spec.point, want_traj ? &traj : nullptr);
    }
    if (a.trajectory == "-") {
      std::cout << compare::TrajectoryCsv(traj);
      if (!a.json) return kExitOk;  // the CSV alone on stdout
    } else if (want_traj) {
      std::string path = a.trajectory;
      if (engines.size() > 1) {
        // t.csv -> t_template.csv, t_bullet.csv, ...
        const std::filesystem::path tp(path);
        path = (tp.parent_path() /
                (tp.stem().string() + "_" + model::EngineName(engine) + tp.extension().string()))
                   .string();
      }
      compare::WriteFileAtomic(path, compare::TrajectoryCsv(traj));
    }
    if (a.json) {
      all.push_back(compare::TrialJson(spec.point, r));
    } else {
      PrintTrial(spec, r);
    }
  }
  if (a.json) std::cout << (engines.size() == 1 ? all[0] : all).dump(2) << "\n";
  if (!a.view.empty()) {
    view.strokes = app::ViewStrokes(spec);
    view.why = app::ViewExplanation(spec, std::move(explain_runs));
    compare::WriteFileAtomic(a.view, compare::TrialViewHtml(view));
    if (!a.json) std::printf("view: %s\n", a.view.c_str());
  }
  return kExitOk;
}

// ---------------------------------------------------------------- explain
/// `selfright explain`: the template against the anchors --engine names (default all) at one
/// point.
int CmdExplain(const TrialArgs& a) {
  if (a.causes) {
    std::cout << compare::ExplainCausesMarkdown();
    return kExitOk;
  }
  const experiment::ExperimentSpec spec = LoadSpec(a.config, TrialOverrides(a, true));
  std::vector<model::Engine> anchors;
  for (const model::Engine e : TrialEngines(a)) {
    if (model::IsAnchor(e)) anchors.push_back(e);
  }
  if (anchors.empty()) {
    throw TrialFlagError("--engine", a.engine,
                         "names no anchor to hold the template against (allowed: all, " +
                             model::EngineNames() + " but template)");
  }
  const compare::Explanation e = app::ExplainPoint(spec, anchors);
  std::cout << (a.json ? e.json.dump(2) + "\n" : e.text);
  return kExitOk;
}

// ---------------------------------------------------------------- run
/// --set KEY=VALUE overrides: KEY a dotted config key, VALUE a TOML value.
experiment::ConfigOverrides ParseSets(const std::vector<std::string>& sets) {
  experiment::ConfigOverrides ov;
  for (const std::string& s : sets) ov.push_back(experiment::ParseSetOverride(s));
  return ov;
}

int CmdRun(const std::string& config, const app::RunOptions& opt,
           const experiment::ConfigOverrides& sets) {
  return app::RunAnalysisJob(LoadSpec(config, sets), opt);
}

// ---------------------------------------------------------------- barrier
int CmdBarrier(const std::string& config, double wing_deg, double leg_deg,
               const experiment::ConfigOverrides& robot) {
  const experiment::ExperimentSpec spec = LoadSpec(config, robot);
  if (!(wing_deg > 0 && wing_deg < 90)) {
    throw model::InputError({model::InputProblem{"<command line>", 0, 0, "--wing-angle-deg",
                                                 model::FormatDouble(wing_deg),
                                                 "outside the allowed range (allowed: (0, 90))"}});
  }
  if (!(std::abs(leg_deg) <= 180)) {
    throw model::InputError({model::InputProblem{
        "<command line>", 0, 0, "--leg-angle-deg", model::FormatDouble(leg_deg),
        "outside the allowed range (allowed: [-180, 180])"}});
  }
  const auto& rb = spec.robot;
  const tmpl::BarrierParams p{model::DegToRad(wing_deg),
                              model::DegToRad(leg_deg),
                              rb.body_mass,
                              rb.leg_mass,
                              rb.wing_length,
                              rb.leg_length};
  const tmpl::Barrier b = tmpl::CalcBarrier(p, rb.gravity);
  std::printf(
      "E_barrier = %.6f mJ (left %.6f mJ, right %.6f mJ) at theta_W = %g deg, theta_L = %g deg%s\n",
      b.value * 1e3, b.left * 1e3, b.right * 1e3, wing_deg, leg_deg,
      tmpl::IsFeasible(p) ? "" : " (CoM outside the tips: infeasible)");
  const char* units[6] = {"J/rad", "J/rad", "J/kg", "J/kg", "J/m", "J/m"};
  for (std::size_t k = 0; k < 6; ++k) {
    std::printf("  dE_barrier/d%-8s = %+.6e %s\n", tmpl::kBarrierParamNames[k], b.gradient[k],
                units[k]);
  }
  return kExitOk;
}

// ---------------------------------------------------------------- design
int CmdDesign(const std::string& config, long samples, std::uint64_t seed,
              const tmpl::DesignBounds& bounds) {
  const experiment::ExperimentSpec spec = LoadSpec(config, {});
  const tmpl::DesignVerdict v = tmpl::RunDesignAnalysis(spec.robot, bounds, samples, seed);
  std::printf("Sec. VII design analysis: %ld feasible samples (%ld rejected), seed %llu\n",
              v.samples, v.rejected, static_cast<unsigned long long>(seed));
  std::printf(
      "bounds: theta_W in (%g, %g) deg, |theta_L| <= %g deg, M, m, R, r in [%g, %g] x paper "
      "(log-uniform)\n",
      model::RadToDeg(bounds.theta_w_lo), model::RadToDeg(bounds.theta_w_hi),
      model::RadToDeg(bounds.theta_l_abs_max), bounds.scale_lo, bounds.scale_hi);
  for (std::size_t k = 0; k < 6; ++k) {
    std::printf("  %-8s min %+.4e  max %+.4e  -> %s\n", tmpl::kBarrierParamNames[k], v.min[k],
                v.max[k], v.verdict[k].c_str());
  }
  return v.samples == samples ? kExitOk : kExitFailure;
}

/// One subcommand: its options bound to state that `run` owns, run after parsing with the
/// command line as typed.
struct Command {
  CLI::App* app = nullptr;
  std::function<int(const std::string& command_line)> run;
};

Command AddCheck(CLI::App& app) {
  struct Args {
    std::string config;
    bool ranges = false, reference = false, columns = false, trial_schema = false;
    std::vector<std::string> sets;
  };
  auto a = std::make_shared<Args>();
  auto* check = app.add_subcommand(
      "check", "Validate a config; print the effective config (every default filled in)");
  check->add_option("CONFIG", a->config, "experiment TOML file (optional with --ranges)");
  check->add_flag("--ranges", a->ranges, "list every key's allowed values and the reason for them");
  check->add_flag("--reference", a->reference,
                  "print docs/reference.md: every key's default, allowed values and reason");
  check->add_flag("--columns", a->columns,
                  "print docs/columns.md: every results.csv column, its unit, type and meaning");
  check->add_flag("--trial-schema", a->trial_schema,
                  "print docs/trial_json.md: every field of trial --json, its type and unit");
  check->add_option("--set", a->sets,
                    "TABLE.KEY=VALUE: override a config key with a TOML value; repeatable");
  return {check, [a](const std::string&) {
            const CheckPage page = a->reference      ? CheckPage::kReference
                                   : a->columns      ? CheckPage::kColumns
                                   : a->trial_schema ? CheckPage::kTrialSchema
                                                     : CheckPage::kNone;
            return CmdCheck(a->config, ParseSets(a->sets), a->ranges, page);
          }};
}

/// The options that name one point, shared by trial and explain: the config, the amplitudes and
/// phase, the attempt and --set overrides.
void AddPointOptions(CLI::App* c, TrialArgs& a) {
  c->add_option("--config", a.config, "experiment TOML file (default: the embedded paper.toml)");
  c->add_option("--wing-amplitude-deg", a.wing_deg, "wing opening amplitude A_W, deg, in (0, 90)");
  c->add_option("--leg-amplitude-deg", a.leg_deg,
                "leg oscillation amplitude A_L, deg, in [0, 180)");
  c->add_option("--phase", a.phase, "wing-leg phase, fraction of the leg period, in [0, 1)");
  c->add_flag("--single-stroke", a.single_stroke,
              "leg holds after the first stroke after wing stop (Eq. 22)");
  c->add_option("--set", a.sets,
                "TABLE.KEY=VALUE: override a config key with a TOML value; repeatable");
}

Command AddTrial(CLI::App& app) {
  auto ta = std::make_shared<TrialArgs>();
  auto* trial =
      app.add_subcommand("trial", "Run one trial and print its outcome and energy budget");
  AddPointOptions(trial, *ta);
  trial->add_option("--engine", ta->engine,
                    "engine: " + model::EngineNames(" | ") + " | all (default: template)");
  trial->add_option("--control", ta->control,
                    "control strategy: none | leg_after_collision (Sec. VI)");
  trial->add_option("--integrator", ta->integrator,
                    "accurate | paper_euler (explicit Euler, dt = 1e-4 s)");
  trial->add_option("--airborne-leg-rule", ta->airborne,
                    "paper | angular_momentum (leg start/stop in the air)");
  trial->add_option("--repeated", ta->repeated,
                    "replicate R (from 0) of the repeated attempts: wing cycles one after another "
                    "with [repeated]'s noise, as `engines.attempts = [\"repeated\"]` runs it");
  trial->add_flag("--json", ta->json, "print one JSON object instead of the table");
  trial->add_option("--trajectory", ta->trajectory,
                    "write the trajectory CSV to this file (- for stdout; with --engine all, "
                    "FILE_ENGINE.csv each); a template event gives two rows at its instant, "
                    "before and after it");
  trial->add_option("--sample-hz", ta->sample_hz,
                    "sample the trajectory uniformly at this rate, with velocities, in [1, 100000] "
                    "(default with --view: 1000)");
  trial->add_option(
      "--view", ta->view,
      "write a self-contained HTML page: the robot animated, time plots, the landscape");
  return {trial, [ta](const std::string& command_line) {
            ta->command_line = command_line;
            return CmdTrial(*ta);
          }};
}

Command AddExplain(CLI::App& app) {
  auto ta = std::make_shared<TrialArgs>();
  ta->engine = "all";
  auto* ex = app.add_subcommand(
      "explain",
      "Why the template and the anchors differ at one point: budgets side by side, the deciding "
      "term, the first divergence of the landings, a named cause (docs/compare.md)");
  AddPointOptions(ex, *ta);
  ex->add_option("--engine", ta->engine,
                 "the anchor(s) to hold the template against: " + model::EngineNames(" | ") +
                     " | all (default: all)");
  ex->add_flag("--json", ta->json, "print one JSON object instead of the text");
  ex->add_flag("--causes", ta->causes,
               "print the causes explain can name and when each applies (docs/compare.md)");
  return {ex, [ta](const std::string&) { return CmdExplain(*ta); }};
}

Command AddRun(CLI::App& app) {
  struct Args {
    std::string config, out, shard;
    int threads = 0, refine = 0;
    bool quiet = false, resume = false;
    std::vector<std::string> sets;
  };
  auto a = std::make_shared<Args>();
  auto* run = app.add_subcommand("run",
                                 "Sweep every engine and attempt over a config's grid, compare "
                                 "them, write a results folder (default: the embedded paper.toml)");
  run->add_option("CONFIG", a->config, "experiment TOML file");
  run->add_option("--out", a->out, "results folder (default: results/NAME-UTCSTAMP)");
  run->add_option("--threads", a->threads,
                  "parallel workers (forked processes for trials), 0 = all cores, in [0, 1024]")
      ->check(CLI::Range(0, 1024).description(""));
  run->add_flag("--quiet", a->quiet, "no progress on stderr");
  run->add_flag(
      "--resume", a->resume,
      "finish an interrupted run in --out (same config only), skipping its finished cells");
  run->add_option(
         "--refine", a->refine,
         "bisection steps refining the anchor boundary per leg amplitude, in [0, 20] (0 = off)")
      ->check(CLI::Range(0, 20).description(""));
  run->add_option("--set", a->sets,
                  "TABLE.KEY=VALUE: override a config key with a TOML value, e.g. --set "
                  "grid.phase=[0.5]; repeatable");
  run->add_option("--shard", a->shard,
                  "K/N: run only the cells c with c % N == K (0 <= K < N), for a cluster job "
                  "array; join with merge");
  return {run, [a](const std::string& command_line) {
            app::RunOptions ro = app::MakeRunOptions(a->out, a->threads, a->quiet, a->resume,
                                                     a->refine, a->config, a->sets, command_line);
            if (!a->shard.empty()) ro.shard = app::ParseShard(a->shard);
            return CmdRun(a->config, ro, ParseSets(a->sets));
          }};
}

Command AddMerge(CLI::App& app) {
  auto m = std::make_shared<app::MergeOptions>();
  auto* merge = app.add_subcommand(
      "merge", "Join the shard folders of run --shard K/N into one results folder and report");
  merge->add_option("SHARD_DIR", m->shards, "finished shard folders (all N of them)")->required();
  merge->add_option("--out", m->out, "the merged results folder (a new folder)")->required();
  merge
      ->add_option("--threads", m->threads,
                   "workers (forked processes) for --refine, 0 = all cores, in [0, 1024]")
      ->check(CLI::Range(0, 1024).description(""));
  merge
      ->add_option("--refine", m->refine,
                   "bisection steps refining the anchor boundary, in [0, 20] (0 = off)")
      ->check(CLI::Range(0, 20).description(""));
  return {merge, [m](const std::string&) { return app::MergeJob(*m); }};
}

Command AddCompare(CLI::App& app) {
  auto cmp = std::make_shared<app::CompareOptions>();
  auto* compare_cmd =
      app.add_subcommand("compare",
                         "Agreement between two results folders on the maps and cells they share, "
                         "and B's signed boundary shift against A per leg amplitude");
  compare_cmd->add_option("DIR_A", cmp->dir_a, "results folder A")->required();
  compare_cmd->add_option("DIR_B", cmp->dir_b, "results folder B")->required();
  compare_cmd
      ->add_option("--engine-a", cmp->engine_a, "engine of A's rows: " + model::EngineNames(" | "))
      ->capture_default_str();
  compare_cmd
      ->add_option("--engine-b", cmp->engine_b, "engine of B's rows: " + model::EngineNames(" | "))
      ->capture_default_str();
  compare_cmd->add_option("--attempt", cmp->attempt, "A's rows: whole | single_stroke | prediction")
      ->capture_default_str();
  compare_cmd->add_option(
      "--attempt-b", cmp->attempt_b,
      "B's rows: whole | single_stroke | prediction (default: as A; single_stroke for prediction)");
  compare_cmd->add_option("--phase", cmp->phases,
                          "compare only this phase of A's maps; repeatable (default: every phase "
                          "both folders have)");
  compare_cmd->add_option("--out", cmp->out, "also write agreement.json into this folder");
  return {compare_cmd, [cmp](const std::string&) { return app::CmdCompare(*cmp); }};
}

Command AddConvergence(CLI::App& app) {
  struct Args {
    std::string config;
    app::ConvergenceOptions opt;
    std::vector<std::string> sets;
  };
  auto a = std::make_shared<Args>();
  auto* convergence =
      app.add_subcommand("convergence",
                         "Each anchor's maps under numerical variants of its settings (time step "
                         "/2, /4, tighter solve) and ramp variants, with a verdict per map; exit 1 "
                         "when a numerical variant misses the bars");
  convergence->add_option("CONFIG", a->config,
                          "experiment TOML file (default: the embedded paper.toml)");
  convergence->add_option("--out", a->opt.out, "also write convergence.json into this folder");
  convergence
      ->add_option("--threads", a->opt.threads,
                   "workers (forked processes), 0 = all cores, in [0, 1024]")
      ->check(CLI::Range(0, 1024).description(""));
  convergence->add_flag("--quiet", a->opt.quiet, "no progress on stderr");
  convergence
      ->add_option(
          "--refine", a->opt.refine,
          "bisection steps measuring each map's boundary shift, in [0, 20] (0 = grid boundaries)")
      ->check(CLI::Range(0, 20).description(""));
  convergence->add_option("--set", a->sets,
                          "TABLE.KEY=VALUE: override a config key with a TOML value; repeatable");
  return {convergence, [a](const std::string&) {
            return app::CmdConvergence(LoadSpec(a->config, ParseSets(a->sets)), a->opt);
          }};
}

Command AddBarrier(CLI::App& app) {
  struct Args {
    std::string config;
    double wing = 76, leg = 40;
    std::optional<double> M, m, R, r;
  };
  auto a = std::make_shared<Args>();
  auto* barrier =
      app.add_subcommand("barrier", "E_barrier and its partial derivatives (Sec. V.A, VII)");
  barrier->add_option("--config", a->config,
                      "robot parameters from this TOML file (default: paper.toml)");
  barrier->add_option("--wing-angle-deg", a->wing, "wing angle theta_W, deg, in (0, 90)")
      ->capture_default_str();
  barrier->add_option("--leg-angle-deg", a->leg, "leg angle theta_L, deg, in [-180, 180]")
      ->capture_default_str();
  barrier->add_option("--body-mass-kg", a->M, "body mass M, kg, > 0 (default: the config's)");
  barrier->add_option("--leg-mass-kg", a->m, "leg mass m, kg, > 0 (default: the config's)");
  barrier->add_option("--wing-length-m", a->R, "wing length R, m, > 0 (default: the config's)");
  barrier->add_option("--leg-length-m", a->r, "leg length r, m, > 0 (default: the config's)");
  return {barrier, [a](const std::string&) {
            experiment::ConfigOverrides ov;
            auto add = [&](const std::optional<double>& v, const char* key, const char* flag) {
              if (v) ov.push_back({key, model::FormatDouble(*v), flag});
            };
            add(a->M, "robot.body_mass_kg", "--body-mass-kg");
            add(a->m, "robot.leg_mass_kg", "--leg-mass-kg");
            add(a->R, "robot.wing_length_m", "--wing-length-m");
            add(a->r, "robot.leg_length_m", "--leg-length-m");
            return CmdBarrier(a->config, a->wing, a->leg, ov);
          }};
}

Command AddDesign(CLI::App& app) {
  struct Args {
    std::string config;
    long samples = 100;
    std::uint64_t seed = 1;
    double leg_max = 90, lo = 0.25, hi = 4.0;
  };
  auto a = std::make_shared<Args>();
  auto* design = app.add_subcommand(
      "design", "Sec. VII: sign of each partial derivative of E_barrier over random designs");
  design->add_option("--config", a->config, "robot parameters (default: paper.toml)");
  design->add_option("--samples", a->samples, "feasible samples, in [1, 1e7]")
      ->check(CLI::Range(1L, 10000000L).description(""))
      ->capture_default_str();
  design->add_option("--seed", a->seed, "random seed")->capture_default_str();
  design->add_option("--leg-angle-max-deg", a->leg_max, "bound on |theta_L|, deg, in (0, 180]")
      ->check(CLI::Range(1e-9, 180.0).description(""))
      ->capture_default_str();
  design
      ->add_option("--scale-min", a->lo,
                   "lower bound on M, m, R, r as a multiple of the paper's, in (0, 1]")
      ->check(CLI::Range(1e-6, 1.0).description(""))
      ->capture_default_str();
  design
      ->add_option("--scale-max", a->hi,
                   "upper bound on M, m, R, r as a multiple of the paper's, in [1, 1e3]")
      ->check(CLI::Range(1.0, 1e3).description(""))
      ->capture_default_str();
  return {design, [a](const std::string&) {
            tmpl::DesignBounds b;
            b.theta_l_abs_max = model::DegToRad(a->leg_max);
            b.scale_lo = a->lo;
            b.scale_hi = a->hi;
            return CmdDesign(a->config, a->samples, a->seed, b);
          }};
}

/// A first word that is no subcommand: name it and the subcommands (CLI11 would only say that
/// one is required). True when the word is unknown (and said so on rank 0).
bool UnknownSubcommand(const CLI::App& app, int argc, char** argv, int rank) {
  if (argc <= 1 || argv[1][0] == '-') return false;
  std::string names;
  bool known = false;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    names += (names.empty() ? "" : ", ") + sub->get_name();
    known = known || sub->get_name() == argv[1];
  }
  if (known) return false;
  if (rank == 0) {
    std::cerr << model::InputProblem{"<command line>",
                                     0,
                                     0,
                                     "subcommand",
                                     argv[1],
                                     "unknown (allowed: " + names + "; see selfright --help)"}
                     .Format()
              << "\n";
  }
  return true;
}

/// Runs the parsed subcommand: an input error is exit 2 with every problem listed, any other
/// error exit 1.
int RunCommand(const std::vector<Command>& commands, const CLI::App& run,
               const app::cluster::World& world, const std::string& command_line) {
  try {
    if (world.size > 1 && !run) {
      throw model::InputError({model::InputProblem{
          "<command line>", 0, 0, "mpirun", std::to_string(world.size) + " ranks",
          "only `selfright run` uses MPI (allowed: run)"}});
    }
    // An --out given as '' is a mistake, not a request for the default folder.
    for (const Command& c : commands) {
      const CLI::Option* o = c.app->get_option_no_throw("--out");
      if (*c.app && o && o->count() > 0 && o->as<std::string>().empty()) {
        throw model::InputError({model::InputProblem{
            "<command line>", 0, 0, "--out", "''",
            "empty (allowed: a folder path; leave --out out for the default)"}});
      }
    }
    for (const Command& c : commands) {
      if (*c.app) return c.run(command_line);
    }
  } catch (const model::InputError& e) {
    for (const auto& p : e.problems()) std::cerr << p.Format() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "selfright: error: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitFailure;
}

}  // namespace

/// The command line proper; main() wraps it in the MPI world (a world of one without mpirun).
int Main(int argc, char** argv) {
  const app::cluster::World world = app::cluster::Current();
  CLI::App app{
      "selfright: validation harness for Xuan & Li's self-righting template (SI units; "
      "angles in degrees only in flags ending in -deg)"};
  app.set_version_flag("--version",
                       std::string("selfright ") + kVersion + " (git " + kGitCommit + ")");
  app.require_subcommand(1);
  const std::vector<Command> commands{AddCheck(app),   AddTrial(app),   AddRun(app),
                                      AddMerge(app),   AddCompare(app), AddConvergence(app),
                                      AddBarrier(app), AddDesign(app),  AddExplain(app)};
  const CLI::App& run = *commands[2].app;
  if (UnknownSubcommand(app, argc, argv, world.rank)) return kExitBadInput;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (world.rank == 0) std::cerr << "selfright: " << e.what() << " (see selfright --help)\n";
    return kExitBadInput;
  }
  // Under mpirun every rank parses the same command line; ranks > 0 only run cells for rank 0.
  if (world.rank > 0) return run ? app::RunJobWorker() : kExitBadInput;
  return RunCommand(commands, run, world, CommandLine(argc, argv));
}

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f) then fails a write with EFBIG, which the writer reports,
  // instead of killing the process with no message.
  std::signal(SIGXFSZ, SIG_IGN);
  app::cluster::Start(&argc, &argv);
  const int rc = Main(argc, argv);
  app::cluster::Finish();
  return rc;
}
