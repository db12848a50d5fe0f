// SPDX-License-Identifier: MIT
#include "synth/render_job.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/eye_sample.h"
#include "core/file_io.h"
#include "core/log.h"
#include "core/progress.h"

namespace gazebank::synth {
namespace fs = std::filesystem;

std::string RenderJobOptions::Check() const {
  if (out_dir.empty()) return "--out is required";
  if (count == 0) return "--count must be at least 1";
  if (size.width <= 0 || size.height <= 0 || size.width > 8192 || size.height > 8192)
    return fmt::format("--size {}x{}: width and height must be in 1..8192", size.width,
                       size.height);
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count)
    return fmt::format("--shard {}/{}: expected K/N with 0 <= K < N", shard_index, shard_count);
  if (format != "jpg" && format != "png")
    return fmt::format("--format {}: expected jpg or png", format);
  if (jpeg_quality < 1 || jpeg_quality > 100) return "--quality must be in 1..100";
  return scene.Check();
}

Status ParseShard(const std::string& text, int* index, int* count) {
  char slash = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", index, &slash, count, &extra) != 3 || slash != '/' ||
      *count < 1 || *index < 0 || *index >= *count)
    return Status::Error(fmt::format("--shard '{}': expected K/N with 0 <= K < N, e.g. 0/4", text));
  return Status::Ok();
}

Status ParseRange4(const std::string& text, const std::string& flag, double* a, double* b,
                   double* c, double* d) {
  std::stringstream ss(text);
  std::string item;
  std::vector<double> v;
  while (std::getline(ss, item, ',')) {
    auto n = ParseNumber(item);
    if (!n.ok()) return Status::Error(fmt::format("{} '{}': {}", flag, text, n.message()));
    v.push_back(*n);
  }
  if (v.size() != 4)
    return Status::Error(
        fmt::format("{} '{}': expected four numbers P,Y,DP,DY in degrees", flag, text));
  *a = v[0], *b = v[1], *c = v[2], *d = v[3];
  return Status::Ok();
}

Status WriteImageAtomic(const fs::path& path, const cv::Mat& image, int jpeg_quality) {
  std::vector<uchar> buf;
  std::vector<int> params;
  const std::string ext = path.extension().string();
  if (ext == ".jpg" || ext == ".jpeg") params = {cv::IMWRITE_JPEG_QUALITY, jpeg_quality};
  if (ext == ".png") params = {cv::IMWRITE_PNG_COMPRESSION, 1};
  if (!cv::imencode(ext, image, buf, params))
    return Status::Error(fmt::format("cannot encode {}", path.string()));
  return WriteFileAtomic(path, std::as_bytes(std::span(buf.data(), buf.size())));
}

StatusOr<RenderSetup> OpenRenderSetup(const std::string& assets_dir, const fs::path& hdr_dir,
                                      Preset preset) {
  RenderSetup s;
  auto choice = FindEyeModelPack(assets_dir);
  if (!choice.ok()) return choice.status();
  s.pack_dir = choice->dir;
  s.pack_why = choice->why;
  auto pack = LoadEyeModelPack(s.pack_dir);
  if (!pack.ok()) return pack.status();
  s.pack = std::make_unique<EyeModelPack>(std::move(pack).value());
  auto envs = LoadEnvironments(hdr_dir.empty() ? DefaultHdrDir() : hdr_dir);
  if (!envs.ok()) return envs.status();
  auto renderer = Renderer::Create(*s.pack, std::move(*envs), RenderOptions::FromPreset(preset));
  if (!renderer.ok()) return renderer.status();
  s.renderer = std::move(renderer).value();
  return s;
}

