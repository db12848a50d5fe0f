// SPDX-License-Identifier: MIT
// The scene in front of the camera (tracker/scene/scene.h): its statistics, the JSON description
// and its checks, the measurement of tracked frames (the largest face, each eye's view of the
// camera, the eye's width, the light) and the plan of a bank adapted to it.
#include "tracker/scene/scene.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>

#include "core/angles.h"
#include "tracker/face/head_pose.h"
#include "tracker/gaze/pose_match.h"

namespace gazebank::tracker {
namespace {

TEST(SceneSpread, PercentilesOfTheFiniteValues) {
  std::vector<double> v;
  for (int i = 11; i >= 1; --i) v.push_back(i);
  v.push_back(std::nan(""));
  const SceneSpread s = SceneSpread::Of(v);
  EXPECT_EQ(s.n, 11);
  EXPECT_DOUBLE_EQ(s.median, 6);
  EXPECT_DOUBLE_EQ(s.p10, 2);
  EXPECT_DOUBLE_EQ(s.p90, 10);
  EXPECT_NEAR(s.sd, std::sqrt(10.0), 1e-12);
  EXPECT_EQ(SceneSpread::Of({}).n, 0);
}

SceneDescription TwoEyedScene() {
  SceneDescription d;
  d.source = "clip.mp4";
  d.source_kind = "video";
  d.frames = d.frames_with_face = 30;
  d.views[0].pitch_deg = SceneSpread::Of({8, 10, 12});
  d.views[0].yaw_deg = SceneSpread::Of({-20, -18, -16});
  d.views[1].pitch_deg = SceneSpread::Of({8, 10, 12});
  d.views[1].yaw_deg = SceneSpread::Of({16, 18, 20});
  d.eye_px = SceneSpread::Of({16, 18, 20});
  d.image_size = {640, 480};
  d.fx = d.fy = 554.3, d.cx = 319.5, d.cy = 239.5;
  d.intrinsics = "--fov 60";
  return d;
}

TEST(SceneDescription, RoundTripsThroughItsJsonAndRefusesOtherVersions) {
  const SceneDescription d = TwoEyedScene();
  auto back = SceneDescription::FromJson(d.ToJson());
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_EQ(back->ToJson(), d.ToJson());
  EXPECT_EQ(back->views[1].yaw_deg.median, 18);

  nlohmann::json j = d.ToJson();
  j["version"] = kSceneDescriptionVersion + 1;
  auto newer = SceneDescription::FromJson(j);
  ASSERT_FALSE(newer.ok());
  EXPECT_NE(newer.message().find("version"), std::string::npos) << newer.message();
  j = d.ToJson();
  j["views_deg"].erase(1);
  EXPECT_FALSE(SceneDescription::FromJson(j).ok());
  j = d.ToJson();
  j["eye_px"]["p10"] = 30;  // above the median
  EXPECT_FALSE(SceneDescription::FromJson(j).ok());
  EXPECT_FALSE(SceneDescription::FromJson(nlohmann::json::array()).ok());
}

// Each eye's view becomes one camera range: its 10th-90th percentile plus the pose margin, and a
// still head still gets the smallest half range; the eye's width widens by the margin.
TEST(AdaptedBankPlan, CentresABankOnEachEyesView) {
  AdaptOptions o;
  o.pose_margin_deg = 5;
  o.min_half_range_deg = 2;
  o.eye_margin = 0.25;
  SceneDescription d = TwoEyedScene();
  auto plan = PlanAdaptedBank(d, o);
  ASSERT_TRUE(plan.ok()) << plan.message();
  ASSERT_EQ(plan->cameras.size(), 2u);
  EXPECT_NEAR(plan->cameras[0].pitch, 10, 1e-9);
  EXPECT_NEAR(plan->cameras[0].yaw, -18, 1e-9);
  EXPECT_NEAR(plan->cameras[1].yaw, 18, 1e-9);
  // 10th-90th percentile of {8, 10, 12}: 8.4..11.6, half 1.6 -> the smallest, 2, + 5.
  EXPECT_NEAR(plan->cameras[0].dpitch, 7, 1e-9);
  EXPECT_NEAR(plan->eye_px_lo, 16.4 / 1.25, 1e-9);
  EXPECT_NEAR(plan->eye_px_hi, 19.6 * 1.25, 1e-9);
  EXPECT_EQ(plan->CameraFlag(), "10.00,-18.00,7.00,7.00;10.00,18.00,7.00,7.00");
  EXPECT_EQ(plan->CaptureFlag(), "webcam,eye=13.1:24.5");

  const auto args = AdaptedBankArgs(*plan, o, "a.bank", "a.bank.scene.json", "builtin");
  auto value = [&](const std::string& flag) {
    for (size_t i = 0; i + 1 < args.size(); ++i)
      if (args[i] == flag) return args[i + 1];
    return std::string("(absent)");
  };
  EXPECT_EQ(args.front(), "bank");
  EXPECT_EQ(value("--camera"), plan->CameraFlag());
  EXPECT_EQ(value("--capture"), plan->CaptureFlag());
  EXPECT_EQ(value("--scene"), "webcam");
  EXPECT_EQ(value("--count"), "20000");
  EXPECT_EQ(value("--scene-description"), "a.bank.scene.json");
  EXPECT_EQ(value("--assets"), "builtin");

  // Only the eye's size: the recipe's camera, no --camera; only the pitch: the recipe's yaw.
  AdaptOptions eye_only = o;
  ASSERT_TRUE(eye_only.ParseAdapted("eye").ok());
  auto eye_plan = PlanAdaptedBank(d, eye_only);
  ASSERT_TRUE(eye_plan.ok()) << eye_plan.message();
  EXPECT_TRUE(eye_plan->cameras.empty());
  EXPECT_EQ(eye_plan->CaptureFlag(), plan->CaptureFlag());
  const auto eye_args = AdaptedBankArgs(*eye_plan, eye_only, "a.bank", "s.json", "");
  EXPECT_EQ(std::count(eye_args.begin(), eye_args.end(), "--camera"), 0);
  AdaptOptions pitch_only = o;
  ASSERT_TRUE(pitch_only.ParseAdapted("pitch").ok());
  EXPECT_EQ(pitch_only.Adapted(), "pitch");
  auto pitch_plan = PlanAdaptedBank(d, pitch_only);
  ASSERT_TRUE(pitch_plan.ok());
  EXPECT_EQ(pitch_plan->CameraFlag(), "10.00,0.00,7.00,25.00;10.00,0.00,7.00,25.00");
  EXPECT_EQ(pitch_plan->CaptureFlag(), "webcam");
  AdaptOptions bad = o;
  EXPECT_FALSE(bad.ParseAdapted("pitch,roll").ok());
  EXPECT_FALSE(bad.ParseAdapted("").ok());

  // One eye seen: one range. No head pose: nothing to centre on.
  d.views[0] = SceneView{};
  plan = PlanAdaptedBank(d, o);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->cameras.size(), 1u);
  d.views[1] = SceneView{};
  EXPECT_FALSE(PlanAdaptedBank(d, o).ok());
  o.pose_margin_deg = -1;
  EXPECT_FALSE(PlanAdaptedBank(TwoEyedScene(), o).ok());
}

// A frame with two faces: only the larger counts. A head facing the camera 500 mm away sees the
// lens on each eye's nasal side, the two eyes alike (their crops are stored mirrored); the
// width is the corners' distance; a ramp brighter towards the image's right gives a gradient
// there (0 deg).
TEST(SceneMeter, MeasuresTheLargestFacesEyesAndTheLight) {
  cv::Mat bgr(480, 640, CV_8UC3);
  for (int x = 0; x < bgr.cols; ++x) bgr.col(x).setTo(cv::Scalar::all(60 + 120.0 * x / bgr.cols));
  GazeResult r;
  FaceResult small, big;
  small.box = {10, 10, 40, 40};
  big.box = {200, 150, 240, 240};
  big.has_head_pose = true;
  big.head_pose.rotation = glm::dmat3(1.0);
  big.head_pose.translation_mm = {0, 0, 500};
  const float y = 240;
  big.eyes[0].status = EyeStatus::kOk;
  big.eyes[0].lateral = {250, y}, big.eyes[0].medial = {280, y};
  big.eyes[1].status = EyeStatus::kOk;
  big.eyes[1].medial = {340, y}, big.eyes[1].lateral = {370, y};
  small.eyes[0].status = small.eyes[1].status = EyeStatus::kOk;
  small.eyes[0].medial = {20, 20}, small.eyes[0].lateral = {22, 20};
  r.faces = {small, big};
  SceneMeter meter("test", "video");
  const CameraIntrinsics k = IntrinsicsFromFov(60, bgr.size());
  meter.AddFrame(bgr, r, k);
  GazeResult none;
  meter.AddFrame(bgr, none, k);
  auto d = meter.Finish();
  ASSERT_TRUE(d.ok()) << d.message();
  EXPECT_EQ(d->frames, 2);
  EXPECT_EQ(d->frames_with_face, 1);
  EXPECT_EQ(d->eye_px.n, 2);
  EXPECT_DOUBLE_EQ(d->eye_px.median, 30);
  const auto centres = EyeballCentresInCamera(big.head_pose);
  const double want_yaw = RadToDeg(EyeCameraPose(big.head_pose, centres[1], Eye::kLeft).y);
  EXPECT_GT(want_yaw, 3);  // 31.5 mm off the axis at about half a metre
  EXPECT_NEAR(d->views[0].yaw_deg.median, want_yaw, 1e-9);
  EXPECT_NEAR(d->views[1].yaw_deg.median, want_yaw, 1e-9);
  EXPECT_EQ(d->image_size, bgr.size());
  EXPECT_NEAR(d->light.gradient_deg.median, 0, 1);
  // 120 grey levels over 640 px, per eye width (30 px), relative to the mean.
  EXPECT_GT(d->light.gradient.median, 0.02);

  SceneMeter empty("test", "video");
  empty.AddFrame(bgr, none, k);
  auto failed = empty.Finish();
  ASSERT_FALSE(failed.ok());
  EXPECT_NE(failed.message().find("no eye"), std::string::npos) << failed.message();
}

}  // namespace
}  // namespace gazebank::tracker
