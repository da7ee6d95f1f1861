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

TEST(ResampleUniform, AnImpulseKeepsBothRecordsAtItsInstantAndIsNeverInterpolatedAcross) {
  // At rest until 2.5 ms, then an impulse to 1 m/s (two records at 2.5 ms: before and after),
  // then uniform motion; sampled at 1 kHz. And a second impulse on a sample's own instant.
  std::vector<model::TrajectorySample> in;
  const auto rec = [&](double t, double z, double vz) {
    model::TrajectorySample s{
        t, 0, z, 0, 0, 0, 0.5 * vz * vz, 0, vz > 0 ? "off/off" : "stick/stick"};
    s.vz_B = vz;
    in.push_back(s);
  };
  rec(0.0, 0, 0);
  rec(0.0025, 0, 0);
  rec(0.0025, 0, 1);
  rec(0.006, 0.0035, 1);
  rec(0.006, 0.0035, 2);
  rec(0.008, 0.0075, 2);
  const auto out = compare::ResampleUniform(in, 1000.0);
  // 0, 1, 2 ms; both records at 2.5 ms; 3, 4, 5 ms; both at 6 ms (instead of the sample); 7, 8 ms.
  ASSERT_EQ(out.size(), 12u);
  const double times[] = {0,     0.001, 0.002, 0.0025, 0.0025, 0.003,
                          0.004, 0.005, 0.006, 0.006,  0.007,  0.008};
  for (std::size_t i = 0; i < 12; ++i) EXPECT_NEAR(out[i].t, times[i], 1e-12) << i;
  EXPECT_EQ(out[3].vz_B, 0.0);             // before the impulse
  EXPECT_EQ(out[4].vz_B, 1.0);             // after it
  EXPECT_EQ(out[2].vz_B, 0.0);             // no sample before it reads the motion after it
  EXPECT_NEAR(out[5].z_B, 0.0005, 1e-12);  // after it, from the post-impulse record on
  EXPECT_NEAR(out[5].vz_B, 1.0, 1e-12);
  EXPECT_EQ(out[8].vz_B, 1.0);
  EXPECT_EQ(out[9].vz_B, 2.0);
  EXPECT_NEAR(out[10].z_B, 0.0055, 1e-12);
  EXPECT_EQ(out[10].mode, "off/off");
}

}  // namespace
}  // namespace selfright
