// SPDX-License-Identifier: MIT
#include "tracker/outputs/overlay.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/angles.h"

namespace gazebank::tracker {

namespace {
const cv::Scalar kEyeColour[2] = {{60, 220, 60}, {60, 160, 255}};  // BGR: eye 0 green, 1 orange
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr int kLabelMargin = 2;  // px between a label and the frame's edge

// An angle in whole degrees, for a label ("+0", never "-0").
double WholeDeg(double rad) { return std::round(RadToDeg(rad)) + 0.0; }

void Label(cv::Mat* img, const std::string& text, cv::Point at, double scale) {
  const LabelPlacement p = PlaceLabel(img->size(), text, at, scale);
  const cv::Point origin(p.box.x, p.box.y + p.box.height - p.baseline);
  const int thin = std::max(1, static_cast<int>(std::lround(p.scale / 0.4)));
  cv::putText(*img, text, origin, kFont, p.scale, cv::Scalar(0, 0, 0), thin + 2, cv::LINE_AA);
  cv::putText(*img, text, origin, kFont, p.scale, cv::Scalar(255, 255, 255), thin, cv::LINE_AA);
}
}  // namespace

double OverlayScale(cv::Size frame) { return std::max(1.0, frame.height / 300.0); }

LabelPlacement PlaceLabel(cv::Size frame, const std::string& text, cv::Point at, double scale) {
  LabelPlacement p;
  p.scale = scale;
  const int thin = std::max(1, static_cast<int>(std::lround(scale / 0.4)));
  cv::Size size = cv::getTextSize(text, kFont, p.scale, thin + 2, &p.baseline);
  const int room = frame.width - 2 * kLabelMargin;
  // Shrink a label wider than the frame until it fits (glyph widths round, so a few steps).
  for (int step = 0; step < 8 && size.width > room && room > 0; ++step) {
    p.scale *= 0.98 * room / size.width;
    size = cv::getTextSize(text, kFont, p.scale, thin + 2, &p.baseline);
  }
  const int height = size.height + p.baseline;
  // `at` is the text's baseline start, as cv::putText takes it; the box is moved inside.
  const int x = std::clamp(at.x, kLabelMargin,
                           std::max(kLabelMargin, frame.width - size.width - kLabelMargin));
  const int top = std::clamp(at.y - size.height, kLabelMargin,
                             std::max(kLabelMargin, frame.height - height - kLabelMargin));
  p.box = cv::Rect(x, top, size.width, height);
  return p;
}

void DrawOverlay(cv::Mat* img, const GazeResult& r, const OverlayOptions& o,
                 const std::string& status) {
  const double ui = OverlayScale(img->size());
  const int line = static_cast<int>(std::lround(2 * ui));
  int crop_y = 4;
  for (const FaceResult& f : r.faces) {
    if (o.landmarks) {
      for (const auto& p : f.landmarks)
        cv::circle(*img, p, static_cast<int>(std::lround(ui)), cv::Scalar(255, 255, 0), -1);
      cv::rectangle(*img, f.box,
                    f.detected ? cv::Scalar(255, 255, 255) : cv::Scalar(160, 160, 160));
    }
    const float face = std::max(1.0f, f.box.width);
    if (o.head_pose && f.has_head_pose) {
      // The face frame's axes, small, from the nose tip (below the eyes, so that the gaze arrows
      // stay clear), drawn as the camera sees their direction (x red towards the subject's left,
      // y green down, z blue into the head).
      const cv::Point2f origin = f.landmarks[30];
      const cv::Scalar colour[3] = {{40, 40, 230}, {40, 200, 40}, {230, 120, 40}};
      for (int a = 0; a < 3; ++a) {
        const glm::dvec3 axis = f.head_pose.rotation[a];
        const cv::Point2f tip =
            origin +
            0.12f * face * cv::Point2f(static_cast<float>(axis.x), static_cast<float>(axis.y));
        cv::line(*img, origin, tip, colour[a], std::max(1, line / 2), cv::LINE_AA);
      }
    }
    int crop_rows = 0;
    for (int e = 0; e < 2; ++e) {
      const EyeResult& er = f.eyes[e];
      const cv::Point2f c = 0.5f * (er.medial + er.lateral);
      if (o.landmarks) {
        cv::circle(*img, er.medial, line, kEyeColour[e], -1, cv::LINE_AA);
        cv::circle(*img, er.lateral, line, kEyeColour[e], -1, cv::LINE_AA);
      }
      if (o.arrows && er.has_gaze) {
        // The gaze projected on the image plane, as long as the face is wide for a 90 deg turn.
        const cv::Point2f tip =
            c + cv::Point2f(static_cast<float>(er.gaze.x), static_cast<float>(er.gaze.y)) * face;
        cv::arrowedLine(*img, c, tip, er.measured ? kEyeColour[e] : cv::Scalar(128, 128, 128), line,
                        cv::LINE_AA, 0, 0.2);
      }
      if (o.crops && !er.crop.empty()) {
        cv::Mat a, b, pair;
        const double zoom = img->cols >= 640 ? std::max(2.0, std::round(ui)) : 1;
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
          if (o.text && er.measured)  // the error this eye's match is expected to have
            Label(img, fmt::format("~{:.0f} deg", er.expected_error_deg),
                  {x + 2, y + pair.rows - 4}, 0.35 * ui);
        }
        crop_rows = std::max(crop_rows, (side ? 1 : 2) * (pair.rows + 4));
      }
    }
    crop_y += crop_rows + 2;
    if (o.text && f.has_gaze)
      Label(img,
            std::isnan(f.expected_error_deg)
                ? fmt::format("face {} gaze x {:+.0f} y {:+.0f} deg  (held)", f.id,
                              WholeDeg(f.gaze_angle_x_rad), WholeDeg(f.gaze_angle_y_rad))
                : fmt::format("face {} gaze x {:+.0f} y {:+.0f} deg  error ~{:.0f} deg", f.id,
                              WholeDeg(f.gaze_angle_x_rad), WholeDeg(f.gaze_angle_y_rad),
                              f.expected_error_deg),
            {static_cast<int>(f.box.x), static_cast<int>(f.box.y) - 4}, 0.4 * ui);
  }
  if (o.text && !status.empty()) Label(img, status, {4, img->rows - 6}, 0.4 * ui);
}

}  // namespace gazebank::tracker