StatusOr<RenderJobResult> RunRenderJob(const RenderJobOptions& o) {
  if (const std::string e = o.Check(); !e.empty()) return Status::Error(e);
  GB_RETURN_IF_ERROR(EnsureDirectory(o.out_dir));
  auto setup = OpenRenderSetup(o.assets_dir, o.hdr_dir, o.preset);
  if (!setup.ok()) return setup.status();
  const EyeModelPack* pack = setup->pack.get();
  Renderer& r = *setup->renderer;
  GB_LOG_INFO("eye model pack: {} ({}): {}", pack->name, setup->pack_dir.string(), setup->pack_why);
  GB_LOG_INFO("renderer: {}; preset {}", r.gl_description(), PresetName(o.preset));
  const std::vector<std::string> env_names = r.environment_names();

  nlohmann::ordered_json ds;
  ds["generator"] = "gazebank-synth";
  ds["version"] = 1;
  ds["model_pack"] = pack->name;
  ds["seed"] = o.seed;
  ds["start"] = o.start;
  ds["count"] = o.count;
  ds["image_size"] = {o.size.width, o.size.height};
  ds["format"] = o.format;
  ds["preset"] = PresetName(o.preset);
  ds["gaze_deg"] = {o.scene.gaze_pitch_deg, o.scene.gaze_yaw_deg, o.scene.gaze_dpitch_deg,
                    o.scene.gaze_dyaw_deg};
  ds["camera_deg"] = {o.scene.camera_pitch_deg, o.scene.camera_yaw_deg, o.scene.camera_dpitch_deg,
                      o.scene.camera_dyaw_deg};
  ds["pca_scale"] = o.scene.pca_scale;
  ds["eye"] = o.scene.eye == EyeSide::kLeft    ? "left"
              : o.scene.eye == EyeSide::kRight ? "right"
                                               : "both";
  ds["environments"] = env_names;
  ds["renderer"] = r.gl_description();
  GB_RETURN_IF_ERROR(WriteFileAtomic(o.out_dir / "dataset.json", ds.dump(2) + "\n"));

  RenderJobResult result;
  result.gl_description = r.gl_description();
  if (!o.from_json.empty()) {
    std::vector<fs::path> files;
    std::error_code ec;
    if (fs::is_directory(o.from_json, ec)) {
      for (const auto& e : fs::directory_iterator(o.from_json, ec))
        if (e.path().extension() == ".json" && e.path().filename() != "dataset.json")
          files.push_back(e.path());
      std::sort(files.begin(), files.end());
    } else if (fs::is_regular_file(o.from_json, ec)) {
      files.push_back(o.from_json);
    } else {
      return Status::Error(
          fmt::format("--from-json {}: no such file or folder", o.from_json.string()));
    }
    const auto t0 = std::chrono::steady_clock::now();
    ProgressReporter progress(files.size(), {.label = "re-render", .enabled = o.progress});
    for (const fs::path& f : files) {
      auto sample = ReadEyeSampleFile(f, o.from_json_size);
      if (!sample.ok()) return sample.status();
      auto scene = SceneFromSample(*sample, *pack, env_names);
      if (!scene.ok()) return scene.status().WithContext(f.string());
      const EyeGeometry geo = BuildSceneGeometry(*pack, *scene, r.options().lashes);
      const EyeCamera cam = MakeCamera(scene->camera_pitch_deg, scene->camera_yaw_deg, o.size);
      auto image = r.Render(*scene, geo, cam);
      if (!image.ok()) return image.status().WithContext(f.string());
      const std::string stem = f.stem().string();
      GB_RETURN_IF_ERROR(
          WriteImageAtomic(o.out_dir / (stem + "." + o.format), *image, o.jpeg_quality));
      EyeSample out = DescribeScene(*pack, *scene, geo, cam);
      out.extras->details["re_rendered_from"] = f.string();
      GB_RETURN_IF_ERROR(WriteEyeSampleFile(o.out_dir / (stem + ".json"), out));
      ++result.rendered;
      progress.Add();
    }
    progress.Done();
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
  }
  // How many indices of [start, start + count) fall in this shard (for the progress total).
  uint64_t mine = 0;
  for (uint64_t i = o.start; i < o.start + o.count; ++i)
    mine += static_cast<int>(i % o.shard_count) == o.shard_index;
  ProgressReporter progress(mine, {.label = "render", .enabled = o.progress});
  const auto t0 = std::chrono::steady_clock::now();
  for (uint64_t i = o.start; i < o.start + o.count; ++i) {
    if (static_cast<int>(i % o.shard_count) != o.shard_index) continue;
    const fs::path json_path = o.out_dir / fmt::format("{}.json", i);
    const fs::path img_path = o.out_dir / fmt::format("{}.{}", i, o.format);
    std::error_code ec;
    if (fs::exists(json_path, ec) && fs::exists(img_path, ec)) {
      ++result.skipped;
      progress.Add();
      continue;
    }
    const SceneParams scene = SampleScene(o.scene, *pack, o.seed, i, env_names);
    const EyeGeometry geo = BuildSceneGeometry(*pack, scene, r.options().lashes);
    const EyeCamera cam = MakeCamera(scene.camera_pitch_deg, scene.camera_yaw_deg, o.size);
    auto image = r.Render(scene, geo, cam);
    if (!image.ok()) return image.status().WithContext(fmt::format("sample {}", i));
    GB_RETURN_IF_ERROR(WriteImageAtomic(img_path, *image, o.jpeg_quality));
    EyeSample sample = DescribeScene(*pack, scene, geo, cam);
    sample.extras->details["preset"] = PresetName(o.preset);
    GB_RETURN_IF_ERROR(WriteEyeSampleFile(json_path, sample));
    ++result.rendered;
    progress.Add();
  }
  progress.Done();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace gazebank::synth
