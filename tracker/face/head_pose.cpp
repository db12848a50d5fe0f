// SPDX-License-Identifier: MIT
#include "tracker/face/head_pose.h"

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <cmath>
#include <vector>

namespace gazebank::tracker {

// Millimetres, face frame (header). docs/head-pose.md derives each value.
const std::array<GenericFacePoint, 14> kGenericFace = {{
    {36, {-45.0, -2.0, 12.0}},   // right eye, lateral corner (exocanthion)
    {39, {-17.0, 0.0, 0.0}},     // right eye, medial corner (endocanthion)
    {42, {17.0, 0.0, 0.0}},      // left eye, medial corner
    {45, {45.0, -2.0, 12.0}},    // left eye, lateral corner
    {27, {0.0, -8.0, -12.0}},    // top of the nasal bridge (sellion)
    {30, {0.0, 30.0, -30.0}},    // nose tip (pronasale)
    {31, {-14.0, 40.0, -12.0}},  // right nostril's outer edge (alar base)
    {33, {0.0, 42.0, -16.0}},    // subnasale
    {35, {14.0, 40.0, -12.0}},   // left nostril's outer edge
    {48, {-25.0, 65.0, -4.0}},   // right mouth corner (cheilion)
    {51, {0.0, 54.0, -17.0}},    // upper lip (labrale superius)
    {54, {25.0, 65.0, -4.0}},    // left mouth corner
    {57, {0.0, 76.0, -15.0}},    // lower lip (labrale inferius)
    {8, {0.0, 112.0, -6.0}},     // chin (menton)
}};

const std::array<glm::dvec3, 2> kEyeballCentresInFace = {{{-31.5, -1.0, 7.0}, {31.5, -1.0, 7.0}}};

std::array<glm::dvec3, 2> EyeballCentresInCamera(const HeadPose& pose) {
  return {pose.rotation * kEyeballCentresInFace[0] + pose.translation_mm,
          pose.rotation * kEyeballCentresInFace[1] + pose.translation_mm};
}

glm::dvec3 EulerXYZFromRotation(const glm::dmat3& r) {
  // glm is column-major: r[col][row]. For R = Rx Ry Rz: R(0,2) = sin(ry),
  // R(1,2) = -sin(rx) cos(ry), R(2,2) = cos(rx) cos(ry), R(0,1) = -cos(ry) sin(rz),
  // R(0,0) = cos(ry) cos(rz).
  const double ry = std::asin(std::clamp(r[2][0], -1.0, 1.0));
  const double rx = std::atan2(-r[2][1], r[2][2]);
  const double rz = std::atan2(-r[1][0], r[0][0]);
  return {rx, ry, rz};
}

glm::dmat3 RotationFromEulerXYZ(double rx, double ry, double rz) {
  const double cx = std::cos(rx), sx = std::sin(rx), cy = std::cos(ry), sy = std::sin(ry),
               cz = std::cos(rz), sz = std::sin(rz);
  // Columns of Rx * Ry * Rz.
  const glm::dmat3 x(glm::dvec3(1, 0, 0), glm::dvec3(0, cx, sx), glm::dvec3(0, -sx, cx));
  const glm::dmat3 y(glm::dvec3(cy, 0, -sy), glm::dvec3(0, 1, 0), glm::dvec3(sy, 0, cy));
  const glm::dmat3 z(glm::dvec3(cz, sz, 0), glm::dvec3(-sz, cz, 0), glm::dvec3(0, 0, 1));
  return x * y * z;
}

StatusOr<HeadPose> EstimateHeadPose(const std::array<cv::Point2f, 68>& landmarks,
                                    const CameraIntrinsics& camera) {
  GB_RETURN_IF_ERROR(camera.Check().WithContext("head pose"));
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (const GenericFacePoint& p : kGenericFace) {
    const cv::Point2f q = landmarks[p.landmark];
    if (!std::isfinite(q.x) || !std::isfinite(q.y))
      return Status::Error(fmt::format("head pose: landmark {} is not finite", p.landmark));
    object.emplace_back(p.x_mm.x, p.x_mm.y, p.x_mm.z);
    image.emplace_back(q.x, q.y);
  }
  // Degenerate sets: the points' spread must span two dimensions, not a line or a point.
  cv::Mat pts(static_cast<int>(image.size()), 2, CV_64F);
  for (int i = 0; i < pts.rows; ++i) {
    pts.at<double>(i, 0) = image[i].x;
    pts.at<double>(i, 1) = image[i].y;
  }
  cv::Mat mean;
  cv::reduce(pts, mean, 0, cv::REDUCE_AVG);
  const cv::Mat centred = pts - cv::repeat(mean, pts.rows, 1);
  cv::Mat w;
  cv::SVD::compute(centred, w, cv::SVD::NO_UV);
  const double major = w.at<double>(0), minor = w.at<double>(1);
  if (!(major > 1.0) || !(minor > 0.05 * major))
    return Status::Error(fmt::format(
        "head pose: the landmarks are degenerate (spread {:.2f} px along their line, {:.2f} px "
        "across it)",
        major, minor));
  const cv::Matx33d k(camera.fx_px, 0, camera.cx_px, 0, camera.fy_px, camera.cy_px, 0, 0, 1);
  cv::Mat rvec, tvec;
  // EPnP needs no starting guess; Levenberg-Marquardt then refines its answer.
  if (!cv::solvePnP(object, image, k, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_EPNP))
    return Status::Error("head pose: solvePnP found no pose");
  cv::solvePnPRefineLM(object, image, k, cv::noArray(), rvec, tvec);
  if (!cv::checkRange(rvec) || !cv::checkRange(tvec) || !(tvec.at<double>(2) > 0))
    return Status::Error("head pose: no pose with the face in front of the camera");
  cv::Matx33d rm;
  cv::Rodrigues(rvec, rm);
  HeadPose hp;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) hp.rotation[c][r] = rm(r, c);
  hp.translation_mm = {tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)};
  const glm::dvec3 e = EulerXYZFromRotation(hp.rotation);
  hp.rx_rad = e.x;
  hp.ry_rad = e.y;
  hp.rz_rad = e.z;
  std::vector<cv::Point2d> projected;
  cv::projectPoints(object, rvec, tvec, k, cv::noArray(), projected);
  double sum = 0;
  for (size_t i = 0; i < image.size(); ++i) {
    const cv::Point2d d = projected[i] - image[i];
    sum += d.dot(d);
  }
  hp.reprojection_px = std::sqrt(sum / image.size());
  return hp;
}

}  // namespace gazebank::tracker
