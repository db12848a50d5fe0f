// SPDX-License-Identifier: MIT
// Draws a GazeResult onto its frame: landmarks, eye corners, the head's axes (small, at the nose
// tip), a gaze arrow per eye, each eye's live crop beside its nearest bank crop (as the paper's
// figure 13) with the error it is expected to have, a label per face (gaze angles and expected
// error) and a status line. Sizes follow the frame's (OverlayScale); labels stay inside it. Shared
// by the headless overlay video and the live window.
#pragma once

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include <string>

#include "tracker/gaze/pipeline.h"

namespace gazebank::tracker {

struct OverlayOptions {
  bool landmarks = true;
  bool arrows = true;
  bool crops = true;
  bool head_pose = true;  // the head's axes, small, at the nose tip
  bool text = true;
};

// How large the overlay draws on a frame: 1 up to 300 rows, then in proportion to the height
// (1280x720: 2.4), so that lines and text keep their share of the picture.
double OverlayScale(cv::Size frame);

// Where a label goes: its box (text and descender) moved inside the frame, `scale` shrunk when the
// text is wider than the frame. `at` is where it would start (the text's baseline, as
// cv::putText takes it).
struct LabelPlacement {
  cv::Rect box;
  double scale = 0;
  int baseline = 0;
};
LabelPlacement PlaceLabel(cv::Size frame, const std::string& text, cv::Point at, double scale);

// Draws in place on an 8-bit BGR frame. `status` is printed at the bottom (e.g. FPS).
void DrawOverlay(cv::Mat* bgr, const GazeResult& result, const OverlayOptions& options,
                 const std::string& status);

}  // namespace gazebank::tracker
