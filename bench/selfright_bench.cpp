// selfright benchmarks (Google Benchmark), and `selfright_bench --table`, which measures every
// ratio of BENCHMARKS.md in one run on one machine and prints the table.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "anchor/anchor_probes.h"
#include "app/engine_registry.h"
#include "app/run_job.h"
#include "app/sweep.h"
#include "bullet_anchor/bullet_engine.h"
#include "dynamics/simulator.h"
#include "experiment/config.h"
#include "model/grid.h"
#include "model/repeated.h"
#include "mujoco_anchor/mujoco_engine.h"

using namespace selfright;

namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

experiment::ExperimentSpec Paper() { return experiment::LoadPaperConfig(); }

std::vector<tmpl::TrialSpec> TemplateCells(model::Integrator integrator, double rtol = 0,
                                           double atol = 0) {
  const experiment::ExperimentSpec e = Paper();
  std::vector<tmpl::TrialSpec> cells;
  for (std::size_t c = 0; c < model::CellCount(e.grid); ++c) {
    tmpl::TrialSpec s = app::TemplateTrialSpec(e, model::CellPoint(e.grid, c));
    s.settings.integrator = integrator;
    if (rtol > 0) {
      s.settings.relative_tolerance = rtol;
      s.settings.absolute_tolerance = atol;
    }
    cells.push_back(s);
  }
  return cells;
}

model::TrialPoint Point(double wing, double leg, double phase) {
  return model::TrialPoint{model::DegToRad(wing), model::DegToRad(leg), phase};
}

/// The legacy Bullet solver: sequential impulse cut off at 100 iterations, split
/// impulse on, cfm 0, every step whole, and the trial starting at t = 0.
experiment::ExperimentSpec LegacyBullet(experiment::ExperimentSpec e) {
  e.bullet.impact_substeps = 1;
  e.bullet.solver = bullet_anchor::BulletSolver::kSequentialImpulse;
  e.bullet.solver_iterations = 100;
  e.bullet.split_impulse = true;
  e.bullet.cfm = 0;
  e.bullet.time_step = 1e-4;
  e.anchor.start_before_ramp = false;
  return e;
}

/// One Bullet trial of the experiment, timed (s).
double TimeBullet(const experiment::ExperimentSpec& e, const model::TrialPoint& p,
                  model::TrialResult* out = nullptr) {
  const double t0 = Now();
  model::TrialResult r = bullet_anchor::RunBulletTrial(e, p);
  const double t = Now() - t0;
  if (out) *out = std::move(r);
  return t;
}

// ------------------------------------------------------------------ Google Benchmark cases

void BM_TemplateTrial(benchmark::State& state) {
  const auto cells = TemplateCells(state.range(0) == 0 ? model::Integrator::kAccurate
                                                       : model::Integrator::kPaperEuler);
  for (auto _ : state) {
    for (const auto& c : cells) benchmark::DoNotOptimize(tmpl::RunTemplateTrial(c).budget.E_cum);
  }
  state.SetItemsProcessed(
      static_cast<int64_t>(state.iterations() * static_cast<int64_t>(cells.size())));
  state.SetLabel(state.range(0) == 0 ? "accurate, 80 paper cells" : "paper_euler, 80 paper cells");
}
BENCHMARK(BM_TemplateTrial)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_BulletTrial(benchmark::State& state) {
  const experiment::ExperimentSpec e = state.range(0) == 0 ? Paper() : LegacyBullet(Paper());
  for (auto _ : state)
    benchmark::DoNotOptimize(bullet_anchor::RunBulletTrial(e, Point(66, 20, 0.5)).steps);
  state.SetLabel(state.range(0) == 0 ? "Bullet default, full trial (66, 20, 0.5)"
                                     : "Bullet legacy sequential impulse, (66, 20, 0.5)");
}
BENCHMARK(BM_BulletTrial)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_BulletBareLoop(benchmark::State& state) {
  const experiment::ExperimentSpec e = Paper();
  const anchor::AnchorTrialSpec s = anchor::MakeAnchorTrialSpec(e, Point(66, 20, 0.5));
  const long steps = bullet_anchor::RunBulletTrial(e, s.point).steps;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        anchor::BareStepLoop(s, bullet_anchor::BulletFactory(s, e.bullet), steps));
  state.SetLabel("bare Bullet step loop, same scene and steps");
}
BENCHMARK(BM_BulletBareLoop)->Unit(benchmark::kMillisecond);

