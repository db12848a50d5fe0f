// SPDX-License-Identifier: MIT
#include "tracker/gaze/pose_match.h"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include <algorithm>
#include <cmath>

#include "core/angles.h"

namespace gazebank::tracker {

Status PoseMatchOptions::Check() const {
  if (!(window_deg >= 0) || !std::isfinite(window_deg))
    return Status::Error("the pose window must be an angle >= 0");
  if (candidates < 1) return Status::Error("the pose match needs at least one candidate");
  if (yaw_only && pitch_only)
    return Status::Error("the pose match: yaw only or pitch only, not both");
  return Status::Ok();
}

nlohmann::json PoseMatchOptions::ToJson() const {
  return {{"window_deg", window_deg},
          {"yaw_only", yaw_only},
          {"pitch_only", pitch_only},
          {"candidates", candidates}};
}

glm::dvec2 StoredCameraPose(double pitch_rad, double yaw_rad, Eye eye) {
  return {pitch_rad, eye == Eye::kRight ? -yaw_rad : yaw_rad};
}

glm::dvec2 RowCameraPose(const BankRecord& r) {
  return StoredCameraPose(r.head_pitch_rad, r.head_yaw_rad, static_cast<Eye>(r.eye));
}

glm::dvec2 EyeCameraPose(const HeadPose& pose, const glm::dvec3& eye_centre_mm, Eye eye) {
  // The lens seen from the eyeball's centre, in the face frame (x to the subject's left, y down,
  // z into the head).
  const glm::dvec3 d = glm::normalize(glm::transpose(pose.rotation) * -eye_centre_mm);
  // The nasal side of the subject's left eye is towards -x; of the right eye (stored mirrored),
  // towards +x.
  const double nasal = eye == Eye::kRight ? d.x : -d.x;
  return {std::asin(std::clamp(-d.y, -1.0, 1.0)), std::atan2(nasal, -d.z)};
}

bool PoseCompatible(const BankRecord& record, const glm::dvec2& pose_rad,
                    const PoseMatchOptions& o) {
  const double window = DegToRad(o.window_deg);
  const glm::dvec2 row = RowCameraPose(record);
  return (o.yaw_only || std::abs(row.x - pose_rad.x) <= window) &&
         (o.pitch_only || std::abs(row.y - pose_rad.y) <= window);
}

}  // namespace gazebank::tracker
