// Barrier map, energy landscape and design analyses as results folders.
#include "experiments.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "cluster.h"
#include "compare/agreement.h"
#include "compare/format.h"
#include "compare/results.h"
#include "compare/svg.h"
#include "dynamics/barrier.h"
#include "dynamics/kinematics.h"
#include "dynamics/simulator.h"
#include "engine_registry.h"
#include "experiment/config.h"
#include "model/actuation.h"
#include "model/errors.h"
#include "model/grid.h"
#include "sweep.h"
#include "validity.h"

namespace selfright::app {

namespace fs = std::filesystem;

namespace {

using compare::G;
using compare::Mj;

model::InputError CommandLineError(const std::string& key, const std::string& value,
                                   const std::string& why) {
  return model::InputError({model::InputProblem{"<command line>", 0, 0, key, value, why}});
}

/// The results folder of an analysis: files written as they are made, manifest.json last.
class Folder {
 public:
  Folder(const experiment::ExperimentSpec& spec, const RunOptions& opt)
      : spec_(spec),
        started_(compare::UtcNow()),
        folder_(OutFolder(opt.out, spec, started_), OutputFolder::Use::kNew),
        dir_(folder_.path()) {
    fs::create_directories(dir_ / "figures");
  }
  /// Writes a file; a figure (.svg) also as PNG and PDF when [output] figure_formats asks.
  void Write(const std::string& rel, const std::string& text) {
    if (fs::path(rel).extension() == ".svg") {
      WriteFigures(dir_, {{rel, text}}, spec_.output);
      return;
    }
    fs::create_directories((dir_ / rel).parent_path());
    compare::WriteFileAtomic((dir_ / rel).string(), text);
  }
  void Finish(std::size_t cells, int threads, const nlohmann::json& files) {
    nlohmann::json m =
        compare::MakeManifest(BuildInfo(), spec_, threads, started_, compare::UtcNow(), cells);
    m["analysis"] = experiment::AnalysisKindName(spec_.analysis.kind);
    m["files"] = files;
    Write("manifest.json", m.dump(2) + "\n");
  }
  std::string Provenance() const { return ProvenanceMarkdown(spec_); }
  const fs::path& dir() const { return dir_; }

