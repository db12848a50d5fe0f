// SPDX-License-Identifier: MIT
// gazebank-synth: renders UnityEyes-style eye-region images with metadata. argv is parsed here
// only; the work is in render_job.cpp and the library.
#include <CLI/CLI.hpp>

#include <string>

#include "core/log.h"
#include "synth/bench.h"
#include "synth/render_job.h"

namespace {

using namespace gazebank;
using namespace gazebank::synth;

int Fail(const std::string& message) {
  GB_LOG_ERROR("{}", message);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gazebank-synth: render synthetic eye images (UnityEyes, Wood et al. ETRA 2016)"};
  app.require_subcommand(1);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "more log output");

  RenderJobOptions job;
  std::string out, size = "400x300", shard = "0/1", gaze = "0,0,30,30", camera = "0,0,20,40";
  std::string eye = "left", preset = "balanced", hdr;
  auto* render = app.add_subcommand("render", "render images + UnityEyes JSON into a folder");
  render->add_option("--out", out, "output folder (created if missing)")->required();
  render->add_option("--count", job.count, "number of samples")->capture_default_str();
  render->add_option("--start", job.start, "first sample index (file number)")
      ->capture_default_str();
  render->add_option("--shard", shard, "render only shard K of N (indices i with i mod N == K)")
      ->capture_default_str();
  render->add_option("--size", size, "image size WxH")->capture_default_str();
  render->add_option("--seed", job.seed, "random seed")->capture_default_str();
  render->add_option("--gaze", gaze, "eyeball pitch,yaw centre and spread, degrees")
      ->capture_default_str();
  render->add_option("--camera", camera, "camera pitch,yaw centre and spread, degrees")
      ->capture_default_str();
  render->add_option("--pca-scale", job.scene.pca_scale, "shape coefficient scale")
      ->capture_default_str();
  render->add_option("--hdr", hdr, "folder of .exr/.hdr panoramas (default: Debian blender-data)");
  render->add_option("--assets", job.assets_dir, "UnityEyes asset pack (default: search)");
  render->add_option("--format", job.format, "jpg or png")->capture_default_str();
  render->add_option("--quality", job.jpeg_quality, "JPEG quality")->capture_default_str();
  render->add_option("--eye", eye, "left, right or both")->capture_default_str();
  render->add_option("--preset", preset, "fast, balanced or full")->capture_default_str();
  std::string from_json, from_json_size = "800x600";
  render->add_option("--from-json", from_json,
                     "re-render the scenes of existing UnityEyes JSON (a file or folder)");
  render
      ->add_option("--from-json-size", from_json_size,
                   "image size the original files were rendered at")
      ->capture_default_str();

  BenchOptions bench;
  std::string bench_assets;
  auto* bench_cmd =
      app.add_subcommand("bench", "median ms/image per preset at 400x300 and crop size");
  bench_cmd->add_option("--samples", bench.samples, "timed images per setting")
      ->capture_default_str();
  bench_cmd->add_option("--assets", bench.assets_dir, "UnityEyes asset pack (default: search)");

  CLI11_PARSE(app, argc, argv);
  InitLogging(verbose ? LogLevel::kVerbose : LogLevel::kNormal);

  if (render->parsed()) {
    job.out_dir = out;
    job.hdr_dir = hdr;
    auto s = ParseImageSize(size, "--size");
    if (!s.ok()) return Fail(s.message());
    job.size = *s;
    if (Status st = ParseShard(shard, &job.shard_index, &job.shard_count); !st.ok())
      return Fail(st.message());
    SceneOptions& so = job.scene;
    if (Status st = ParseRange4(gaze, "--gaze", &so.gaze_pitch_deg, &so.gaze_yaw_deg,
                                &so.gaze_dpitch_deg, &so.gaze_dyaw_deg);
        !st.ok())
      return Fail(st.message());
    if (Status st = ParseRange4(camera, "--camera", &so.camera_pitch_deg, &so.camera_yaw_deg,
                                &so.camera_dpitch_deg, &so.camera_dyaw_deg);
        !st.ok())
      return Fail(st.message());
    if (eye == "left")
      so.eye = EyeSide::kLeft;
    else if (eye == "right")
      so.eye = EyeSide::kRight;
    else if (eye == "both")
      so.eye = EyeSide::kBoth;
    else
      return Fail("--eye '" + eye + "': expected left, right or both");
    auto p = ParsePreset(preset);
    if (!p.ok()) return Fail(p.message());
    job.preset = *p;
    if (!from_json.empty()) {
      job.from_json = from_json;
      auto fs = ParseImageSize(from_json_size, "--from-json-size");
      if (!fs.ok()) return Fail(fs.message());
      job.from_json_size = *fs;
    }
    auto result = RunRenderJob(job);
    if (!result.ok()) return Fail(result.message());
    GB_LOG_INFO("rendered {}, skipped {} already finished, in {:.1f} s ({:.1f} ms/image)",
                result->rendered, result->skipped, result->seconds,
                result->rendered ? 1000.0 * result->seconds / result->rendered : 0.0);
    return 0;
  }
  if (bench_cmd->parsed()) {
    auto result = RunBench(bench);
    if (!result.ok()) return Fail(result.message());
    fmt::print("renderer: {}\n", result->gl_description);
    fmt::print("| preset | size | render ms (median) | render + save ms (median) | n |\n");
    fmt::print("| --- | --- | --- | --- | --- |\n");
    for (const BenchRow& row : result->rows)
      fmt::print("| {} | {}x{} | {:.1f} | {:.1f} | {} |\n", row.preset, row.size.width,
                 row.size.height, row.render_ms_median, row.render_save_ms_median, row.samples);
    return 0;
  }
  return 2;
}
