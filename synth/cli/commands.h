// SPDX-License-Identifier: MIT
// The `gazebank-synth` CLI's subcommands, one file each (as app/ does for `gazebank`). Each
// Register* adds one subcommand to the CLI11 app and returns the function that runs it; argv is
// parsed only in this folder, the work is done by the synth library.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>

#include "core/index_set.h"
#include "core/status.h"
#include "synth/renderer.h"
#include "synth/scene.h"

namespace gazebank::synth::cli {

using Runner = std::function<int()>;

Runner RegisterRender(CLI::App& app);
Runner RegisterBank(CLI::App& app);
Runner RegisterBankMerge(CLI::App& app);
Runner RegisterBankDefault(CLI::App& app);
Runner RegisterInteractive(CLI::App& app);  // only with GAZEBANK_HAVE_INTERACTIVE
Runner RegisterBench(CLI::App& app);
Runner RegisterPack(CLI::App& app);

inline constexpr const char* kAssetsHelp =
    "eye model pack: auto (UnityEyes when found, else built-in), builtin, unityeyes, or a pack "
    "folder";

// The flags `render` and `bank` share: which samples, and from which distribution.
struct DistributionFlags {
  uint64_t count = 1, start = 1, seed = 1;
  std::string shard = "0/1", gaze = "0,0,30,30", camera = "0,0,20,40";
  double pca_scale = 1.0;
  std::string hdr, assets, preset = "balanced";
  std::string scene = "unityeyes", capture;  // capture empty: the scene's
  CLI::Option *gaze_opt = nullptr, *camera_opt = nullptr;

  void Add(CLI::App* cmd);
  // The values as the jobs take them; errors name the flag.
  Status Parse(IndexSet* indices, SceneOptions* scene, Preset* preset) const;
};

// A check for an unsigned flag (core/index_set.h ParseUnsigned): "-1" is refused with the flag's
// name, not wrapped to 2^64 - 1 by the conversion.
inline CLI::Validator UnsignedAtMost(uint64_t max) {
  return CLI::Validator(
      [max](std::string& text) {
        auto v = ParseUnsigned(text, max);
        return v.ok() ? std::string() : v.message();
      },
      "UINT");
}

// A "WxH" flag value; errors name the flag.
StatusOr<cv::Size> ParseSizeFlag(const std::string& text, const std::string& flag);

}  // namespace gazebank::synth::cli
