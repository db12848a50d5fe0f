// SPDX-License-Identifier: MIT
// The label-free video measures (tracker/studies/video_eval.h) on hand-made frames with known
// answers.
#include "tracker/studies/video_eval.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>

#include "core/angles.h"

namespace gazebank::tracker {
namespace {

// A frame whose face has both eyes measured, eye 0 looking `yaw0` and eye 1 `yaw1` (deg, MPIIGaze
// yaw), each seen along the optical axis.
GazeResult Frame(int64_t index, double yaw0_deg, double yaw1_deg, bool eye1_measured = true) {
  GazeResult r;
  r.frame = index;
  FaceResult f;
  const double yaws[2] = {yaw0_deg, yaw1_deg};
  glm::dvec3 sum(0.0);
  for (int e = 0; e < 2; ++e) {
    EyeResult& eye = f.eyes[e];
    eye.measured = e == 0 || eye1_measured;
    eye.has_gaze = eye.measured;
    eye.gaze = VectorFromPitchYaw({0, DegToRad(yaws[e])});
    eye.yaw_rad = DegToRad(yaws[e]);
    eye.view_ray = {0, 0, 1};
    if (eye.measured) sum += eye.gaze;
  }
  f.has_gaze = true;
  f.gaze = glm::normalize(sum);
  r.faces.push_back(f);
  return r;
}

TEST(VideoEvalTest, MeasuresAgreementJitterAndTheCameraRay) {
  VideoEvaluator ev({.looks_at_camera = true, .within_deg = 15});
  const std::array<double, 2> px{0.4, 0.5};
  ev.Add(Frame(0, -5, 5), px);        // disagree 10, face gaze 0 -> at the camera
  ev.Add(Frame(1, -4, 6), px);        // disagree 10, face yaw +1: jitter 1
  ev.Add(Frame(2, 16, 24), px);       // disagree 8, face yaw 20: jitter 19, 20 off the camera
  ev.Add(Frame(3, 0, 0, false), px);  // one eye: no disagreement, no camera angle, no jitter
  GazeResult no_face;
  no_face.frame = 4;
  ev.Add(no_face, px);
  const VideoEvalSummary s = ev.Summary();
  EXPECT_EQ(s.frames, 5);
  EXPECT_EQ(s.frames_with_face, 4);
  EXPECT_EQ(s.frames_both_eyes, 3);
  EXPECT_DOUBLE_EQ(s.both_eyes_share, 3.0 / 5.0);
  EXPECT_NEAR(s.median_disagreement_deg, 10, 1e-9);
  EXPECT_NEAR(s.median_jitter_deg, 10, 1e-6);  // median of 1 and 19
  EXPECT_NEAR(s.median_camera_angle_deg, 1, 1e-6);
  EXPECT_NEAR(s.median_yaw_offset_deg, 1, 1e-6);
  EXPECT_NEAR(s.median_pitch_offset_deg, 0, 1e-9);
  EXPECT_NEAR(s.share_within, 2.0 / 3.0, 1e-12);
  // Pixel errors of measured eyes only: 0.4 x4 frames (eye 0), 0.5 x3 (eye 1).
  EXPECT_NEAR(s.median_pixel_error, 0.4, 1e-12);
  EXPECT_NEAR(s.median_yaw_deg[1], 6, 1e-9);
  EXPECT_TRUE(std::isnan(ev.frames()[3].disagreement_deg));
  EXPECT_TRUE(std::isnan(ev.frames()[3].jitter_deg));
}

// The camera ray counts where the eyes are: eyes at the image's right edge that look straight
// ahead (along the optical axis) are looking 30 deg away from the camera.
TEST(VideoEvalTest, TheCameraRayDependsOnWhereTheEyesAre) {
  VideoEvaluator ev({.looks_at_camera = true});
  GazeResult r = Frame(0, 0, 0);
  const glm::dvec3 ray = glm::normalize(glm::dvec3(std::tan(DegToRad(30)), 0, 1));
  for (auto& eye : r.faces[0].eyes) eye.view_ray = ray;
  ev.Add(r, {0.4, 0.4});
  const VideoEvalSummary s = ev.Summary();
  EXPECT_NEAR(s.median_camera_angle_deg, 30, 1e-9);
  // The camera is towards the image's left of these eyes: yaw towards the camera's left is
  // positive, so the gaze (yaw 0) is 30 deg to the right of it.
  EXPECT_NEAR(s.median_yaw_offset_deg, -30, 1e-9);
  EXPECT_EQ(s.share_within, 0.0);
}

TEST(VideoEvalTest, WithoutLooksAtThereIsNoCameraMeasure) {
  VideoEvaluator ev({});
  ev.Add(Frame(0, 1, 2), {0.3, 0.3});
  const VideoEvalSummary s = ev.Summary();
  EXPECT_FALSE(s.looks_at_camera);
  EXPECT_TRUE(std::isnan(s.median_camera_angle_deg));
  EXPECT_TRUE(std::isnan(s.median_jitter_deg));  // a single frame has no jitter
  EXPECT_NEAR(s.median_disagreement_deg, 1, 1e-9);
}

TEST(VideoEvalTest, FiniteMedianSkipsNaN) {
  EXPECT_TRUE(std::isnan(FiniteMedian({})));
  EXPECT_TRUE(std::isnan(FiniteMedian({VideoFrameMetrics::kNone})));
  EXPECT_EQ(FiniteMedian({3, VideoFrameMetrics::kNone, 1, 2}), 2);
  EXPECT_EQ(FiniteMedian({4, 1}), 2.5);
}

}  // namespace
}  // namespace gazebank::tracker