// ------------------------------------------------------------------ the table

long PeakRssKiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

/// Runs `selfright_bench --memory-probe N H P` in a child and returns its peak RSS (KiB).
long ProbeMemory(const char* self, long cells, double wing_hold, int phases = 10) {
  const std::string cmd = std::string(self) + " --memory-probe " + std::to_string(cells) + " " +
                          std::to_string(wing_hold) + " " + std::to_string(phases);
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return -1;
  long kib = -1;
  char line[512];
  while (std::fgets(line, sizeof line, p)) {
    long v = 0;
    if (std::sscanf(line, "peak_rss_kib %ld", &v) == 1) kib = v;
  }
  pclose(p);
  return kib;
}

/// Child side: a template-only `selfright run` of about `cells` cells over `phases` maps into a
/// temporary folder.
int MemoryProbe(long cells, double wing_hold, int phases) {
  experiment::ExperimentSpec e = Paper();
  e.engines = {model::Engine::kTemplate};
  e.attempts = {model::Attempt::kWhole};
  e.actuation.wing_hold = wing_hold;
  e.actuation.wing_period = 2.0 + wing_hold;
  const long side = std::max(
      1L, std::lround(std::sqrt(static_cast<double>(cells) / static_cast<double>(phases))));
  e.grid.wing_amplitude.clear();
  e.grid.leg_amplitude.clear();
  e.grid.phase.clear();
  for (long i = 0; i < side; ++i) {
    e.grid.wing_amplitude.push_back(
        model::DegToRad(60.0 + 25.0 * static_cast<double>(i) / static_cast<double>(side)));
    e.grid.leg_amplitude.push_back(
        model::DegToRad(10.0 + 50.0 * static_cast<double>(i) / static_cast<double>(side)));
  }
  for (int i = 0; i < phases; ++i) e.grid.phase.push_back(phases == 1 ? 0.5 : 1.0 * i / phases);
  const auto dir =
      std::filesystem::temp_directory_path() / ("selfright_mem_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  app::RunOptions ro;
  ro.out = dir.string();
  // One worker: the whole run (its trials included) in this process, whose peak RSS is reported.
  ro.threads = 1;
  ro.quiet = true;
  ro.config_label = "memory probe";
  app::RunJob(e, ro);
  std::filesystem::remove_all(dir);
  std::printf("peak_rss_kib %ld\n", PeakRssKiB());
  return 0;
}

double TimeTemplate(const std::vector<tmpl::TrialSpec>& cells, int repeat,
                    std::vector<model::TrialResult>* out) {
  const double t0 = Now();
  for (int r = 0; r < repeat; ++r) {
    for (std::size_t i = 0; i < cells.size(); ++i) {
      model::TrialResult res = tmpl::RunTemplateTrial(cells[i]);
      if (out && r == 0) out->push_back(std::move(res));
    }
  }
  return (Now() - t0) / repeat;
}

/// Times two cell sets in interleaved rounds and keeps the fastest round of each: a busy machine
/// can slow a round down but never speed one up, and interleaving exposes both sets to the same
/// conditions. Results of the first round go to *out_a and *out_b.
std::pair<double, double> TimeInterleaved(const std::vector<tmpl::TrialSpec>& a,
                                          const std::vector<tmpl::TrialSpec>& b, int rounds,
                                          std::vector<model::TrialResult>* out_a,
                                          std::vector<model::TrialResult>* out_b) {
  double ta = 1e30, tb = 1e30;
  for (int r = 0; r < rounds; ++r) {
    ta = std::min(ta, TimeTemplate(a, 1, r == 0 ? out_a : nullptr));
    tb = std::min(tb, TimeTemplate(b, 1, r == 0 ? out_b : nullptr));
  }
  return {ta, tb};
}

/// The cell every anchor row times, failing, so its trial runs to the end.
model::TrialPoint FailingCell() { return Point(66, 20, 0.5); }

/// The template rows: accurate against paper_euler and a converged reference (accurate, rtol
/// 1e-13); returns paper_euler's time and mean error for the tolerance rows.
std::pair<double, double> TemplateRows(std::vector<model::TrialResult>& ref) {
  // Template: accurate vs paper_euler against a converged reference (accurate, rtol 1e-13).
  std::vector<model::TrialResult> acc, eul;
  TimeTemplate(TemplateCells(model::Integrator::kAccurate, 1e-13, 1e-15), 1, &ref);
  const auto [t_acc, t_eul] =
      TimeInterleaved(TemplateCells(model::Integrator::kAccurate),
                      TemplateCells(model::Integrator::kPaperEuler), 5, &acc, &eul);
  double e_acc = 0, e_eul = 0;
  int same_acc = 0, same_eul = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    e_acc += std::abs(acc[i].budget.E_cum - ref[i].budget.E_cum) / static_cast<double>(ref.size());
    e_eul += std::abs(eul[i].budget.E_cum - ref[i].budget.E_cum) / static_cast<double>(ref.size());
    same_acc += acc[i].outcome == ref[i].outcome;
    same_eul += eul[i].outcome == ref[i].outcome;
  }
  const double time_ratio = t_acc / t_eul, err_ratio = e_eul / std::max(e_acc, 1e-300);
  std::printf(
      "| template: accurate / paper_euler time, 80 paper cells | %.3f (%.1f ms vs %.1f ms per "
      "sweep) | <= 0.1 | %s |\n",
      time_ratio, t_acc * 1e3, t_eul * 1e3, time_ratio <= 0.1 ? "yes" : "no");
  std::printf(
      "| template: mean abs(E_cum - reference), paper_euler / accurate | %.3g (%.3g J vs %.3g J) | "
      ">= 1000 | %s |\n",
      err_ratio, e_eul, e_acc, err_ratio >= 1000 ? "yes" : "no");
  std::printf(
      "| template: outcome equal to the reference's (accurate; paper_euler) | %d / %zu; %d / %zu | "
      "- | - |\n",
      same_acc, ref.size(), same_eul, ref.size());
  return {t_eul, e_eul};
}

