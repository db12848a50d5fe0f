// SPDX-License-Identifier: MIT
#include "core/geometry.h"
#include "synth/cli/commands.h"
#include "synth/render_job.h"

namespace gazebank::synth::cli {

void DistributionFlags::Add(CLI::App* cmd) {
  cmd->add_option("--count", count, "number of samples")
      ->check(UnsignedAtMost(kMaxJobSamples))
      ->capture_default_str();
  cmd->add_option("--start", start, "first sample index (file number)")
      ->check(UnsignedAtMost(kMaxSampleIndex))
      ->capture_default_str();
  cmd->add_option("--shard", shard, "only shard K of N (indices i with i mod N == K)")
      ->capture_default_str();
  cmd->add_option("--seed", seed, "random seed")
      ->check(UnsignedAtMost(UINT64_MAX))
      ->capture_default_str();
  cmd->add_option("--scene", scene,
                  "distributions: unityeyes (the paper's) or webcam (people at a laptop or "
                  "desktop webcam, with its capture model); --gaze, --camera, --capture override")
      ->check(CLI::IsMember({"unityeyes", "webcam"}))
      ->capture_default_str();
  gaze_opt = cmd->add_option("--gaze", gaze,
                             "eyeball pitch,yaw centre and spread, degrees (unityeyes: 0,0,30,30)");
  camera_opt = cmd->add_option("--camera", camera,
                               "camera pitch,yaw centre and spread, degrees (unityeyes: "
                               "0,0,20,40); several joined by ';' are a mixture: sample i "
                               "draws from range i mod their count");
  cmd->add_option("--capture", capture,
                  "webcam capture model: off, webcam, or key=lo:hi,... with keys eye, blur, "
                  "motion, noise, jpeg, gain, lamp (synth/capture.h; webcam,key=lo:hi,...: the "
                  "webcam model with those parts changed); default: the scene's");
  cmd->add_option("--pca-scale", pca_scale, "shape coefficient scale")->capture_default_str();
  cmd->add_option("--hdr", hdr, "folder of .exr/.hdr panoramas (default: Debian blender-data)");
  cmd->add_option("--assets", assets, kAssetsHelp);
  cmd->add_option("--preset", preset, "fast, balanced or full")->capture_default_str();
}

Status DistributionFlags::Parse(IndexSet* indices, SceneOptions* so, Preset* p) const {
  indices->start = start;
  indices->count = count;
  GB_RETURN_IF_ERROR(ParseShard(shard, indices).WithContext("--shard"));
  const SceneOptions base = scene == "webcam" ? SceneOptions::Webcam() : SceneOptions();
  *so = base;
  if (gaze_opt == nullptr || gaze_opt->count() > 0) {
    GB_ASSIGN_OR_RETURN(const auto g, ParseRange4(gaze).WithContext("--gaze"));
    so->gaze_pitch_deg = g[0], so->gaze_yaw_deg = g[1], so->gaze_dpitch_deg = g[2],
    so->gaze_dyaw_deg = g[3];
  }
  if (camera_opt == nullptr || camera_opt->count() > 0) {
    std::vector<SceneOptions::CameraRange> ranges;
    size_t from = 0;
    while (true) {
      const size_t semi = camera.find(';', from);
      const std::string part = camera.substr(from, semi - from);
      GB_ASSIGN_OR_RETURN(const auto c, ParseRange4(part).WithContext("--camera"));
      ranges.push_back({c[0], c[1], c[2], c[3]});
      if (semi == std::string::npos) break;
      from = semi + 1;
    }
    so->camera_pitch_deg = ranges[0].pitch_deg, so->camera_yaw_deg = ranges[0].yaw_deg,
    so->camera_dpitch_deg = ranges[0].dpitch_deg, so->camera_dyaw_deg = ranges[0].dyaw_deg;
    if (ranges.size() > 1) so->camera_mixture = ranges;
  }
  if (!capture.empty()) {
    GB_ASSIGN_OR_RETURN(so->capture, CaptureOptions::Parse(capture).WithContext("--capture"));
  }
  so->pca_scale = pca_scale;
  GB_ASSIGN_OR_RETURN(*p, ParsePreset(preset).WithContext("--preset"));
  return Status::Ok();
}

StatusOr<cv::Size> ParseSizeFlag(const std::string& text, const std::string& flag) {
  auto size = ParseImageSize(text);
  if (!size.ok()) return size.status().WithContext(flag);
  return size;
}

}  // namespace gazebank::synth::cli
