// SPDX-License-Identifier: MIT
#include "synth/bench.h"

#include <algorithm>
#include <chrono>

#include <fmt/format.h>

#include "core/file_io.h"
#include "core/log.h"
#include "synth/render_job.h"

namespace gazebank::synth {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

StatusOr<BenchResult> RunBench(const BenchOptions& o) {
  GB_ASSIGN_OR_RETURN(auto choice, FindEyeModelPack(o.assets_dir));
  GB_LOG_INFO("eye model pack: {}: {}", choice.dir.string(), choice.why);
  GB_ASSIGN_OR_RETURN(auto pack, LoadEyeModelPack(choice.dir));
  GB_ASSIGN_OR_RETURN(auto envs, LoadEnvironments(DefaultHdrDir()));
  GB_RETURN_IF_ERROR(EnsureDirectory(o.out_dir));
  BenchResult result;
  for (Preset preset : o.presets) {
    GB_ASSIGN_OR_RETURN(auto r, Renderer::Create(pack, envs, RenderOptions::FromPreset(preset)));
    Renderer& renderer = *r;
    result.gl_description = renderer.gl_description();
    const auto names = renderer.environment_names();
    const SceneOptions so;
    for (cv::Size size : o.sizes) {
      // A crop-sized image frames the eye: the orthographic window shrinks with it.
      const double half_height = size.height >= 200 ? 4.0 : 1.2;
      auto prepare = [&](uint64_t i) {
        SceneParams s = SampleScene(so, pack, 99, i, names);
        EyeGeometry g = BuildSceneGeometry(pack, s, renderer.options().lashes);
        return std::make_tuple(s, g,
                               MakeCamera(s.camera_pitch_deg, s.camera_yaw_deg, size, half_height));
      };
      for (size_t skin = 0; skin < pack.skins.size(); ++skin) {  // warm-up: every skin once
        auto [s, g, c] = prepare(skin);
        s.skin = static_cast<int>(skin);
        GB_ASSIGN_OR_RETURN(auto img, renderer.Render(s, g, c));
      }
      std::vector<double> render_ms, total_ms;
      for (int i = 0; i < o.samples; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        auto [s, g, c] = prepare(1000 + i);
        GB_ASSIGN_OR_RETURN(auto img, renderer.Render(s, g, c));
        const auto t1 = std::chrono::steady_clock::now();
        GB_RETURN_IF_ERROR(WriteImageAtomic(fmt::format("{}/{}.jpg", o.out_dir, i), img, 95));
        GB_RETURN_IF_ERROR(WriteEyeSampleFile(fmt::format("{}/{}.json", o.out_dir, i),
                                              DescribeScene(pack, s, g, c)));
        const auto t2 = std::chrono::steady_clock::now();
        render_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        total_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t0).count());
      }
      result.rows.push_back(
          {PresetName(preset), size, Median(render_ms), Median(total_ms), o.samples});
      // Passes that cannot show are skipped: the same scenes with the directional light off
      // need no shadow pass. Measured where shadows exist (not in the fast preset).
      if (renderer.options().shadow_map_size > 0) {
        std::vector<double> off_ms;
        for (int i = 0; i < o.samples; ++i) {
          auto [s, g, c] = prepare(1000 + i);
          s.lighting.light_intensity = 0;
          const auto t0 = std::chrono::steady_clock::now();
          GB_ASSIGN_OR_RETURN(auto img, renderer.Render(s, g, c));
          off_ms.push_back(
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                  .count());
        }
        result.rows.push_back(
            {std::string(PresetName(preset)) + ", light off (shadow pass skipped)", size,
             Median(off_ms), 0, o.samples});
      }
    }
  }
  return result;
}

}  // namespace gazebank::synth
