// The MuJoCo anchor: the "2-D" robot (Sec. V.C) in MuJoCo 2.2.2, a second engine of
// another design (generalized coordinates, soft contacts solved to a tolerance by Newton's
// method), so that engine artifacts can be told from template errors. Only its scene (an MJCF
// made from the config) and its step live here; what a trial measures is the engine-neutral
// protocol (model/anchor_protocol.h).
#pragma once

#include <string>
#include <vector>

#include "anchor/anchor_protocol.h"
#include "experiment/spec.h"
#include "model/trial_result.h"

namespace selfright::mujoco_anchor {

/// The MJCF of the robot in `pose` under `gravity`, as MuJoCo loads it (written into every
/// results folder that ran MuJoCo as mujoco_model.xml, so MuJoCo's own tools can open it).
std::string ModelXml(const anchor::AnchorTrialSpec& spec,
                     const mujoco_anchor::MujocoSettings& mujoco,
                     const anchor::AnchorPose& pose = {},
                     anchor::PlanarVector gravity = {0.0, -9.81});

/// Fresh MuJoCo scenes of the spec's robot with these numerical settings.
anchor::AnchorEngineFactory MujocoFactory(const anchor::AnchorTrialSpec& spec,
                                          const mujoco_anchor::MujocoSettings& mujoco);

/// One trial of the experiment's MuJoCo anchor at `point` (engine name "mujoco").
model::TrialResult RunMujocoTrial(const experiment::ExperimentSpec& e,
                                  const model::TrialPoint& point,
                                  std::vector<model::TrajectorySample>* trajectory = nullptr,
                                  double sample_interval = 1e-3);

/// MuJoCo's version string, e.g. "2.2.2".
std::string MujocoVersion();

}  // namespace selfright::mujoco_anchor
