// SPDX-License-Identifier: MIT
#include "tracker/sources/dataset.h"

#include <algorithm>
#include <charconv>

#include <fmt/format.h>

namespace gazebank::tracker {
namespace fs = std::filesystem;

namespace {

Status CheckDir(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return Status::Error(fmt::format("{}: no such folder", dir.string()));
  if (!fs::is_directory(dir, ec))
    return Status::Error(fmt::format("{}: not a folder", dir.string()));
  return Status::Ok();
}

// Numeric stems first, in numeric order; the rest by name.
bool StemLess(const fs::path& a, const fs::path& b) {
  const std::optional<uint64_t> na = NumericStem(a), nb = NumericStem(b);
  if (na.has_value() != nb.has_value()) return na.has_value();
  if (na && *na != *nb) return *na < *nb;
  return a.stem().string() < b.stem().string();
}

bool IsImage(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png";
}

}  // namespace

std::optional<uint64_t> NumericStem(const fs::path& file) {
  const std::string s = file.stem().string();
  uint64_t n = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), n);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return n;
}

StatusOr<std::vector<SampleFiles>> ListSamples(const fs::path& dir) {
  GB_RETURN_IF_ERROR(CheckDir(dir));
  std::vector<fs::path> jsons;
  for (const auto& e : fs::directory_iterator(dir)) {
    const fs::path& p = e.path();
    if (e.is_regular_file() && p.extension() == ".json" && p.filename() != "dataset.json" &&
        p.filename().string()[0] != '.')
      jsons.push_back(p);
  }
  std::sort(jsons.begin(), jsons.end(), StemLess);
  std::vector<SampleFiles> out;
  out.reserve(jsons.size());
  for (const fs::path& j : jsons) {
    SampleFiles s{j, {}};
    for (const char* ext : {".jpg", ".png", ".jpeg"}) {
      fs::path img = j;
      img.replace_extension(ext);
      if (fs::exists(img)) {
        s.image = img;
        break;
      }
    }
    out.push_back(std::move(s));
  }
  return out;
}

StatusOr<std::vector<fs::path>> ListImages(const fs::path& dir) {
  GB_RETURN_IF_ERROR(CheckDir(dir));
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && IsImage(e.path()) && e.path().filename().string()[0] != '.')
      out.push_back(e.path());
  std::sort(out.begin(), out.end(), StemLess);
  return out;
}

}  // namespace gazebank::tracker