/// The accurate mode's speed-accuracy trade at tolerances looser than its default.
void ToleranceRows(const std::vector<model::TrialResult>& ref, double t_eul, double e_eul) {
  // The accurate mode's speed-accuracy trade: looser tolerances than the default (rtol 1e-11,
  // atol 1e-13, chosen for a ledger closing to ~1e-13 J), against the same Euler run.
  for (const double rtol : {1e-10, 1e-9, 1e-8, 1e-7}) {
    std::vector<model::TrialResult> loose;
    double t_loose = 1e30;
    for (int r = 0; r < 5; ++r) {
      t_loose = std::min(
          t_loose, TimeTemplate(TemplateCells(model::Integrator::kAccurate, rtol, rtol * 1e-2), 1,
                                r == 0 ? &loose : nullptr));
    }
    double e_loose = 0, ledger = 0;
    int same = 0;
    for (std::size_t i = 0; i < ref.size(); ++i) {
      e_loose +=
          std::abs(loose[i].budget.E_cum - ref[i].budget.E_cum) / static_cast<double>(ref.size());
      ledger = std::max(ledger, std::abs(loose[i].ledger.residual));
      same += loose[i].outcome == ref[i].outcome;
    }
    const double tr = t_loose / t_eul, er = e_eul / std::max(e_loose, 1e-300);
    std::printf(
        "| template at rtol %.0e, atol %.0e: time / paper_euler; paper_euler error / its error; "
        "worst ledger; outcomes as reference "
        "| %.3f; %.3g; %.2g J; %d / %zu | <= 0.1; >= 1000 | %s |\n",
        rtol, rtol * 1e-2, tr, er, ledger, same, ref.size(),
        tr <= 0.1 && er >= 1000 ? "yes" : "no");
  }
}

