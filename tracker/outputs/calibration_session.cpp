// SPDX-License-Identifier: MIT
#include "tracker/outputs/calibration_session.h"

#include <cmath>

#include "tracker/face/head_pose.h"

namespace gazebank::tracker {

Status CalibrationSchedule::Check() const {
  if (!(settle_s >= 0 && settle_s <= 10) || !(dwell_s > 0 && dwell_s <= 30))
    return Status::Error("settle time must be 0..10 s and dwell time 0..30 s (above 0)");
  return Status::Ok();
}

CalibrationSession::CalibrationSession(std::vector<CalibrationTarget> targets,
                                       CalibrationSchedule schedule)
    : targets_(std::move(targets)), schedule_(schedule) {}

int CalibrationSession::TargetAt(double t) const {
  if (!(t >= 0)) return targets_.empty() ? -1 : 0;
  const double i = std::floor(t / schedule_.per_target_s());
  return i < static_cast<double>(targets_.size()) ? static_cast<int>(i) : -1;
}

double CalibrationSession::PhaseAt(double t) const {
  if (!(t >= 0)) return 0;
  const double per = schedule_.per_target_s();
  return (t - std::floor(t / per) * per) / per;
}

bool CalibrationSession::Settled(double t) const {
  return TargetAt(t) >= 0 && PhaseAt(t) * schedule_.per_target_s() >= schedule_.settle_s;
}

void CalibrationSession::Add(double t, const GazeResult& result) {
  const int target = TargetAt(t);
  if (target < 0 || !Settled(t)) return;
  if (result.faces.empty()) {
    ++frames_without_face_;
    return;
  }
  samples_.push_back(SampleFromFace(target, t, result.faces[0]));
}

CalibrationSample SampleFromFace(int target, double t, const FaceResult& face) {
  CalibrationSample s;
  s.target = target;
  s.timestamp_s = t;
  s.has_pose = face.has_head_pose;
  if (face.has_head_pose) s.eye_centre_mm = EyeballCentresInCamera(face.head_pose);
  for (int e = 0; e < 2; ++e) {
    const EyeResult& er = face.eyes[e];
    s.measured[e] = er.measured && er.has_gaze;
    s.gaze[e] = er.gaze;
    s.confidence[e] = er.confidence;
  }
  return s;
}

}  // namespace gazebank::tracker
