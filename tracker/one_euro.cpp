// SPDX-License-Identifier: MIT
#include "tracker/one_euro.h"

#include <glm/geometric.hpp>

#include <cmath>
#include <numbers>

namespace gazebank::tracker {

namespace {
// Smoothing factor of an exponential filter with cutoff fc at sample interval dt.
double Alpha(double fc, double dt) {
  const double tau = 1.0 / (2.0 * std::numbers::pi * fc);
  return 1.0 / (1.0 + tau / dt);
}
}  // namespace

double OneEuroFilter::Filter(double x, double t) {
  if (!std::isfinite(x)) return x_;  // a bad sample does not poison the state
  if (!last_t_) {
    last_t_ = t;
    x_ = x;
    dx_ = 0;
    return x;
  }
  const double dt = t > *last_t_ ? t - *last_t_ : 1e-3;
  last_t_ = *last_t_ + dt;
  const double dx = (x - x_) / dt;
  dx_ += Alpha(options_.d_cutoff_hz, dt) * (dx - dx_);
  const double fc = options_.min_cutoff_hz + options_.beta * std::abs(dx_);
  x_ += Alpha(fc, dt) * (x - x_);
  return x_;
}

glm::dvec3 GazeFilter::Filter(const glm::dvec3& g, double t) {
  const glm::dvec3 f(x_.Filter(g.x, t), y_.Filter(g.y, t), z_.Filter(g.z, t));
  const double len = glm::length(f);
  return len > 1e-9 ? f / len : g;
}

}  // namespace gazebank::tracker
