// SPDX-License-Identifier: MIT
// Label-free measures of gaze on real video (`gazebank eval video`). No gaze labels exist for a
// webcam clip, but some things are known without them:
//   - the two eyes of a face look at nearly the same point: at a screen 50 cm away their gaze
//     directions differ by the vergence angle, under about 7 deg, so more disagreement is error;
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
  double jitter_deg = kNone;  // face gaze against the previous frame's (both measured)
  // Against the eyes-to-camera direction (looks_at_camera only).
  double camera_angle_deg = kNone, yaw_offset_deg = kNone, pitch_offset_deg = kNone;
};

struct VideoEvalOptions {
  bool looks_at_camera = false;  // the subject looks at the camera or the screen around it
  double within_deg = 15.0;      // "near the camera ray" threshold
};

struct VideoEvalSummary {
  int64_t frames = 0, frames_with_face = 0, frames_both_eyes = 0;
  double both_eyes_share = 0;  // of all frames
  double median_disagreement_deg = VideoFrameMetrics::kNone;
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
