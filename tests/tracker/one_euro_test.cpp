// SPDX-License-Identifier: MIT
#include "tracker/gaze/one_euro.h"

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

// A face of `size` px between the outer eye corners (points 36 and 45) at x offset `dx`, every
// point on a line so each has its own position.
std::array<cv::Point2f, 68> Face(double size, double dx) {
  std::array<cv::Point2f, 68> p;
  for (int i = 0; i < 68; ++i)
    p[i] = {static_cast<float>(200 + dx + size * (i - 36) / 9.0), static_cast<float>(150 + i)};
  return p;
}

// Landmark noise on a still face is taken out, and by the same share for a near and a far face
// with the same noise relative to their size (speeds are measured in face sizes).
TEST(LandmarkFilter, SteadiesAStillFaceAlikeAtAnySize) {
  double spread[2] = {0, 0};
  for (int s = 0; s < 2; ++s) {
    const double size = s == 0 ? 60.0 : 240.0;
    LandmarkFilter f;
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, size / 300.0);  // 0.2 px at 60 px
    double raw = 0, out = 0;
    for (int t = 0; t < 300; ++t) {
      auto seen = Face(size, 0);
      for (auto& q : seen) q += cv::Point2f(static_cast<float>(noise(rng)), 0);
      const auto got = f.Filter(seen, t / 30.0);
      if (t < 30) continue;
      const auto truth = Face(size, 0);
      for (int i = 0; i < 68; ++i) {
        raw += std::pow(seen[i].x - truth[i].x, 2);
        out += std::pow(got[i].x - truth[i].x, 2);
      }
    }
    spread[s] = std::sqrt(out / raw);
    EXPECT_LT(spread[s], 0.75) << "face of " << size << " px";  // 1 = not filtered
  }
  EXPECT_NEAR(spread[0], spread[1], 0.02);
}

// A head turning at half a face size per second: the filtered points follow with a lag under a
// twentieth of the face once the filter has caught up, where a fixed 2 Hz low-pass would trail by
// 0.08 of the face (speed x 1/(2 pi fc)).
TEST(LandmarkFilter, FollowsAMovingHead) {
  LandmarkFilter f;
  const double size = 90, speed = 0.5 * size;  // px/s
  double lag = 0;
  for (int t = 0; t < 60; ++t) {
    const auto seen = Face(size, speed * t / 30.0);
    lag = seen[30].x - f.Filter(seen, t / 30.0)[30].x;
  }
  EXPECT_GT(lag, 0);
  EXPECT_LT(lag, 0.05 * size);
}

TEST(LandmarkFilter, BadPointsAndOptions) {
  LandmarkFilter f;
  auto face = Face(90, 0);
  EXPECT_EQ(f.Filter(face, 0.0)[10], face[10]);  // the first sample passes
  auto bad = face;
  bad[10] = {std::nanf(""), std::nanf("")};
  EXPECT_TRUE(std::isnan(f.Filter(bad, 1 / 30.0)[10].x));  // passes through, flagged as it was
  EXPECT_EQ(f.Filter(face, 2 / 30.0)[10], face[10]);       // and left the state as it was
  auto collapsed = face;
  collapsed[45] = collapsed[36];  // no face size to measure speeds in: passed unfiltered
  EXPECT_EQ(f.Filter(collapsed, 3 / 30.0)[20], collapsed[20]);
  LandmarkFilterOptions o;
  EXPECT_TRUE(o.Check().ok());
  o.min_cutoff_hz = 0;
  EXPECT_FALSE(o.Check().ok());
  o = {};
  o.beta = -1;
  EXPECT_FALSE(o.Check().ok());
  o = {};
  o.d_cutoff_hz = std::nan("");
  EXPECT_FALSE(o.Check().ok());
}

}  // namespace
}  // namespace gazebank::tracker
