// SPDX-License-Identifier: MIT
#include "app/input_mode.h"

#include <filesystem>

#include "core/log.h"
#include "tracker/sources/v4l2_source.h"

namespace gazebank::app {

StatusOr<std::string> InputOrFirstCamera(const std::string& input) {
  if (!input.empty()) return input;
  GB_ASSIGN_OR_RETURN(const std::string camera,
                      tracker::FindFirstCamera(tracker::ListVideoDevices()));
  GB_LOG_INFO("no --input given: opening the first camera, {} (`gazebank devices` lists them)",
              camera);
  return camera;
}

void AddStillsFlag(CLI::App* cmd, bool* stills) {
  cmd->add_flag("--stills", *stills,
                "the input's images are unrelated photos: detect faces afresh in each, smooth and "
                "hold nothing across images");
}

void LogInputMode(const std::string& input, bool stills) {
  std::error_code ec;
  if (stills) {
    GB_LOG_INFO(
        "per-image mode (--stills): each image on its own, faces detected afresh, nothing "
        "smoothed or held from one image to the next");
  } else if (std::filesystem::is_directory(input, ec)) {
    GB_LOG_INFO(
        "{}: images read as a frame sequence (faces tracked, gaze smoothed and held across "
        "images); pass --stills if they are unrelated photos",
        input);
  }
}

}  // namespace gazebank::app
