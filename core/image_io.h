// SPDX-License-Identifier: MIT
// Reading images that come from outside (real eyes for `eval realism`, folders for `track`):
// whole or not at all. OpenCV's decoders fill a truncated JPEG's missing rows with grey and
// return it as if whole (libjpeg only warns), which would be scored or tracked as a real eye; a
// JPEG without its end-of-image marker, or a PNG without its IEND chunk, is refused here.
#pragma once

#include <opencv2/core/mat.hpp>

#include <filesystem>
#include <string_view>

#include "core/status.h"

namespace gazebank {

// "" when `bytes` end as a complete JPEG or PNG (other formats are left to the decoder), else why
// not.
std::string ImageTruncation(std::string_view bytes);

// Reads and decodes `path` (cv::IMREAD_* `flags`); an error names the file and says whether it
// is missing, truncated or not decodable.
StatusOr<cv::Mat> ReadImageFile(const std::filesystem::path& path, int flags);

}  // namespace gazebank
