// SPDX-License-Identifier: MIT
// Draws a GazeResult onto its frame: landmarks, eye corners, a gaze arrow per eye, each eye's
// live crop beside its nearest bank crop (as the paper's figure 13), and a status line. Shared by
// the headless overlay video and the live window.
#pragma once

#include <opencv2/core/mat.hpp>

#include <string>

#include "tracker/gaze/pipeline.h"

namespace gazebank::tracker {

struct OverlayOptions {
  bool landmarks = true;
  bool arrows = true;
  bool crops = true;
  bool head_pose = true;  // the head's axes
  bool text = true;
};

// Draws in place on an 8-bit BGR frame. `status` is printed at the bottom (e.g. FPS).
void DrawOverlay(cv::Mat* bgr, const GazeResult& result, const OverlayOptions& options,
                 const std::string& status);

}  // namespace gazebank::tracker
