// The Bullet anchor in reduced coordinates (candidate 3, `bullet.coordinates =
// "reduced"`): one btMultiBody with exact hinges, behind the same engine-neutral protocol.
#pragma once

#include "anchor/anchor_protocol.h"
#include "experiment/spec.h"

namespace selfright::bullet_anchor {

/// Fresh multibody scenes of the spec's robot with these numerical settings.
anchor::AnchorEngineFactory MultiBodyFactory(const anchor::AnchorTrialSpec& spec,
                                             const bullet_anchor::BulletSettings& bullet);

}  // namespace selfright::bullet_anchor
