// SPDX-License-Identifier: MIT
// `gazebank-synth render`: renders samples [start, start + count) into DIR/<index>.<ext> +
// DIR/<index>.json (UnityEyes schema + our extras) and DIR/dataset.json describing the run.
// Each sample is a pure function of (seed, index); a shard K/N renders the indices i with
// i mod N == K, so shards and resumed runs produce the same files as one run. Files are written
// atomically (temp + rename), the JSON last: a sample whose JSON exists is finished and skipped
// on resume; anything else is redone.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "core/eye_sample.h"
#include "core/geometry.h"
#include "core/index_set.h"
#include "core/status.h"
#include "synth/renderer.h"
#include "synth/scene.h"

namespace gazebank::synth {

struct RenderJobOptions {
  std::filesystem::path out_dir;
  IndexSet indices{.start = 1, .count = 1};  // UnityEyes numbers its files from 1
  cv::Size size{400, 300};
  uint64_t seed = 1;
  SceneOptions scene;
  std::string assets_dir;         // auto|builtin|unityeyes|DIR (see FindEyeModelPack)
  std::filesystem::path hdr_dir;  // empty: Debian's blender-data panoramas
  std::string format = "jpg";     // jpg or png
  int jpeg_quality = 95;
  Preset preset = Preset::kBalanced;
  bool progress = true;
  // Re-render the scenes that existing UnityEyes JSON files describe (a file or a folder of
  // them) instead of sampling new ones; outputs keep the inputs' file stems. Original files do
  // not record their image size: `from_json_size` gives it (UnityEyes' default is 800x600).
  std::filesystem::path from_json;
  cv::Size from_json_size{800, 600};
  Status Check() const;  // OK, or what is wrong
};

struct RenderJobResult {
  uint64_t rendered = 0, skipped = 0;
  double seconds = 0;
  std::string gl_description;
};

StatusOr<RenderJobResult> RunRenderJob(const RenderJobOptions& options);

// What every rendering command opens first: the eye model pack (chosen as FindEyeModelPack says),
// the HDR panoramas (Debian's blender-data when `hdr_dir` is empty) and a renderer for a preset.
// The renderer refers to the pack, which is why both live here together.
struct RenderSetup {
  std::filesystem::path pack_dir;
  std::string pack_why;  // why this pack (printed by every command)
  std::unique_ptr<EyeModelPack> pack;
  std::unique_ptr<Renderer> renderer;
};
StatusOr<RenderSetup> OpenRenderSetup(const std::string& assets_dir,
                                      const std::filesystem::path& hdr_dir, Preset preset);

// One sampled scene rendered as `render` writes it: sample `index` of `seed` at `size`, through
// the capture model when the scene has one, with its metadata (UnityEyes schema + extras, the
// preset and version recorded). The renderer must have been made for `pack` and `preset`.
struct RenderedSample {
  cv::Mat image;  // 8-bit BGR
  EyeSample sample;
};
StatusOr<RenderedSample> RenderSample(const SceneOptions& scene, uint64_t seed, uint64_t index,
                                      cv::Size size, Preset preset, const EyeModelPack& pack,
                                      Renderer& renderer,
                                      const std::vector<std::string>& environment_names);

// Parses "P,Y,DP,DY" (four numbers: a centre and spread of pitch and yaw, degrees). Errors quote
// the text; the caller names where it came from. (Shards: core/index_set.h; sizes:
// core/geometry.h.)
StatusOr<std::array<double, 4>> ParseRange4(const std::string& text);

// Encodes an image (by extension) and writes it atomically.
Status WriteImageAtomic(const std::filesystem::path& path, const cv::Mat& image, int jpeg_quality);

}  // namespace gazebank::synth