void AnchorOverheadRow() {
  const experiment::ExperimentSpec pe = Paper();
  const model::TrialPoint cell = FailingCell();
  // Anchor: harness overhead per step against a bare step loop on the same scene.
  const anchor::AnchorTrialSpec as = anchor::MakeAnchorTrialSpec(pe, cell);
  double t_trial = 1e30, t_bare = 1e30;
  long steps = 0;
  for (int r = 0; r < 5; ++r) {
    model::TrialResult tr;
    t_trial = std::min(t_trial, TimeBullet(pe, cell, &tr));
    steps = tr.steps;
    const double t0 = Now();
    benchmark::DoNotOptimize(
        anchor::BareStepLoop(as, bullet_anchor::BulletFactory(as, pe.bullet), steps));
    t_bare = std::min(t_bare, Now() - t0);
  }
  const double overhead = 100.0 * (t_trial / t_bare - 1.0);
  std::printf(
      "| Bullet anchor: harness overhead over a bare step loop (%ld steps) | %.1f%% (%.0f ms vs "
      "%.0f ms) | <= 5%% | %s |\n",
      steps, overhead, t_trial * 1e3, t_bare * 1e3, overhead <= 5 ? "yes" : "no");
}

void BulletAgainstLegacyRows() {
  const experiment::ExperimentSpec pe = Paper();
  const model::TrialPoint cell = FailingCell();
  // Bullet default against the legacy solver, interleaved, fastest of 3, on a failing
  // cell (the whole 2.3 s attempt) and on the good-phase cell of the paper.
  for (const model::TrialPoint& p : {cell, Point(76, 40, 0.5)}) {
    double t_new = 1e30, t_old = 1e30;
    model::TrialResult rn, ro;
    for (int r = 0; r < 3; ++r) {
      t_new = std::min(t_new, TimeBullet(pe, p, &rn));
      t_old = std::min(t_old, TimeBullet(LegacyBullet(pe), p, &ro));
    }
    // A trial's length is its outcome's (a success ends it early), and the two solvers may end
    // the same cell at different times; the goal is judged per simulated second, which is what
    // a sweep of many cells pays. Both ratios are printed.
    const auto simulated = [](const experiment::ExperimentSpec& x, const model::TrialResult& r) {
      return r.t_end + (x.anchor.start_before_ramp ? 0.5 * x.anchor.motor_ramp : 0.0);
    };
    const double sim_new = simulated(pe, rn), sim_old = simulated(LegacyBullet(pe), ro);
    const double per_s = (t_new / sim_new) / (t_old / sim_old);
    std::printf(
        "| Bullet default (%s, dt %g s) / legacy sequential impulse (100 iterations, dt 1e-4 s), "
        "one trial at (%g, %g, %g): "
        "per trial; per simulated second | %.3f (%.0f ms for %.2f s vs %.0f ms for %.2f s); %.3f "
        "(%.0f vs %.0f ms/s) | <= 1 per simulated second | %s |\n",
        bullet_anchor::BulletSolverName(pe.bullet.solver), pe.bullet.time_step,
        model::RadToDeg(p.wing_amplitude), model::RadToDeg(p.leg_amplitude), p.phase, t_new / t_old,
        t_new * 1e3, sim_new, t_old * 1e3, sim_old, per_s, t_new / sim_new * 1e3,
        t_old / sim_old * 1e3, per_s <= 1 ? "yes" : "no");
  }
}

