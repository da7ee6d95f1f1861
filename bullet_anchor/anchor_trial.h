// The Bullet anchor: the "2-D" robot (Sec. V.C) as planar rigid bodies and hinge motors, driven
// by the same actuation profiles as the template, measured with the same budget terms.
#pragma once

#include <vector>

#include "model/experiment.h"
#include "model/trial_result.h"

namespace selfright::anchor {

/// Everything one anchor trial needs.
struct AnchorTrialSpec {
  model::RobotParams robot;
  model::ActuationParams actuation;
  model::TrialPoint point;
  model::BulletSettings bullet;
  model::ControlSettings control;
};

AnchorTrialSpec MakeAnchorTrialSpec(const model::ExperimentSpec& e, const model::TrialPoint& point);

/// Runs one trial in a fresh, single-threaded world. Numerical trouble is an outcome, not a
/// crash. `trajectory` receives one sample every `sample_every` steps.
model::TrialResult RunAnchorTrial(const AnchorTrialSpec& spec,
                                  std::vector<model::TrajectorySample>* trajectory = nullptr,
                                  int sample_every = 10);

/// The same scene as a trial, stepped `steps` times with nothing else per step than the same
/// motor commands and stepSimulation: the baseline of the harness-overhead benchmark. Returns the
/// body's final height (so the work cannot be optimised away).
double BareStepLoop(const AnchorTrialSpec& spec, long steps);

/// Scene-level checks used by the tests (each builds a fresh world).
struct SceneProbe {
  double max_drift = 0;       ///< m, largest displacement of the body from its start
  double max_rebound = 0;     ///< m, largest rise of the CoM above its lowest point after touch-down
  double restitution = 0;     ///< largest upward CoM speed after touch-down / impact speed
  double max_penetration = 0; ///< m
};
/// Robot resting on both tips, wings held at `wing_angle`, leg at 0, for `duration` seconds.
SceneProbe ProbeRest(const AnchorTrialSpec& spec, double wing_angle, double duration);
/// Robot with wings held at `wing_angle` dropped from `height` (m) above the ground.
SceneProbe ProbeDrop(const AnchorTrialSpec& spec, double wing_angle, double height, double duration);
/// Robot resting on both tips on a slope of `incline` rad (gravity tilted, all joints held):
/// returns the mean acceleration of the body along the slope over `duration`, m/s^2 (down-slope
/// positive) and its displacement.
struct SlopeProbe {
  double acceleration = 0, displacement = 0;
};
SlopeProbe ProbeIncline(const AnchorTrialSpec& spec, double wing_angle, double incline, double duration);

}  // namespace selfright::anchor
