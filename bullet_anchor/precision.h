// Link-time guard that the Bullet headers and the linked library agree on double precision.
#pragma once

#include <cstddef>

namespace selfright::bullet_anchor {

/// sizeof(btScalar) as compiled into the anchor (8 with BT_USE_DOUBLE_PRECISION).
std::size_t BulletScalarBytes();

/// Bullet's version number as compiled (e.g. 324 for 3.24).
int BulletVersion();

/// Drops a unit sphere in a fresh, fixed-step world for `steps` steps of `dt` and returns its
/// height change. With the right library it matches -g t^2 / 2 to integrator accuracy; a
/// float/double mismatch between headers and library corrupts it.
double BulletFreeFallDrop(double dt, int steps, double gravity);

}  // namespace selfright::bullet_anchor
