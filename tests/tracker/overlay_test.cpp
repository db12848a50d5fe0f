// SPDX-License-Identifier: MIT
// The overlay reads at any frame size (#33, item 3): labels lie inside the frame wherever their
// face is, a label wider than the frame is shrunk to fit, and lines grow with the frame.
#include "tracker/outputs/overlay.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

namespace gazebank::tracker {
namespace {

const cv::Rect Inside(cv::Size s) { return cv::Rect(0, 0, s.width, s.height); }

TEST(Overlay, LabelsStayInsideTheFrameWhereverTheyStart) {
  const std::string label = "face 1 gaze x +12 y -3 deg  error ~7 deg";
  for (const cv::Size frame : {cv::Size(400, 300), cv::Size(1280, 720), cv::Size(160, 120)}) {
    const double scale = 0.4 * OverlayScale(frame);
    for (const cv::Point at : {cv::Point(0, 0), cv::Point(frame.width - 10, 12),
                               cv::Point(frame.width + 50, frame.height + 50), cv::Point(-80, -20),
                               cv::Point(frame.width / 2, frame.height - 1)}) {
      const LabelPlacement p = PlaceLabel(frame, label, at, scale);
      EXPECT_EQ(p.box & Inside(frame), p.box)
          << frame << " from " << at << ": " << p.box << " leaves the frame";
      EXPECT_GT(p.box.area(), 0);
    }
  }
}

TEST(Overlay, ALabelWiderThanTheFrameIsShrunkToFit) {
  const cv::Size frame(160, 120);
  const LabelPlacement p = PlaceLabel(frame, std::string(60, 'x'), {4, 20}, 0.4);
  EXPECT_LT(p.scale, 0.4);
  EXPECT_LE(p.box.width, frame.width - 4);
  // One that fits keeps its size and its place.
  const LabelPlacement q = PlaceLabel(cv::Size(400, 300), "frame 3", {4, 100}, 0.4);
  EXPECT_EQ(q.scale, 0.4);
  EXPECT_EQ(q.box.x, 4);
  EXPECT_EQ(q.box.y + q.box.height - q.baseline, 100);
}

TEST(Overlay, DrawingGrowsWithTheFrame) {
  EXPECT_EQ(OverlayScale({400, 300}), 1.0);
  EXPECT_EQ(OverlayScale({320, 240}), 1.0);
  EXPECT_DOUBLE_EQ(OverlayScale({1280, 720}), 2.4);
}

TEST(Overlay, TheFaceLabelOfAFaceAtTheRightEdgeIsDrawnInsideTheFrame) {
  // A face whose box starts near the right edge: its label is moved left, into the frame.
  cv::Mat frame(300, 400, CV_8UC3, cv::Scalar(0, 0, 0));
  GazeResult r;
  FaceResult f;
  f.box = cv::Rect2f(340, 100, 55, 70);
  for (auto& p : f.landmarks) p = {360, 130};
  f.has_gaze = true;
  r.faces.push_back(f);
  DrawOverlay(&frame, r, {.landmarks = false, .arrows = false, .crops = false}, "");
  // White text pixels exist, and some lie left of the box (the label was moved in).
  cv::Mat white;
  cv::inRange(frame, cv::Scalar(200, 200, 200), cv::Scalar(255, 255, 255), white);
  ASSERT_GT(cv::countNonZero(white), 50);
  EXPECT_GT(cv::countNonZero(white(cv::Rect(0, 0, 340, 100))), 50);
}

}  // namespace
}  // namespace gazebank::tracker
