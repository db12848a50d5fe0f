// SPDX-License-Identifier: MIT
#include "core/image_io.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstring>

#include <fmt/format.h>

#include "core/file_io.h"

namespace gazebank {

std::string ImageTruncation(std::string_view b) {
  const auto starts = [&](std::string_view magic) { return b.substr(0, magic.size()) == magic; };
  // Encoders may pad after the end marker; look for it near the end only.
  const size_t tail = std::min<size_t>(b.size(), 4096);
  const std::string_view end = b.substr(b.size() - tail);
  if (starts("\xFF\xD8\xFF")) {
    if (end.rfind("\xFF\xD9") == std::string_view::npos)
      return "a truncated JPEG (no end-of-image marker)";
  } else if (starts("\x89PNG\r\n\x1A\n")) {
    if (end.rfind("IEND") == std::string_view::npos) return "a truncated PNG (no IEND chunk)";
  }
  return "";
}

StatusOr<cv::Mat> ReadImageFile(const std::filesystem::path& path, int flags) {
  GB_ASSIGN_OR_RETURN(const std::string bytes, ReadFile(path));
  if (const std::string why = ImageTruncation(bytes); !why.empty())
    return Status::Error(fmt::format("{}: {}", path.string(), why));
  cv::Mat img;
  try {
    img = cv::imdecode(
        cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data())),
        flags);
  } catch (const cv::Exception& e) {
    return Status::Error(fmt::format("{}: cannot decode the image ({})", path.string(), e.what()));
  }
  if (img.empty()) return Status::Error(fmt::format("{}: cannot decode the image", path.string()));
  return img;
}

}  // namespace gazebank
