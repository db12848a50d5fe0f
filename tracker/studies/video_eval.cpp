// SPDX-License-Identifier: MIT
#include "tracker/studies/video_eval.h"

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include "core/angles.h"
#include "tracker/face/head_pose.h"

namespace gazebank::tracker {

double FiniteMedian(const std::vector<double>& values) {
  std::vector<double> v;
  for (double x : values)
    if (std::isfinite(x)) v.push_back(x);
  if (v.empty()) return VideoFrameMetrics::kNone;
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

Status VideoEvalOptions::Check() const {
  // Human IPDs span about 40-80 mm (Dodgson 2004); the bounds only catch a unit slip.
  if (!(ipd_mm >= 30 && ipd_mm <= 100))
    return Status::Error("the interpupillary distance must be 30-100 mm");
  if (!(within_deg > 0 && within_deg < 180))
    return Status::Error("the camera-ray threshold must be within (0, 180) deg");
  return Status::Ok();
}

double SignedVergenceDeg(const glm::dvec3& gaze0, const glm::dvec3& gaze1) {
  return RadToDeg(
      WrapAngleRad(PitchYawFromVector(gaze1).yaw_rad - PitchYawFromVector(gaze0).yaw_rad));
}

double ExpectedVergenceDeg(double ipd_mm, double distance_mm) {
  return RadToDeg(2 * std::atan(0.5 * ipd_mm / distance_mm));
}

const VideoFrameMetrics& VideoEvaluator::Add(const GazeResult& r,
                                             const std::array<double, 2>& pixel_error) {
  VideoFrameMetrics m;
  m.frame = r.frame;
  bool face_gaze = false;
  glm::dvec3 face_gaze_dir(0, 0, -1);
  if (!r.faces.empty()) {
    const FaceResult& f = r.faces.front();
    m.face = true;
    for (int e = 0; e < 2; ++e) {
      const EyeResult& eye = f.eyes[e];
      m.measured[e] = eye.measured;
      if (!eye.measured) continue;
      m.pitch_deg[e] = RadToDeg(eye.pitch_rad);
      m.yaw_deg[e] = RadToDeg(eye.yaw_rad);
      m.pixel_error[e] = pixel_error[e];
      m.neighbor_row[e] = static_cast<int64_t>(eye.neighbor_row);
    }
    if (m.measured[0] && m.measured[1]) {
      m.disagreement_deg = RadToDeg(AngularDistanceRad(f.eyes[0].gaze, f.eyes[1].gaze));
      m.vergence_deg = SignedVergenceDeg(f.eyes[0].gaze, f.eyes[1].gaze);
      if (f.has_head_pose) {
        const std::array<glm::dvec3, 2> centres = EyeballCentresInCamera(f.head_pose);
        m.head_distance_mm = glm::length(0.5 * (centres[0] + centres[1]));
        m.expected_vergence_deg = ExpectedVergenceDeg(options_.ipd_mm, m.head_distance_mm);
      }
      face_gaze = true;
      face_gaze_dir = f.gaze;
      if (options_.looks_at_camera) {
        // From the eyes back to the camera: minus the mean of the rays through the two eyes.
        const glm::dvec3 to_camera = -glm::normalize(f.eyes[0].view_ray + f.eyes[1].view_ray);
        m.camera_angle_deg = RadToDeg(AngularDistanceRad(f.gaze, to_camera));
        const PitchYaw g = PitchYawFromVector(f.gaze), c = PitchYawFromVector(to_camera);
        m.yaw_offset_deg = RadToDeg(WrapAngleRad(g.yaw_rad - c.yaw_rad));
        m.pitch_offset_deg = RadToDeg(g.pitch_rad - c.pitch_rad);
      }
    }
  }
  if (face_gaze && have_previous_)
    m.jitter_deg = RadToDeg(AngularDistanceRad(face_gaze_dir, previous_));
  have_previous_ = face_gaze;
  previous_ = face_gaze_dir;
  frames_.push_back(m);
  return frames_.back();
}

VideoEvalSummary VideoEvaluator::Summary() const {
  VideoEvalSummary s;
  s.frames = static_cast<int64_t>(frames_.size());
  s.looks_at_camera = options_.looks_at_camera;
  s.within_deg = options_.within_deg;
  s.ipd_mm = options_.ipd_mm;
  std::vector<double> disagree, pixel, jitter, angle, yaw_off, pitch_off;
  std::vector<double> vergence, distance, expected, vergence_error;
  std::array<std::vector<double>, 2> yaw, pitch;
  int64_t within = 0, with_angle = 0;
  for (const VideoFrameMetrics& m : frames_) {
    s.frames_with_face += m.face;
    s.frames_both_eyes += m.measured[0] && m.measured[1];
    disagree.push_back(m.disagreement_deg);
    vergence.push_back(m.vergence_deg);
    distance.push_back(m.head_distance_mm);
    expected.push_back(m.expected_vergence_deg);
    vergence_error.push_back(m.vergence_deg - m.expected_vergence_deg);  // NaN unless both
    jitter.push_back(m.jitter_deg);
    for (int e = 0; e < 2; ++e) {
      pixel.push_back(m.pixel_error[e]);
      yaw[e].push_back(m.yaw_deg[e]);
      pitch[e].push_back(m.pitch_deg[e]);
    }
    angle.push_back(m.camera_angle_deg);
    yaw_off.push_back(m.yaw_offset_deg);
    pitch_off.push_back(m.pitch_offset_deg);
    if (std::isfinite(m.camera_angle_deg)) {
      ++with_angle;
      within += m.camera_angle_deg <= options_.within_deg;
    }
  }
  for (int e = 0; e < 2; ++e) {
    std::map<int64_t, int64_t> count;
    int64_t measured = 0, top = 0;
    for (const VideoFrameMetrics& m : frames_)
      if (m.neighbor_row[e] >= 0) ++measured, top = std::max(top, ++count[m.neighbor_row[e]]);
    s.distinct_neighbors[e] = static_cast<int64_t>(count.size());
    if (measured > 0) s.top_neighbor_share[e] = double(top) / measured;
  }
  s.both_eyes_share = s.frames ? double(s.frames_both_eyes) / s.frames : 0.0;
  s.median_disagreement_deg = FiniteMedian(disagree);
  s.median_vergence_deg = FiniteMedian(vergence);
  s.median_head_distance_mm = FiniteMedian(distance);
  s.median_expected_vergence_deg = FiniteMedian(expected);
  s.median_vergence_error_deg = FiniteMedian(vergence_error);
  s.median_pixel_error = FiniteMedian(pixel);
  s.median_jitter_deg = FiniteMedian(jitter);
  for (int e = 0; e < 2; ++e) {
    s.median_yaw_deg[e] = FiniteMedian(yaw[e]);
    s.median_pitch_deg[e] = FiniteMedian(pitch[e]);
  }
  if (options_.looks_at_camera) {
    s.median_camera_angle_deg = FiniteMedian(angle);
    s.median_yaw_offset_deg = FiniteMedian(yaw_off);
    s.median_pitch_offset_deg = FiniteMedian(pitch_off);
    s.share_within = with_angle ? double(within) / with_angle : VideoFrameMetrics::kNone;
  }
  return s;
}

cv::Mat CropPairSheet(const std::vector<CropPair>& pairs, int columns, int scale) {
  if (pairs.empty()) return cv::Mat(32, 32, CV_8UC1, cv::Scalar(255));
  const cv::Size c = pairs.front().real.size();
  const int cw = c.width * scale, ch = c.height * scale, label = 18, gap = 8;
  const int n = static_cast<int>(pairs.size());
  const int cols = std::max(1, std::min(columns, n)), rows = (n + cols - 1) / cols;
  const int cell_w = 2 * cw + gap / 2, cell_h = ch + label;
  cv::Mat sheet(rows * (cell_h + gap) + gap, cols * (cell_w + gap) + gap, CV_8UC1, cv::Scalar(255));
  for (int i = 0; i < n; ++i) {
    const CropPair& p = pairs[i];
    const int x = gap + (i % cols) * (cell_w + gap), y = gap + (i / cols) * (cell_h + gap);
    cv::Mat big;
    cv::resize(p.real, big, {cw, ch}, 0, 0, cv::INTER_NEAREST);
    big.copyTo(sheet(cv::Rect(x, y, cw, ch)));
    cv::resize(p.neighbour, big, {cw, ch}, 0, 0, cv::INTER_NEAREST);
    big.copyTo(sheet(cv::Rect(x + cw + gap / 2, y, cw, ch)));
    cv::putText(sheet, fmt::format("frame {} eye {}  {:.3f}", p.frame, p.eye, p.pixel_error),
                {x, y + ch + label - 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0), 1,
                cv::LINE_AA);
  }
  return sheet;
}

}  // namespace gazebank::tracker
