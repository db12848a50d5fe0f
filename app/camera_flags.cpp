// SPDX-License-Identifier: MIT
#include "app/camera_flags.h"

namespace gazebank::app {

void CameraFlags::Add(CLI::App* cmd) {
  cmd->add_option("--fov", fov_deg,
                  "camera's horizontal field of view in degrees (for perspective; without "
                  "--camera-matrix)")
      ->capture_default_str();
  cmd->add_option("--camera-matrix", matrix, "camera intrinsics fx,fy,cx,cy in pixels");
  cmd->add_flag("--no-perspective", no_perspective,
                "take every eye as seen along the optical axis (the bank's view; for comparison)");
}

StatusOr<tracker::CameraOptions> CameraFlags::Options() const {
  tracker::CameraOptions o;
  o.perspective = !no_perspective;
  o.horizontal_fov_deg = fov_deg;
  if (!matrix.empty()) {
    GB_ASSIGN_OR_RETURN(auto k,
                        tracker::CameraOptions::ParseMatrix(matrix).WithContext("--camera-matrix"));
    o.matrix = k;
  }
  GB_RETURN_IF_ERROR(o.Check().WithContext("--fov"));
  return o;
}

}  // namespace gazebank::app
