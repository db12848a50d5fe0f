// SPDX-License-Identifier: MIT
// Label-free measures of gaze on real video (`gazebank eval video`). No gaze labels exist for a
// webcam clip, but some things are known without them:
//   - the two eyes of a face look at one point, so they converge: for a point at distance d the
//     signed horizontal vergence (the eyes' yaw difference, + = turned towards each other) is
//     2 atan(IPD / 2d), about 7-8 deg at a screen 45-50 cm away. Its expectation comes from the
//     head pose's distance; the unsigned angle between the two gazes is kept as information;
//   - a steady gaze changes little from frame to frame (jitter);
//   - when the user says the subject looks at the camera (or the screen around it), the gaze
//     should point from the eyes back at the camera;
//   - the real crops' pixel error to their nearest bank crop (the paper's realism measure, on raw
//     normalised pixels) says how well the bank covers *these* eyes.
// Everything is measured on the first face of each frame, with the filtered gaze the tracker
// reports; only eyes measured in the frame (not held) count.
#pragma once

#include <glm/vec3.hpp>
#include <opencv2/core/mat.hpp>

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/status.h"
#include "tracker/gaze/pipeline.h"

namespace gazebank::tracker {

struct VideoFrameMetrics {
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  int64_t frame = 0;
  bool face = false;
  std::array<bool, 2> measured{false, false};
  std::array<double, 2> pitch_deg{kNone, kNone}, yaw_deg{kNone, kNone};  // filtered gaze
  std::array<double, 2> pixel_error{kNone, kNone};  // to the nearest bank crop, raw pixels
  std::array<int64_t, 2> neighbor_row{-1, -1};      // the nearest bank row (-1: not measured)
  double disagreement_deg = kNone;                  // both eyes measured
  // Signed horizontal vergence: eye 1's yaw minus eye 0's (eye 0 is the left one in the image,
  // the subject's right), + = the eyes turn towards each other. Both eyes measured.
  double vergence_deg = kNone;
  // With a head pose: the distance from the eyeball centres' midpoint to the camera, and the
  // vergence of two eyes `ipd_mm` apart fixating a point that far away (2 atan(IPD / 2d)).
  double head_distance_mm = kNone, expected_vergence_deg = kNone;
  double jitter_deg = kNone;  // face gaze against the previous frame's (both measured)
  // Against the eyes-to-camera direction (looks_at_camera only).
  double camera_angle_deg = kNone, yaw_offset_deg = kNone, pitch_offset_deg = kNone;
};

struct VideoEvalOptions {
  bool looks_at_camera = false;  // the subject looks at the camera or the screen around it
  double within_deg = 15.0;      // "near the camera ray" threshold
  // The interpupillary distance the expected vergence assumes: 63 mm, the adult mean (Dodgson,
  // "Variation and extrema of human interpupillary distance", SPIE 5291, 2004: 63.4 mm for men,
  // 61.7 mm for women), as the generic face's eyeball centres (tracker/face/head_pose.h).
  double ipd_mm = 63.0;
  Status Check() const;
};

struct VideoEvalSummary {
  int64_t frames = 0, frames_with_face = 0, frames_both_eyes = 0;
  double both_eyes_share = 0;  // of all frames
  double median_disagreement_deg = VideoFrameMetrics::kNone;
  // Medians over the frames with both eyes (and a head pose for the last three): the signed
  // vergence, the head distance, its expected vergence, and the per-frame difference of the two.
  double median_vergence_deg = VideoFrameMetrics::kNone;
  double median_head_distance_mm = VideoFrameMetrics::kNone;
  double median_expected_vergence_deg = VideoFrameMetrics::kNone;
  double median_vergence_error_deg = VideoFrameMetrics::kNone;
  double ipd_mm = 63.0;
  double median_pixel_error = VideoFrameMetrics::kNone;
  double median_jitter_deg = VideoFrameMetrics::kNone;  // per frame
  std::array<double, 2> median_yaw_deg{VideoFrameMetrics::kNone, VideoFrameMetrics::kNone};
  std::array<double, 2> median_pitch_deg{VideoFrameMetrics::kNone, VideoFrameMetrics::kNone};
  // Per eye: the share of its measured frames whose nearest bank row is its most frequent one,
  // and how many distinct rows were nearest.
  std::array<double, 2> top_neighbor_share{VideoFrameMetrics::kNone, VideoFrameMetrics::kNone};
  std::array<int64_t, 2> distinct_neighbors{0, 0};
  bool looks_at_camera = false;
  double median_camera_angle_deg = VideoFrameMetrics::kNone;
  double median_yaw_offset_deg = VideoFrameMetrics::kNone;
  double median_pitch_offset_deg = VideoFrameMetrics::kNone;
  double share_within = VideoFrameMetrics::kNone;  // of frames with a face gaze
  double within_deg = 15.0;
};

class VideoEvaluator {
 public:
  explicit VideoEvaluator(const VideoEvalOptions& options) : options_(options) {}
  // One frame's result; `pixel_error[e]` is eye e's realism pixel error (NaN when not measured).
  const VideoFrameMetrics& Add(const GazeResult& result, const std::array<double, 2>& pixel_error);
  VideoEvalSummary Summary() const;
  const std::vector<VideoFrameMetrics>& frames() const { return frames_; }

 private:
  VideoEvalOptions options_;
  std::vector<VideoFrameMetrics> frames_;
  bool have_previous_ = false;
  glm::dvec3 previous_{0, 0, -1};
};

// Eye 1's yaw minus eye 0's, deg, wrapped to (-180, 180]: + = converging (eye 0 is the left eye
// in the image). Yaw as core/angles.h: positive towards the camera's left.
double SignedVergenceDeg(const glm::dvec3& gaze0, const glm::dvec3& gaze1);
// 2 atan(IPD / 2d): the vergence of two eyes `ipd_mm` apart fixating a point `distance_mm` away.
double ExpectedVergenceDeg(double ipd_mm, double distance_mm);

// Median of the finite values (NaN when there are none).
double FiniteMedian(const std::vector<double>& values);

// A sheet of real crops beside the bank crops they were matched to (the paper's figure 13 for a
// clip), `scale` times enlarged, each pair labelled "frame F eye E  pixel error".
struct CropPair {
  int64_t frame = 0;
  int eye = 0;
  cv::Mat real, neighbour;  // 8-bit grey, crop size
  double pixel_error = 0;
};
cv::Mat CropPairSheet(const std::vector<CropPair>& pairs, int columns = 4, int scale = 4);

}  // namespace gazebank::tracker
