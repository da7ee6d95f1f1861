// A whole experiment, what a config file describes once validated: the template's parameters
// (model/experiment.h), each anchor engine's settings (from its own folder), the engines, attempts
// and variants a run sweeps, and the output, threshold and analysis settings of the experiment
// layer.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "anchor/settings.h"
#include "bullet_anchor/settings.h"
#include "model/experiment.h"
#include "model/repeated.h"
#include "model/vocabulary.h"
#include "mujoco_anchor/settings.h"

namespace selfright::experiment {

struct OutputSettings {
  bool trajectories = false;     ///< write a trajectory CSV per cell (large)
  double figure_width_in = 7.0;  ///< in: 3.5 a single column, 7 a double
  double figure_font_pt = 9.0;   ///< pt, the figures' text at that width
  std::vector<std::string> figure_formats{
      "svg", "png", "pdf"};  ///< svg always; png and pdf rendered by librsvg + cairo
};

/// Pass/fail thresholds `selfright run` checks after the comparison (CI agreement tests); the
/// defaults never fail.
struct AgreementThresholds {
  model::Pairing pairing = model::Pairing::kWholeAttempt;  ///< template against each anchor
  bool certain_cells_only = true;          ///< judge agreement on the certain cells, else on all
  double min_agreement = 0.0;              ///< per map, fraction of agreeing cells
  double max_mean_abs_offset_deg = 180.0;  ///< per map, mean |boundary offset|, deg
};

/// Degrees start, start + step, ..., stop (from an integer count, as config ranges are read),
/// in radians.
inline std::vector<double> DegRange(double start, double stop, double step) {
  std::vector<double> v;
  const long n = std::lround((stop - start) / step);
  for (long i = 0; i <= n; ++i)
    v.push_back(model::DegToRad(i == n ? stop : start + static_cast<double>(i) * step));
  return v;
}

/// What `selfright run` does with a config (one config file per paper analysis).
enum class AnalysisKind {
  kSweep,            ///< engines x attempts over the grid, then the comparison (Figs. 1F, 6-9)
  kBarrierMap,       ///< E_barrier over wing angle x leg angle (Fig. 4B); no trials
  kEnergyLandscape,  ///< energy over the potential landscape vs body roll, per phase (Fig. 5)
  kDesign,           ///< Sec. VII sign verdicts, and finite-difference sensitivity of E_cum
  kValidity,         ///< each [grid.sweep] key swept alone from the config's value: the anchor
                     ///< maps' shifts and the template's agreement per assumption
};
inline constexpr model::NameTable<AnalysisKind, 5> kAnalysisKindNames{
    {{AnalysisKind::kSweep, "sweep"},
     {AnalysisKind::kBarrierMap, "barrier_map"},
     {AnalysisKind::kEnergyLandscape, "energy_landscape"},
     {AnalysisKind::kDesign, "design"},
     {AnalysisKind::kValidity, "validity"}}};
struct AnalysisSettings {
  AnalysisKind kind = AnalysisKind::kSweep;
  bool energy_figures = false;  ///< sweep: a heatmap of every budget term per engine and phase
  std::vector<double> barrier_wing_angle = DegRange(5.0, 85.0, 5.0);    ///< rad (Fig. 4B axes)
  std::vector<double> barrier_leg_angle = DegRange(-90.0, 90.0, 10.0);  ///< rad
  std::vector<double> landscape_phases{0.25, 0.5};  ///< Fig. 5 trials at [trial]'s amplitudes
  long design_samples = 2000;                       ///< Sec. VII random designs
  long design_seed = 1;
  double design_relative_step = 0.01;  ///< central differences at p (1 +- h) for dE_cum/dp
};

/// One attempt of a measured trial ([measured] file; experiment/measured.h reads it).
struct MeasuredAttempt {
  double wing_amplitude_deg = 0, leg_amplitude_deg = 0;
  double phase = -1;  ///< -1 when the file gives none (the start phase was not controlled)
  std::string trial;  ///< the trial's label, unique per (wing, leg, phase)
  long attempt = 0;   ///< 1-based, consecutive within a trial
  bool righted = false;
  long line = 0;  ///< where in the file
};
/// The [measured] table: a physical (or other) experiment's trials to compare the engines'
/// repeated attempts with.
struct MeasuredSettings {
  std::string file;  ///< as the config gives it; "" for none
  std::string path;  ///< the file as read: relative to the config file's folder
  std::vector<MeasuredAttempt> attempts;  ///< its rows, read when the config loads
};

/// A whole experiment: what a config file describes once validated.
struct ExperimentSpec {
  std::string name = "paper";
  model::RobotParams robot;
  model::ActuationParams actuation;
  model::TrialPoint point;
  model::GridSpec grid;
  model::TemplateSettings template_settings;
  anchor::AnchorSettings anchor;
  bullet_anchor::BulletSettings bullet;
  mujoco_anchor::MujocoSettings mujoco;
  model::ControlSettings control;
  model::RepeatedSettings repeated;
  MeasuredSettings measured;
  std::vector<model::Engine> engines{model::Engine::kTemplate, model::Engine::kBullet,
                                     model::Engine::kMujoco};
  /// What `selfright run` sweeps per engine: the whole attempt, the single stroke, and repeated
  /// attempts ([repeated]).
  std::vector<model::Attempt> attempts{model::Attempt::kWhole, model::Attempt::kSingleStroke};
  /// Numerical variants `selfright run` adds for every anchor, to tell certain cells from
  /// uncertain ones: "time_step/2", "time_step/4", "solver".
  std::vector<std::string> anchor_variants{"time_step/2"};
  OutputSettings output;
  AgreementThresholds thresholds;
  AnalysisSettings analysis;
};

inline const char* AnalysisKindName(AnalysisKind k) { return model::NameIn(kAnalysisKindNames, k); }

}  // namespace selfright::experiment
