// SPDX-License-Identifier: MIT
#include "core/angles.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace gazebank {

double WrapAngleRad(double angle_rad) {
  if (!std::isfinite(angle_rad)) return std::nan("");
  double wrapped = std::remainder(angle_rad, 2.0 * kPi);  // [-pi, pi]
  if (wrapped <= -kPi) wrapped += 2.0 * kPi;              // -pi -> pi
  return wrapped;
}

double Wrap360Deg(double angle_deg) {
  double w = std::fmod(angle_deg, 360.0);
  if (w < 0) w += 360.0;
  if (w >= 360.0) w -= 360.0;  // a tiny negative w rounds to 360 when shifted
  return w;
}

double WrapAngleDeg(double angle_deg) {
  if (!std::isfinite(angle_deg)) return std::nan("");
  double wrapped = std::remainder(angle_deg, 360.0);
  if (wrapped <= -180.0) wrapped += 360.0;
  return wrapped;
}

PitchYaw PitchYawFromVector(const glm::dvec3& g_in_camera) {
  const glm::dvec3& g = g_in_camera;
  if (std::isnan(g.x) || std::isnan(g.y) || std::isnan(g.z)) {
    return {std::nan(""), std::nan("")};
  }
  const double norm = glm::length(g);
  if (!(norm > 0.0) || !std::isfinite(norm)) return {0.0, 0.0};
  const glm::dvec3 u = g / norm;
  PitchYaw out;
  out.pitch_rad = std::asin(std::clamp(-u.y, -1.0, 1.0));
  // atan2(+-0, +-0) is +-0 or +-pi depending on the zeros' signs; define yaw = 0 there (gaze
  // straight up or down) so the result does not depend on the sign of a rounding residue.
  if (u.x == 0.0 && u.z == 0.0) {
    out.yaw_rad = 0.0;
  } else {
    out.yaw_rad = WrapAngleRad(std::atan2(-u.x, -u.z));
  }
  return out;
}

glm::dvec3 VectorFromPitchYaw(const PitchYaw& angles) {
  const double cp = std::cos(angles.pitch_rad), sp = std::sin(angles.pitch_rad);
  const double cy = std::cos(angles.yaw_rad), sy = std::sin(angles.yaw_rad);
  return {-cp * sy, -sp, -cp * cy};
}

double AngularDistanceRad(const glm::dvec3& a, const glm::dvec3& b) {
  const double dot = glm::dot(a, b);
  if (std::isnan(dot)) return std::nan("");
  if (glm::length(a) == 0.0 || glm::length(b) == 0.0) return kPi / 2.0;
  return std::atan2(glm::length(glm::cross(a, b)), dot);
}

glm::dvec3 RotateAboutZ(const glm::dvec3& v, double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return {c * v.x - s * v.y, s * v.x + c * v.y, v.z};
}

}  // namespace gazebank
