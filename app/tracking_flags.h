// SPDX-License-Identifier: MIT
// The "Bank and search" group that the tracking commands (`track`, `live`) share: --bank,
// --assets, --k, the index's tracking options (app/index_flags.h) and --pose-match.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "app/camera_flags.h"
#include "app/index_flags.h"
#include "tracker/gaze/pipeline.h"

namespace gazebank::app {

struct TrackingBankFlags {
  std::string bank, assets;  // empty bank: the default bank of `assets`' pack
  int k = tracker::kDefaultNeighbours;
  IndexFlags index = IndexFlags::ForTracking();
  PoseMatchFlags pose_match;

  void Add(CLI::App* cmd);  // under the kBankGroup heading
};

}  // namespace gazebank::app
