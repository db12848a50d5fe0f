// SPDX-License-Identifier: MIT
#include "synth/render_job.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/eye_crop.h"
#include "core/eye_sample.h"
#include "core/file_io.h"
#include "core/log.h"
#include "core/progress.h"
#include "core/version.h"

namespace gazebank::synth {
namespace fs = std::filesystem;

Status RenderJobOptions::Check() const {
  if (out_dir.empty()) return Status::Error("no output folder given");
  if (indices.count == 0) return Status::Error("the sample count must be at least 1");
  GB_RETURN_IF_ERROR(indices.Check());
  if (size.width <= 0 || size.height <= 0 || size.width > kMaxImageSidePx ||
      size.height > kMaxImageSidePx)
    return Status::Error(fmt::format("image size {}x{}: width and height must be in 1..{}",
                                     size.width, size.height, kMaxImageSidePx));
  if (format != "jpg" && format != "png")
    return Status::Error(fmt::format("image format '{}': expected jpg or png", format));
  if (jpeg_quality < 1 || jpeg_quality > 100)
    return Status::Error(fmt::format("JPEG quality {} must be in 1..100", jpeg_quality));
  return scene.Check();
}

StatusOr<std::array<double, 4>> ParseRange4(const std::string& text) {
  std::stringstream ss(text);
  std::string item;
  std::vector<double> v;
  while (std::getline(ss, item, ',')) {
    auto n = ParseNumber(item);
    if (!n.ok()) return Status::Error(fmt::format("'{}': {}", text, n.message()));
    v.push_back(*n);
  }
  if (v.size() != 4)
    return Status::Error(fmt::format("'{}': expected four numbers P,Y,DP,DY in degrees", text));
  return std::array<double, 4>{v[0], v[1], v[2], v[3]};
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
  GB_ASSIGN_OR_RETURN(auto choice, FindEyeModelPack(assets_dir));
  s.pack_dir = choice.dir;
  s.pack_why = choice.why;
  GB_ASSIGN_OR_RETURN(auto pack, LoadEyeModelPack(s.pack_dir));
  s.pack = std::make_unique<EyeModelPack>(std::move(pack));
  GB_ASSIGN_OR_RETURN(auto envs, LoadEnvironments(hdr_dir.empty() ? DefaultHdrDir() : hdr_dir));
  GB_ASSIGN_OR_RETURN(
      auto renderer, Renderer::Create(*s.pack, std::move(envs), RenderOptions::FromPreset(preset)));
  s.renderer = std::move(renderer);
  return s;
}

StatusOr<RenderedSample> RenderSample(const SceneOptions& scene_options, uint64_t seed,
                                      uint64_t index, cv::Size size, Preset preset,
                                      const EyeModelPack& pack, Renderer& r,
                                      const std::vector<std::string>& env_names) {
  const SceneParams scene = SampleScene(scene_options, pack, seed, index, env_names);
  const EyeGeometry geo = BuildSceneGeometry(pack, scene, r.options().lashes);
  const EyeCamera cam = MakeCamera(scene.camera_pitch_deg, scene.camera_yaw_deg, size);
  RenderedSample out;
  GB_ASSIGN_OR_RETURN(out.image,
                      r.Render(scene, geo, cam).WithContext(fmt::format("sample {}", index)));
  out.sample = DescribeScene(pack, scene, geo, cam);
  out.sample.extras->details["preset"] = PresetName(preset);
  out.sample.extras->details["gazebank_version"] = GazebankVersion();
  if (scene_options.capture.enabled()) {
    // Through the webcam: the eye's width and centre from its own alignment corners.
    GB_ASSIGN_OR_RETURN(const auto corners, AlignmentCorners(out.sample));
    const CaptureParams cp = SampleCapture(scene_options.capture, seed, index);
    out.image = ApplyCapture(out.image, cv::norm(corners.lateral - corners.medial),
                             0.5 * (corners.medial + corners.lateral), cp);
    out.sample.extras->details["capture"] = cp.ToJson();
  }
  return out;
}

namespace {

// dataset.json: how the folder was made.
nlohmann::ordered_json DatasetDescription(const RenderJobOptions& o, const std::string& pack_name,
                                          const std::vector<std::string>& env_names,
                                          const std::string& gl_description) {
  nlohmann::ordered_json ds;
  ds["generator"] = "gazebank-synth";
  ds["version"] = 1;
  ds["model_pack"] = pack_name;
  ds["seed"] = o.seed;
  ds["start"] = o.indices.start;
  ds["count"] = o.indices.count;
  ds["image_size"] = {o.size.width, o.size.height};
  ds["format"] = o.format;
  ds["preset"] = PresetName(o.preset);
  ds["gaze_deg"] = {o.scene.gaze_pitch_deg, o.scene.gaze_yaw_deg, o.scene.gaze_dpitch_deg,
                    o.scene.gaze_dyaw_deg};
  ds["camera_deg"] = o.scene.CameraJson();
  ds["pca_scale"] = o.scene.pca_scale;
  ds["capture"] = o.scene.capture.ToString();
  ds["eye"] = o.scene.eye == EyeSide::kLeft    ? "left"
              : o.scene.eye == EyeSide::kRight ? "right"
                                               : "both";
  ds["environments"] = env_names;
  ds["renderer"] = gl_description;
  return ds;
}

// The JSON files `o.from_json` names: one file, or every sample of a folder (sorted).
StatusOr<std::vector<fs::path>> FromJsonFiles(const RenderJobOptions& o) {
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
    return Status::Error(fmt::format("{}: no such file or folder of JSON samples to re-render",
                                     o.from_json.string()));
  }
  return files;
}

// Re-renders the scenes existing JSON files describe, keeping their stems.
Status ReRenderFromJson(const RenderJobOptions& o, const EyeModelPack& pack, Renderer& r,
                        const std::vector<std::string>& env_names, RenderJobResult* result) {
  GB_ASSIGN_OR_RETURN(const std::vector<fs::path> files, FromJsonFiles(o));
  ProgressReporter progress(files.size(), {.label = "re-render", .enabled = o.progress});
  for (const fs::path& f : files) {
    GB_ASSIGN_OR_RETURN(auto sample, ReadEyeSampleFile(f, o.from_json_size));
    GB_ASSIGN_OR_RETURN(const SceneParams scene,
                        SceneFromSample(sample, pack, env_names).WithContext(f.string()));
    const EyeGeometry geo = BuildSceneGeometry(pack, scene, r.options().lashes);
    const EyeCamera cam = MakeCamera(scene.camera_pitch_deg, scene.camera_yaw_deg, o.size);
    GB_ASSIGN_OR_RETURN(const cv::Mat image, r.Render(scene, geo, cam).WithContext(f.string()));
    const std::string stem = f.stem().string();
    GB_RETURN_IF_ERROR(
        WriteImageAtomic(o.out_dir / (stem + "." + o.format), image, o.jpeg_quality));
    EyeSample out = DescribeScene(pack, scene, geo, cam);
    out.extras->details["re_rendered_from"] = f.string();
    GB_RETURN_IF_ERROR(WriteEyeSampleFile(o.out_dir / (stem + ".json"), out));
    ++result->rendered;
    progress.Add();
  }
  progress.Done();
  return Status::Ok();
}

// Samples the shard's indices, skipping those whose image and JSON are already there (resume).
Status RenderSampledScenes(const RenderJobOptions& o, const EyeModelPack& pack, Renderer& r,
                           const std::vector<std::string>& env_names, RenderJobResult* result) {
  ProgressReporter progress(o.indices.size(), {.label = "render", .enabled = o.progress});
  for (uint64_t i = o.indices.start; i < o.indices.end(); ++i) {
    if (!o.indices.Contains(i)) continue;
    const fs::path json_path = o.out_dir / fmt::format("{}.json", i);
    const fs::path img_path = o.out_dir / fmt::format("{}.{}", i, o.format);
    std::error_code ec;
    if (fs::exists(json_path, ec) && fs::exists(img_path, ec)) {
      ++result->skipped;
      progress.Add();
      continue;
    }
    GB_ASSIGN_OR_RETURN(const RenderedSample rendered,
                        RenderSample(o.scene, o.seed, i, o.size, o.preset, pack, r, env_names));
    GB_RETURN_IF_ERROR(WriteImageAtomic(img_path, rendered.image, o.jpeg_quality));
    GB_RETURN_IF_ERROR(WriteEyeSampleFile(json_path, rendered.sample));
    ++result->rendered;
    progress.Add();
  }
  progress.Done();
  return Status::Ok();
}

}  // namespace