 private:
  const experiment::ExperimentSpec& spec_;
  std::string started_;
  OutputFolder folder_;  ///< created, checked and locked before anything is written
  fs::path dir_;
};

// ---------------------------------------------------------------- barrier map (Fig. 4B)
/// Steps between neighbouring cells of the barrier map: along the wing angle, and along the
/// leg angle away from 0; rises, flats and the smallest |theta_L| where a step rises.
struct BarrierSteps {
  std::size_t w_steps = 0, w_rise = 0, w_flat = 0, l_steps = 0, l_rise = 0, l_flat = 0;
  double first_leg_rise =
      compare::kNaN;  ///< deg, smallest |theta_L| where a step away from 0 rises
};

BarrierSteps CountBarrierSteps(const std::vector<double>& wdeg, const std::vector<double>& ldeg,
                               const std::vector<std::vector<double>>& value) {
  BarrierSteps st;
  // The paper: the barrier decreases with both wing and leg angles (Fig. 4B), i.e. with
  // theta_W and with |theta_L| (the lower side is the one the leg leans toward).
  // A rise smaller than kFlat counts as flat (a zero barrier on both sides of a step: the CoM
  // already beyond the tip).
  constexpr double kFlat = 1e-12;  // J
  for (std::size_t l = 0; l < ldeg.size(); ++l) {
    for (std::size_t w = 0; w + 1 < wdeg.size(); ++w, ++st.w_steps) {
      const double d = value[l][w + 1] - value[l][w];
      st.w_rise += d > kFlat, st.w_flat += std::abs(d) <= kFlat;
    }
  }
  for (std::size_t w = 0; w < wdeg.size(); ++w) {
    for (std::size_t l = 0; l + 1 < ldeg.size(); ++l) {
      const bool outward =
          std::abs(ldeg[l + 1]) > std::abs(ldeg[l]);  // moving away from theta_L = 0
      const std::size_t from = outward ? l : l + 1, to = outward ? l + 1 : l;
      const double d = value[to][w] - value[from][w];
      ++st.l_steps;
      st.l_flat += std::abs(d) <= kFlat;
      if (d > kFlat) {
        ++st.l_rise;
        if (std::isnan(st.first_leg_rise) || std::abs(ldeg[from]) < st.first_leg_rise)
          st.first_leg_rise = std::abs(ldeg[from]);
      }
    }
  }
  return st;
}

std::string BarrierReport(const experiment::ExperimentSpec& spec, const std::vector<double>& wdeg,
                          const std::vector<double>& ldeg, const BarrierSteps& st,
                          std::size_t infeasible, const std::string& provenance) {
  std::ostringstream md;
  md << "# selfright: " << spec.name
     << " (potential energy barrier, Fig. 4B)\n\n![E_barrier](figures/barrier_map.svg)\n\n"
     << "E_barrier over " << wdeg.size() << " wing angles (" << G(wdeg.front()) << " to "
     << G(wdeg.back()) << " deg) x " << ldeg.size() << " leg angles (" << G(ldeg.front()) << " to "
     << G(ldeg.back()) << " deg); table: `barrier_map.csv`.\n\n"
     << "The paper (Sec. V.A): the barrier decreases with both wing and leg angles. Steps between "
        "neighbouring cells:\n\n"
     << "| along | steps | falls | flat (both zero) | rises |\n| --- | --- | --- | --- | --- |\n"
     << "| wing angle, increasing | " << st.w_steps << " | " << st.w_steps - st.w_rise - st.w_flat
     << " | " << st.w_flat << " | " << st.w_rise << " |\n"
     << "| leg angle, away from 0 (either side) | " << st.l_steps << " | "
     << st.l_steps - st.l_rise - st.l_flat << " | " << st.l_flat << " | " << st.l_rise << " |\n\n";
  if (st.l_rise > 0) {
    md << "The barrier rises again with the leg angle from |theta_L| = " << G(st.first_leg_rise)
       << " deg on (at some wing angle): leaning the leg further lowers the resting CoM more than "
          "the crest.\n\n";
  }
  md << "Cells whose CoM lies outside the tips (infeasible, Sec. VII): " << infeasible << ".\n\n"
     << provenance;
  return md.str();
}

int BarrierMap(const experiment::ExperimentSpec& spec, const RunOptions& opt) {
  Folder f(spec, opt);
  const auto& a = spec.analysis;
  const auto& rb = spec.robot;
  std::vector<double> wdeg, ldeg;
  for (double w : a.barrier_wing_angle) wdeg.push_back(model::RadToDeg(w));
  for (double l : a.barrier_leg_angle) ldeg.push_back(model::RadToDeg(l));
  std::vector<std::vector<double>> value(ldeg.size(), std::vector<double>(wdeg.size()));
  std::ostringstream csv;
  csv << "wing_angle_deg,leg_angle_deg,E_barrier_J,E_barrier_left_J,E_barrier_right_J,feasible\n";
  std::size_t infeasible = 0;
  for (std::size_t l = 0; l < ldeg.size(); ++l) {
    for (std::size_t w = 0; w < wdeg.size(); ++w) {
      const tmpl::BarrierParams p{
          a.barrier_wing_angle[w], a.barrier_leg_angle[l], rb.body_mass, rb.leg_mass,
          rb.wing_length,          rb.leg_length};
      const tmpl::Barrier b = tmpl::CalcBarrier(p, rb.gravity);
      const bool feasible = tmpl::IsFeasible(p);
      infeasible += !feasible;
      value[l][w] = b.value;
      csv << model::FormatDouble(wdeg[w]) << "," << model::FormatDouble(ldeg[l]) << ","
          << model::FormatDouble(b.value) << "," << model::FormatDouble(b.left) << ","
          << model::FormatDouble(b.right) << "," << (feasible ? "true" : "false") << "\n";
    }
  }
  f.Write("barrier_map.csv", csv.str());
  f.Write(
      "figures/barrier_map.svg",
      compare::HeatmapSvg("E_barrier (Fig. 4B): M " + G(rb.body_mass) + " kg, m " + G(rb.leg_mass) +
                              " kg, R " + G(rb.wing_length) + " m, r " + G(rb.leg_length) + " m",
                          "wing angle theta_W (deg)", wdeg, "leg angle theta_L (deg)", ldeg, value,
                          "E_barrier (mJ)", 1e3, false));
  const BarrierSteps st = CountBarrierSteps(wdeg, ldeg, value);
  const std::string report = BarrierReport(spec, wdeg, ldeg, st, infeasible, f.Provenance());
  f.Write("report.md", report);
  const nlohmann::json summary{
      {"wing_steps", st.w_steps},
      {"wing_steps_rising", st.w_rise},
      {"wing_steps_flat", st.w_flat},
      {"leg_steps", st.l_steps},
      {"leg_steps_rising", st.l_rise},
      {"leg_steps_flat", st.l_flat},
      {"first_leg_rise_abs_deg",
       std::isnan(st.first_leg_rise) ? nlohmann::json(nullptr) : nlohmann::json(st.first_leg_rise)},
      {"infeasible_cells", infeasible}};
  f.Write("summary.json", summary.dump(2) + "\n");
  f.Finish(wdeg.size() * ldeg.size(), 1,
           {{"barrier_map.csv", "E_barrier and both sides per wing and leg angle"},
            {"summary.json", "the monotonicity counts"},
            {"report.md", "the figure and the paper's claim"},
            {"figures/", "barrier_map.svg"}});
  std::printf(
      "barrier map: %zu x %zu angles; rises with wing angle on %zu of %zu steps, with |leg angle| "
      "on %zu of %zu; %s\n",
      wdeg.size(), ldeg.size(), st.w_rise, st.w_steps, st.l_rise, st.l_steps,
      (f.dir() / "report.md").string().c_str());
  return 0;
}

// ---------------------------------------------------------------- energy landscape (Fig. 5)
// Fig. 5's window: the two humps of the landscape lie at +-(90 deg - theta_W), within 45 deg for
// the paper's wing amplitudes (>= 66 deg, Fig. 7 grid).
constexpr int kRollWindowDeg = 45;

struct Instant {
  const char* name;
  double t;
};

/// Roll and energy at t, linear between the trajectory samples around it (the template records
/// flight, which it solves in closed form, only at its ends; its energy is constant there).
struct StateAt {
  double roll = 0, energy = 0;
};
StateAt Interpolate(const std::vector<model::TrajectorySample>& traj, double t) {
  const auto e = [](const model::TrajectorySample& s) { return s.kinetic + s.potential; };
  if (t <= traj.front().t) return {traj.front().roll, e(traj.front())};
  for (std::size_t i = 1; i < traj.size(); ++i) {
    if (traj[i].t >= t) {
      const auto &a = traj[i - 1], &b = traj[i];
      const double u = b.t > a.t ? (t - a.t) / (b.t - a.t) : 1.0;
      return {a.roll + u * (b.roll - a.roll), e(a) + u * (e(b) - e(a))};
    }
  }
  return {traj.back().roll, e(traj.back())};
}

/// The landscape at each instant of one trial (a curve each, into landscape.csv too) and the
/// trial's energy there (a dot each).
void LandscapeAtInstants(const experiment::ExperimentSpec& spec, model::Engine engine, double phase,
                         const model::ActuationProfile& prof, double half, double wing_mass,
                         double collision_dE, const std::vector<model::TrajectorySample>& traj,
                         const std::vector<Instant>& instants, std::ostringstream& lcsv,
                         std::vector<compare::Curve>& curves, std::vector<compare::Dot>& dots,
                         std::map<std::string, double>& energy_at) {
  const char* colours[] = {"#1f4e9e", "#4f8fd8", "#8cc0f0"};
  for (std::size_t i = 0; i < instants.size(); ++i) {
    const Instant& in = instants[i];
    if (in.t > traj.back().t) continue;
    StateAt s = Interpolate(traj, in.t);
    // The template samples a collision's instant before its impulse: add the impulse's
    // energy change (the anchor's sample is after the step that held the contact).
    if (std::string(in.name) == "collision") s.energy += collision_dE;
    // The motor angles at the instant from the profiles both engines follow (the anchor's
    // ramped).
    const double tw = half > 0 ? prof.wing().RampedAngle(in.t, 2 * half) : prof.wing().Angle(in.t);
    const double tl = half > 0 ? prof.leg().RampedAngle(in.t, 2 * half) : prof.leg().Angle(in.t);
    compare::Curve c{std::string("landscape at ") + in.name, colours[i], i > 0, {}};
    for (int d = -kRollWindowDeg; d <= kRollWindowDeg; ++d) {
      const double roll = model::DegToRad(d);
      const double pe = LandscapePotential(spec.robot, tw, tl, roll, wing_mass,
                                           IsAnchor(engine) ? spec.anchor.leg_link_mass : 0.0);
      c.points.push_back({static_cast<double>(d), pe * 1e3});
      lcsv << model::EngineName(engine) << "," << model::FormatDouble(phase) << "," << in.name
           << "," << model::FormatDouble(in.t) << "," << d << "," << model::FormatDouble(pe)
           << "\n";
    }
    curves.push_back(std::move(c));
    dots.push_back({std::string("energy at ") + in.name,
                    i == 0   ? "#d01010"
                    : i == 1 ? "#ff8080"
                             : "#ffd0d0",
                    model::RadToDeg(s.roll), s.energy * 1e3});
    energy_at[in.name] = s.energy;
  }
}

/// One engine's trial at one phase: its figure, trajectory, report row and JSON.
void LandscapeTrial(Folder& f, const experiment::ExperimentSpec& spec, model::Engine engine,
                    double phase, std::ostringstream& md, std::ostringstream& lcsv,
                    nlohmann::json& trials) {
  model::TrialPoint p = spec.point;
  p.phase = phase;
  std::vector<model::TrajectorySample> traj;
  model::TrialResult r;
  double wing_mass = 0, t_collision = -1, collision_dE = 0;
  const model::ActuationProfile prof(spec.actuation, p, spec.control.single_stroke, false);
  const double half = IsAnchor(engine) ? 0.5 * spec.anchor.motor_ramp : 0.0;
  if (engine == model::Engine::kTemplate) {
    r = RunEngineTrial(engine, spec, p, &traj);
    for (const auto& e : r.events) {
      if (e.kind == model::EventKind::kCollision && e.t > prof.t_wing_stop()) {
        t_collision = e.t;
        collision_dE = e.dE;
        break;
      }
    }
  } else {
    r = RunEngineTrial(engine, spec, p, &traj, 5e-4);
    wing_mass = spec.anchor.wing_mass;
    for (const auto& e : r.events) {
      if (e.kind == model::EventKind::kContactOnset && model::IsWingTip(e.tip) &&
          e.t > prof.t_wing_stop() + half) {
        t_collision = e.t;
        break;
      }
    }
  }
  if (traj.empty()) return;
  const int k1 = prof.first_stroke();
  const double t_leg_stop =
      k1 >= 0 ? prof.strokes()[static_cast<std::size_t>(k1)].t_stop + half : -1;
  std::vector<Instant> instants{{"wing stop", prof.t_wing_stop() + half}};
  if (t_collision > 0) instants.push_back({"collision", t_collision});
  if (t_leg_stop > 0) instants.push_back({"leg stop", t_leg_stop});
  std::vector<compare::Curve> curves;
  std::vector<compare::Dot> dots;
  std::map<std::string, double> energy_at;
  LandscapeAtInstants(spec, engine, phase, prof, half, wing_mass, collision_dE, traj, instants,
                      lcsv, curves, dots, energy_at);
  // The energy scale of the figure: the landscapes and the dots, not the climb from the closed
  // wings at t = 0 (drawn on the bottom edge).
  double y_lo = std::numeric_limits<double>::infinity(), y_hi = -y_lo;
  for (const auto& c : curves) {
    for (const auto& pt : c.points)
      y_lo = std::min(y_lo, pt.second), y_hi = std::max(y_hi, pt.second);
  }
  for (const auto& d : dots) y_lo = std::min(y_lo, d.y), y_hi = std::max(y_hi, d.y);
  compare::Curve path{"mechanical energy (trajectory)", "#d01010", false, {}};
  for (const auto& s : traj) {
    if (std::abs(model::RadToDeg(s.roll)) <= kRollWindowDeg)
      path.points.push_back({model::RadToDeg(s.roll), (s.kinetic + s.potential) * 1e3});
  }
  curves.push_back(std::move(path));
  const double pad = std::max(2.0, 0.05 * (y_hi - y_lo));
  const std::string tag = std::string(model::EngineName(engine)) + "_phase_" + G(phase);
  const std::string fig = "figures/landscape_" + tag + ".svg";
  f.Write(fig, compare::CurvesSvg(std::string(model::EngineName(engine)) + ", phase " + G(phase) +
                                      ": " + model::OutcomeName(r.outcome),
                                  "body roll (deg)", "energy (mJ)", curves, dots, y_lo - pad,
                                  y_hi + pad));
  f.Write("trajectory_" + tag + ".csv", compare::TrajectoryCsv(traj));
  const auto e_at = [&](const char* k) {
    return energy_at.count(k) ? Mj(energy_at[k]) : std::string("n/a");
  };
  md << "| " << model::EngineName(engine) << " | " << G(phase) << " | "
     << model::OutcomeName(r.outcome) << " | " << Mj(r.budget.margin) << " | " << e_at("wing stop")
     << " | " << e_at("collision") << " | " << e_at("leg stop") << " | [" << tag << "](" << fig
     << ") |\n";
  nlohmann::json j = compare::TrialJson(p, r);
  j.erase("events");
  trials.push_back(j);
}

int EnergyLandscape(const experiment::ExperimentSpec& spec, const RunOptions& opt) {
  Folder f(spec, opt);
  std::ostringstream md, lcsv;
  md << "# selfright: " << spec.name
     << " (energy landscape, Fig. 5)\n\nThe system's mechanical energy (red) over the potential "
     << "energy landscape against body roll (blue: the landscape at the instant named, for the "
        "wing and leg angles of that "
     << "instant; the robot resting on its lower wing tip). Wing amplitude "
     << G(model::RadToDeg(spec.point.wing_amplitude)) << " deg, leg amplitude "
     << G(model::RadToDeg(spec.point.leg_amplitude))
     << " deg. Roll: positive clockwise as drawn.\n\n"
     << "| engine | phase | outcome | E_cum - E_barrier (mJ) | E at wing stop (mJ) | E at "
        "collision (mJ) | E at leg stop (mJ) | figure |\n"
     << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  lcsv << "engine,phase,instant,t_s,roll_deg,potential_J\n";
  nlohmann::json trials = nlohmann::json::array();
  for (const model::Engine engine : spec.engines) {
    for (const double phase : spec.analysis.landscape_phases) {
      LandscapeTrial(f, spec, engine, phase, md, lcsv, trials);
    }
  }
  md << "\nLandscapes: `landscape.csv`; trajectories: `trajectory_*.csv`; trials: `trials.json`. "
        "The anchor's landscape adds "
        "its wing rods' mass at mid-wing.\n\n"
     << f.Provenance();
  f.Write("landscape.csv", lcsv.str());
  f.Write("trials.json", trials.dump(2) + "\n");
  f.Write("report.md", md.str());
  f.Finish(trials.size(), 1,
           {{"landscape.csv", "potential over body roll at each instant"},
            {"trajectory_*.csv", "each trial's trajectory"},
            {"trials.json", "each trial's outcome and budget"},
            {"report.md", "figures and energies"},
            {"figures/", "landscape_*.svg"}});
  std::printf("energy landscape: %zu trials; %s\n", trials.size(),
              (f.dir() / "report.md").string().c_str());
  return 0;
}

// ---------------------------------------------------------------- design (Sec. VII)
struct DesignParam {
  const char* name;  // as in the config
  double model::RobotParams::*field;
};
const DesignParam kDesignParams[] = {{"body_mass_kg", &model::RobotParams::body_mass},
                                     {"leg_mass_kg", &model::RobotParams::leg_mass},
                                     {"wing_length_m", &model::RobotParams::wing_length},
                                     {"leg_length_m", &model::RobotParams::leg_length}};

// dE/d ln p below this counts as zero: 1e-9 J, as the report's energy ties (compare/analysis.cpp).
constexpr double kFlatDerivative = 1e-9;  // J per unit ln p

/// The template's whole attempt at a cell, and with each design parameter scaled up and down.
struct DesignCell {
  model::TrialResult base;
  std::vector<model::TrialResult> up, down;
};

/// One design parameter's sensitivity over the grid: its rows of sensitivity.csv and of the
/// report, a figure per phase, and its summary (returned).
nlohmann::json DesignParamRows(Folder& f, const experiment::ExperimentSpec& spec, std::size_t k,
                               const std::vector<DesignCell>& cells, const std::vector<double>& wv,
                               const std::vector<double>& lv, const std::set<double>& phases,
                               double h, std::ostringstream& csv, std::ostringstream& md) {
  const std::size_t n = cells.size();
  std::vector<double> de, db;
  std::size_t pos_e = 0, pos_b = 0, pos_m = 0, changes = 0;
  std::map<double, std::vector<std::vector<double>>> field;
  for (double ph : phases)
    field[ph].assign(lv.size(), std::vector<double>(wv.size(), compare::kNaN));
  for (std::size_t c = 0; c < n; ++c) {
    const DesignCell& cl = cells[c];
    const model::TrialPoint p = model::CellPoint(spec.grid, c);
    const auto& up = cl.up[k].budget;
    const auto& dn = cl.down[k].budget;
    const double d_e = (up.E_cum - dn.E_cum) / (2 * h),
                 d_b = (up.E_barrier - dn.E_barrier) / (2 * h),
                 d_m = (up.margin - dn.margin) / (2 * h);
    const bool change =
        cl.up[k].outcome != cl.base.outcome || cl.down[k].outcome != cl.base.outcome;
    de.push_back(d_e), db.push_back(d_b);
    // A derivative within kFlatDerivative of zero is no sign (round-off of equal energies).
    pos_e += d_e > kFlatDerivative, pos_b += d_b > kFlatDerivative, pos_m += d_m > kFlatDerivative,
        changes += change;
    const double wd = model::RadToDeg(p.wing_amplitude), ld = model::RadToDeg(p.leg_amplitude);
    const auto l =
        static_cast<std::size_t>(std::lower_bound(lv.begin(), lv.end(), ld) - lv.begin());
    const auto w =
        static_cast<std::size_t>(std::lower_bound(wv.begin(), wv.end(), wd) - wv.begin());
    field[p.phase][l][w] = d_e;
    csv << c << "," << model::FormatDouble(wd) << "," << model::FormatDouble(ld) << ","
        << model::FormatDouble(p.phase) << "," << kDesignParams[k].name << ","
        << model::OutcomeName(cl.base.outcome) << "," << (change ? "true" : "false") << ","
        << model::FormatDouble(cl.base.budget.E_cum) << "," << model::FormatDouble(d_e) << ","
        << model::FormatDouble(d_b) << "," << model::FormatDouble(d_m) << "\n";
  }
  const double me = compare::Median(de), mb = compare::Median(db);
  md << "| " << kDesignParams[k].name << " | " << n << " | " << pos_e << " | " << Mj(me) << " | "
     << pos_b << " | " << Mj(mb) << " | " << pos_m << " | " << changes << " |\n";
  const nlohmann::json row{{"parameter", kDesignParams[k].name}, {"cells", n},
                           {"dE_cum_positive", pos_e},           {"dE_cum_median_J", me},
                           {"dE_barrier_positive", pos_b},       {"dE_barrier_median_J", mb},
                           {"dmargin_positive", pos_m},          {"outcome_changes", changes}};
  for (const auto& [ph, fl] : field) {
    const std::string fig =
        std::string("figures/dEcum_dln_") + kDesignParams[k].name + "_phase_" + G(ph) + ".svg";
    f.Write(fig, compare::HeatmapSvg(
                     std::string("dE_cum / d ln ") + kDesignParams[k].name + ", phase " + G(ph),
                     "wing opening amplitude (deg)", wv, "leg oscillation amplitude (deg)", lv, fl,
                     "mJ per unit ln p", 1e3, true));
  }
  return row;
}

/// Every cell's trial at the design and with each parameter scaled by 1 +- h.
std::vector<DesignCell> DesignCells(const experiment::ExperimentSpec& spec, double h, int threads) {
  std::vector<DesignCell> cells(model::CellCount(spec.grid));
  ParallelFor(cells.size(), threads, [&](std::size_t c) {
    const experiment::ExperimentSpec e = experiment::SpecForCell(spec, c);
    const model::TrialPoint p = model::CellPoint(spec.grid, c);
    cells[c].base = tmpl::RunTemplateTrial(TemplateTrialSpec(e, p));
    for (const DesignParam& dp : kDesignParams) {
      for (const double s : {1.0 + h, 1.0 - h}) {
        experiment::ExperimentSpec x = e;
        x.robot.*dp.field *= s;
        (s > 1 ? cells[c].up : cells[c].down)
            .push_back(tmpl::RunTemplateTrial(TemplateTrialSpec(x, p)));
      }
    }
  });
  return cells;
}

int Design(const experiment::ExperimentSpec& spec, const RunOptions& opt) {
  Folder f(spec, opt);
  const auto& a = spec.analysis;
  // 1. Sign verdicts of the partial derivatives of E_barrier (the paper's analysis).
  const tmpl::DesignVerdict v =
      tmpl::RunDesignAnalysis(spec.robot, tmpl::DesignBounds{}, a.design_samples,
                              static_cast<std::uint64_t>(a.design_seed));
  nlohmann::json verdicts = nlohmann::json::array();
  for (std::size_t k = 0; k < 6; ++k) {
    verdicts.push_back({{"parameter", tmpl::kBarrierParamNames[k]},
                        {"min", v.min[k]},
                        {"max", v.max[k]},
                        {"verdict", v.verdict[k]}});
  }
  // 2. Sensitivity of E_cum (and E_barrier, the margin) to each parameter over the grid, by
  // central differences at p (1 +- h) of the template's whole attempt.
  const double h = a.design_relative_step;
  const std::size_t n = model::CellCount(spec.grid), np = std::size(kDesignParams);
  const int threads = ResolveThreads(opt.threads);
  const std::vector<DesignCell> cells = DesignCells(spec, h, threads);

  std::ostringstream csv;
  csv << "cell_index,wing_amplitude_deg,leg_amplitude_deg,phase,parameter,outcome,outcome_changes,"
         "E_cum_J,dE_cum_dlnp_J,"
         "dE_barrier_dlnp_J,dmargin_dlnp_J\n";
  std::set<double> wings, legs, phases;
  for (std::size_t c = 0; c < n; ++c) {
    const model::TrialPoint p = model::CellPoint(spec.grid, c);
    wings.insert(model::RadToDeg(p.wing_amplitude)), legs.insert(model::RadToDeg(p.leg_amplitude)),
        phases.insert(p.phase);
  }
  const std::vector<double> wv(wings.begin(), wings.end()), lv(legs.begin(), legs.end());
  nlohmann::json sens = nlohmann::json::array();
  std::ostringstream md;
  md << "# selfright: " << spec.name
     << " (design, Sec. VII)\n\n## Partial derivatives of E_barrier\n\n"
     << v.samples << " feasible random designs (seed " << a.design_seed
     << "; theta_W in (0, 90) deg, |theta_L| <= 90 deg, M, m, R, r in "
     << "[0.25, 4] x the paper's, log-uniform).\n\n| parameter | min | max | verdict |\n| --- | "
        "--- | --- | --- |\n";
  for (std::size_t k = 0; k < 6; ++k) {
    md << "| " << tmpl::kBarrierParamNames[k] << " | " << G(v.min[k], 4) << " | " << G(v.max[k], 4)
       << " | " << v.verdict[k] << " |\n";
  }
  md << "\n## Sensitivity of E_cum over the grid (the paper did not study it)\n\ndE/d ln p = p "
        "dE/dp by central differences at "
     << "p (1 +- " << G(h) << "), template whole attempt, " << n
     << " cells; in mJ per unit relative change of p. A cell whose "
     << "outcome differs between p (1 - h), p and p (1 + h) straddles a boundary or an event "
        "change, where E_cum jumps.\n\n"
     << "| parameter | cells | dE_cum/d ln p > 0 (by > 1e-9 J) | median (mJ) | dE_barrier/d ln p > "
        "0 | median (mJ) | d margin/d ln p > 0 | outcome changes |\n"
     << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (std::size_t k = 0; k < np; ++k) {
    sens.push_back(DesignParamRows(f, spec, k, cells, wv, lv, phases, h, csv, md));
  }
  md << "\nPer cell: `sensitivity.csv`; maps: `figures/dEcum_dln_*.svg`.\n\n" << f.Provenance();
  f.Write("sensitivity.csv", csv.str());
  f.Write("design.json", nlohmann::json{{"barrier_verdicts", verdicts},
                                        {"samples", v.samples},
                                        {"rejected", v.rejected},
                                        {"sensitivity", sens}}
                                 .dump(2) +
                             "\n");
  f.Write("report.md", md.str());
  f.Finish(n, threads,
           {{"design.json", "E_barrier verdicts and the E_cum sensitivity summary"},
            {"sensitivity.csv", "per cell and parameter"},
            {"report.md", "tables"},
            {"figures/", "dEcum_dln_*.svg"}});
  std::printf("design: %ld designs; E_cum sensitivity over %zu cells x %zu parameters; %s\n",
              v.samples, n, np, (f.dir() / "report.md").string().c_str());
  return v.samples == a.design_samples ? 0 : 1;
}

}  // namespace

double LandscapePotential(const model::RobotParams& robot, double theta_w, double theta_l,
                          double roll, double wing_mass, double leg_link_mass) {
  const tmpl::Kinematics k = tmpl::CalcKinematics(robot, tmpl::Vec3(0, 0, roll), tmpl::Vec3::Zero(),
                                                  tmpl::Drive{theta_w, 0, theta_l, 0});
  const double lift = -std::min(k.tip[0].p.y(), k.tip[1].p.y());  // the lower tip on the ground
  double pe =
      robot.gravity * (robot.body_mass * (k.p_B.y() + lift) + robot.leg_mass * (k.p_L.y() + lift));
  for (const auto& tip : k.tip)
    pe += robot.gravity * wing_mass * (0.5 * (k.p_B.y() + tip.p.y()) + lift);
  pe += robot.gravity * leg_link_mass * (0.5 * (k.p_B.y() + k.p_L.y()) + lift);
  return pe;
}

int RunAnalysisJob(const experiment::ExperimentSpec& spec, const RunOptions& opt) {
  if (spec.analysis.kind == experiment::AnalysisKind::kSweep) return RunJob(spec, opt);
  if (opt.shard.count > 1) {
    throw CommandLineError("--shard",
                           std::to_string(opt.shard.index) + "/" + std::to_string(opt.shard.count),
                           std::string("shards split sweeps; analysis.kind = \"") +
                               experiment::AnalysisKindName(spec.analysis.kind) +
                               "\" runs whole (allowed: no --shard)");
  }
  if (cluster::Current().size > 1) {
    throw CommandLineError("mpirun", std::to_string(cluster::Current().size) + " ranks",
                           std::string("MPI spreads sweeps; analysis.kind = \"") +
                               experiment::AnalysisKindName(spec.analysis.kind) +
                               "\" runs in one process");
  }
  if (opt.resume || opt.refine > 0) {
    throw CommandLineError(opt.resume ? "--resume" : "--refine",
                           opt.resume ? "true" : std::to_string(opt.refine),
                           std::string("applies to sweeps only, not analysis.kind = \"") +
                               experiment::AnalysisKindName(spec.analysis.kind) + "\"");
  }
  switch (spec.analysis.kind) {
    case experiment::AnalysisKind::kBarrierMap:
      return BarrierMap(spec, opt);
    case experiment::AnalysisKind::kEnergyLandscape:
      return EnergyLandscape(spec, opt);
    case experiment::AnalysisKind::kDesign:
      return Design(spec, opt);
    case experiment::AnalysisKind::kValidity:
      return Validity(spec, opt);
    case experiment::AnalysisKind::kSweep:
      break;  // returned above
  }
  return 1;
}

}  // namespace selfright::app
