// Scene-level probes of an anchor engine, apart from the trial protocol: the robot at rest, dropped
// and on a slope, and the bare step loop (each builds a fresh engine from the factory).
#pragma once

#include "anchor_protocol.h"

namespace selfright::anchor {

/// The same scene driven by the same joint references for `steps` steps, with nothing else per
/// step: the baseline of the harness-overhead benchmark. Returns the body's final height.
double BareStepLoop(const AnchorTrialSpec& spec, const AnchorEngineFactory& make, long steps);

/// Scene-level checks (each builds a fresh engine).
struct SceneProbe {
  double max_drift = 0;    ///< m, largest displacement of the body from its start
  double max_rebound = 0;  ///< m, largest rise of the CoM above its lowest point after touch-down
  double restitution = 0;  ///< largest upward CoM speed after touch-down / impact speed
  double max_penetration = 0;  ///< m
};
/// Robot resting on both tips, wings held at `wing_angle`, leg at 0, for `duration` s.
SceneProbe ProbeRest(const AnchorTrialSpec& spec, const AnchorEngineFactory& make,
                     double wing_angle, double duration);
/// Robot with wings held at `wing_angle` dropped from `height` (m) above the ground.
SceneProbe ProbeDrop(const AnchorTrialSpec& spec, const AnchorEngineFactory& make,
                     double wing_angle, double height, double duration);
/// Robot resting on both tips on a slope of `incline` rad (gravity tilted, joints held): mean
/// acceleration of the CoM along the slope over the last 80 % of `duration` (m/s^2, down-slope
/// positive) and its displacement.
struct SlopeProbe {
  double acceleration = 0, displacement = 0;
};
SlopeProbe ProbeIncline(const AnchorTrialSpec& spec, const AnchorEngineFactory& make,
                        double wing_angle, double incline, double duration);

}  // namespace selfright::anchor
