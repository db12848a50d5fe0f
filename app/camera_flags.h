// SPDX-License-Identifier: MIT
// The camera flags of the commands that turn real eyes into gaze (`track`, `live`, `eval video`,
// `bench track`): --fov, --camera-matrix, --no-perspective (tracker/camera.h).
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "core/status.h"
#include "tracker/camera.h"

namespace gazebank::app {

struct CameraFlags {
  double fov_deg = tracker::kDefaultHorizontalFovDeg;
  std::string matrix;  // "fx,fy,cx,cy"; empty: from --fov
  bool no_perspective = false;

  void Add(CLI::App* cmd);
  StatusOr<tracker::CameraOptions> Options() const;  // an error names the flag
};

}  // namespace gazebank::app
