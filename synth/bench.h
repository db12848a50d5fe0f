// SPDX-License-Identifier: MIT
// `gazebank-synth bench`: milliseconds per image for rendering alone and for rendering + encoding
// + saving (image and JSON), per preset and size, after a warm-up that loads every skin texture
// once (texture decoding is a one-off per process, not a per-image cost). Reports medians.
#pragma once

#include <string>
#include <vector>

#include "core/status.h"
#include "synth/renderer.h"

namespace gazebank::synth {

struct BenchOptions {
  std::vector<Preset> presets = {Preset::kFast, Preset::kBalanced, Preset::kFull};
  std::vector<cv::Size> sizes = {{400, 300}, {60, 38}};
  int samples = 30;
  std::string assets_dir;
  std::string out_dir = "/tmp/gazebank-bench";  // where the saved images go
};

struct BenchRow {
  std::string preset;
  cv::Size size;
  double render_ms_median = 0, render_save_ms_median = 0;
  int samples = 0;
};

struct BenchResult {
  std::string gl_description;
  std::vector<BenchRow> rows;
};

StatusOr<BenchResult> RunBench(const BenchOptions& options);

}  // namespace gazebank::synth
