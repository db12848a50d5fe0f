// SPDX-License-Identifier: MIT
// Head pose (tracker/face/head_pose.h): landmarks projected from the generic face at known poses,
// with dlib-sized noise, are recovered; degenerate and non-finite sets are refused.
#include "tracker/face/head_pose.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <random>

#include "core/angles.h"
#include "tracker/face/camera.h"
#include "tracker/screen/screen.h"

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

TEST(HeadPoseTest, EyeballCentresAreRigidWithTheFace) {
  const std::array<glm::dvec3, 2> c0 = EyeballCentresInCamera(HeadPose{});
  EXPECT_NEAR(glm::distance(c0[0], c0[1]), 63.0, 1e-12);
  EXPECT_LT(c0[0].x, c0[1].x);  // eye 0 is the subject's right: the image's left
  HeadPose p;
  p.rotation = RotationFromEulerXYZ(0.3, -0.8, 0.1);
  p.translation_mm = {30, -20, 650};
  const std::array<glm::dvec3, 2> c = EyeballCentresInCamera(p);
  EXPECT_NEAR(glm::distance(c[0], c[1]), 63.0, 1e-9);
  EXPECT_NEAR(glm::length(0.5 * (c[0] + c[1]) - p.translation_mm),
              glm::length(0.5 * (kEyeballCentresInFace[0] + kEyeballCentresInFace[1])), 1e-9);
}

// A simulated subject: the generic face at known poses, its landmarks projected with 0.5 px of
// noise; each eye looks from its true centre at a known point of the screen. The head pose is
// estimated from the landmarks and the point of gaze computed from the estimated centres. The
// only error is the estimated origin; it must cost less than 1 deg of gaze at the subject's
// distance (10.5 mm at 600 mm), or calibration would have to absorb it.
TEST(HeadPoseTest, ASimulatedSubjectsPointOfGazeIsFoundFromItsLandmarks) {
  const CameraIntrinsics k = IntrinsicsFromFov(60, {640, 480});
  ScreenGeometry screen;  // 344 x 194 mm under a camera at its top edge's centre
  uint32_t seed = 1;
  double worst_mm = 0;
  for (double ry_deg : {-30.0, 0.0, 25.0})
    for (double rx_deg : {-15.0, 10.0})
      for (const glm::dvec2 target_mm :
           {glm::dvec2(172, 97), glm::dvec2(20, 180), glm::dvec2(330, 10)}) {
        HeadPose truth;
        truth.rotation = RotationFromEulerXYZ(rx_deg * kPi / 180, ry_deg * kPi / 180, 0.05);
        truth.translation_mm = {25, 90, 600};
        const auto hp =
            EstimateHeadPose(Project(truth.rotation, truth.translation_mm, k, 0.5, seed++), k);
        ASSERT_TRUE(hp.ok()) << hp.message();
        const glm::dvec3 target = screen.top_centre_mm +
                                  (target_mm.x - screen.width_mm / 2) * screen.u() +
                                  target_mm.y * screen.v();
        const std::array<glm::dvec3, 2> true_centres = EyeballCentresInCamera(truth);
        std::array<std::optional<glm::dvec3>, 2> gaze;
        for (int e = 0; e < 2; ++e) gaze[e] = glm::normalize(target - true_centres[e]);
        const PointOfGaze p = ComputePointOfGaze(screen, EyeballCentresInCamera(*hp), gaze);
        ASSERT_TRUE(p.combined && p.eyes[0] && p.eyes[1]);
        EXPECT_TRUE(p.combined->on_screen);
        const double err = glm::length(p.combined->mm - target_mm);
        worst_mm = std::max(worst_mm, err);
        EXPECT_LT(err, 10.5) << "yaw " << ry_deg << " pitch " << rx_deg << " target " << target_mm.x
                             << "," << target_mm.y;
      }
  RecordProperty("worst_point_of_gaze_error_mm", std::to_string(worst_mm));
  std::printf("worst point-of-gaze error from the estimated eye centres: %.2f mm\n", worst_mm);
  // An eye without a gaze gives no point; the other still does, and is the combined point.
  const auto hp = EstimateHeadPose(Project(glm::dmat3(1.0), {0, 90, 600}, k, 0.0, 1), k);
  ASSERT_TRUE(hp.ok());
  const PointOfGaze one = ComputePointOfGaze(screen, EyeballCentresInCamera(*hp),
                                             {std::nullopt, glm::dvec3(0, -0.15, -1)});
  EXPECT_FALSE(one.eyes[0]);
  ASSERT_TRUE(one.eyes[1] && one.combined);
  EXPECT_EQ(one.combined->mm, one.eyes[1]->mm);
}

}  // namespace
}  // namespace gazebank::tracker
