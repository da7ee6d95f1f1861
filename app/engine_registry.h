// The engine registry: per engine, everything the application does differently for it (its
// runner, the time step its variants scale, how its solve is tightened, the workers its trials
// run on, the model file a run writes beside its results, its library's version). The names,
// roles and figure styles come from the model's engine list (model/engines.h), which the config
// reader and the analysis read; nothing else in the application branches on an engine.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "dynamics/simulator.h"
#include "experiment/spec.h"
#include "model/engines.h"
#include "model/trial_result.h"
#include "workers.h"

namespace selfright::app {

struct EngineEntry {
  const model::EngineInfo* info;  ///< name, anchor or not, colour and marker in figures
  /// One trial at `point`; `trajectory` (optional) receives samples (the template's at its steps
  /// and events, an anchor's every `sample_interval` s).
  model::TrialResult (*run)(const experiment::ExperimentSpec& e, const model::TrialPoint& point,
                            std::vector<model::TrajectorySample>* trajectory,
                            double sample_interval);
  /// The fixed time step the time_step/N variants divide (an anchor's); nullptr for the template.
  double* (*time_step)(experiment::ExperimentSpec& e);
  /// The "solver" variant: the same step, a tighter solve; nullptr for the template.
  void (*tighten_solver)(experiment::ExperimentSpec& e);
  /// What the "solver" variant set, in words with values ("cfm 1e-12, impact substeps 32").
  std::string (*describe_solver)(const experiment::ExperimentSpec& e);
  /// How a trial ran, for `selfright trial`'s header ("dt 0.0001 s", "accurate").
  std::string (*describe_run)(const experiment::ExperimentSpec& e);
  /// The report's settings line for this engine ("Bullet mlcp_coulomb in maximal coordinates,
  /// ...").
  std::string (*settings_text)(const experiment::ExperimentSpec& e);
  Workers workers;  ///< where a sweep runs its trials (Bullet: processes; docs in sweep.h)
  /// The engine's model as the engine loads it, written into a run's folder so the engine's own
  /// tools can open what ran (MuJoCo's MJCF); nullptr where there is none.
  void (*write_model)(const experiment::ExperimentSpec& e, const std::filesystem::path& dir);
  /// The engine library's version for the manifest ("" for the template, which is selfright's).
  std::string (*library_version)();
};

/// Every engine, in model::kEngines' order.
const std::vector<EngineEntry>& EngineRegistry();
const EngineEntry& RegistryEntry(model::Engine engine);

/// The template's trial of an experiment at one point of its grid.
tmpl::TrialSpec TemplateTrialSpec(const experiment::ExperimentSpec& e,
                                  const model::TrialPoint& point);

/// Runs one trial of `engine` at `point` with the experiment's settings (its entry's runner).
/// Makes `spec`'s trial replicate `replicate` of its repeated attempts (the wing cycles the
/// [repeated] noise draws for the trial point), as `engines.attempts = ["repeated"]` runs it.
/// Throws model::InputError naming `source` and `what` (the flag or argument) for a replicate
/// outside [0, repeated.replicates) or with the single stroke or Sec. VI control.
void UseRepeatedReplicate(experiment::ExperimentSpec& spec, long replicate,
                          const std::string& source, const std::string& what);

model::TrialResult RunEngineTrial(model::Engine engine, const experiment::ExperimentSpec& e,
                                  const model::TrialPoint& point,
                                  std::vector<model::TrajectorySample>* trajectory = nullptr,
                                  double sample_interval = 1e-3);

}  // namespace selfright::app
