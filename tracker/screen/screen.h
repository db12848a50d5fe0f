// SPDX-License-Identifier: MIT
// The screen as a plane in the camera frame, and where a gaze ray meets it (the point of gaze).
//
// Camera frame as everywhere in the tracker: x to the image's right, y down, z along the optical
// axis (towards the user), millimetres. The screen is a W x H mm rectangle; its top edge's centre
// sits at `top_centre_mm` (default: at the lens, a webcam on the screen's top edge with the lens in
// the screen plane). Its axes: u along the top edge (the camera's x) and v down the screen, tilted
// by `tilt_deg` about the camera's x axis: v = (0, cos t, sin t), so a positive tilt brings the
// screen's bottom towards the user (a laptop lid leaning back under a camera that looks level).
// Screen coordinates are from the top-left corner, x right, y down, in mm and in pixels.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <optional>

#include "core/status.h"

namespace gazebank::tracker {

struct ScreenGeometry {
  double width_mm = 344, height_mm = 194;  // a 15.6" 16:9 laptop panel
  int width_px = 1920, height_px = 1080;
  glm::dvec3 top_centre_mm{0.0};
  double tilt_deg = 0;
  Status Check() const;  // OK, or what is wrong (sizes, non-finite values, |tilt| >= 90)
  glm::dvec3 u() const;  // unit, along the top edge to the right
  glm::dvec3 v() const;  // unit, down the screen
  // A point on the screen, mm from its top-left corner: in pixels, and in the camera frame.
  glm::dvec2 MmToPx(const glm::dvec2& mm) const;
  glm::dvec3 PointInCamera(const glm::dvec2& mm) const;
  // A point in the camera frame as mm on the screen's axes (its projection onto the plane).
  glm::dvec2 MmOf(const glm::dvec3& point_in_camera) const;
  // Whether a point (mm, or px) lies on the rectangle.
  bool ContainsMm(const glm::dvec2& mm) const;
  bool ContainsPx(const glm::dvec2& px) const;
};

struct ScreenPoint {
  glm::dvec2 mm{0.0}, px{0.0};  // from the top-left corner
  bool on_screen = false;       // inside the rectangle
  double distance_mm = 0;       // from the ray's origin
};

// Where the ray from `origin_mm` along `direction` meets the screen's plane; none when the ray is
// parallel to it, points away from it, or anything is non-finite. Points off the rectangle are
// returned with on_screen false.
std::optional<ScreenPoint> IntersectScreen(const ScreenGeometry& screen,
                                           const glm::dvec3& origin_mm,
                                           const glm::dvec3& direction);

// The point of gaze of two eyes: the mean of the points that exist (none when neither does).
std::optional<ScreenPoint> CombineEyes(const ScreenGeometry& screen,
                                       const std::optional<ScreenPoint>& a,
                                       const std::optional<ScreenPoint>& b);

// Each eye's point of gaze (its ray from its eyeball centre, EyeballCentresInCamera, along its
// gaze in the camera frame) and the two combined.
struct PointOfGaze {
  std::array<std::optional<ScreenPoint>, 2> eyes;
  std::optional<ScreenPoint> combined;
};
PointOfGaze ComputePointOfGaze(const ScreenGeometry& screen,
                               const std::array<glm::dvec3, 2>& eye_centres_mm,
                               const std::array<std::optional<glm::dvec3>, 2>& gaze);

}  // namespace gazebank::tracker
