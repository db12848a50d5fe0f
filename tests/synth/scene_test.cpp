// SPDX-License-Identifier: MIT
// Scene sampling and description (synth/scene.h): the original tool's landmarks reproduced, the
// requested distributions, purity in (seed, index), and range checks.
#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>

#include <nlohmann/json.hpp>

#include "core/angles.h"
#include "core/eye_sample.h"
#include "synth/capture.h"
#include "synth/eye_geometry.h"
#include "synth/model_pack.h"
#include "synth/scene.h"
#include "tests/synth/shared_pack.h"
#include "tests/test_paths.h"
#include "tracker/scene/scene.h"

namespace gazebank::synth {
namespace {

class SceneTest : public testing_support::PackTest {};

// Acceptance against the original tool: re-deriving the scene from its metadata reproduces all
// 55 landmarks (16 margin, 7 caruncle, 32 iris) of sample_output/1.json at 800x600 within 0.5 px.
TEST_F(SceneTest, ReproducesTheOriginalSampleLandmarks) {
  GB_REQUIRE_SHARED_PACK();
  const auto path = testing::SharedDir() / "unityeyes" / "sample_output" / "1.json";
  GB_REQUIRE_SHARED_FILE(path);
  auto sample = ReadEyeSampleFile(path, cv::Size(800, 600));
  ASSERT_TRUE(sample.ok()) << sample.message();
  auto scene = SceneFromSample(*sample, *pack_, {});
  ASSERT_TRUE(scene.ok()) << scene.message();
  EyeGeometryParams gp{scene->shape_coeffs, scene->eye_euler_x_deg, scene->eye_euler_y_deg,
                       scene->iris_scale, false};
  const EyeGeometry geo = BuildEyeGeometry(*pack_, gp);
  const EyeCamera cam = MakeCamera(scene->camera_pitch_deg, scene->camera_yaw_deg, {800, 600});
  const EyeSample ours = DescribeScene(*pack_, *scene, geo, cam);
  double worst = 0;
  auto compare = [&](const std::vector<ImageLandmark>& a, const std::vector<ImageLandmark>& b,
                     const char* what) {
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
      const double err = glm::length(a[i].px - b[i].px);
      worst = std::max(worst, err);
      EXPECT_LT(err, 0.5) << what << "[" << i << "]";
      EXPECT_NEAR(a[i].depth_mm, b[i].depth_mm, 0.05) << what << "[" << i << "]";
    }
  };
  compare(ours.interior_margin, sample->interior_margin, "interior_margin");
  compare(ours.caruncle, sample->caruncle, "caruncle");
  compare(ours.iris, sample->iris, "iris");
  RecordProperty("worst_landmark_error_px", std::to_string(worst));
  EXPECT_LT(AngularDistanceRad(ours.gaze_in_camera, sample->gaze_in_camera), DegToRad(0.05));
}

TEST_F(SceneTest, SampledDistributionsMatchTheRequestedRanges) {
  SceneOptions o;
  o.gaze_pitch_deg = 5;
  o.gaze_dpitch_deg = 20;
  o.camera_dyaw_deg = 10;
  const int n = 4000;
  double min_p = 1e9, max_p = -1e9, sum_p = 0, sum_z = 0, sum_z2 = 0, max_cy = 0;
  for (int i = 0; i < n; ++i) {
    const SceneParams s = SampleScene(o, *pack_, 7, i, {"a", "b"});
    const double pitch = -s.eye_euler_x_deg;
    min_p = std::min(min_p, pitch);
    max_p = std::max(max_p, pitch);
    sum_p += pitch;
    max_cy = std::max(max_cy, std::abs(s.camera_yaw_deg));
    sum_z += s.shape_coeffs_sigma[0];
    sum_z2 += s.shape_coeffs_sigma[0] * s.shape_coeffs_sigma[0];
    ASSERT_GE(s.iris_scale, 0.9);
    ASSERT_LT(s.iris_scale, 1.0);
  }
  EXPECT_GE(min_p, -15.0);
  EXPECT_LT(max_p, 25.0);
  EXPECT_LT(min_p, -14.5);  // the whole range is covered
  EXPECT_GT(max_p, 24.5);
  // Mean of U(-15, 25) is 5, standard error 20/sqrt(3)/sqrt(n) = 0.18: 5 sigma.
  EXPECT_NEAR(sum_p / n, 5.0, 0.9);
  EXPECT_LE(max_cy, 10.0);
  EXPECT_NEAR(sum_z / n, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(sum_z2 / n, 1.0, 5 * std::sqrt(2.0 / n));
}

TEST_F(SceneTest, SceneIsAPureFunctionOfSeedAndIndex) {
  const SceneOptions o;
  const SceneParams a = SampleScene(o, *pack_, 11, 12345, {"x"});
  const SceneParams b = SampleScene(o, *pack_, 11, 12345, {"x"});
  EXPECT_EQ(a.shape_coeffs, b.shape_coeffs);
  EXPECT_EQ(a.eye_euler_x_deg, b.eye_euler_x_deg);
  EXPECT_EQ(a.lighting.light_dir_u, b.lighting.light_dir_u);
  EXPECT_NE(SampleScene(o, *pack_, 11, 12346, {"x"}).eye_euler_x_deg, a.eye_euler_x_deg);
}

TEST_F(SceneTest, RejectsRangesPastTheLimits) {
  SceneOptions o;
  o.gaze_dpitch_deg = 200;
  EXPECT_NE(o.Check().message().find("gaze pitch"), std::string::npos);
  o = SceneOptions();
  o.camera_dyaw_deg = -1;
  EXPECT_NE(o.Check().message().find("negative"), std::string::npos);
  EXPECT_TRUE(SceneOptions().Check().ok());
}

// A camera mixture (`--camera A;B`, issue 31): sample i draws from component i mod K, with the
// component's own range; one range alone is drawn as the plain fields are, and the metadata
// keeps the single range's four numbers.
TEST_F(SceneTest, ACameraMixtureDrawsEachComponentInTurn) {
  SceneOptions o;
  o.camera_mixture = {{10, 20, 0, 0}, {-5, -30, 2, 3}};
  ASSERT_TRUE(o.Check().ok()) << o.Check().message();
  for (uint64_t i = 0; i < 40; ++i) {
    const SceneParams s = SampleScene(o, *pack_, 3, i, {});
    if (i % 2 == 0) {
      EXPECT_EQ(s.camera_pitch_deg, 10) << i;
      EXPECT_EQ(s.camera_yaw_deg, 20) << i;
    } else {
      EXPECT_GE(s.camera_pitch_deg, -7) << i;
      EXPECT_LE(s.camera_pitch_deg, -3) << i;
      EXPECT_GE(s.camera_yaw_deg, -33) << i;
      EXPECT_LE(s.camera_yaw_deg, -27) << i;
    }
  }
  EXPECT_EQ(o.CameraJson().dump(), "[[10.0,20.0,0.0,0.0],[-5.0,-30.0,2.0,3.0]]");
  SceneOptions plain;
  EXPECT_EQ(plain.CameraJson().dump(), "[0.0,0.0,20.0,40.0]");
  SceneOptions one = plain;
  one.camera_mixture = {{0, 0, 20, 40}};
  for (uint64_t i = 0; i < 20; ++i) {
    EXPECT_EQ(SampleScene(one, *pack_, 3, i, {}).camera_yaw_deg,
              SampleScene(plain, *pack_, 3, i, {}).camera_yaw_deg);
  }
  o.camera_mixture[1].dyaw_deg = 80;
  EXPECT_NE(o.Check().message().find("camera yaw"), std::string::npos);
}

// bank-adapt keeps the recipe's camera on an axis it does not adapt (tracker/scene/scene.h):
// the webcam scene's.
TEST(SceneOptionsWebcam, IsTheCameraBankAdaptKeepsForAnAxisNotAdapted) {
  const SceneOptions w = SceneOptions::Webcam();
  const tracker::AdaptOptions a;
  EXPECT_EQ(a.generic_pitch, w.camera_pitch_deg);
  EXPECT_EQ(a.generic_dpitch, w.camera_dpitch_deg);
  EXPECT_EQ(a.generic_yaw, w.camera_yaw_deg);
  EXPECT_EQ(a.generic_dyaw, w.camera_dyaw_deg);
}

// "webcam,key=value": the webcam capture model with those parts changed.
TEST(CaptureSpec, TheWebcamModelWithSomePartsChanged) {
  auto changed = CaptureOptions::Parse("webcam,eye=16:20");
  ASSERT_TRUE(changed.ok()) << changed.message();
  CaptureOptions want = CaptureOptions::Webcam();
  want.eye_px = {16, 20};
  EXPECT_EQ(*changed, want);
  EXPECT_NE(*changed, CaptureOptions::Webcam());
  auto bad = CaptureOptions::Parse("webcam,size=3");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("'size=3'"), std::string::npos) << bad.message();
}

}  // namespace
}  // namespace gazebank::synth