void ReducedCoordinateRows() {
  const experiment::ExperimentSpec pe = Paper();
  const model::TrialPoint cell = FailingCell();
  // The candidate 3 against the default: the same robot as one btMultiBody (exact hinges,
  // bullet.coordinates = "reduced"), interleaved, fastest of 3, per simulated second; no goal (the
  // default is chosen by convergence, docs/anchor.md).
  for (const model::TrialPoint& p : {cell, Point(76, 40, 0.5)}) {
    experiment::ExperimentSpec reduced = pe;
    reduced.bullet.coordinates = bullet_anchor::BulletCoordinates::kReduced;
    double t_max = 1e30, t_red = 1e30;
    model::TrialResult rm, rr;
    for (int r = 0; r < 3; ++r) {
      t_max = std::min(t_max, TimeBullet(pe, p, &rm));
      t_red = std::min(t_red, TimeBullet(reduced, p, &rr));
    }
    const double per_s = (t_red / rr.t_end) / (t_max / rm.t_end);
    std::printf(
        "| Bullet reduced / maximal coordinates (default solver), one trial at (%g, %g, %g): per "
        "trial; per simulated second "
        "| %.3f (%.0f ms for %.2f s vs %.0f ms for %.2f s); %.3f | - | - |\n",
        model::RadToDeg(p.wing_amplitude), model::RadToDeg(p.leg_amplitude), p.phase, t_red / t_max,
        t_red * 1e3, rr.t_end, t_max * 1e3, rm.t_end, per_s);
  }
}

void MujocoRows() {
  const experiment::ExperimentSpec pe = Paper();
  const model::TrialPoint cell = FailingCell();
  // MuJoCo against Bullet at their defaults (at most 1.5x), interleaved, fastest of 3,
  // on the same two cells.
  for (const model::TrialPoint& p : {cell, Point(76, 40, 0.5)}) {
    double t_mj = 1e30, t_bt = 1e30;
    model::TrialResult rm, rb;
    for (int r = 0; r < 3; ++r) {
      t_bt = std::min(t_bt, TimeBullet(pe, p, &rb));
      const double t0 = Now();
      rm = mujoco_anchor::RunMujocoTrial(pe, p);
      t_mj = std::min(t_mj, Now() - t0);
    }
    // Both start at the same instant; per simulated second as above (the outcome sets the length).
    const double per_s = (t_mj / rm.t_end) / (t_bt / rb.t_end);
    std::printf(
        "| MuJoCo default (dt %g s) / Bullet default (dt %g s), one trial at (%g, %g, %g): per "
        "trial; per simulated second "
        "| %.3f (%.0f ms for %.2f s vs %.0f ms for %.2f s); %.3f | <= 1.5 per simulated second | "
        "%s |\n",
        pe.mujoco.time_step, pe.bullet.time_step, model::RadToDeg(p.wing_amplitude),
        model::RadToDeg(p.leg_amplitude), p.phase, t_mj / t_bt, t_mj * 1e3, rm.t_end, t_bt * 1e3,
        rb.t_end, per_s, per_s <= 1.5 ? "yes" : "no");
  }
}

