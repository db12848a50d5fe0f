// SPDX-License-Identifier: MIT
#include "tracker/one_euro.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <random>

namespace gazebank::tracker {
namespace {

TEST(OneEuro, SmoothsJitterOfAStillSignalAndFollowsAStep) {
  OneEuroFilter f;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.02);
  double raw_var = 0, out_var = 0;
  for (int i = 0; i < 300; ++i) {
    const double x = 0.5 + noise(rng);
    const double y = f.Filter(x, i / 30.0);
    if (i > 30) raw_var += (x - 0.5) * (x - 0.5), out_var += (y - 0.5) * (y - 0.5);
  }
  EXPECT_LT(out_var, 0.25 * raw_var);  // at 30 Hz the default cutoff removes most jitter
  // A step of 0.5: the filter gets most of the way within 0.2 s thanks to beta.
  double y = 0;
  for (int i = 300; i < 306; ++i) y = f.Filter(1.0, i / 30.0);
  EXPECT_GT(y, 0.9);
  // NaN does not poison the state; a reset makes the next sample pass unchanged.
  EXPECT_TRUE(std::isfinite(f.Filter(std::nan(""), 11.0)));
  f.Reset();
  EXPECT_EQ(f.Filter(-3.0, 12.0), -3.0);
}

TEST(OneEuro, GazeFilterKeepsUnitLength) {
  GazeFilter g;
  for (int i = 0; i < 20; ++i) {
    const glm::dvec3 out =
        g.Filter(glm::normalize(glm::dvec3(0.1 * std::sin(i), 0.2, -1.0)), i / 30.0);
    EXPECT_NEAR(glm::length(out), 1.0, 1e-9);
  }
}

}  // namespace
}  // namespace gazebank::tracker
