// SPDX-License-Identifier: MIT
// Head pose (tracker/head_pose.h): landmarks projected from the generic face at known poses,
// with dlib-sized noise, are recovered; degenerate and non-finite sets are refused.
#include "tracker/head_pose.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <random>

#include "core/angles.h"
#include "tracker/camera.h"

namespace gazebank::tracker {
namespace {

std::array<cv::Point2f, 68> Project(const glm::dmat3& r, const glm::dvec3& t,
                                    const CameraIntrinsics& k, double noise_px, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise_px);
  std::array<cv::Point2f, 68> out{};
  for (auto& p : out) p = {NAN, NAN};  // points the pose does not use stay unknown
  for (const GenericFacePoint& p : kGenericFace) {
    const auto px = k.Project(r * p.x_mm + t);
    EXPECT_TRUE(px.has_value());
    out[p.landmark] =
        cv::Point2f(static_cast<float>(px->x + n(rng)), static_cast<float>(px->y + n(rng)));
  }
  return out;
}

TEST(HeadPoseTest, EulerAnglesRoundTrip) {
  for (double rx : {-0.5, 0.0, 0.3})
    for (double ry : {-1.0, 0.0, 1.0})
      for (double rz : {-0.4, 0.2}) {
        const glm::dvec3 e = EulerXYZFromRotation(RotationFromEulerXYZ(rx, ry, rz));
        EXPECT_NEAR(e.x, rx, 1e-12);
        EXPECT_NEAR(e.y, ry, 1e-12);
        EXPECT_NEAR(e.z, rz, 1e-12);
      }
  // Rx alone turns y towards z (pitch), as OpenFace's R = Rx Ry Rz.
  const glm::dmat3 x = RotationFromEulerXYZ(0.5, 0, 0);
  EXPECT_NEAR(glm::length(x * glm::dvec3(0, 1, 0) - glm::dvec3(0, std::cos(0.5), std::sin(0.5))), 0,
              1e-12);
}

// Poses from frontal to +-60 deg yaw, with pitch and roll, 60 cm from a 640x480 60 deg camera,
// landmarks off by 0.5 px: recovered within 3 deg and 3% of the distance.
TEST(HeadPoseTest, RecoversKnownPosesIncludingSixtyDegreesOfYaw) {
  const CameraIntrinsics k = IntrinsicsFromFov(60, {640, 480});
  uint32_t seed = 1;
  for (double yaw : {-60.0, -30.0, 0.0, 30.0, 60.0})
    for (double pitch : {-20.0, 0.0, 20.0})
      for (double roll : {-15.0, 10.0}) {
        const glm::dmat3 r = RotationFromEulerXYZ(DegToRad(pitch), DegToRad(yaw), DegToRad(roll));
        const glm::dvec3 t(40, -20, 600);
        auto hp = EstimateHeadPose(Project(r, t, k, 0.5, seed++), k);
        ASSERT_TRUE(hp.ok()) << hp.message();
        // The angle of the rotation between truth and estimate.
        const glm::dmat3 d = glm::transpose(r) * hp->rotation;
        const double angle =
            RadToDeg(std::acos(std::clamp((d[0][0] + d[1][1] + d[2][2] - 1) / 2, -1.0, 1.0)));
        EXPECT_LT(angle, 3.0) << "yaw " << yaw << " pitch " << pitch << " roll " << roll;
        EXPECT_NEAR(hp->translation_mm.z, t.z, 0.03 * t.z);
        EXPECT_NEAR(RadToDeg(hp->ry_rad), yaw, 3.0);
        EXPECT_LT(hp->reprojection_px, 1.5);
      }
}

TEST(HeadPoseTest, ExactLandmarksGiveTheExactPose) {
  const CameraIntrinsics k = IntrinsicsFromFov(60, {640, 480});
  const glm::dmat3 r = RotationFromEulerXYZ(0.1, -0.4, 0.05);
  auto hp = EstimateHeadPose(Project(r, {0, 0, 500}, k, 0.0, 1), k);
  ASSERT_TRUE(hp.ok()) << hp.message();
  EXPECT_NEAR(hp->rx_rad, 0.1, 1e-4);
  EXPECT_NEAR(hp->ry_rad, -0.4, 1e-4);
  EXPECT_NEAR(hp->rz_rad, 0.05, 1e-4);
  EXPECT_NEAR(hp->translation_mm.z, 500, 0.1);
  EXPECT_LT(hp->reprojection_px, 1e-3);
}

TEST(HeadPoseTest, DegenerateAndNonFiniteLandmarksAreRefused) {
  const CameraIntrinsics k = IntrinsicsFromFov(60, {640, 480});
  std::array<cv::Point2f, 68> line{};
  for (int i = 0; i < 68; ++i) line[i] = {100.0f + 3.0f * i, 200.0f + 1.5f * i};  // collinear
  auto a = EstimateHeadPose(line, k);
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.message().find("degenerate"), std::string::npos) << a.message();
  std::array<cv::Point2f, 68> point{};
  point.fill({320, 240});
  EXPECT_FALSE(EstimateHeadPose(point, k).ok());
  auto good = Project(glm::dmat3(1.0), {0, 0, 600}, k, 0, 1);
  good[30].x = NAN;
  auto b = EstimateHeadPose(good, k);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.message().find("not finite"), std::string::npos) << b.message();
}

}  // namespace
}  // namespace gazebank::tracker
