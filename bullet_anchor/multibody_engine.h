// The Bullet anchor in reduced coordinates (candidate 3, `bullet.coordinates =
// "reduced"`): one btMultiBody with exact hinges, behind the same engine-neutral protocol.
#pragma once

#include "anchor/anchor_protocol.h"
#include "experiment/spec.h"

namespace selfright::bullet_anchor {

/// Fresh multibody scenes of the spec's robot with these numerical settings.
model::AnchorEngineFactory MultiBodyFactory(const model::AnchorTrialSpec& spec,
                                            const model::BulletSettings& bullet);

}  // namespace selfright::bullet_anchor
