// The config schema table (config_schema.h): every key with its range and its place in the spec.
#include "config_schema.h"

#include <map>
#include <type_traits>
#include <utility>

#include "model/engines.h"
#include "model/frames.h"

namespace selfright::experiment::config_detail {

using namespace model;   // the template's parameters and the engine list
using namespace anchor;  // each engine's settings, which the schema reads and writes
using namespace bullet_anchor;
using namespace mujoco_anchor;

bool IsExperimentName(const std::string& v) {
  // The name becomes part of a folder name (results/NAME-TIME): portable file-name characters
  // only, and short enough that the folder and its files stay under common path limits.
  if (v.empty() || v.size() > kMaxExperimentNameLength || v.front() == '.' || v.front() == '-')
    return false;
  for (const char c : v) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

const std::vector<KeySpec>& Schema() {
  static const std::vector<KeySpec> schema = [] {
    std::vector<KeySpec> s;
    const double deg = DegToRad(1.0);
    // The engines' settings tables are named as the engines are (model/engines.h).
    const std::string bullet = EngineName(Engine::kBullet), mujoco = EngineName(Engine::kMujoco);
    auto dbl = [&](std::string t, std::string n, Range r, double scale,
                   std::function<double&(ExperimentSpec&)> f) {
      KeySpec k{std::move(t),
                std::move(n),
                Kind::kDouble,
                r,
                scale,
                {},
                std::move(f),
                {},
                {},
                {},
                {},
                {},
                {},
                {}};
      s.push_back(std::move(k));
    };
    auto axis = [&](std::string n, Range r, double scale,
                    std::function<std::vector<double>&(ExperimentSpec&)> f,
                    std::string table = "grid") {
      KeySpec k{std::move(table), std::move(n), Kind::kAxis, r,  scale, {}, {},
                std::move(f),     {},           {},          {}, {},    {}, {}};
      s.push_back(std::move(k));
    };
    auto text = [&](std::string t, std::string n, std::vector<std::string> choices,
                    std::function<std::string(const ExperimentSpec&)> get,
                    std::function<bool(ExperimentSpec&, const std::string&)> set) {
      KeySpec k{std::move(t),
                std::move(n),
                Kind::kString,
                {},
                1.0,
                std::move(choices),
                {},
                {},
                std::move(get),
                std::move(set),
                {},
                {},
                {},
                {}};
      s.push_back(std::move(k));
    };
    // A key naming one of an enum's values, spelled by the enum's name table (model/
    // vocabulary.h); `field(e)` is the member, a generic lambda so the same accessor reads a
    // const spec and writes a mutable one.
    auto choice = [&](std::string t, std::string n, const auto& table, auto field) {
      text(
          std::move(t), std::move(n), NamesOf(table),
          [=](const ExperimentSpec& e) { return std::string(NameIn(table, field(e))); },
          [=](ExperimentSpec& e, const std::string& v) {
            const auto found = FindName(table, v);
            if (found) field(e) = *found;
            return found.has_value();
          });
    };
    auto flag = [&](std::string t, std::string n, std::function<bool&(ExperimentSpec&)> f) {
      KeySpec k{std::move(t), std::move(n), Kind::kBool, {},           1,  {}, {},
                {},           {},           {},          std::move(f), {}, {}, {}};
      s.push_back(std::move(k));
    };
    // An integer key; `field(e)` is the member (int, long or double), read and written as long.
    auto integer = [&](std::string t, std::string n, Range r, auto field) {
      KeySpec k{std::move(t),
                std::move(n),
                Kind::kInt,
                r,
                1,
                {},
                {},
                {},
                {},
                {},
                {},
                [=](const ExperimentSpec& e) { return static_cast<long>(field(e)); },
                [=](ExperimentSpec& e, long v) {
                  using T = std::remove_reference_t<decltype(field(e))>;
                  field(e) = static_cast<T>(v);
                },
                {}};
      s.push_back(std::move(k));
    };
    text(
        "experiment", "name", {}, [](const ExperimentSpec& e) { return e.name; },
        [](ExperimentSpec& e, const std::string& v) {
          e.name = v;
          return IsExperimentName(v);
        });
    // Robot (Fig. 2A).
    dbl("robot", "body_mass_kg", Closed(1e-4, 1e3), 1,
        [](ExperimentSpec& e) -> double& { return e.robot.body_mass; });
    dbl("robot", "leg_mass_kg", Closed(1e-5, 1e3), 1,
        [](ExperimentSpec& e) -> double& { return e.robot.leg_mass; });
    dbl("robot", "wing_length_m", Closed(1e-3, 10), 1,
        [](ExperimentSpec& e) -> double& { return e.robot.wing_length; });
    dbl("robot", "leg_length_m", Closed(1e-3, 10), 1,
        [](ExperimentSpec& e) -> double& { return e.robot.leg_length; });
    dbl("robot", "friction_coefficient", Closed(0, 10), 1,
        [](ExperimentSpec& e) -> double& { return e.robot.friction; });
    dbl("robot", "gravity_m_per_s2", Closed(0.1, 100), 1,
        [](ExperimentSpec& e) -> double& { return e.robot.gravity; });
    dbl("robot", "body_roll_inertia_kg_m2", Closed(0, 10), 1,
        [](ExperimentSpec& e) -> double& { return e.robot.body_roll_inertia; });
    // Actuation (Fig. 1E, 2B).
    dbl("actuation", "wing_opening_speed_deg_per_s", Closed(1, 1e4), deg,
        [](ExperimentSpec& e) -> double& { return e.actuation.wing_opening_speed; });
    dbl("actuation", "wing_closing_speed_deg_per_s", Closed(1, 1e4), deg,
        [](ExperimentSpec& e) -> double& { return e.actuation.wing_closing_speed; });
    dbl("actuation", "wing_hold_s", Closed(0, 100), 1,
        [](ExperimentSpec& e) -> double& { return e.actuation.wing_hold; });
    dbl("actuation", "wing_period_s", OpenClosed(0, 1000), 1,
        [](ExperimentSpec& e) -> double& { return e.actuation.wing_period; });
    dbl("actuation", "leg_stroke_duration_s", Closed(1e-3, 100), 1,
        [](ExperimentSpec& e) -> double& { return e.actuation.leg_stroke_duration; });
    dbl("actuation", "leg_hold_s", Closed(0, 100), 1,
        [](ExperimentSpec& e) -> double& { return e.actuation.leg_hold; });
    dbl("actuation", "leg_period_s", OpenClosed(0, 1000), 1,
        [](ExperimentSpec& e) -> double& { return e.actuation.leg_period; });
    integer(
        "actuation", "leg_first_direction", Closed(-1, 1),
        [](auto& e) -> auto& { return e.actuation.leg_first_direction; });
    // The single trial (used by `selfright trial` and as the point when nothing is swept).
    dbl("trial", "wing_amplitude_deg", Open(0, 90), deg,
        [](ExperimentSpec& e) -> double& { return e.point.wing_amplitude; });
    dbl("trial", "leg_amplitude_deg", ClosedOpen(0, 180), deg,
        [](ExperimentSpec& e) -> double& { return e.point.leg_amplitude; });
    dbl("trial", "phase", ClosedOpen(0, 1), 1,
        [](ExperimentSpec& e) -> double& { return e.point.phase; });
    // Grid axes: a list or {start, stop, step}.
    axis("wing_amplitude_deg", Open(0, 90), deg,
         [](ExperimentSpec& e) -> std::vector<double>& { return e.grid.wing_amplitude; });
    axis("leg_amplitude_deg", ClosedOpen(0, 180), deg,
         [](ExperimentSpec& e) -> std::vector<double>& { return e.grid.leg_amplitude; });
    axis("phase", ClosedOpen(0, 1), 1,
         [](ExperimentSpec& e) -> std::vector<double>& { return e.grid.phase; });
    integer(
        "grid", "max_cells", Closed(1, 1e9), [](auto& e) -> auto& { return e.grid.max_cells; });
    // Template runner.
    choice(
        "template", "integrator", kIntegratorNames,
        [](auto& e) -> auto& { return e.template_settings.integrator; });
    dbl("template", "relative_tolerance", Closed(1e-14, 1e-3), 1,
        [](ExperimentSpec& e) -> double& { return e.template_settings.relative_tolerance; });
    dbl("template", "absolute_tolerance", Closed(1e-16, 1e-3), 1,
        [](ExperimentSpec& e) -> double& { return e.template_settings.absolute_tolerance; });
    dbl("template", "event_time_tolerance_s", Closed(1e-15, 1e-6), 1,
        [](ExperimentSpec& e) -> double& { return e.template_settings.event_time_tolerance; });
    dbl("template", "euler_time_step_s", OpenClosed(0, 1e-2), 1,
        [](ExperimentSpec& e) -> double& { return e.template_settings.euler_time_step; });
    choice(
        "template", "pivot_impulse_rule", kPivotImpulseRuleNames,
        [](auto& e) -> auto& { return e.template_settings.pivot_impulse_rule; });
    choice(
        "template", "airborne_leg_rule", kAirborneLegRuleNames,
        [](auto& e) -> auto& { return e.template_settings.airborne_leg_rule; });
    integer(
        "template", "max_events", Closed(10, 1e7),
        [](auto& e) -> auto& { return e.template_settings.max_events; });
    integer(
        "template", "max_steps", Closed(1000, 1e10),
        [](auto& e) -> auto& { return e.template_settings.max_steps; });
    dbl("template", "max_trial_wall_s", Closed(1, 86400), 1,
        [](ExperimentSpec& e) -> double& { return e.template_settings.max_trial_wall_s; });
    dbl("template", "rest_speed_threshold", Closed(0, 1e-2), 1,
        [](ExperimentSpec& e) -> double& { return e.template_settings.rest_speed; });
    // The "2-D" robot of every anchor and the rules both anchors measure it by (docs/anchor.md).
    dbl("anchor", "wing_mass_kg", Closed(1e-5, 1), 1,
        [](ExperimentSpec& e) -> double& { return e.anchor.wing_mass; });
    dbl("anchor", "tip_radius_m", Closed(1e-4, 0.02), 1,
        [](ExperimentSpec& e) -> double& { return e.anchor.tip_radius; });
    dbl("anchor", "motor_ramp_s", Closed(0, 0.1), 1,
        [](ExperimentSpec& e) -> double& { return e.anchor.motor_ramp; });
    dbl("anchor", "success_hold_s", Closed(0, 1), 1,
        [](ExperimentSpec& e) -> double& { return e.anchor.success_hold; });
    dbl("anchor", "max_penetration_m", Open(0, 0.1), 1,
        [](ExperimentSpec& e) -> double& { return e.anchor.max_penetration; });
    flag("anchor", "start_before_ramp",
         [](ExperimentSpec& e) -> bool& { return e.anchor.start_before_ramp; });
    integer(
        "anchor", "max_steps", Closed(1000, 1e9),
        [](auto& e) -> auto& { return e.anchor.max_steps; });
    dbl("anchor", "max_trial_wall_s", Closed(1, 86400), 1,
        [](ExperimentSpec& e) -> double& { return e.anchor.max_trial_wall_s; });
    // Relaxations of the template's approximations in the anchors (docs/anchor.md).
    dbl("anchor", "leg_link_mass_kg", Closed(0, 1), 1,
        [](ExperimentSpec& e) -> double& { return e.anchor.leg_link_mass; });
    choice(
        "anchor", "body_shape", kAnchorBodyShapeNames,
        [](auto& e) -> auto& { return e.anchor.body_shape; });
    dbl("anchor", "body_half_length_m", Closed(1e-3, 0.5), 1,
        [](ExperimentSpec& e) -> double& { return e.anchor.body_half_length; });
    dbl("anchor", "body_half_height_m", Closed(1e-3, 0.5), 1,
        [](ExperimentSpec& e) -> double& { return e.anchor.body_half_height; });
    dbl("anchor", "wing_spring_stiffness_n_m_per_rad", OpenClosed(0, kInf), 1,
        [](ExperimentSpec& e) -> double& { return e.anchor.wing_spring_stiffness; });
    dbl("anchor", "wing_spring_damping_n_m_s_per_rad", Closed(0, 100), 1,
        [](ExperimentSpec& e) -> double& { return e.anchor.wing_spring_damping; });
    choice(
        "anchor", "contact_model", kAnchorContactModelNames,
        [](auto& e) -> auto& { return e.anchor.contact_model; });
    dbl("anchor", "contact_youngs_modulus_pa", Closed(1e3, 1e12), 1,
        [](ExperimentSpec& e) -> double& { return e.anchor.contact_youngs_modulus; });
    dbl("anchor", "contact_poisson_ratio", ClosedOpen(0, 0.5), 1,
        [](ExperimentSpec& e) -> double& { return e.anchor.contact_poisson_ratio; });
    // Bullet anchor.
    dbl(bullet, "time_step_s", Closed(1e-6, 1e-2), 1,
        [](ExperimentSpec& e) -> double& { return e.bullet.time_step; });
    choice(
        bullet, "solver", kBulletSolverNames, [](auto& e) -> auto& { return e.bullet.solver; });
    choice(
        bullet, "coordinates", kBulletCoordinatesNames,
        [](auto& e) -> auto& { return e.bullet.coordinates; });
    integer(
        bullet, "solver_iterations", Closed(1, 100000),
        [](auto& e) -> auto& { return e.bullet.solver_iterations; });
    dbl(bullet, "solver_residual_threshold", Closed(0, 1), 1,
        [](ExperimentSpec& e) -> double& { return e.bullet.solver_residual_threshold; });
    flag(bullet, "split_impulse",
         [](ExperimentSpec& e) -> bool& { return e.bullet.split_impulse; });
    flag(bullet, "coulomb_warm_bounds",
         [](ExperimentSpec& e) -> bool& { return e.bullet.coulomb_warm_bounds; });
    dbl(bullet, "erp", Closed(0, 1), 1, [](ExperimentSpec& e) -> double& { return e.bullet.erp; });
    dbl(bullet, "cfm", Closed(0, 1), 1, [](ExperimentSpec& e) -> double& { return e.bullet.cfm; });
    dbl(bullet, "split_impulse_penetration_threshold_m", Closed(-0.1, 0), 1,
        [](ExperimentSpec& e) -> double& { return e.bullet.split_penetration_threshold; });
    dbl(bullet, "ground_margin_m", Closed(0, 0.04), 1,
        [](ExperimentSpec& e) -> double& { return e.bullet.ground_margin; });
    dbl(bullet, "motor_torque_cap_n_m", OpenClosed(0, kInf), 1,
        [](ExperimentSpec& e) -> double& { return e.bullet.motor_torque_cap; });
    dbl(bullet, "motor_position_gain", OpenClosed(0, 1), 1,
        [](ExperimentSpec& e) -> double& { return e.bullet.motor_position_gain; });
    integer(
        bullet, "impact_substeps", Closed(1, 1024),
        [](auto& e) -> auto& { return e.bullet.impact_substeps; });
    // MuJoCo anchor.
    dbl(mujoco, "time_step_s", Closed(1e-7, 1e-2), 1,
        [](ExperimentSpec& e) -> double& { return e.mujoco.time_step; });
    choice(
        mujoco, "integrator", kMujocoIntegratorNames,
        [](auto& e) -> auto& { return e.mujoco.integrator; });
    choice(
        mujoco, "cone", kMujocoConeNames, [](auto& e) -> auto& { return e.mujoco.cone; });
    choice(
        mujoco, "solver", kMujocoSolverNames, [](auto& e) -> auto& { return e.mujoco.solver; });
    dbl(mujoco, "tolerance", Closed(0, 1e-2), 1,
        [](ExperimentSpec& e) -> double& { return e.mujoco.tolerance; });
    integer(
        mujoco, "iterations", Closed(1, 100000),
        [](auto& e) -> auto& { return e.mujoco.iterations; });
    dbl(mujoco, "impratio", Closed(1e-4, 1e4), 1,
        [](ExperimentSpec& e) -> double& { return e.mujoco.impratio; });
    integer(
        mujoco, "noslip_iterations", Closed(0, 100000),
        [](auto& e) -> auto& { return e.mujoco.noslip_iterations; });
    dbl(mujoco, "contact_time_constant_s", Closed(1e-7, 1), 1,
        [](ExperimentSpec& e) -> double& { return e.mujoco.contact_time_constant; });
    dbl(mujoco, "contact_damping_ratio", Closed(0.01, 100), 1,
        [](ExperimentSpec& e) -> double& { return e.mujoco.contact_damping_ratio; });
    dbl(mujoco, "contact_impedance_min", Open(0, 1), 1,
        [](ExperimentSpec& e) -> double& { return e.mujoco.contact_impedance_min; });
    dbl(mujoco, "contact_impedance_max", Open(0, 1), 1,
        [](ExperimentSpec& e) -> double& { return e.mujoco.contact_impedance_max; });
    dbl(mujoco, "contact_impedance_width_m", Open(0, 1), 1,
        [](ExperimentSpec& e) -> double& { return e.mujoco.contact_impedance_width; });
    dbl(mujoco, "drive_time_constant_s", Closed(1e-7, 1), 1,
        [](ExperimentSpec& e) -> double& { return e.mujoco.drive_time_constant; });
    dbl(mujoco, "drive_impedance", Open(0, 1), 1,
        [](ExperimentSpec& e) -> double& { return e.mujoco.drive_impedance; });
    // Control (Sec. VI) and the single-stroke counterfactual (Eq. 22).
    choice(
        "control", "strategy", kControlStrategyNames,
        [](auto& e) -> auto& { return e.control.strategy; });
    flag("control", "single_stroke",
         [](ExperimentSpec& e) -> bool& { return e.control.single_stroke; });
    // Repeated attempts (model/repeated.h) and measured trials to compare them with.
    integer(
        "repeated", "attempts", Closed(1, 100),
        [](auto& e) -> auto& { return e.repeated.attempts; });
    choice(
        "repeated", "noise", kPeriodNoiseNames, [](auto& e) -> auto& { return e.repeated.noise; });
    dbl("repeated", "wing_period_noise_sd_s", Closed(0, 10), 1,
        [](ExperimentSpec& e) -> double& { return e.repeated.wing_period_noise_sd; });
    integer(
        "repeated", "seed", Closed(0, 9007199254740992.0),
        [](auto& e) -> auto& { return e.repeated.seed; });
    integer(
        "repeated", "replicates", Closed(1, 100000),
        [](auto& e) -> auto& { return e.repeated.replicates; });
    text(
        "measured", "file", {}, [](const ExperimentSpec& e) { return e.measured.file; },
        [](ExperimentSpec& e, const std::string& v) {
          e.measured.file = v;
          return true;
        });
    {
      std::vector<std::string> names;
      for (const EngineInfo& i : kEngines) names.emplace_back(i.name);
      KeySpec k{"engines", "run", Kind::kEngines, {}, 1, names, {}, {}, {}, {}, {}, {}, {}, {}};
      s.push_back(std::move(k));
    }
    {
      KeySpec k{"engines", "attempts", Kind::kAttempts,
                {},        1,          NamesOf(kAttemptNames),
                {},        {},         {},
                {},        {},         {},
                {},        {}};
      s.push_back(std::move(k));
    }
    {
      KeySpec k{"engines", "variants", Kind::kVariants,
                {},        1,          {"time_step/2", "time_step/4", "solver"},
                {},        {},         {},
                {},        {},         {},
                {},        {}};
      s.push_back(std::move(k));
    }
    choice(
        "thresholds", "pairing", kPairingNames,
        [](auto& e) -> auto& { return e.thresholds.pairing; });
    flag("thresholds", "certain_cells_only",
         [](ExperimentSpec& e) -> bool& { return e.thresholds.certain_cells_only; });
    dbl("thresholds", "min_agreement", Closed(0, 1), 1,
        [](ExperimentSpec& e) -> double& { return e.thresholds.min_agreement; });
    dbl("thresholds", "max_mean_abs_boundary_offset_deg", Closed(0, 180), 1,
        [](ExperimentSpec& e) -> double& { return e.thresholds.max_mean_abs_offset_deg; });
    flag("output", "trajectories",
         [](ExperimentSpec& e) -> bool& { return e.output.trajectories; });
    dbl("output", "figure_width_in", Closed(1, 20), 1,
        [](ExperimentSpec& e) -> double& { return e.output.figure_width_in; });
    dbl("output", "figure_font_pt", Closed(4, 24), 1,
        [](ExperimentSpec& e) -> double& { return e.output.figure_font_pt; });
    {
      KeySpec k{"output",
                "figure_formats",
                Kind::kFormats,
                {},
                1,
                {"svg", "png", "pdf"},
                {},
                {},
                {},
                {},
                {},
                {},
                {},
                {}};
      s.push_back(std::move(k));
    }
    // What `selfright run` does with the config.
    choice(
        "analysis", "kind", kAnalysisKindNames, [](auto& e) -> auto& { return e.analysis.kind; });
    flag("analysis", "energy_figures",
         [](ExperimentSpec& e) -> bool& { return e.analysis.energy_figures; });
    axis(
        "barrier_wing_angle_deg", Open(0, 90), deg,
        [](ExperimentSpec& e) -> std::vector<double>& { return e.analysis.barrier_wing_angle; },
        "analysis");
    axis(
        "barrier_leg_angle_deg", Closed(-180, 180), deg,
        [](ExperimentSpec& e) -> std::vector<double>& { return e.analysis.barrier_leg_angle; },
        "analysis");
    axis(
        "landscape_phases", ClosedOpen(0, 1), 1,
        [](ExperimentSpec& e) -> std::vector<double>& { return e.analysis.landscape_phases; },
        "analysis");
    integer(
        "analysis", "design_samples", Closed(1, 1e7),
        [](auto& e) -> auto& { return e.analysis.design_samples; });
    integer(
        "analysis", "design_seed", Closed(0, 9.007199254740992e15),
        [](auto& e) -> auto& { return e.analysis.design_seed; });
    dbl("analysis", "design_relative_step", Closed(1e-6, 0.2), 1,
        [](ExperimentSpec& e) -> double& { return e.analysis.design_relative_step; });
    // Why each key has its range (printed by `selfright check`).
    static const std::map<std::string, std::string> reasons{
        {"experiment.name",
         "names the results folder: letters, digits, '.', '_', '-', at most 64 characters"},
        {"robot.body_mass_kg",
         "M, Fig. 2A (0.21 kg); a gram to a tonne, the sizes the tolerances scale over"},
        {"robot.leg_mass_kg", "m, Fig. 2A (0.05 kg); 10 mg to a tonne"},
        {"robot.wing_length_m", "R, Fig. 2A (0.12 m); a millimetre to 10 m"},
        {"robot.leg_length_m", "r, Fig. 2A (0.07 m); a millimetre to 10 m"},
        {"robot.friction_coefficient",
         "mu, Fig. 2A (1.0); real surfaces are below ~2, 10 leaves room"},
        {"robot.gravity_m_per_s2", "g; a small moon (0.1) to 10 g"},
        {"robot.body_roll_inertia_kg_m2", "I_B about B; 0 in the paper (point mass)"},
        {"actuation.wing_opening_speed_deg_per_s",
         "omega_W opening, Sec. III (300 deg/s); 1 deg/s to 28 turns/s"},
        {"actuation.wing_closing_speed_deg_per_s", "omega_W closing, Sec. III (250 deg/s)"},
        {"actuation.wing_hold_s", "wings held open; not in the paper (docs/template.md)"},
        {"actuation.wing_period_s", "one attempt, Sec. III (2 s)"},
        {"actuation.leg_stroke_duration_s", "Sec. III (0.15 s); a millisecond to 100 s"},
        {"actuation.leg_hold_s", "held at each extreme, Sec. V.B (0.25 s)"},
        {"actuation.leg_period_s", "Sec. III (0.8 s); must be 2 (stroke + hold)"},
        {"actuation.leg_first_direction",
         "+1: the first stroke toward +theta_L (Fig. 1E); -1 mirrors it"},
        {"trial.wing_amplitude_deg", "A_W; the wings must stay below horizontal-down"},
        {"trial.leg_amplitude_deg", "A_L; below a half turn"},
        {"trial.phase", "fraction of the leg period, Fig. 1E"},
        {"grid.wing_amplitude_deg", "A_W axis, Fig. 7"},
        {"grid.leg_amplitude_deg", "A_L axis, Fig. 7"},
        {"grid.phase", "phase axis"},
        {"grid.max_cells",
         "a cap checked before anything runs, so a mistyped step cannot start a sweep of 1e13 "
         "cells"},
        {"template.integrator",
         "accurate (RKF 7(8), events isolated) or the paper's explicit Euler"},
        {"template.relative_tolerance", "RKF 7(8) local error; docs/template.md, tolerances"},
        {"template.absolute_tolerance", "RKF 7(8) local error"},
        {"template.event_time_tolerance_s", "guard roots are refined to this"},
        {"template.euler_time_step_s", "paper_euler only, Sec. IV (1e-4 s)"},
        {"template.pivot_impulse_rule",
         "motor events at a pivot: the paper's Eq. 21, Coulomb, or paper_pivot (Eq. 21 but at "
         "a leg start or stop while the wings open, where the tips slide: Coulomb; "
         "docs/template.md)"},
        {"template.airborne_leg_rule",
         "leg start/stop in the air: the paper's Eq. 17 or angular momentum"},
        {"template.max_events", "hybrid events per trial; more ends the trial as event_cap"},
        {"template.max_steps", "integrator steps per trial; more ends it as a numerical fault"},
        {"template.max_trial_wall_s",
         "wall-clock seconds per trial, the one machine-dependent rule: a safety valve, far above "
         "any sane trial"},
        {"template.rest_speed_threshold",
         "impacts slower than this x sqrt(g R) rest (ends rocking Zeno)"},
        {"anchor.wing_mass_kg", "each wing rod of the anchors (2 g)"},
        {"anchor.tip_radius_m", "the anchors' contact spheres (3 mm)"},
        {"anchor.motor_ramp_s",
         "a physical parameter: the robot's motors take < 0.04 s (Sec. III)"},
        {"anchor.success_hold_s", "the CoM beyond the outer tip this long is a success"},
        {"anchor.max_penetration_m", "deeper is a numerical fault"},
        {"anchor.start_before_ramp",
         "the trial starts where the first ramp begins (false: at t = 0, the legacy setting)"},
        {"anchor.max_steps",
         "time steps per anchor trial (duration / dt); above it the config is refused"},
        {"anchor.max_trial_wall_s",
         "wall-clock seconds per anchor trial: the same safety valve as the template's"},
        {"anchor.leg_link_mass_kg",
         "a uniform leg link from B to the leg's point mass m (the template's link is massless)"},
        {"anchor.body_shape",
         "the body's mass: point (the template's; a tip-sized sphere plus "
         "robot.body_roll_inertia_kg_m2), ellipse (a uniform plate) or shell (a thin ring) of the "
         "same mass M"},
        {"anchor.body_half_length_m",
         "the body ellipse's semi-axis along the wings (ellipse, shell); not in the paper: half "
         "the wing length"},
        {"anchor.body_half_height_m", "its semi-axis across them (ellipse, shell)"},
        {"anchor.wing_spring_stiffness_n_m_per_rad",
         "a torsion spring between each wing motor and its wing (Sec. VIII's wing springs); inf: "
         "the rigid drive"},
        {"anchor.wing_spring_damping_n_m_s_per_rad", "damping in parallel with the wing spring"},
        {"anchor.contact_model",
         "rigid (each engine's stiff contact), hertz (compliant: Hertz for the tip sphere, "
         "linearised at the resting load, critically damped: restitution 0) or chrono_paper "
         "(Hertz at the paper's Chrono values, Sec. V.C, with Chrono's 0.1 m effective radius)"},
        {"anchor.contact_youngs_modulus_pa",
         "Young's modulus of tip and ground (hertz; chrono_paper takes 1e5, Sec. V.C)"},
        {"anchor.contact_poisson_ratio",
         "Poisson's ratio of tip and ground (hertz; chrono_paper "
         "takes 0.1)"},
        {"bullet.time_step_s", "fixed step; docs/anchor.md"},
        {"bullet.solver",
         "mlcp_coulomb (default), mlcp_dantzig or sequential_impulse (the legacy iterative "
         "solver)"},
        {"bullet.coordinates",
         "maximal (default): rigid parts and hinge constraints; reduced: one btMultiBody, exact "
         "hinges (docs/anchor.md, \"Reduced coordinates\")"},
        {"bullet.solver_iterations", "sequential impulse cap, and the MLCPs' fallback"},
        {"bullet.solver_residual_threshold", "sequential impulse stops below this"},
        {"bullet.split_impulse", "a separate penetration solve (off with the MLCP)"},
        {"bullet.coulomb_warm_bounds",
         "mlcp_coulomb starts from the previous step's normal impulses (false: from Bullet's "
         "frictionless ones)"},
        {"bullet.erp", "error reduction of joints and contacts"},
        {"bullet.cfm", "regularizes the MLCP (0: singular on some steps)"},
        {"bullet.split_impulse_penetration_threshold_m", "Bullet's default -0.04 m injects energy"},
        {"bullet.ground_margin_m", "collision margin of the ground plane"},
        {"bullet.motor_torque_cap_n_m",
         "each joint motor's cap; inf: an ideal drive, as the template's prescribed profiles"},
        {"bullet.motor_position_gain", "position error corrected per step"},
        {"bullet.impact_substeps",
         "substeps of a step in which a contact lands (1: none); docs/anchor.md"},
        {"mujoco.time_step_s", "fixed step; docs/anchor.md"},
        {"mujoco.integrator", "implicit or Euler (the same for this model)"},
        {"mujoco.cone", "friction cone"},
        {"mujoco.solver", "constraint solver"},
        {"mujoco.tolerance", "solver tolerance"},
        {"mujoco.iterations", "solver iteration cap"},
        {"mujoco.impratio", "friction to normal impedance; 1 lets a held tip creep"},
        {"mujoco.noslip_iterations", "no-slip post-pass (0: off)"},
        {"mujoco.contact_time_constant_s", "solref[0] of the contacts"},
        {"mujoco.contact_damping_ratio", "solref[1] of the contacts"},
        {"mujoco.contact_impedance_min", "solimp[0]"},
        {"mujoco.contact_impedance_max", "solimp[1]"},
        {"mujoco.contact_impedance_width_m", "solimp[2]"},
        {"mujoco.drive_time_constant_s", "solref[0] of the joint drives"},
        {"mujoco.drive_impedance", "solimp[0] = solimp[1] of the joint drives"},
        {"control.strategy", "Sec. VI control"},
        {"control.single_stroke",
         "the leg holds after the first stroke after wing stop (Eq. 22's experiment)"},
        {"engines.run", "which engines run"},
        {"repeated.attempts", "wing cycles of a repeated trial at most (the robot tested: 5)"},
        {"repeated.noise", "how each wing cycle's period is perturbed"},
        {"repeated.wing_period_noise_sd_s",
         "standard deviation of each cycle's period; 0.23 s spreads the phase over a leg period"},
        {"repeated.seed", "with the cell's point and the replicate, seeds each replicate"},
        {"repeated.replicates", "repeated trials per cell"},
        {"measured.file",
         "a trials.csv of measured attempts (docs/measured.md), relative to the config's folder"},
        {"engines.attempts", "whole attempt, single stroke and/or repeated attempts"},
        {"engines.variants", "numerical variants beside every anchor, for certain cells"},
        {"thresholds.pairing", "which pairing the CI thresholds judge"},
        {"thresholds.certain_cells_only", "judge agreement on certain cells"},
        {"thresholds.min_agreement", "exit 1 below this"},
        {"thresholds.max_mean_abs_boundary_offset_deg", "exit 1 above this"},
        {"output.trajectories", "a trajectory CSV per cell"},
        {"output.figure_width_in", "3.5 a single column, 7 a double"},
        {"output.figure_font_pt", "text size at that width"},
        {"output.figure_formats", "svg always; png and pdf beside it"},
        {"analysis.kind", "what run does with the config"},
        {"analysis.energy_figures", "a heatmap per budget term"},
        {"analysis.barrier_wing_angle_deg", "Fig. 4B axis"},
        {"analysis.barrier_leg_angle_deg", "Fig. 4B axis"},
        {"analysis.landscape_phases", "Fig. 5 trials"},
        {"analysis.design_samples", "Sec. VII random designs"},
        {"analysis.design_seed", "their seed"},
        {"analysis.design_relative_step", "central differences at p (1 +- h)"},
    };
    for (KeySpec& k : s) {
      if (auto it = reasons.find(k.Path()); it != reasons.end()) k.reason = it->second;
    }
    return s;
  }();
  return schema;
}

/// Keys [grid.sweep] may vary: numbers, and strings with named choices, outside [trial] and
/// [grid] (the experiment's name is not a setting).
bool IsSweepable(const KeySpec& k) {
  if (k.table == "trial" || k.table == "grid" || k.table == "analysis") return false;
  return k.kind == Kind::kDouble || (k.kind == Kind::kString && !k.choices.empty());
}

const KeySpec* FindKey(const std::string& path) {
  for (const KeySpec& k : Schema()) {
    if (k.Path() == path) return &k;
  }
  return nullptr;
}

}  // namespace selfright::experiment::config_detail
