// SPDX-License-Identifier: MIT
// The One Euro filter (Casiez, Roussel and Vogel, CHI 2012): a low-pass filter whose cutoff rises
// with the signal's speed, so a still gaze is smoothed hard (little jitter) and a saccade passes
// with little lag. Cutoff = min_cutoff_hz + beta * |speed|; the speed itself is low-passed at
// d_cutoff_hz. Applied per component to a gaze unit vector, then renormalised, and per coordinate
// to a face's landmarks with the speed measured in face sizes per second (LandmarkFilter).
#pragma once

#include <glm/vec3.hpp>
#include <opencv2/core/types.hpp>

#include <array>
#include <optional>

#include "core/status.h"

namespace gazebank::tracker {

struct OneEuroOptions {
  double min_cutoff_hz = 1.0;  // smoothing of a still gaze; lower = smoother, more lag
  double beta = 2.0;           // per unit of speed (units/s): higher = less lag when moving
  double d_cutoff_hz = 1.0;    // smoothing of the speed estimate
};

class OneEuroFilter {
 public:
  explicit OneEuroFilter(const OneEuroOptions& options = {}) : options_(options) {}
  // Filters x observed at time t (seconds, increasing). The first sample passes unchanged; a
  // sample with t not after the last one is treated as 1 ms later. The speed that raises the
  // cutoff is |dx/dt| / speed_unit, so that beta can be stated in units of something else than
  // x's (a face's size for landmarks in pixels).
  double Filter(double x, double t, double speed_unit = 1.0);
  void Reset() { last_t_.reset(); }

 private:
  OneEuroOptions options_;
  std::optional<double> last_t_;
  double x_ = 0, dx_ = 0;
};

class GazeFilter {
 public:
  explicit GazeFilter(const OneEuroOptions& options = {}) : x_(options), y_(options), z_(options) {}
  glm::dvec3 Filter(const glm::dvec3& gaze, double t);
  void Reset() { x_.Reset(), y_.Reset(), z_.Reset(); }

 private:
  OneEuroFilter x_, y_, z_;
};

// Landmark noise: dlib's points move by about a pixel from frame to frame on a still face, and at
// a webcam eye of 18 px between the corners a pixel of corner moves the aligned crop, and so the
// match, by a visible amount. Smoothing the points before the crop is cut takes that noise out at
// its source. Each coordinate has its own One Euro filter; speeds are measured in face sizes per
// second (the distance between the outer eye corners, points 36 and 45), so one setting fits a
// near and a far face.
// Defaults chosen on rendered eyes with known gaze (`gazebank eval gaze --corner-noise`,
// docs/results/landmarks-and-neighbours.md "Landmarks and neighbours"): 4 Hz takes about 40% of the
// corner error and of the gaze jitter out for a still head while costing under 0.1 deg of median
// error; lower cutoffs steady more and cost more.
struct LandmarkFilterOptions {
  double min_cutoff_hz = 4.0;  // a still face; lower = steadier points, more lag
  double beta = 40.0;          // per face size per second: a moving head passes with little lag
  double d_cutoff_hz = 1.0;
  Status Check() const;
};

class LandmarkFilter {
 public:
  explicit LandmarkFilter(const LandmarkFilterOptions& options = {});
  // The 68 points observed at t (seconds, increasing), filtered. Non-finite points pass through
  // without touching the state.
  std::array<cv::Point2f, 68> Filter(const std::array<cv::Point2f, 68>& points, double t);
  void Reset();

 private:
  LandmarkFilterOptions options_;
  std::array<OneEuroFilter, 136> filters_;
};

// The same filter for just two points (an eye's corners), for studies on rendered eyes.
class CornerFilter {
 public:
  explicit CornerFilter(const LandmarkFilterOptions& options = {});
  // `scale`: the face size in pixels the speeds are measured in.
  std::array<cv::Point2d, 2> Filter(const std::array<cv::Point2d, 2>& corners, double scale,
                                    double t);

 private:
  std::array<OneEuroFilter, 4> filters_;
};

}  // namespace gazebank::tracker
