// SPDX-License-Identifier: MIT
#include "tracker/outputs/overlay.h"

#include <opencv2/imgproc.hpp>

#include <cmath>

#include <fmt/format.h>

#include "core/angles.h"

namespace gazebank::tracker {

namespace {
const cv::Scalar kEyeColour[2] = {{60, 220, 60}, {60, 160, 255}};  // BGR: eye 0 green, 1 orange

void Label(cv::Mat* img, const std::string& text, cv::Point at, double scale = 0.4) {
  cv::putText(*img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(*img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
}
}  // namespace

void DrawOverlay(cv::Mat* img, const GazeResult& r, const OverlayOptions& o,
                 const std::string& status) {
  int crop_y = 4;
  for (const FaceResult& f : r.faces) {
    if (o.landmarks) {
      for (const auto& p : f.landmarks) cv::circle(*img, p, 1, cv::Scalar(255, 255, 0), -1);
      cv::rectangle(*img, f.box,
                    f.detected ? cv::Scalar(255, 255, 255) : cv::Scalar(160, 160, 160));
    }
    const float face = std::max(1.0f, f.box.width);
    if (o.head_pose && f.has_head_pose) {
      // The face frame's axes from the nose bridge, drawn as the camera sees their direction
      // (x red towards the subject's left, y green down, z blue into the head).
      const cv::Point2f origin = f.landmarks[27];
      const cv::Scalar colour[3] = {{40, 40, 230}, {40, 200, 40}, {230, 120, 40}};
      for (int a = 0; a < 3; ++a) {
        const glm::dvec3 axis = f.head_pose.rotation[a];
        const cv::Point2f tip =
            origin +
            0.35f * face * cv::Point2f(static_cast<float>(axis.x), static_cast<float>(axis.y));
        cv::line(*img, origin, tip, colour[a], 2, cv::LINE_AA);
      }
    }
    int crop_rows = 0;
    for (int e = 0; e < 2; ++e) {
      const EyeResult& er = f.eyes[e];
      const cv::Point2f c = 0.5f * (er.medial + er.lateral);
      if (o.landmarks) {
        cv::circle(*img, er.medial, 2, kEyeColour[e], -1, cv::LINE_AA);
        cv::circle(*img, er.lateral, 2, kEyeColour[e], -1, cv::LINE_AA);
      }
      if (o.arrows && er.has_gaze) {
        // The gaze projected on the image plane, as long as the face is wide for a 90 deg turn.
        const cv::Point2f tip =
            c + cv::Point2f(static_cast<float>(er.gaze.x), static_cast<float>(er.gaze.y)) * face;
        cv::arrowedLine(*img, c, tip, er.measured ? kEyeColour[e] : cv::Scalar(128, 128, 128), 2,
                        cv::LINE_AA, 0, 0.2);
      }
      if (o.crops && !er.crop.empty()) {
        cv::Mat a, b, pair;
        const double zoom = img->cols >= 640 ? 2 : 1;
        cv::resize(er.crop, a, {}, zoom, zoom, cv::INTER_NEAREST);
        cv::resize(er.neighbor_crop.empty() ? er.crop : er.neighbor_crop, b, a.size(), 0, 0,
                   cv::INTER_NEAREST);
        cv::hconcat(a, b, pair);
        cv::cvtColor(pair, pair, cv::COLOR_GRAY2BGR);
        // Eye 0 and eye 1 side by side when they fit, else one above the other.
        const bool side = 2 * pair.cols + 14 <= img->cols;
        const int x = 4 + (side ? e * (pair.cols + 6) : 0);
        const int y = crop_y + (side ? 0 : e * (pair.rows + 4));
        if (x + pair.cols <= img->cols && y + pair.rows <= img->rows) {
          pair.copyTo((*img)(cv::Rect(x, y, pair.cols, pair.rows)));
          cv::rectangle(*img, cv::Rect(x, y, pair.cols, pair.rows), kEyeColour[e]);
          if (o.text)
            Label(img, fmt::format("{:.2f}", er.pixel_error), {x + 2, y + pair.rows - 4}, 0.35);
        }
        crop_rows = std::max(crop_rows, (side ? 1 : 2) * (pair.rows + 4));
      }
    }
    crop_y += crop_rows + 2;
    if (o.text && f.has_gaze)
      Label(img,
            fmt::format("face {} gaze x {:+.0f} y {:+.0f} deg  conf {:.2f}", f.id,
                        RadToDeg(f.gaze_angle_x_rad), RadToDeg(f.gaze_angle_y_rad), f.confidence),
            {static_cast<int>(f.box.x), std::max(12, static_cast<int>(f.box.y) - 4)});
  }
  if (o.text && !status.empty()) Label(img, status, {4, img->rows - 6});
}

}  // namespace gazebank::tracker
