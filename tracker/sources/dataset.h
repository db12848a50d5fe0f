// SPDX-License-Identifier: MIT
// A folder of rendered samples in the UnityEyes layout (ours or the original tool's):
// <stem>.json beside <stem>.jpg or <stem>.png, dataset.json ignored. Listed in numeric stem order
// (1, 2, ..., 10), then other stems alphabetically.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "core/status.h"

namespace gazebank::tracker {

struct SampleFiles {
  std::filesystem::path json, image;  // image empty when none sits beside the JSON
};

StatusOr<std::vector<SampleFiles>> ListSamples(const std::filesystem::path& dir);

// A file name's stem as a number ("0042.jpg" -> 42), or none when the stem is not all digits
// (or does not fit in 64 bits). The listings below put numeric stems first, in numeric order.
std::optional<uint64_t> NumericStem(const std::filesystem::path& file);

// Image files (.jpg, .jpeg, .png) of a folder, sorted by name.
StatusOr<std::vector<std::filesystem::path>> ListImages(const std::filesystem::path& dir);

}  // namespace gazebank::tracker
