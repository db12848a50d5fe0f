// SPDX-License-Identifier: MIT
// The camera flags of the commands that turn real eyes into gaze (`track`, `live`, `eval video`,
// `bench track`): --fov, --camera-matrix, --no-perspective (tracker/camera.h); and where the screen
// is, for the point of gaze (`track`: --screen and its geometry, tracker/screen.h).
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include "core/status.h"
#include "tracker/camera.h"
#include "tracker/screen.h"

namespace gazebank::app {

struct CameraFlags {
  double fov_deg = tracker::kDefaultHorizontalFovDeg;
  std::string matrix;  // "fx,fy,cx,cy"; empty: from --fov
  bool no_perspective = false;

  void Add(CLI::App* cmd);
  StatusOr<tracker::CameraOptions> Options() const;  // an error names the flag
};

struct ScreenFlags {
  bool enabled = false;
  std::string size_mm, size_px, offset_mm;  // "WxH", "WxH", "X,Y,Z"; empty: the defaults
  double tilt_deg = 0;

  void Add(CLI::App* cmd);
  // None without --screen; an error names the flag.
  StatusOr<std::optional<tracker::ScreenGeometry>> Geometry() const;
};

}  // namespace gazebank::app
