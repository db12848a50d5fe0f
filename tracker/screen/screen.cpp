// SPDX-License-Identifier: MIT
#include "tracker/screen/screen.h"

#include <glm/geometric.hpp>

#include <cmath>
#include <numbers>

namespace gazebank::tracker {

namespace {
bool Finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
// Below this |cos| between the ray and the screen's plane the ray counts as parallel to it.
constexpr double kParallelCos = 1e-9;
}  // namespace

Status ScreenGeometry::Check() const {
  if (!(width_mm > 0 && height_mm > 0) || !std::isfinite(width_mm) || !std::isfinite(height_mm))
    return Status::Error("the screen's size in mm must be positive");
  if (width_px < 1 || height_px < 1)
    return Status::Error("the screen's size in pixels must be >= 1");
  if (!Finite(top_centre_mm)) return Status::Error("the screen's position must be finite");
  if (!std::isfinite(tilt_deg) || std::abs(tilt_deg) >= 90)
    return Status::Error("the screen's tilt must be within +-90 deg");
  return Status::Ok();
}

glm::dvec3 ScreenGeometry::u() const { return {1, 0, 0}; }

glm::dvec3 ScreenGeometry::v() const {
  const double t = tilt_deg * std::numbers::pi / 180.0;
  return {0, std::cos(t), std::sin(t)};
}

glm::dvec2 ScreenGeometry::MmToPx(const glm::dvec2& mm) const {
  return {mm.x * width_px / width_mm, mm.y * height_px / height_mm};
}

glm::dvec3 ScreenGeometry::PointInCamera(const glm::dvec2& mm) const {
  return top_centre_mm + (mm.x - width_mm / 2) * u() + mm.y * v();
}

glm::dvec2 ScreenGeometry::MmOf(const glm::dvec3& point) const {
  const glm::dvec3 rel = point - top_centre_mm;
  return {glm::dot(rel, u()) + 0.5 * width_mm, glm::dot(rel, v())};
}

bool ScreenGeometry::ContainsMm(const glm::dvec2& mm) const {
  return mm.x >= 0 && mm.x <= width_mm && mm.y >= 0 && mm.y <= height_mm;
}

bool ScreenGeometry::ContainsPx(const glm::dvec2& px) const {
  return px.x >= 0 && px.x <= width_px && px.y >= 0 && px.y <= height_px;
}

std::optional<ScreenPoint> IntersectScreen(const ScreenGeometry& s, const glm::dvec3& origin,
                                           const glm::dvec3& direction) {
  if (!s.Check().ok() || !Finite(origin) || !Finite(direction)) return std::nullopt;
  const double len = glm::length(direction);
  if (!(len > 0)) return std::nullopt;
  const glm::dvec3 d = direction / len;
  const glm::dvec3 n = glm::cross(s.u(), s.v());
  const double cos = glm::dot(n, d);
  if (std::abs(cos) < kParallelCos) return std::nullopt;
  const double t = glm::dot(n, s.top_centre_mm - origin) / cos;
  if (!(t > 0) || !std::isfinite(t)) return std::nullopt;  // behind the eye, or at infinity
  ScreenPoint p;
  p.mm = s.MmOf(origin + t * d);
  p.px = s.MmToPx(p.mm);
  p.on_screen = s.ContainsMm(p.mm);
  p.distance_mm = t;
  return p;
}

std::optional<ScreenPoint> CombineEyes(const ScreenGeometry& s, const std::optional<ScreenPoint>& a,
                                       const std::optional<ScreenPoint>& b) {
  if (!a || !b) return a ? a : b;
  ScreenPoint p;
  p.mm = 0.5 * (a->mm + b->mm);
  p.px = 0.5 * (a->px + b->px);
  p.distance_mm = 0.5 * (a->distance_mm + b->distance_mm);
  p.on_screen = s.ContainsMm(p.mm);
  return p;
}

PointOfGaze ComputePointOfGaze(const ScreenGeometry& screen,
                               const std::array<glm::dvec3, 2>& eye_centres_mm,
                               const std::array<std::optional<glm::dvec3>, 2>& gaze) {
  PointOfGaze p;
  for (int e = 0; e < 2; ++e)
    if (gaze[e]) p.eyes[e] = IntersectScreen(screen, eye_centres_mm[e], *gaze[e]);
  p.combined = CombineEyes(screen, p.eyes[0], p.eyes[1]);
  return p;
}

}  // namespace gazebank::tracker
