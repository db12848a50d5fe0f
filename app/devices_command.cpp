// SPDX-License-Identifier: MIT
// `gazebank devices`: the V4L2 cameras (/dev/video*) and their YUYV/MJPEG modes.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "app/commands.h"
#include "core/exit_code.h"
#include "core/log.h"
#include "tracker/sources/v4l2_source.h"

namespace gazebank::app {
namespace {

StatusOr<ExitCode> RunDevices() {
  const std::vector<std::string> paths = tracker::ListVideoDevices();
  if (paths.empty()) {
    fmt::print(
        "no V4L2 cameras (/dev/video* absent); gazebank track and live take video files and "
        "image folders too\n");
    return kExitOk;
  }
  for (const std::string& p : paths) {
    auto device = tracker::MakeKernelV4l2Device();
    auto info = tracker::QueryV4l2Device(*device, p);
    if (!info.ok()) {
      fmt::print("{}: {}\n", p, info.message());
      continue;
    }
    fmt::print("{}: {} ({}, {}){}\n", p, info->card, info->driver, info->bus,
               info->capture ? "" : " [not a capture device]");
    for (const auto& m : info->modes) {
      std::string rates;
      for (double r : m.fps) rates += fmt::format(" {:g}", r);
      fmt::print("  {} {}x{} fps:{}\n", m.format, m.size.width, m.size.height, rates);
    }
  }
  return kExitOk;
}

}  // namespace

Runner RegisterDevices(CLI::App& app) {
  app.add_subcommand("devices", "list V4L2 cameras and their modes");
  return [] { return ExitCodeOf(RunDevices()); };
}

}  // namespace gazebank::app
