// SPDX-License-Identifier: MIT
#include "core/geometry.h"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <cmath>
#include <cstdio>

#include <fmt/format.h>

namespace gazebank {

CameraIntrinsics CameraIntrinsics::Approximate(int width_px, int height_px) {
  CameraIntrinsics k;
  k.fx_px = k.fy_px = width_px;
  k.cx_px = (width_px - 1) / 2.0;
  k.cy_px = (height_px - 1) / 2.0;
  k.width_px = width_px;
  k.height_px = height_px;
  return k;
}

Status CameraIntrinsics::Check() const {
  if (width_px <= 0 || height_px <= 0)
    return Status::Error(fmt::format("image size {}x{} must be positive", width_px, height_px));
  if (!(fx_px > 0.0) || !(fy_px > 0.0) || !std::isfinite(fx_px) || !std::isfinite(fy_px))
    return Status::Error(
        fmt::format("focal lengths ({}, {}) px must be positive and finite", fx_px, fy_px));
  if (!std::isfinite(cx_px) || !std::isfinite(cy_px))
    return Status::Error("principal point must be finite");
  return Status::Ok();
}

std::optional<glm::dvec2> CameraIntrinsics::Project(const glm::dvec3& x_in_camera) const {
  if (!(x_in_camera.z > 0.0)) return std::nullopt;
  return glm::dvec2(cx_px + fx_px * x_in_camera.x / x_in_camera.z,
                    cy_px + fy_px * x_in_camera.y / x_in_camera.z);
}

glm::dvec3 CameraIntrinsics::Unproject(const glm::dvec2& pixel) const {
  return glm::normalize(glm::dvec3((pixel.x - cx_px) / fx_px, (pixel.y - cy_px) / fy_px, 1.0));
}

RigidTransform RigidTransform::Inverse() const {
  const glm::dmat3 rt = glm::transpose(rotation);
  return {rt, -(rt * translation)};
}

glm::dmat3 RotationFromAxisAngle(const glm::dvec3& axis, double angle_rad) {
  const double len = glm::length(axis);
  if (!(len > 0.0)) return glm::dmat3(1.0);
  const glm::dvec3 k = axis / len;
  const double c = std::cos(angle_rad), s = std::sin(angle_rad), t = 1.0 - c;
  // glm is column-major: m[col][row].
  glm::dmat3 m;
  m[0] = {t * k.x * k.x + c, t * k.x * k.y + s * k.z, t * k.x * k.z - s * k.y};
  m[1] = {t * k.x * k.y - s * k.z, t * k.y * k.y + c, t * k.y * k.z + s * k.x};
  m[2] = {t * k.x * k.z + s * k.y, t * k.y * k.z - s * k.x, t * k.z * k.z + c};
  return m;
}

StatusOr<cv::Size> ParseImageSize(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
    return Status::Error(fmt::format("'{}': expected WIDTHxHEIGHT, e.g. 400x300", text));
  if (w <= 0 || h <= 0 || w > kMaxImageSidePx || h > kMaxImageSidePx)
    return Status::Error(
        fmt::format("'{}': width and height must be in 1..{}", text, kMaxImageSidePx));
  return cv::Size(w, h);
}

}  // namespace gazebank
