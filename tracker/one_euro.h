// SPDX-License-Identifier: MIT
// The One Euro filter (Casiez, Roussel and Vogel, CHI 2012): a low-pass filter whose cutoff rises
// with the signal's speed, so a still gaze is smoothed hard (little jitter) and a saccade passes
// with little lag. Cutoff = min_cutoff_hz + beta * |speed|; the speed itself is low-passed at
// d_cutoff_hz. Applied per component to a gaze unit vector, then renormalised.
#pragma once

#include <glm/vec3.hpp>

#include <optional>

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
  // sample with t not after the last one is treated as 1 ms later.
  double Filter(double x, double t);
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

}  // namespace gazebank::tracker
