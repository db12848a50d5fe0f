// SPDX-License-Identifier: MIT
#include "core/angles.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <limits>

namespace gazebank {
namespace {

constexpr double kEps = 1e-12;

TEST(AnglesTest, StraightAtCameraIsZeroZero) {
  const PitchYaw py = PitchYawFromVector({0, 0, -1});
  EXPECT_NEAR(py.pitch_rad, 0.0, kEps);
  EXPECT_NEAR(py.yaw_rad, 0.0, kEps);
}

TEST(AnglesTest, SignConventionMatchesMpiiGaze) {
  // Looking up: gaze has negative y in the OpenCV frame (y down).
  EXPECT_GT(PitchYawFromVector(glm::normalize(glm::dvec3(0, -0.3, -1))).pitch_rad, 0.0);
  // Looking towards the camera's left (image left, -x).
  EXPECT_GT(PitchYawFromVector(glm::normalize(glm::dvec3(-0.3, 0, -1))).yaw_rad, 0.0);
}

TEST(AnglesTest, RoundTripOverTheSphere) {
  for (double p = -89.5; p <= 89.5; p += 4.5) {
    for (double y = -179.5; y <= 180.0; y += 7.5) {
      const PitchYaw in{DegToRad(p), DegToRad(y)};
      const glm::dvec3 g = VectorFromPitchYaw(in);
      EXPECT_NEAR(glm::length(g), 1.0, kEps);
      const PitchYaw out = PitchYawFromVector(g);
      EXPECT_NEAR(out.pitch_rad, in.pitch_rad, 1e-9) << p << " " << y;
      EXPECT_NEAR(WrapAngleRad(out.yaw_rad - in.yaw_rad), 0.0, 1e-9) << p << " " << y;
      EXPECT_NEAR(AngularDistanceRad(VectorFromPitchYaw(out), g), 0.0, 1e-9);
    }
  }
}

TEST(AnglesTest, PitchAtPlusMinus90IsFiniteWithYawZero) {
  // Straight up and down: yaw is undefined, the convention defines it as 0 regardless of the
  // signs of the zero components (atan2(-0, -0) would be -pi).
  for (glm::dvec3 g : {glm::dvec3(0, -1, 0), glm::dvec3(-0.0, -1, -0.0), glm::dvec3(0, 1, 0),
                       glm::dvec3(-0.0, 1, -0.0)}) {
    const PitchYaw py = PitchYawFromVector(g);
    EXPECT_NEAR(std::abs(py.pitch_rad), kPi / 2, kEps);
    EXPECT_EQ(py.yaw_rad, 0.0);
  }
  EXPECT_NEAR(PitchYawFromVector({0, -1, 0}).pitch_rad, kPi / 2, kEps);
  EXPECT_NEAR(PitchYawFromVector({0, 1, 0}).pitch_rad, -kPi / 2, kEps);
}

TEST(AnglesTest, NearPoleStaysFiniteAndAccurate) {
  // 1e-9 rad from the pole: asin's argument is within rounding of 1; clamping keeps it finite.
  const PitchYaw in{kPi / 2 - 1e-9, DegToRad(30)};
  const PitchYaw out = PitchYawFromVector(VectorFromPitchYaw(in));
  EXPECT_TRUE(std::isfinite(out.pitch_rad));
  EXPECT_NEAR(out.pitch_rad, in.pitch_rad, 1e-7);
  // A vector slightly longer than unit with |y| > 1 after rounding must not give NaN.
  EXPECT_TRUE(std::isfinite(PitchYawFromVector({1e-300, -1.0000000001, 0}).pitch_rad));
}

TEST(AnglesTest, YawWrapsAtPlusMinus180) {
  // Looking away from the camera: yaw = +-180 deg is reported as +pi, never -pi.
  EXPECT_NEAR(PitchYawFromVector({0, 0, 1}).yaw_rad, kPi, kEps);
  EXPECT_NEAR(PitchYawFromVector({-0.0, 0, 1}).yaw_rad, kPi, kEps);
  // Just either side of 180: continuous across the wrap by angular distance.
  const glm::dvec3 a = VectorFromPitchYaw({0, DegToRad(179.999)});
  const glm::dvec3 b = VectorFromPitchYaw({0, DegToRad(-179.999)});
  EXPECT_NEAR(RadToDeg(AngularDistanceRad(a, b)), 0.002, 1e-9);
  EXPECT_GT(PitchYawFromVector(a).yaw_rad, 0);
  EXPECT_LT(PitchYawFromVector(b).yaw_rad, 0);
}

TEST(AnglesTest, WrapAngle) {
  EXPECT_NEAR(WrapAngleRad(3 * kPi), kPi, kEps);
  EXPECT_NEAR(WrapAngleRad(-kPi), kPi, kEps);
  EXPECT_NEAR(WrapAngleRad(-3 * kPi / 2), kPi / 2, kEps);
  EXPECT_NEAR(WrapAngleDeg(-180.0), 180.0, kEps);
  EXPECT_NEAR(WrapAngleDeg(540.0), 180.0, kEps);
  EXPECT_NEAR(WrapAngleDeg(359.0), -1.0, kEps);
  EXPECT_TRUE(std::isnan(WrapAngleRad(std::numeric_limits<double>::infinity())));
}

TEST(AnglesTest, ZeroAndNanVectors) {
  const PitchYaw zero = PitchYawFromVector({0, 0, 0});
  EXPECT_EQ(zero.pitch_rad, 0.0);
  EXPECT_EQ(zero.yaw_rad, 0.0);
  const PitchYaw nan = PitchYawFromVector({std::nan(""), 0, -1});
  EXPECT_TRUE(std::isnan(nan.pitch_rad));
  EXPECT_TRUE(std::isnan(nan.yaw_rad));
  EXPECT_TRUE(std::isnan(AngularDistanceRad({std::nan(""), 0, 1}, {0, 0, 1})));
  EXPECT_NEAR(AngularDistanceRad({0, 0, 0}, {0, 0, 1}), kPi / 2, kEps);
}

TEST(AnglesTest, AngularDistanceIsAccurateForTinyAngles) {
  // acos(dot) cannot resolve 1e-9 rad (dot rounds to 1); atan2 of cross and dot does.
  for (double angle : {1e-9, 1e-6, 1e-3, 0.5, 2.0, kPi - 1e-6}) {
    const glm::dvec3 a(0, 0, -1);
    const glm::dvec3 b(std::sin(angle), 0, -std::cos(angle));
    EXPECT_NEAR(AngularDistanceRad(a, b), angle, angle * 1e-6 + 1e-15) << angle;
  }
  EXPECT_NEAR(AngularDistanceRad({0, 0, 1}, {0, 0, -1}), kPi, kEps);
  // Not sensitive to vector length.
  EXPECT_NEAR(AngularDistanceRad({0, 0, 5}, {1e-3, 0, 1e-3}), kPi / 4, kEps);
}

TEST(AnglesTest, RotateAboutZ) {
  const glm::dvec3 r = RotateAboutZ({1, 0, 0.5}, kPi / 2);
  EXPECT_NEAR(r.x, 0, kEps);
  EXPECT_NEAR(r.y, 1, kEps);
  EXPECT_NEAR(r.z, 0.5, kEps);
  const glm::dvec3 g = VectorFromPitchYaw({0.2, -0.4});
  const glm::dvec3 back = RotateAboutZ(RotateAboutZ(g, 0.7), -0.7);
  EXPECT_NEAR(AngularDistanceRad(g, back), 0, 1e-12);
}

}  // namespace
}  // namespace gazebank
