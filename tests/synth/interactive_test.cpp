// SPDX-License-Identifier: MIT
// The interactive mode's controls, apart from the window (tests/app/interactive_test.sh runs
// the window itself under Xvfb).
#include "synth/interactive.h"

#include <gtest/gtest.h>

#include "core/angles.h"
#include "tests/synth/shared_pack.h"

namespace gazebank::synth {
namespace {

TEST(InteractiveControls, DragsMoveCameraOrGazeAndStayInRange) {
  ViewState v;
  ApplyDrag(&v, Control::kOrbit, 10, -20);
  EXPECT_DOUBLE_EQ(v.camera_yaw_deg, -3.0);
  EXPECT_DOUBLE_EQ(v.camera_pitch_deg, -6.0);
  EXPECT_EQ(v.gaze_pitch_deg, 0.0);
  ApplyDrag(&v, Control::kGaze, -10, -10);
  EXPECT_DOUBLE_EQ(v.gaze_yaw_deg, 3.0);
  EXPECT_DOUBLE_EQ(v.gaze_pitch_deg, 3.0);  // dragging up looks up
  ApplyDrag(&v, Control::kOrbit, 0, 1e6);
  EXPECT_EQ(v.camera_pitch_deg, 89.0);  // never onto the pole
  ApplyDrag(&v, Control::kGaze, 1e6, 0);
  EXPECT_EQ(v.gaze_yaw_deg, -60.0);
}

TEST(InteractiveControls, ZoomStaysInItsBounds) {
  ViewState v;
  ApplyZoom(&v, 1);
  EXPECT_NEAR(v.half_height_cm, 3.6, 1e-12);
  ApplyZoom(&v, 100);
  EXPECT_EQ(v.half_height_cm, 0.3);
  ApplyZoom(&v, -100);
  EXPECT_EQ(v.half_height_cm, 8.0);
}

TEST(InteractiveControls, TheViewsGazeIsTheSceneGaze) {
  GB_REQUIRE_TEST_PACK();
  const EyeModelPack& pack = *testing_support::TestPack();
  ViewState v;
  v.gaze_pitch_deg = 12;
  v.gaze_yaw_deg = -25;
  const SceneParams s = ViewScene(v, pack, {});
  const EyeGeometry g = BuildSceneGeometry(pack, s, false);
  const EyeSample sample = DescribeScene(pack, s, g, MakeCamera(0, 0, {400, 300}));
  const PitchYaw py = PitchYawFromVector(sample.gaze_in_camera);
  EXPECT_NEAR(RadToDeg(py.pitch_rad), 12, 0.5);
  EXPECT_NEAR(RadToDeg(py.yaw_rad), -25, 0.5);
}

}  // namespace
}  // namespace gazebank::synth
