// SPDX-License-Identifier: MIT
#include "tracker/gaze/one_euro.h"

#include <glm/geometric.hpp>
#include <opencv2/core.hpp>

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

double OneEuroFilter::Filter(double x, double t, double speed_unit) {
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
  const double fc = options_.min_cutoff_hz + options_.beta * std::abs(dx_) / speed_unit;
  x_ += Alpha(fc, dt) * (x - x_);
  return x_;
}

glm::dvec3 GazeFilter::Filter(const glm::dvec3& g, double t) {
  const glm::dvec3 f(x_.Filter(g.x, t), y_.Filter(g.y, t), z_.Filter(g.z, t));
  const double len = glm::length(f);
  return len > 1e-9 ? f / len : g;
}

namespace {
OneEuroOptions PointOptions(const LandmarkFilterOptions& o) {
  return {.min_cutoff_hz = o.min_cutoff_hz, .beta = o.beta, .d_cutoff_hz = o.d_cutoff_hz};
}
// Points through their filters (two per point), speeds in units of `scale`; a non-finite point
// passes through without touching its filters.
template <typename Point, size_t N>
std::array<Point, N> FilterPoints(std::array<OneEuroFilter, 2 * N>& filters,
                                  const std::array<Point, N>& points, double scale, double t) {
  std::array<Point, N> out = points;
  for (size_t i = 0; i < N; ++i) {
    if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y)) continue;
    out[i].x = static_cast<decltype(out[i].x)>(filters[2 * i].Filter(points[i].x, t, scale));
    out[i].y = static_cast<decltype(out[i].y)>(filters[2 * i + 1].Filter(points[i].y, t, scale));
  }
  return out;
}
}  // namespace

Status LandmarkFilterOptions::Check() const {
  if (!(min_cutoff_hz > 0) || !(d_cutoff_hz > 0) || !(beta >= 0) || !std::isfinite(min_cutoff_hz) ||
      !std::isfinite(d_cutoff_hz) || !std::isfinite(beta))
    return Status::Error("landmark filter: cutoffs must be positive and beta non-negative");
  return Status::Ok();
}

LandmarkFilter::LandmarkFilter(const LandmarkFilterOptions& options) : options_(options) {
  filters_.fill(OneEuroFilter(PointOptions(options)));
}

void LandmarkFilter::Reset() {
  for (OneEuroFilter& f : filters_) f.Reset();
}

std::array<cv::Point2f, 68> LandmarkFilter::Filter(const std::array<cv::Point2f, 68>& points,
                                                   double t) {
  const double scale = cv::norm(points[45] - points[36]);
  if (!std::isfinite(scale) || scale < 1.0) return points;  // no size to measure speed in
  return FilterPoints(filters_, points, scale, t);
}

CornerFilter::CornerFilter(const LandmarkFilterOptions& options) {
  filters_.fill(OneEuroFilter(PointOptions(options)));
}

std::array<cv::Point2d, 2> CornerFilter::Filter(const std::array<cv::Point2d, 2>& corners,
                                                double scale, double t) {
  return FilterPoints(filters_, corners, scale, t);
}

}  // namespace gazebank::tracker
