// SPDX-License-Identifier: MIT
#include "tracker/face/camera.h"

#include <fmt/format.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <cstdio>

#include "core/angles.h"

namespace gazebank::tracker {

CameraIntrinsics IntrinsicsFromFov(double horizontal_fov_deg, cv::Size size) {
  CameraIntrinsics k;
  k.fx_px = k.fy_px = 0.5 * size.width / std::tan(0.5 * DegToRad(horizontal_fov_deg));
  // Pixel centres at integers: the image centre is at (w - 1) / 2.
  k.cx_px = 0.5 * (size.width - 1);
  k.cy_px = 0.5 * (size.height - 1);
  k.width_px = size.width;
  k.height_px = size.height;
  return k;
}

CameraIntrinsics CameraOptions::FromMatrix(const std::array<double, 4>& m, cv::Size size) {
  CameraIntrinsics k;
  k.fx_px = m[0];
  k.fy_px = m[1];
  k.cx_px = m[2];
  k.cy_px = m[3];
  k.width_px = size.width;
  k.height_px = size.height;
  return k;
}

StatusOr<std::array<double, 4>> CameraOptions::ParseMatrix(const std::string& text) {
  std::array<double, 4> m{};
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf,%lf%c", &m[0], &m[1], &m[2], &m[3], &tail) != 4)
    return Status::Error(fmt::format(
        "camera matrix '{}': expected fx,fy,cx,cy in pixels (e.g. 520,520,319.5,239.5)", text));
  GB_RETURN_IF_ERROR(
      FromMatrix(m, {1, 1}).Check().WithContext(fmt::format("camera matrix '{}'", text)));
  return m;
}

Status CameraOptions::Check() const {
  if (matrix) return FromMatrix(*matrix, {1, 1}).Check().WithContext("camera matrix");
  if (!(horizontal_fov_deg > 1.0 && horizontal_fov_deg < 179.0))
    return Status::Error(
        fmt::format("field of view {} deg: expected between 1 and 179", horizontal_fov_deg));
  return Status::Ok();
}

CameraIntrinsics CameraOptions::ForFrame(cv::Size size) const {
  return matrix ? FromMatrix(*matrix, size) : IntrinsicsFromFov(horizontal_fov_deg, size);
}

glm::dmat3 ViewToCamera(const glm::dvec3& ray) {
  const glm::dvec3 z = glm::normalize(ray);
  // x = y_camera x z, kept in the camera's x-z plane; a ray along y (never seen by a camera with
  // a field of view under 180 deg) falls back to the camera's x.
  glm::dvec3 x(z.z, 0.0, -z.x);
  const double len = glm::length(x);
  x = len > 1e-12 ? x / len : glm::dvec3(1, 0, 0);
  const glm::dvec3 y = glm::cross(z, x);
  return glm::dmat3(x, y, z);  // columns: the viewing frame's axes in camera coordinates
}

}  // namespace gazebank::tracker