/// Repeated attempts: the template's five attempts against its single attempt per replicate (the
/// 80 paper cells, 4 replicates each of uniform noise spreading the phase over a leg period, so
/// failures run all five cycles).
void RepeatedRows() {
  model::RepeatedSettings r;
  r.noise = model::PeriodNoise::kUniform;
  r.wing_period_noise_sd = 0.2309;
  std::vector<tmpl::TrialSpec> single, repeated;
  for (const tmpl::TrialSpec& s : TemplateCells(model::Integrator::kAccurate)) {
    for (long rep = 0; rep < 4; ++rep) {
      single.push_back(s);
      tmpl::TrialSpec m = s;
      m.control.wing_cycle_periods = model::WingCyclePeriods(r, s.actuation, s.point, rep);
      repeated.push_back(m);
    }
  }
  // Each trial timed alone, the fastest of 3 interleaved rounds: a replicate that meets the
  // template's event cap (a chatter between its tips while the wings close, at some phases off the
  // paper's grid: docs/template.md) costs as much as a hundred others, so it is counted apart.
  std::vector<double> ts(single.size(), 1e30), tr(single.size(), 1e30), tp(single.size(), 1e30);
  std::vector<model::TrialResult> out_repeated(single.size());
  for (int round = 0; round < 3; ++round) {
    for (std::size_t i = 0; i < single.size(); ++i) {
      double t0 = Now();
      tmpl::RunTemplateTrial(single[i]);
      ts[i] = std::min(ts[i], Now() - t0);
      t0 = Now();
      out_repeated[i] = tmpl::RunTemplateTrial(repeated[i]);
      tr[i] = std::min(tr[i], Now() - t0);
      // The same cycles as single attempts at their phases: what the repeated trial adds.
      t0 = Now();
      for (const model::AttemptRecord& a : out_repeated[i].attempts) {
        tmpl::TrialSpec one = single[i];
        one.point.phase = a.phase;
        tmpl::RunTemplateTrial(one);
      }
      tp[i] = std::min(tp[i], Now() - t0);
    }
  }
  double t_single = 0, t_repeated = 0, t_single_ok = 0, t_repeated_ok = 0, t_phases = 0;
  std::size_t cycles = 0, capped = 0;
  for (std::size_t i = 0; i < single.size(); ++i) {
    t_single += ts[i];
    t_repeated += tr[i];
    t_phases += tp[i];
    cycles += out_repeated[i].attempts.size();
    if (out_repeated[i].outcome == model::Outcome::kEventCap) {
      ++capped;
      continue;
    }
    t_single_ok += ts[i];
    t_repeated_ok += tr[i];
  }
  const double ratio = t_repeated / t_single, ratio_ok = t_repeated_ok / t_single_ok;
  std::printf(
      "| template: repeated attempts (5 at most) / single attempt, per replicate, 80 paper cells x "
      "4 replicates | %.2f (%.1f ms vs %.1f ms; %.2f cycles run per replicate) | <= 6 | %s |\n",
      ratio, t_repeated * 1e3, t_single * 1e3,
      static_cast<double>(cycles) / static_cast<double>(out_repeated.size()),
      ratio <= 6 ? "yes" : "no");
  std::printf(
      "| template: the same without the %zu of %zu replicates that met the event cap | %.2f (%.1f "
      "ms vs %.1f ms) | - | - |\n",
      capped, out_repeated.size(), ratio_ok, t_repeated_ok * 1e3, t_single_ok * 1e3);
  std::printf(
      "| template: repeated attempts / the same cycles run as single attempts at their phases | "
      "%.3f (%.1f ms vs %.1f ms) | - | - |\n",
      t_repeated / t_phases, t_repeated * 1e3, t_phases * 1e3);
}

/// Bullet's repeated trial per simulated second against its single attempt (fastest of 3).
void RepeatedBulletRow() {
  model::RepeatedSettings r;
  r.noise = model::PeriodNoise::kUniform;
  r.wing_period_noise_sd = 0.2309;
  const experiment::ExperimentSpec pe = Paper();
  experiment::ExperimentSpec pr = pe;
  const model::TrialPoint cell = FailingCell();
  pr.control.wing_cycle_periods = model::WingCyclePeriods(r, pe.actuation, cell, 0);
  double t_one = 1e30, t_rep = 1e30;
  model::TrialResult one, rep;
  for (int round = 0; round < 3; ++round) {
    t_one = std::min(t_one, TimeBullet(pe, cell, &one));
    t_rep = std::min(t_rep, TimeBullet(pr, cell, &rep));
  }
  const double per_s = (t_rep / rep.t_end) / (t_one / one.t_end);
  std::printf(
      "| Bullet: repeated trial / single attempt per simulated second, (66, 20, 0.5) | %.3f (%.0f "
      "ms "
      "for %.2f s vs %.0f ms for %.2f s) | <= 1.1 | %s |\n",
      per_s, t_rep * 1e3, rep.t_end, t_one * 1e3, one.t_end, per_s <= 1.1 ? "yes" : "no");
}

