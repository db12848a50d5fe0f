// SPDX-License-Identifier: MIT
#include "tracker/screen/screen.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>

namespace gazebank::tracker {
namespace {

// An eye 600 mm in front of the camera, 60 mm below it: rays to the screen's centre, corners and
// beyond land where they were aimed.
TEST(Screen, RaysFromAKnownEyeHitKnownPoints) {
  ScreenGeometry s;  // 344 x 194 mm, 1920 x 1080 px, top edge centred at the lens, upright
  const glm::dvec3 eye(0, 60, 600);
  struct Case {
    glm::dvec2 mm;
    bool on;
  };
  for (const Case c : {Case{{172, 97}, true}, Case{{0.5, 0.5}, true}, Case{{343.5, 193.5}, true},
                       Case{{0.5, 193.5}, true}, Case{{400, 50}, false}, Case{{100, -20}, false}}) {
    const glm::dvec3 target(c.mm.x - 172, c.mm.y, 0);  // the point in the camera frame
    const auto p = IntersectScreen(s, eye, target - eye);
    ASSERT_TRUE(p) << c.mm.x << "," << c.mm.y;
    EXPECT_NEAR(p->mm.x, c.mm.x, 1e-9);
    EXPECT_NEAR(p->mm.y, c.mm.y, 1e-9);
    EXPECT_NEAR(p->px.x, c.mm.x * 1920 / 344, 1e-6);
    EXPECT_NEAR(p->px.y, c.mm.y * 1080 / 194, 1e-6);
    EXPECT_EQ(p->on_screen, c.on);
    EXPECT_NEAR(p->distance_mm, glm::length(target - eye), 1e-9);
  }
}

// A tilted screen below an offset camera: a point on the tilted plane is found again.
TEST(Screen, TiltAndOffsetMoveThePlane) {
  ScreenGeometry s;
  s.tilt_deg = 20;
  s.top_centre_mm = {0, 8, -5};
  const glm::dvec3 eye(-30, 40, 550);
  const glm::dvec3 target = s.top_centre_mm + (250.0 - 172.0) * s.u() + 120.0 * s.v();
  const auto p = IntersectScreen(s, eye, target - eye);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->mm.x, 250, 1e-9);
  EXPECT_NEAR(p->mm.y, 120, 1e-9);
  EXPECT_TRUE(p->on_screen);
}

// Rays that never reach the screen give no point, never a NaN.
TEST(Screen, ParallelBackwardsAndNonFiniteRaysGiveNoPoint) {
  ScreenGeometry s;
  const glm::dvec3 eye(0, 60, 600);
  EXPECT_FALSE(IntersectScreen(s, eye, {1, 0, 0}));     // parallel to the plane
  EXPECT_FALSE(IntersectScreen(s, eye, {0, 0.2, 1}));   // away from the screen
  EXPECT_FALSE(IntersectScreen(s, eye, {0, 0, 0}));     // no direction
  EXPECT_FALSE(IntersectScreen(s, eye, {NAN, 0, -1}));  // NaN gaze
  EXPECT_FALSE(IntersectScreen(s, {0, INFINITY, 600}, {0, 0, -1}));
  s.width_mm = 0;
  EXPECT_FALSE(s.Check().ok());
  EXPECT_FALSE(IntersectScreen(s, eye, {0, 0, -1}));
  s = {};
  s.tilt_deg = 90;
  EXPECT_FALSE(s.Check().ok());
}

TEST(Screen, BothEyesAreAveragedAndOneEyeServesAlone) {
  ScreenGeometry s;
  const auto a = IntersectScreen(s, {-32, 60, 600}, {0.05, 0.05, -1});
  const auto b = IntersectScreen(s, {32, 60, 600}, {-0.05, 0.05, -1});
  ASSERT_TRUE(a && b);
  const auto both = CombineEyes(s, a, b);
  ASSERT_TRUE(both);
  EXPECT_NEAR(both->mm.x, 0.5 * (a->mm.x + b->mm.x), 1e-12);
  EXPECT_NEAR(both->mm.y, 0.5 * (a->mm.y + b->mm.y), 1e-12);
  EXPECT_EQ(CombineEyes(s, a, std::nullopt)->mm, a->mm);
  EXPECT_FALSE(CombineEyes(s, std::nullopt, std::nullopt));
}

}  // namespace
}  // namespace gazebank::tracker
