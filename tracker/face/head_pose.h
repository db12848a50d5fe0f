// SPDX-License-Identifier: MIT
// Head pose from the 68 iBUG landmarks: OpenCV's solvePnP against a generic 3-D face.
//
// The face (kGenericFace, millimetres) is built from adult anthropometric averages, not from any
// scan; docs/head-pose.md gives each point's derivation. Its frame: origin midway between the
// two medial eye corners, x towards the subject's left (the image's right when they face the
// camera), y down, z into the head, so that a face looking into the camera has the identity
// rotation, as in OpenFace. Only points whose place on a face varies little between people and
// expressions are used: the eye corners, the nose and the mouth's outline, the chin.
//
// The result follows OpenFace's pose columns: T in mm (the model origin in the camera frame) and
// R = Rx(pose_Rx) * Ry(pose_Ry) * Rz(pose_Rz) in radians (pitch, yaw, roll). A landmark set that
// cannot fix a pose (non-finite, or degenerate: its points on a line or a point) is refused.
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <opencv2/core/types.hpp>

#include <array>
#include <utility>

#include "core/geometry.h"
#include "core/status.h"

namespace gazebank::tracker {

struct GenericFacePoint {
  int landmark;     // iBUG 68-point index (0-based)
  glm::dvec3 x_mm;  // in the face frame above
};
extern const std::array<GenericFacePoint, 14> kGenericFace;

struct HeadPose {
  glm::dmat3 rotation{1.0};                   // face frame -> camera frame
  glm::dvec3 translation_mm{0.0};             // face origin in the camera frame
  double rx_rad = 0, ry_rad = 0, rz_rad = 0;  // OpenFace's pose_Rx, pose_Ry, pose_Rz
  double reprojection_px = 0;                 // RMS over the points used
};

// Euler angles of R = Rx(rx) Ry(ry) Rz(rz), and back.
glm::dvec3 EulerXYZFromRotation(const glm::dmat3& r);
glm::dmat3 RotationFromEulerXYZ(double rx_rad, double ry_rad, double rz_rad);

// The centres of the two eyeballs in the face frame above: eye 0 (the subject's right, landmarks
// 36-41), eye 1 (the left). Derived, not measured on anyone (docs/head-pose.md): x = +-31.5 mm,
// half the mean adult interpupillary distance (63 mm); y = the corners' mean height (-1 mm);
// z = 7 mm: the corneal apex lies about 6 mm in front of the medial canthus (z = -6) and the
// eyeball's centre about 13 mm behind the apex (12 mm radius plus the cornea's bulge). An error of
// 5 mm in this origin moves a point of gaze 600 mm away by 5 mm, under 0.5 deg.
extern const std::array<glm::dvec3, 2> kEyeballCentresInFace;
// The same in the camera frame, mm, for a head pose.
std::array<glm::dvec3, 2> EyeballCentresInCamera(const HeadPose& pose);

// The pose of a face from its 68 landmarks (image pixels) and the camera's intrinsics.
StatusOr<HeadPose> EstimateHeadPose(const std::array<cv::Point2f, 68>& landmarks,
                                    const CameraIntrinsics& camera);

}  // namespace gazebank::tracker