StatusOr<RenderJobResult> RunRenderJob(const RenderJobOptions& o) {
  GB_RETURN_IF_ERROR(o.Check());
  GB_RETURN_IF_ERROR(EnsureDirectory(o.out_dir));
  GB_ASSIGN_OR_RETURN(auto setup, OpenRenderSetup(o.assets_dir, o.hdr_dir, o.preset));
  const EyeModelPack& pack = *setup.pack;
  Renderer& r = *setup.renderer;
  GB_LOG_INFO("eye model pack: {} ({}): {}", pack.name, setup.pack_dir.string(), setup.pack_why);
  GB_LOG_INFO("renderer: {}; preset {}", r.gl_description(), PresetName(o.preset));
  const std::vector<std::string> env_names = r.environment_names();
  GB_RETURN_IF_ERROR(WriteFileAtomic(
      o.out_dir / "dataset.json",
      DatasetDescription(o, pack.name, env_names, r.gl_description()).dump(2) + "\n"));

  RenderJobResult result;
  result.gl_description = r.gl_description();
  const auto t0 = std::chrono::steady_clock::now();
  if (!o.from_json.empty())
    GB_RETURN_IF_ERROR(ReRenderFromJson(o, pack, r, env_names, &result));
  else
    GB_RETURN_IF_ERROR(RenderSampledScenes(o, pack, r, env_names, &result));
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace gazebank::synth
