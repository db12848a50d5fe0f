// SPDX-License-Identifier: MIT
// Perspective (tracker/face/camera.h): the ray through a pixel, and the rotation that carries a
// gaze from an eye's viewing frame into the camera frame, checked on eyes at the image's corner.
#include "tracker/face/camera.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "core/angles.h"

namespace gazebank::tracker {
namespace {

TEST(CameraTest, FieldOfViewGivesTheFocalLengthAndCentre) {
  const auto k = IntrinsicsFromFov(60, {640, 480});
  EXPECT_NEAR(k.fx_px, 320 / std::tan(DegToRad(30)), 1e-9);
  EXPECT_EQ(k.fx_px, k.fy_px);
  EXPECT_EQ(k.cx_px, 319.5);
  EXPECT_EQ(k.cy_px, 239.5);
  EXPECT_TRUE(k.Check().ok());
  // The centre pixel looks along the optical axis; the edge pixel 30 deg off it.
  const glm::dvec3 centre = k.Unproject({319.5, 239.5});
  EXPECT_NEAR(centre.z, 1.0, 1e-12);
  EXPECT_NEAR(RadToDeg(AngularDistanceRad(k.Unproject({319.5 + 320, 239.5}), {0, 0, 1})), 30, 1e-9);
}

TEST(CameraTest, ParsesAMatrixAndRefusesNonsense) {
  auto m = CameraOptions::ParseMatrix("520,510,319.5,239.5");
  ASSERT_TRUE(m.ok()) << m.message();
  CameraOptions o;
  o.matrix = *m;
  const CameraIntrinsics k = o.ForFrame({640, 480});
  EXPECT_EQ(k.fy_px, 510);
  EXPECT_EQ(k.cx_px, 319.5);
  EXPECT_TRUE(o.Check().ok());
  for (const char* bad : {"", "520,510,319.5", "0,510,1,1", "-5,5,1,1", "nan,1,1,1", "1,1,1,1,1"})
    EXPECT_FALSE(CameraOptions::ParseMatrix(bad).ok()) << bad;
  o = {};
  o.horizontal_fov_deg = 0;
  EXPECT_FALSE(o.Check().ok());
  o.horizontal_fov_deg = 180;
  EXPECT_FALSE(o.Check().ok());
}

TEST(CameraTest, ViewToCameraIsARotationThatKeepsUpright) {
  const auto k = IntrinsicsFromFov(60, {400, 300});
  for (const cv::Point2d p : {cv::Point2d(0, 0), cv::Point2d(399, 0), cv::Point2d(0, 299),
                              cv::Point2d(399, 299), cv::Point2d(199.5, 149.5)}) {
    const glm::dvec3 ray = k.Unproject({p.x, p.y});
    const glm::dmat3 r = ViewToCamera(ray);
    // Orthonormal, right-handed, its z along the ray, its x in the camera's x-z plane.
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(glm::dot(r[i], r[j]), i == j ? 1.0 : 0.0, 1e-12);
    EXPECT_NEAR(glm::determinant(r), 1.0, 1e-12);
    EXPECT_NEAR(glm::length(r * glm::dvec3(0, 0, 1) - ray), 0.0, 1e-12);
    EXPECT_NEAR(r[0].y, 0.0, 1e-12);
  }
}

// An eye at the top-left corner of a 60 deg image, looking into the camera: the bank (which looks
// straight at its eye) says (0, 0, -1) in the viewing frame; in the camera frame that is the ray
// back to the camera, about 36 deg off the optical axis, where the orthographic reading would be
// (0, 0, -1).
TEST(CameraTest, AnEyeAtTheCornerLookingAtTheCamera) {
  const auto k = IntrinsicsFromFov(60, {400, 300});
  const glm::dvec3 ray = k.Unproject({0, 0});
  const glm::dvec3 gaze = ViewToCamera(ray) * glm::dvec3(0, 0, -1);
  EXPECT_NEAR(glm::length(gaze + ray), 0.0, 1e-12);
  const double off_axis = RadToDeg(AngularDistanceRad(gaze, {0, 0, -1}));
  EXPECT_NEAR(off_axis, RadToDeg(std::atan(std::hypot(199.5, 149.5) / k.fx_px)), 1e-9);
  EXPECT_GT(off_axis, 35.0);
  // Pitch and yaw of the corrected gaze: towards the image's centre, i.e. down and to the right
  // in the image for an eye at its top-left (MPIIGaze: pitch < 0 down, yaw < 0 to the image's
  // right).
  const PitchYaw py = PitchYawFromVector(gaze);
  EXPECT_LT(py.pitch_rad, 0);
  EXPECT_LT(py.yaw_rad, 0);
  // A gaze 10 deg to the subject's side in the viewing frame stays 10 deg from the corrected ray.
  const glm::dvec3 side = VectorFromPitchYaw({0, DegToRad(10)});
  EXPECT_NEAR(RadToDeg(AngularDistanceRad(ViewToCamera(ray) * side, gaze)), 10, 1e-9);
}

}  // namespace
}  // namespace gazebank::tracker
