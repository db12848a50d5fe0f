// SPDX-License-Identifier: MIT
// Faces and their 68 landmarks (iBUG 300-W order) with dlib: the HOG face detector on a
// downscaled frame every few frames, and between detections each face tracked by re-fitting the
// shape predictor in a box derived from its previous landmarks (about 1 ms a face instead of a
// detection's 5-20 ms); a tracked fit that jumps (max_track_jump) is checked by a detection in
// the same frame. Faces keep an id while they are tracked.
//
// Eye corners: points 36 (lateral) and 39 (medial) are the subject's right eye (on the image's
// left), 42 (medial) and 45 (lateral) the subject's left eye.
#pragma once

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/status.h"

namespace gazebank::tracker {

inline constexpr const char* kDefaultShapePredictor =
    "/usr/share/dlib/shape_predictor_68_face_landmarks.dat";

struct LandmarkOptions {
  std::string model_path = kDefaultShapePredictor;  // Debian libdlib-data
  // The detector sees the frame scaled so its shorter side is <= this (faces in a wide frame of
  // several people stay as large as in a single-person one).
  int detect_short_side = 240;
  int redetect_every = 10;  // frames between detections while faces are tracked
  // A tracked face whose landmarks move (on average) or change size by more than this share of
  // the face (outer eye corners' distance) in one frame is detected afresh in that frame.
  double max_track_jump = 0.2;
  int max_faces = 4;
  double min_face_px = 40;  // smaller detections (full-frame pixels) are ignored
  // Landmarks in fractions of a pixel (dlib's cascade without its final rounding); false gives
  // dlib::shape_predictor's whole pixels.
  bool subpixel = true;
  Status Check() const;  // OK, or what is wrong
};

struct FaceLandmarks {
  int id = 0;                            // stable while tracked
  cv::Rect2f box;                        // the box the shape was fitted in
  std::array<cv::Point2f, 68> points{};  // full-frame pixels
  bool detected = false;                 // from a detection this frame (else tracked)
  double detection_score = 0;            // HOG score of the last detection
};

struct LandmarkTimings {
  double detect_ms = 0, shape_ms = 0;
};

class LandmarkTracker {
 public:
  ~LandmarkTracker();
  static StatusOr<std::unique_ptr<LandmarkTracker>> Create(const LandmarkOptions& options);
  // Faces in an 8-bit BGR or grey frame.
  std::vector<FaceLandmarks> Process(const cv::Mat& frame, LandmarkTimings* timings = nullptr);
  void Reset();  // forget tracked faces (a new stream)

 private:
  struct Impl;
  explicit LandmarkTracker(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The eye aspect ratio (Soukupova and Cech 2016) of landmarks first..first+5: about 0.3 open,
// under ~0.15 closed.
double EyeAspectRatio(const std::array<cv::Point2f, 68>& points, int first);

}  // namespace gazebank::tracker
