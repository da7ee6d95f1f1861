// The Bullet anchor: the "2-D" robot (Sec. V.C) as planar rigid bodies and hinge motors in
// Bullet. Only its scene and its step live here; what a trial measures is the
// engine-neutral protocol (model/anchor_protocol.h).
#pragma once

#include <vector>

#include "anchor/anchor_protocol.h"
#include "experiment/spec.h"
#include "model/trial_result.h"

namespace selfright::bullet_anchor {

/// Fresh Bullet scenes of the spec's robot with these numerical settings.
anchor::AnchorEngineFactory BulletFactory(const anchor::AnchorTrialSpec& spec,
                                          const bullet_anchor::BulletSettings& bullet);

/// One trial of the experiment's Bullet anchor at `point` (engine name "bullet").
model::TrialResult RunBulletTrial(const experiment::ExperimentSpec& e,
                                  const model::TrialPoint& point,
                                  std::vector<model::TrajectorySample>* trajectory = nullptr,
                                  double sample_interval = 1e-3);

}  // namespace selfright::bullet_anchor
