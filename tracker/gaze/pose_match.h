// SPDX-License-Identifier: MIT
// Head pose in the match: among an eye's nearest bank crops, prefer those rendered with the
// camera where the head pose puts it.
//
// Every bank row records its camera's place on the sphere around the eye (BankRecord::
// head_pitch_rad, head_yaw_rad). In the frame the crop is stored in (a left eye; right eyes
// mirrored), pitch is positive with the camera above the eye and yaw positive with the camera on
// the eye's nasal side. A tracked face's head pose gives the same two angles for each of its
// eyes: the direction from the eyeball's centre to the lens, in the face's frame. Neighbours
// whose camera lies within `window_deg` of that on each axis compared (both, or one alone) are
// kept in order of distance; when fewer than k are, the rest fill up in order. With known truth
// (`eval gaze --pose-window`, docs/results/head-pose-match.md) this lowers the rendered error;
// on real faces it is only as good as the pose estimate.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include <vector>

#include "core/bank.h"
#include "core/eye.h"
#include "tracker/face/head_pose.h"
#include "tracker/search/knn.h"

namespace gazebank::tracker {

struct PoseMatchOptions {
  double window_deg = 0;    // 0: off
  bool yaw_only = false;    // compare yaw alone (a face's pitch is the harder half to estimate)
  bool pitch_only = false;  // compare pitch alone (an error in it moves both eyes alike)
  int candidates = 200;     // nearest neighbours the compatible ones are chosen from
  bool enabled() const { return window_deg > 0; }
  Status Check() const;
  nlohmann::json ToJson() const;  // {"window_deg", "yaw_only", "pitch_only", "candidates"}
};

// A sample's camera (pitch, yaw) as its sample metadata has it, in the frame its crop is stored
// in: a right eye's yaw was mirrored with its image, and its crop is mirrored back.
glm::dvec2 StoredCameraPose(double pitch_rad, double yaw_rad, Eye eye);
// A bank row's camera (pitch, yaw) in its stored frame, radians.
glm::dvec2 RowCameraPose(const BankRecord& record);

// The camera's (pitch, yaw) in the stored frame of `eye` (kRight: the subject's right eye, whose
// crop is mirrored) for a face at `pose` whose eyeball centre is `eye_centre_mm` (camera frame).
glm::dvec2 EyeCameraPose(const HeadPose& pose, const glm::dvec3& eye_centre_mm, Eye eye);

// Whether row `record`'s camera is within the window of `pose_rad` on the compared axes.
bool PoseCompatible(const BankRecord& record, const glm::dvec2& pose_rad,
                    const PoseMatchOptions& options);

}  // namespace gazebank::tracker