void SweepRows() {
  // Sweeps: cells per second at 1 and 2 workers (RunSweep: Bullet's trials on worker processes, as
  // in `selfright run`; the template's and MuJoCo's on threads).
  const experiment::ExperimentSpec e = Paper();
  double tpl[2], anc[2], mjc[2];
  experiment::ExperimentSpec ea = e;
  ea.grid.wing_amplitude = {model::DegToRad(70), model::DegToRad(74), model::DegToRad(78),
                            model::DegToRad(80)};
  ea.grid.leg_amplitude = {model::DegToRad(30), model::DegToRad(50)};
  // Fastest of 3 interleaved rounds per thread count (a busy second core shows as a slow round).
  tpl[0] = tpl[1] = anc[0] = anc[1] = mjc[0] = mjc[1] = 0;
  for (int round = 0; round < 3; ++round) {
    for (int th = 1; th <= 2; ++th) {
      double t0 = Now();
      for (int r = 0; r < 5; ++r) app::RunSweep(e, model::Engine::kTemplate, {th, false});
      tpl[th - 1] =
          std::max(tpl[th - 1], 5.0 * static_cast<double>(model::CellCount(e.grid)) / (Now() - t0));
      t0 = Now();
      app::RunSweep(ea, model::Engine::kBullet, {th, false});
      anc[th - 1] =
          std::max(anc[th - 1], static_cast<double>(model::CellCount(ea.grid)) / (Now() - t0));
      t0 = Now();
      app::RunSweep(ea, model::Engine::kMujoco, {th, false});
      mjc[th - 1] =
          std::max(mjc[th - 1], static_cast<double>(model::CellCount(ea.grid)) / (Now() - t0));
    }
  }
  std::printf(
      "| template sweep: cells/s at 1 and 2 workers | %.0f, %.0f (x%.2f) | >= x1.8 | %s |\n",
      tpl[0], tpl[1], tpl[1] / tpl[0], tpl[1] / tpl[0] >= 1.8 ? "yes" : "no");
  std::printf("| Bullet sweep: cells/s at 1 and 2 workers | %.2f, %.2f (x%.2f) | >= x1.8 | %s |\n",
              anc[0], anc[1], anc[1] / anc[0], anc[1] / anc[0] >= 1.8 ? "yes" : "no");
  std::printf("| MuJoCo sweep: cells/s at 1 and 2 workers | %.2f, %.2f (x%.2f) | >= x1.8 | %s |\n",
              mjc[0], mjc[1], mjc[1] / mjc[0], mjc[1] / mjc[0] >= 1.8 ? "yes" : "no");
}

void CostGrowthRows() {
  const experiment::ExperimentSpec pe = Paper(), e = Paper();
  const model::TrialPoint cell = FailingCell();
  // Cost growth: time per trial as the simulated time grows (longer wing hold).
  for (double hold : {0.5, 1.0, 2.0, 4.0}) {
    std::vector<tmpl::TrialSpec> cells = TemplateCells(model::Integrator::kAccurate);
    double sim = 0;
    for (auto& c : cells) {
      c.actuation.wing_hold = hold;
      c.actuation.wing_period = 2.0 + hold;
    }
    std::vector<model::TrialResult> rs;
    const double t = TimeTemplate(cells, 3, &rs);
    for (const auto& r : rs) sim += r.t_end / static_cast<double>(rs.size());
    experiment::ExperimentSpec a = pe;
    a.actuation.wing_hold = hold;
    a.actuation.wing_period = 2.0 + hold;
    model::TrialResult ar;
    const double ta = TimeBullet(a, cell, &ar);
    std::printf(
        "| cost growth, wing hold %.1f s: template %.2f ms per trial (mean simulated %.2f s); "
        "anchor %.0f ms for %.2f s | - | - | - |\n",
        hold, 1e3 * t / static_cast<double>(cells.size()), sim, 1e3 * ta, ar.t_end);
  }
  // Cost growth with the grid: a template sweep of 80, 320 and 1280 cells.
  for (int k : {1, 2, 4}) {
    experiment::ExperimentSpec g = e;
    std::vector<double> w, l;
    for (int i = 0; i < 8 * k; ++i) w.push_back(model::DegToRad(66 + 14.0 * i / (8 * k - 1)));
    for (int i = 0; i < 5 * k; ++i) l.push_back(model::DegToRad(20 + 40.0 * i / (5 * k - 1)));
    g.grid.wing_amplitude = w;
    g.grid.leg_amplitude = l;
    const double t0 = Now();
    app::RunSweep(g, model::Engine::kTemplate, {2, false});
    const double t = Now() - t0;
    std::printf(
        "| cost growth, template sweep of %zu cells (2 workers) | %.3f s, %.2f ms per cell | "
        "linear | - |\n",
        model::CellCount(g.grid), t, 1e3 * t / static_cast<double>(model::CellCount(g.grid)));
  }
}

