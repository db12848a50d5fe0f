// SPDX-License-Identifier: MIT
// The eye-region renderer (paper section 5): rasterised with OpenGL core on a headless EGL
// context. One directional light with a shadow map plus image-based lighting (SH irradiance for
// diffuse, a mip-mapped panorama for reflections) from HDR panoramas; pre-integrated skin; an
// eyeball with corneal refraction; a wet lid margin; alpha-blended eyelashes.
//
// Passes whose effect cannot show are skipped and counted (RenderStats): the shadow pass when the
// light has no intensity, the lashes when the request turns them off, lash strips wholly outside
// the frame (a crop window).
#pragma once

#include <opencv2/core/mat.hpp>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/status.h"
#include "synth/environment.h"
#include "synth/eye_geometry.h"
#include "synth/gl_context.h"
#include "synth/model_pack.h"
#include "synth/scene.h"

namespace gazebank::synth {

enum class Preset { kFast, kBalanced, kFull };
StatusOr<Preset> ParsePreset(const std::string& name);
const char* PresetName(Preset p);

struct RenderOptions {
  int msaa_samples = 4;        // 1 = off
  int shadow_map_size = 1024;  // 0 = no shadows
  int shadow_taps = 4;         // PCF taps: 1 or 4
  bool lashes = true;
  bool wetness = true;
  bool indirect_specular = true;  // skin reflections (the original dropped them)
  int max_texture_size = 1024;    // skin/iris textures are downscaled to at most this
  double background = 0.5;        // grey level of the background, as in the paper
  // Label render instead of shading: skin pure red, eyeball pure green, background grey; no
  // lashes or wetness. For analytic tests of the landmarks (and as a segmentation output).
  bool segmentation = false;
  static RenderOptions FromPreset(Preset preset);
  Status Check() const;  // OK, or what is wrong
};

struct RenderStats {
  int shadow_passes = 0, shadow_skipped = 0;
  int lash_draws = 0, lash_skipped = 0;  // skipped: off in the preset, or all strips culled
  int lash_strips_culled = 0;            // strips wholly outside the frame
  int wetness_draws = 0;
};

// Lifetime: a Renderer keeps a pointer to the pack it was created with (its meshes and texture
// ids are read per render): the pack must outlive the renderer. It owns its GL context, the
// environments and every GL object; one thread uses it at a time.
class Renderer {
 public:
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Creates the GL context, compiles the shaders and uploads the pack's shared textures.
  static StatusOr<std::unique_ptr<Renderer>> Create(const EyeModelPack& pack,
                                                    std::vector<Environment> environments,
                                                    const RenderOptions& options);

  // Renders one scene at camera.image_size. Returns 8-bit BGR, top row first. A right eye
  // (scene.eye == Eye::kRight) comes out mirrored, as DescribeScene's metadata expects.
  StatusOr<cv::Mat> Render(const SceneParams& scene, const EyeGeometry& geometry,
                           const EyeCamera& camera);

  const std::string& gl_description() const { return context_->description(); }
  // Leaves the renderer's context not current (Render makes it current again).
  void ReleaseContext() { context_->Release(); }
  const RenderStats& stats() const { return stats_; }
  const RenderOptions& options() const { return options_; }
  std::vector<std::string> environment_names() const;

 private:
  struct Impl;
  Renderer() = default;
  std::unique_ptr<GlContext> context_;
  std::unique_ptr<Impl> impl_;
  RenderOptions options_;
  RenderStats stats_;
};

}  // namespace gazebank::synth
