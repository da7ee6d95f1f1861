// `selfright trial --view`: the trials of the page, sampled uniformly.
#include "trial_view.h"

#include <algorithm>
#include <cmath>

#include "compare/results.h"
#include "dynamics/kinematics.h"
#include "engine_registry.h"
#include "experiments.h"
#include "explain_stage.h"
#include "model/actuation.h"

namespace selfright::app {

namespace {

/// A template tip mode ("stick", "slide+", "slide-", "off"; "grounded" before the wings start)
/// as the view's three.
std::string ViewMode(const std::string& m) {
  if (m == "grounded" || m == "stick") return "stick";
  if (m.rfind("slide", 0) == 0) return "slide";
  return "off";
}

/// Slip faster than this is sliding in an anchor's drawing (the anchors report contact, not its
/// mode): a tip at rest creeps by < 1e-4 m/s in both engines (docs/anchor.md).
constexpr double kViewSlipSpeed = 1e-3;  // m/s

}  // namespace

compare::ViewEngine ViewOfTrial(model::Engine engine, const experiment::ExperimentSpec& spec,
                                double hz, std::vector<model::TrajectorySample>* uniform,
                                std::vector<model::TrajectorySample>* raw) {
  compare::ViewEngine v;
  v.name = model::EngineName(engine);
  const bool anchor = IsAnchor(engine);
  std::vector<model::TrajectorySample> recorded;
  v.result = RunEngineTrial(engine, spec, spec.point, &recorded, 1.0 / hz);
  const std::vector<model::TrajectorySample> samples = compare::ResampleUniform(recorded, hz);
  if (uniform) *uniform = samples;
  if (raw) *raw = std::move(recorded);

  const model::ActuationProfile prof(spec.actuation, spec.point, spec.control.single_stroke, false);
  const double ramp = anchor ? spec.anchor.motor_ramp : 0.0;
  const double wing_mass = anchor ? spec.anchor.wing_mass : 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const model::TrajectorySample& s = samples[i];
    const tmpl::Kinematics k = tmpl::CalcKinematics(spec.robot, tmpl::Vec3(s.x_B, s.z_B, s.roll),
                                                    tmpl::Vec3(s.vx_B, s.vz_B, s.roll_rate),
                                                    tmpl::Drive{s.theta_W, 0, s.theta_L, 0});
    compare::ViewSample x;
    x.t = s.t;
    x.body = {k.p_B.x(), k.p_B.y()};
    x.left_tip = {k.tip[0].p.x(), k.tip[0].p.y()};
    x.right_tip = {k.tip[1].p.x(), k.tip[1].p.y()};
    x.leg_tip = {k.p_L.x(), k.p_L.y()};
    x.com = {k.p_C.x(), k.p_C.y()};
    x.roll = s.roll;
    x.theta_W = s.theta_W;
    x.theta_L = s.theta_L;
    x.wing_reference = ramp > 0 ? prof.wing().RampedAngle(s.t, ramp) : prof.wing().Angle(s.t);
    x.leg_reference = ramp > 0 ? prof.leg().RampedAngle(s.t, ramp) : prof.leg().Angle(s.t);
    x.kinetic = s.kinetic;
    x.potential = s.potential;
    if (!anchor) {
      const std::size_t slash = s.mode.find('/');
      x.left_mode = ViewMode(s.mode.substr(0, slash));
      x.right_mode = slash == std::string::npos ? x.left_mode : ViewMode(s.mode.substr(slash + 1));
    } else {
      x.left_mode = s.mode.rfind("contact", 0) == 0 ? "stick" : "off";
      x.right_mode = s.mode.find("/contact") != std::string::npos ? "stick" : "off";
    }
    v.samples.push_back(x);
  }
  if (anchor) {
    // Sliding: a touching tip whose horizontal speed (central differences) exceeds kViewSlipSpeed.
    for (std::size_t i = 0; i < v.samples.size(); ++i) {
      const std::size_t a = i > 0 ? i - 1 : i, b = i + 1 < v.samples.size() ? i + 1 : i;
      if (b == a) continue;
      const double dt = v.samples[b].t - v.samples[a].t;
      auto& x = v.samples[i];
      if (x.left_mode == "stick" &&
          std::abs(v.samples[b].left_tip[0] - v.samples[a].left_tip[0]) / dt > kViewSlipSpeed)
        x.left_mode = "slide";
      if (x.right_mode == "stick" &&
          std::abs(v.samples[b].right_tip[0] - v.samples[a].right_tip[0]) / dt > kViewSlipSpeed)
        x.right_mode = "slide";
    }
  }

  // The budget's window, as the engine's budget took it.
  v.window_start = v.result.budget.window_start;
  v.window_end = v.result.budget.window_end;
  // The landscape the barrier is measured on: wings at A_W, the leg where the first stroke ends.
  for (int d = -45; d <= 45; ++d) {
    const double roll = model::DegToRad(d);
    v.landscape.push_back({roll, LandscapePotential(spec.robot, spec.point.wing_amplitude,
                                                    v.result.budget.theta_L_end, roll, wing_mass,
                                                    anchor ? spec.anchor.leg_link_mass : 0.0)});
  }
  v.barrier_top = v.result.budget.E_min + v.result.budget.E_barrier;
  return v;
}

std::vector<compare::ViewStroke> ViewStrokes(const experiment::ExperimentSpec& spec) {
  const model::ActuationProfile prof(spec.actuation, spec.point, spec.control.single_stroke, false);
  // Before any stroke starts at the wing stop the budget's first is the next one; -1: none.
  const int first =
      prof.first_stroke() >= 0 ? prof.first_stroke() : static_cast<int>(prof.strokes().size());
  std::vector<compare::ViewStroke> out;
  for (std::size_t k = 0; k < prof.strokes().size(); ++k) {
    out.push_back(
        {prof.strokes()[k].t_start, prof.strokes()[k].t_stop, static_cast<int>(k) - first + 1});
  }
  return out;
}

nlohmann::json ViewExplanation(const experiment::ExperimentSpec& spec,
                               std::vector<compare::ExplainRun> runs) {
  const auto tmpl = std::find_if(runs.begin(), runs.end(), [](const compare::ExplainRun& r) {
    return r.engine == model::Engine::kTemplate;
  });
  if (tmpl == runs.end() || runs.size() < 2) return nullptr;
  std::rotate(runs.begin(), tmpl, tmpl + 1);
  return compare::Explain(spec, runs, RunCounterfactuals(spec, runs)).json;
}

}  // namespace selfright::app
