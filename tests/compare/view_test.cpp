// The trial view's samples: uniform in time, Hermite positions between the engine's steps.
#include "compare/view.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "compare/results.h"
#include "dynamics/kinematics.h"
#include "experiment/config.h"
#include "model/actuation.h"
#include "model/frames.h"

namespace selfright {
namespace {

TEST(ResampleUniform, HermitePositionsFollowAParabolaAndTimesAreUniform) {
  // Free fall sampled every 25 ms (the template's longest steps): the resampled height at 1 kHz
  // is the parabola's (cubic Hermite is exact for it), the time grid uniform.
  std::vector<model::TrajectorySample> in;
  const double g = 9.81, v0 = 1.0;
  for (int k = 0; k <= 8; ++k) {
    const double t = 0.025 * k;
    model::TrajectorySample s{t, 0, v0 * t - 0.5 * g * t * t, 0, 0, 0, 0, 0, "off/off"};
    s.vz_B = v0 - g * t;
    in.push_back(s);
  }
  const auto out = compare::ResampleUniform(in, 1000.0);
  ASSERT_EQ(out.size(), 201u);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double t = 1e-3 * static_cast<double>(i);
    EXPECT_NEAR(out[i].t, t, 1e-12);
    EXPECT_NEAR(out[i].z_B, v0 * t - 0.5 * g * t * t, 1e-12);
    EXPECT_NEAR(out[i].vz_B, v0 - g * t, 1e-12);  // linear velocity is exact too
  }
}

}  // namespace
}  // namespace selfright
