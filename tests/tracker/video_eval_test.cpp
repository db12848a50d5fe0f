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

// Issue 29: the signed vergence is eye 1's yaw minus eye 0's, + when the eyes turn towards each
// other (eye 0, the image's left eye, looks towards the image's right: a negative yaw), and its
// expectation is 2 atan(IPD / 2d) at the head pose's distance.
TEST(VideoEvalTest, SignedVergenceTellsConvergingFromDiverging) {
  EXPECT_NEAR(SignedVergenceDeg(VectorFromPitchYaw({0, DegToRad(-4)}),
                                VectorFromPitchYaw({0, DegToRad(3)})),
              7, 1e-9);
  EXPECT_NEAR(SignedVergenceDeg(VectorFromPitchYaw({0, DegToRad(4)}),
                                VectorFromPitchYaw({0, DegToRad(-3)})),
              -7, 1e-9);
  // A common lean moves both yaws alike and leaves the vergence.
  EXPECT_NEAR(SignedVergenceDeg(VectorFromPitchYaw({DegToRad(10), DegToRad(-24)}),
                                VectorFromPitchYaw({DegToRad(10), DegToRad(-17)})),
              7, 1e-9);
  // Across the yaw wrap-around at 180 deg.
  EXPECT_NEAR(SignedVergenceDeg(VectorFromPitchYaw({0, DegToRad(179)}),
                                VectorFromPitchYaw({0, DegToRad(-179)})),
              2, 1e-9);
  // 63 mm at 450 mm: 2 atan(31.5 / 450) = 8.008 deg; at 1 m 3.609 deg.
  EXPECT_NEAR(ExpectedVergenceDeg(63, 450), 8.0083, 1e-3);
  EXPECT_NEAR(ExpectedVergenceDeg(63, 1000), 3.6085, 1e-3);
}

TEST(VideoEvalTest, ExpectedVergenceFollowsTheHeadDistanceAndTheIpd) {
  for (double ipd : {63.0, 70.0}) {
    VideoEvaluator ev({.ipd_mm = ipd});
    GazeResult near = Frame(0, -4, 4), far = Frame(1, -2, 2), no_pose = Frame(2, -1, 1);
    near.faces[0].has_head_pose = far.faces[0].has_head_pose = true;
    near.faces[0].head_pose.translation_mm = {0, 0, 450};
    far.faces[0].head_pose.translation_mm = {0, 0, 900};
    ev.Add(near, {0.4, 0.4});
    ev.Add(far, {0.4, 0.4});
    ev.Add(no_pose, {0.4, 0.4});
    const auto& f = ev.frames();
    for (int i = 0; i < 2; ++i) {
      // The eyeball centres sit a little in front of the head's origin (tracker/face/head_pose.h).
      EXPECT_NEAR(f[i].head_distance_mm, i == 0 ? 450 : 900, 30) << i;
      EXPECT_NEAR(f[i].expected_vergence_deg, ExpectedVergenceDeg(ipd, f[i].head_distance_mm),
                  1e-9);
    }
    EXPECT_NEAR(f[0].vergence_deg, 8, 1e-9);
    EXPECT_TRUE(std::isnan(f[2].head_distance_mm));
    EXPECT_TRUE(std::isnan(f[2].expected_vergence_deg));
    EXPECT_NEAR(f[2].vergence_deg, 2, 1e-9);  // measured without a pose, not expected
    const VideoEvalSummary s = ev.Summary();
    EXPECT_EQ(s.ipd_mm, ipd);
    EXPECT_NEAR(s.median_vergence_deg, 4, 1e-9);  // of 8, 4, 2
    // The per-frame error, over the two frames with a pose.
    EXPECT_NEAR(s.median_vergence_error_deg,
                0.5 * ((8 - f[0].expected_vergence_deg) + (4 - f[1].expected_vergence_deg)), 1e-9);
  }
  EXPECT_FALSE(VideoEvalOptions{.ipd_mm = 6.3}.Check().ok());  // cm for mm
  EXPECT_TRUE(VideoEvalOptions{}.Check().ok());
}

TEST(VideoEvalTest, FiniteMedianSkipsNaN) {
  EXPECT_TRUE(std::isnan(FiniteMedian({})));
  EXPECT_TRUE(std::isnan(FiniteMedian({VideoFrameMetrics::kNone})));
  EXPECT_EQ(FiniteMedian({3, VideoFrameMetrics::kNone, 1, 2}), 2);
  EXPECT_EQ(FiniteMedian({4, 1}), 2.5);
}

}  // namespace
}  // namespace gazebank::tracker
