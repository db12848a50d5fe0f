// SPDX-License-Identifier: MIT
// `gazebank inspect FILE.json...`: reads UnityEyes metadata (ours or the original tool's) and
// prints what a consumer would take from it, in the project's conventions.
#include <fmt/format.h>

#include <string>
#include <vector>

#include "app/commands.h"
#include "app/index_flags.h"
#include "core/angles.h"
#include "core/exit_code.h"
#include "core/eye_crop.h"
#include "core/eye_sample.h"
#include "core/log.h"

namespace gazebank::app {
namespace {

struct InspectOptions {
  std::vector<std::string> files;
  std::string size;  // WxH for original files that do not record it
};

StatusOr<ExitCode> RunInspect(const InspectOptions& o) {
  auto parsed = ParseSizeFlag(o.size, "--size");
  if (!parsed.ok()) return UsageError(parsed.status());
  const std::optional<cv::Size> size = *parsed;
  int failures = 0;
  for (const auto& file : o.files) {
    auto s = ReadEyeSampleFile(file, size);
    if (!s.ok()) {
      GB_LOG_ERROR("{}", s.message());
      ++failures;
      continue;
    }
    const PitchYaw py = PitchYawFromVector(s->gaze_in_camera);
    // The corners banks and the tracker align this sample by (one rule, core/eye_crop.h).
    auto corners = AlignmentCorners(*s);
    if (!corners.ok()) {
      GB_LOG_ERROR("{}: {}", file, corners.message());
      ++failures;
      continue;
    }
    const cv::Point2d mc = corners->medial, lc = corners->lateral;
    fmt::print(
        "{}: image {}x{} gaze_pitch_deg={:.3f} gaze_yaw_deg={:.3f} camera_pitch_deg={:.3f} "
        "camera_yaw_deg={:.3f} medial_corner_px=({:.2f},{:.2f}) lateral_corner_px=({:.2f},{:.2f}) "
        "iris={} skin={}{}\n",
        file, s->image_size.width, s->image_size.height, RadToDeg(py.pitch_rad),
        RadToDeg(py.yaw_rad), RadToDeg(s->camera_pitch_rad), RadToDeg(s->camera_yaw_rad), mc.x,
        mc.y, lc.x, lc.y, s->iris_texture, s->primary_skin_texture,
        s->extras ? fmt::format(" seed={} index={} eye={}", s->extras->seed, s->extras->index,
                                EyeName(s->extras->eye_side))
                  : "");
  }
  return failures == 0 ? kExitOk : kExitFailure;  // each bad file was reported above
}

}  // namespace

Runner RegisterInspect(CLI::App& app) {
  auto opts = std::make_shared<InspectOptions>();
  auto* cmd =
      app.add_subcommand("inspect", "print gaze, head pose and corners of UnityEyes JSON files");
  cmd->add_option("files", opts->files, "UnityEyes JSON files")->required();
  cmd->add_option("--size", opts->size,
                  "image size WxH, for original UnityEyes files without an image beside them");
  return [opts] { return ExitCodeOf(RunInspect(*opts)); };
}

}  // namespace gazebank::app
