// SPDX-License-Identifier: MIT
// The webcam as a pinhole camera, and what perspective does to a gaze estimate.
//
// A bank crop is rendered by a camera that looks straight at the eye, so a matched gaze is in
// the eye's viewing frame: z along the ray from the camera to the eye. A real eye at pixel p is
// seen along the ray K^-1 p instead; for an eye at the edge of a 60 deg image that ray is 30 deg
// off the optical axis, and the same crop means a gaze 30 deg different in the camera's frame.
// ViewToCamera is the rotation that carries a gaze from the viewing frame into the camera frame
// (the inverse of the rotation MPIIGaze's normalisation applies, with the camera's y axis as the
// "up" the viewing frame keeps: its x axis stays in the camera's x-z plane).
//
// Without a calibration the intrinsics come from a horizontal field of view (principal point at
// the image centre, square pixels). kDefaultHorizontalFovDeg is a typical laptop webcam's.
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <opencv2/core/types.hpp>

#include <array>
#include <optional>
#include <string>

#include "core/geometry.h"
#include "core/status.h"

namespace gazebank::tracker {

inline constexpr double kDefaultHorizontalFovDeg = 60.0;

// How a tracker gets its intrinsics for a frame: a fixed matrix, or a field of view applied to
// whatever frame size arrives.
struct CameraOptions {
  bool perspective = true;  // false: every eye is taken as seen along the optical axis
  double horizontal_fov_deg = kDefaultHorizontalFovDeg;
  // fx, fy, cx, cy (pixels) of a calibrated camera; overrides the field of view.
  std::optional<std::array<double, 4>> matrix;
  // "fx,fy,cx,cy" in pixels.
  static StatusOr<std::array<double, 4>> ParseMatrix(const std::string& text);
  // The intrinsics of fx, fy, cx, cy over an image of `size`.
  static CameraIntrinsics FromMatrix(const std::array<double, 4>& m, cv::Size size);
  Status Check() const;
  CameraIntrinsics ForFrame(cv::Size size) const;
};

// Intrinsics from a horizontal field of view over an image of `size` (square pixels, principal
// point at the centre).
CameraIntrinsics IntrinsicsFromFov(double horizontal_fov_deg, cv::Size size);

// The rotation from the viewing frame of a point seen along `ray` (unit) to the camera frame.
glm::dmat3 ViewToCamera(const glm::dvec3& ray);

}  // namespace gazebank::tracker
