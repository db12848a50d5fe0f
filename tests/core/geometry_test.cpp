// SPDX-License-Identifier: MIT
#include "core/geometry.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "core/angles.h"

namespace gazebank {
namespace {

TEST(GeometryTest, IntrinsicsProjectUnprojectRoundTrip) {
  const CameraIntrinsics k = CameraIntrinsics::Approximate(640, 480);
  EXPECT_TRUE(k.Check().ok());
  const glm::dvec3 x(12.0, -30.0, 500.0);
  const auto px = k.Project(x);
  ASSERT_TRUE(px.has_value());
  const glm::dvec3 ray = k.Unproject(*px);
  EXPECT_NEAR(AngularDistanceRad(ray, x), 0.0, 1e-12);
  EXPECT_FALSE(k.Project({0, 0, -1}).has_value());
  EXPECT_FALSE(k.Project({0, 0, 0}).has_value());
}

TEST(GeometryTest, IntrinsicsCheckNamesTheProblem) {
  CameraIntrinsics k = CameraIntrinsics::Approximate(640, 480);
  k.fx_px = -1;
  EXPECT_NE(k.Check().message().find("focal"), std::string::npos);
  k = CameraIntrinsics::Approximate(0, 480);
  EXPECT_NE(k.Check().message().find("size"), std::string::npos);
}

TEST(GeometryTest, RigidTransformComposeAndInverse) {
  RigidTransform camera_from_eye{RotationFromAxisAngle({0, 1, 0}, 0.3), {1, 2, 3}};
  RigidTransform eye_from_head{RotationFromAxisAngle({1, 1, 0}, -0.7), {-4, 0, 2}};
  const RigidTransform camera_from_head = camera_from_eye * eye_from_head;
  const glm::dvec3 x_in_head(0.5, -1.5, 2.5);
  const glm::dvec3 a = camera_from_head * x_in_head;
  const glm::dvec3 b = camera_from_eye * (eye_from_head * x_in_head);
  EXPECT_NEAR(glm::length(a - b), 0.0, 1e-12);
  const glm::dvec3 back = camera_from_head.Inverse() * a;
  EXPECT_NEAR(glm::length(back - x_in_head), 0.0, 1e-12);
}

TEST(GeometryTest, AxisAngleRightHandRule) {
  const glm::dvec3 y = RotationFromAxisAngle({0, 0, 1}, kPi / 2) * glm::dvec3(1, 0, 0);
  EXPECT_NEAR(glm::length(y - glm::dvec3(0, 1, 0)), 0.0, 1e-12);
  // Zero axis: identity, not NaN.
  const glm::dvec3 same = RotationFromAxisAngle({0, 0, 0}, 1.0) * glm::dvec3(1, 2, 3);
  EXPECT_NEAR(glm::length(same - glm::dvec3(1, 2, 3)), 0.0, 1e-12);
}

}  // namespace
}  // namespace gazebank
