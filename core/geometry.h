// SPDX-License-Identifier: MIT
// Camera intrinsics and rigid transforms in the OpenCV camera convention (x right, y down,
// z forward; pixel centres at integer coordinates, origin at the top-left pixel's centre).
// Transforms are named target_from_source: `camera_from_eye * x_in_eye` is x in the camera frame.
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <opencv2/core/types.hpp>

#include <optional>
#include <string>

#include "core/status.h"

namespace gazebank {

// A pinhole camera. Used for real webcams (perspective). Rendered eye images use an orthographic
// camera, described by OrthographicCamera below; both map camera-frame points to pixels.
struct CameraIntrinsics {
  double fx_px = 0.0;  // focal length in pixels
  double fy_px = 0.0;
  double cx_px = 0.0;  // principal point, pixels
  double cy_px = 0.0;
  int width_px = 0;
  int height_px = 0;

  // A guess for an uncalibrated webcam: focal length = image width (about 53 deg horizontal
  // field of view), principal point at the image centre.
  static CameraIntrinsics Approximate(int width_px, int height_px);

  // Empty string when usable, else what is wrong.
  Status Check() const;  // OK, or what is wrong

  // Pixel of a camera-frame point; nullopt when the point is not in front of the camera.
  std::optional<glm::dvec2> Project(const glm::dvec3& x_in_camera) const;
  // Unit ray through a pixel.
  glm::dvec3 Unproject(const glm::dvec2& pixel) const;
};

// An orthographic camera as UnityEyes uses: `pixels_per_mm` scales camera-frame x/y (mm) to
// pixels around the principal point, independent of depth.
struct OrthographicCamera {
  double pixels_per_mm = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;
  int width_px = 0;
  int height_px = 0;

  glm::dvec2 Project(const glm::dvec3& x_in_camera_mm) const {
    return {cx_px + x_in_camera_mm.x * pixels_per_mm, cy_px + x_in_camera_mm.y * pixels_per_mm};
  }
};

// A rotation followed by a translation: y = rotation * x + translation.
struct RigidTransform {
  glm::dmat3 rotation{1.0};
  glm::dvec3 translation{0.0};

  glm::dvec3 operator*(const glm::dvec3& x) const { return rotation * x + translation; }
  // a_from_b * b_from_c = a_from_c
  RigidTransform operator*(const RigidTransform& rhs) const {
    return {rotation * rhs.rotation, rotation * rhs.translation + translation};
  }
  RigidTransform Inverse() const;
  // Rotates a direction (no translation).
  glm::dvec3 RotateDirection(const glm::dvec3& d) const { return rotation * d; }
};

// Rotation matrix from an axis (need not be unit) and an angle, right-hand rule in the frame the
// axis is expressed in. A zero axis gives the identity.
glm::dmat3 RotationFromAxisAngle(const glm::dvec3& axis, double angle_rad);

// The largest image side any command renders or reads as a size (pixels).
inline constexpr int kMaxImageSidePx = 8192;

// Parses "WIDTHxHEIGHT" with both in 1..kMaxImageSidePx. Errors quote the text; the caller says
// where it came from (a flag, a file).
StatusOr<cv::Size> ParseImageSize(const std::string& text);

}  // namespace gazebank
