// SPDX-License-Identifier: MIT
// `gazebank bank-build`: a bank from a folder of rendered images + UnityEyes JSON (ours or the
// original tool's), each aligned by its own corner landmarks (core/eye_crop.h) exactly as the
// tracker aligns a live eye. Right-eye samples are mirrored into the left-eye space.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/bank.h"
#include "core/status.h"

namespace gazebank::tracker {

struct BankBuildOptions {
  std::filesystem::path images_dir;
  std::filesystem::path out;
  CropGeometry crop = CropGeometry::Paper();
  std::optional<cv::Size> image_size;  // for original UnityEyes files (else read from images)
  bool progress = true;
};

struct BankBuildResult {
  uint64_t added = 0;
  std::vector<std::pair<std::filesystem::path, std::string>> skipped;  // file, reason
};

StatusOr<BankBuildResult> BuildBankFromImages(const BankBuildOptions& options);

}  // namespace gazebank::tracker
