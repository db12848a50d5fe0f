// SPDX-License-Identifier: MIT
// Gaze under landmark noise, on rendered eyes whose truth is known (`gazebank eval gaze
// --corner-noise`). Each labelled sample becomes a still clip of `frames` frames at `fps`: every
// frame its two alignment corners are the true ones plus independent Gaussian noise (dlib's corner
// noise on a real webcam eye, stated as a fraction of the corner distance), optionally rounded to
// a webcam's pixel grid as dlib::shape_predictor rounds them, and, with `motion`, a
// steady sideways drift of the whole eye (a head turning), which the crop follows exactly when the
// corners are exact. The tracker's stages run as on video: optional corner filter (the pipeline's
// LandmarkFilter, here on the two corners), crop, match, the pipeline's gaze filter. Measured per
// frame against the label: gaze error, and jitter (the change of the reported gaze from frame to
// frame, which for a still eye is all error).
#pragma once

#include <filesystem>

#include "core/bank.h"
#include "tracker/gaze/one_euro.h"
#include "tracker/gaze/pipeline.h"
#include "tracker/search/knn.h"
#include "tracker/studies/eval.h"

namespace gazebank::tracker {

struct CornerNoiseOptions {
  double sigma = 0.05;  // sd of each corner coordinate, as a fraction of the corner distance
  int frames = 30;
  double fps = 30;
  // Sideways drift of the eye in corner distances per second (0 = a still head).
  double motion = 0;
  // dlib's whole-pixel landmarks: the corners are rounded to the pixel grid of a sensor on which
  // the eye is this many pixels between the corners (0 = not rounded). The grid's offset from the
  // eye is drawn per sample, so each eye gets its own fixed rounding error, as a still face does.
  double sensor_eye_px = 0;
  // The face size the landmark filter measures speeds in, in corner distances of one eye (the
  // outer corners of a face are about three eye widths apart).
  double face_scale = 3.0;
  bool filter_corners = true;
  LandmarkFilterOptions corner_filter;
  bool filter_gaze = true;  // the pipeline's default
  OneEuroOptions gaze_filter;
  int k = kDefaultNeighbours;
  uint64_t seed = 1;
  bool progress = true;
  Status Check() const;
};

struct CornerNoiseResult {
  ErrorSummary error;   // per frame, all frames of all samples
  ErrorSummary jitter;  // per frame after the first, degrees
  // Mean corner error the crop was cut with, as a fraction of the corner distance.
  double mean_corner_error = 0;
  std::vector<std::pair<std::filesystem::path, std::string>> invalid;
};

StatusOr<CornerNoiseResult> EvaluateGazeUnderCornerNoise(const Bank& bank, const KnnIndex& index,
                                                         const std::filesystem::path& dataset,
                                                         const CornerNoiseOptions& options);

}  // namespace gazebank::tracker
