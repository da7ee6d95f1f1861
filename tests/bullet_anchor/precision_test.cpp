// Bullet is used in double precision, headers and library alike.
#include "bullet_anchor/precision.h"

#include <gtest/gtest.h>

namespace selfright::bullet_anchor {
namespace {

TEST(BulletPrecision, ScalarIsDouble) { EXPECT_EQ(BulletScalarBytes(), 8u); }

TEST(BulletPrecision, FreeFallMatchesSymplecticEulerInDouble) {
  // Bullet integrates v += g dt, x += v dt: after n steps the drop is -g dt^2 n (n + 1) / 2.
  const double dt = 1e-3, g = 9.81;
  const int n = 100;
  const double expected = -g * dt * dt * n * (n + 1) / 2.0;
  EXPECT_NEAR(BulletFreeFallDrop(dt, n, g), expected, 1e-12);  // float would be off by ~1e-6
}

TEST(BulletPrecision, VersionIsDebians324) { EXPECT_EQ(BulletVersion(), 324); }

}  // namespace
}  // namespace selfright::bullet_anchor