void MemoryRows(const char* self) {
  // Memory: peak resident memory of template `selfright run`s, in child processes.
  const long m10 = ProbeMemory(self, 10000, 1.0), m100 = ProbeMemory(self, 100000, 1.0),
             m10long = ProbeMemory(self, 10000, 4.0), m_map = ProbeMemory(self, 100000, 1.0, 1),
             m_million = ProbeMemory(self, 1000000, 1.0, 1);
  std::printf(
      "| memory: peak RSS of a template run, 10k / 100k cells | %.1f MiB / %.1f MiB | grows with "
      "cells | - |\n",
      static_cast<double>(m10) / 1024.0, static_cast<double>(m100) / 1024.0);
  std::printf(
      "| memory: 10k cells with 4x longer holds (more time steps) | %.1f MiB | same as 10k | %s "
      "|\n",
      static_cast<double>(m10long) / 1024.0,
      std::abs(static_cast<double>(m10long - m10)) <= 0.1 * static_cast<double>(m10) ? "yes"
                                                                                     : "no");
  std::printf(
      "| memory: peak RSS of a template run of one 100k-cell map (one phase) | %.1f MiB | "
      "< 200 MiB | %s |\n",
      static_cast<double>(m_map) / 1024.0, m_map < 200 * 1024 ? "yes" : "no");
  std::printf(
      "| memory: peak RSS of a template run of one 1,000,000-cell map (the grid cap) | %.1f MiB "
      "| < 1024 MiB | %s |\n",
      static_cast<double>(m_million) / 1024.0, m_million < 1024 * 1024 ? "yes" : "no");
}

int Table(const char* self) {
  // Line-buffered: the table takes many minutes, and each row should show as soon as it is measured
  // (a pipe or file would otherwise hold every row until exit).
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  std::printf("# selfright benchmark table\n\n");
  char host[256] = "?";
  gethostname(host, sizeof host);
  std::printf(
      "Machine: %u hardware threads (`nproc`), host %s. Command: "
      "`build/release/bench/selfright_bench --table`.\n\n",
      std::thread::hardware_concurrency(), host);
  std::printf("| measure | value | goal | met |\n| --- | --- | --- | --- |\n");

  std::vector<model::TrialResult> ref;
  const auto [t_eul, e_eul] = TemplateRows(ref);
  ToleranceRows(ref, t_eul, e_eul);
  AnchorOverheadRow();
  BulletAgainstLegacyRows();
  ReducedCoordinateRows();
  MujocoRows();
  RepeatedRows();
  RepeatedBulletRow();
  SweepRows();
  CostGrowthRows();
  MemoryRows(self);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "--table") return Table(argv[0]);
  if (argc >= 4 && std::string(argv[1]) == "--memory-probe")
    return MemoryProbe(std::atol(argv[2]), std::atof(argv[3]), argc >= 5 ? std::atoi(argv[4]) : 10);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
