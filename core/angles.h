// SPDX-License-Identifier: MIT
// Gaze and head-pose angle conventions, fixed once for the whole project.
//
// Frame: the OpenCV camera frame (x right, y down, z forward, metres or millimetres).
// A gaze vector g is a unit vector in that frame pointing from the eyeball centre out of the
// pupil; a subject looking straight into the camera has g = (0, 0, -1).
//
// Pitch/yaw follow MPIIGaze and GazeML:
//   pitch = asin(-g.y)          positive = looking up
//   yaw   = atan2(-g.x, -g.z)   positive = looking towards the camera's left (image left)
// and the inverse g = (-cos(pitch) sin(yaw), -sin(pitch), -cos(pitch) cos(yaw)).
//
// Every function here is total: NaN in gives NaN out (callers flag it), anything else gives a
// finite answer. asin's argument is clamped, yaw is defined as 0 where it is undefined (gaze
// straight up or down, or a zero vector), and yaw is reported in (-pi, pi].
#pragma once

#include <glm/vec3.hpp>

#include <numbers>

namespace gazebank {

inline constexpr double kPi = std::numbers::pi;

constexpr double DegToRad(double deg) { return deg * (kPi / 180.0); }
constexpr double RadToDeg(double rad) { return rad * (180.0 / kPi); }

// Wraps an angle to (-pi, pi]. NaN and infinities give NaN.
double WrapAngleRad(double angle_rad);
// Wraps an angle in degrees to (-180, 180]. NaN and infinities give NaN.
double WrapAngleDeg(double angle_deg);
// Wraps an angle in degrees to [0, 360), as Unity writes Euler angles. NaN stays NaN.
double Wrap360Deg(double angle_deg);

struct PitchYaw {
  double pitch_rad = 0.0;  // [-pi/2, pi/2], positive = up
  double yaw_rad = 0.0;    // (-pi, pi], positive = towards the camera's left
};

// Pitch/yaw of a direction in the OpenCV camera frame. The vector need not be unit length.
// A zero vector gives (0, 0); a vector with a NaN component gives NaN angles.
PitchYaw PitchYawFromVector(const glm::dvec3& g_in_camera);

// Unit gaze vector in the OpenCV camera frame for the given angles (any real input accepted).
glm::dvec3 VectorFromPitchYaw(const PitchYaw& angles);

// Angle in radians, [0, pi], between two directions (not necessarily unit length). Computed as
// atan2(|a x b|, a . b), which stays accurate for tiny angles where acos(a . b) loses all
// precision. A zero vector gives pi/2 (orthogonal to everything); NaN gives NaN.
double AngularDistanceRad(const glm::dvec3& a, const glm::dvec3& b);

// Rotates a direction about the camera z axis (the optical axis) by angle_rad in the x-towards-y
// sense: (1,0,0) goes to (cos, sin, 0), which is *clockwise* as seen in the image (y points down).
// Used to carry a gaze vector between an eye crop and the camera image when the crop was aligned by
// an in-plane rotation.
glm::dvec3 RotateAboutZ(const glm::dvec3& v, double angle_rad);

}  // namespace gazebank
