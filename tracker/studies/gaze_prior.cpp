// SPDX-License-Identifier: MIT
#include "tracker/studies/gaze_prior.h"

#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "core/angles.h"
#include "core/file_io.h"
#include "core/index_set.h"
#include "tracker/sources/dataset.h"

namespace gazebank::tracker {

namespace {

StatusOr<ImageGroups> ParseRanges(const std::string& spec) {
  ImageGroups g;
  std::stringstream in(spec);
  std::string part;
  while (std::getline(in, part, ',')) {
    const size_t dash = part.find('-');
    if (dash == std::string::npos)
      return Status::Error(fmt::format("'{}': expected a range LO-HI of file-name numbers", part));
    auto lo = ParseUnsigned(part.substr(0, dash), kMaxSampleIndex);
    auto hi = ParseUnsigned(part.substr(dash + 1), kMaxSampleIndex);
    if (!lo.ok() || !hi.ok() || *lo > *hi)
      return Status::Error(fmt::format("'{}': expected LO-HI with LO <= HI", part));
    g.ranges.push_back({part, *lo, *hi});
  }
  if (g.ranges.empty()) return Status::Error("no range given");
  return g;
}

StatusOr<ImageGroups> ParseList(const std::filesystem::path& path) {
  GB_ASSIGN_OR_RETURN(const std::string text, ReadFile(path));
  ImageGroups g;
  std::stringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream words(line);
    std::string stem, group;
    if (!(words >> stem >> group))
      return Status::Error(fmt::format("{}:{}: expected 'STEM GROUP'", path.string(), n));
    g.listed[stem] = group;
  }
  if (g.listed.empty()) return Status::Error(path.string() + ": no 'STEM GROUP' lines");
  return g;
}

}  // namespace

PitchYaw CropGaze(const BankRecord& record) {
  return PitchYawFromVector(
      glm::dvec3(record.gaze_in_crop[0], record.gaze_in_crop[1], record.gaze_in_crop[2]));
}

std::vector<std::string> ImageGroups::Of(const std::filesystem::path& image) const {
  std::vector<std::string> out;
  if (const auto it = listed.find(image.stem().string()); it != listed.end())
    out.push_back(it->second);
  if (const auto number = NumericStem(image))
    for (const Range& r : ranges)
      if (*number >= r.lo && *number <= r.hi) out.push_back(r.name);
  return out;
}

std::vector<std::string> ImageGroups::Names() const {
  std::vector<std::string> out;
  for (const Range& r : ranges) out.push_back(r.name);
  std::vector<std::string> listed_names;
  for (const auto& [stem, group] : listed) listed_names.push_back(group);
  std::sort(listed_names.begin(), listed_names.end());
  listed_names.erase(std::unique(listed_names.begin(), listed_names.end()), listed_names.end());
  out.insert(out.end(), listed_names.begin(), listed_names.end());
  return out;
}

StatusOr<ImageGroups> ParseImageGroups(const std::string& spec) {
  if (!spec.empty() && spec[0] == '@') return ParseList(spec.substr(1));
  return ParseRanges(spec);
}

std::vector<NearestGazeSummary> SummariseNearestGaze(const Bank& bank, const RealismResult& result,
                                                     const ImageGroups& groups) {
  struct Values {
    std::vector<double> error, pitch, yaw;
  };
  std::map<std::string, Values> by_group;
  for (const RealismPair& p : result.pairs) {
    const PitchYaw py = CropGaze(bank.record(p.row));
    std::vector<std::string> names = groups.Of(p.image);
    names.push_back("all");
    for (const std::string& name : names) {
      Values& v = by_group[name];
      v.error.push_back(p.pixel_error);
      v.pitch.push_back(RadToDeg(py.pitch_rad));
      v.yaw.push_back(RadToDeg(py.yaw_rad));
    }
  }
  std::vector<std::string> order = {"all"};
  for (const std::string& n : groups.Names()) order.push_back(n);
  std::vector<NearestGazeSummary> out;
  for (const std::string& name : order) {
    NearestGazeSummary s;
    s.group = name;
    const Values& v = by_group[name];
    s.n = v.error.size();
    if (s.n > 0) {
      const ErrorSummary pitch = Summarise(v.pitch), yaw = Summarise(v.yaw);
      s.mean_pixel_error = Summarise(v.error).mean;
      s.mean_pitch_deg = pitch.mean;
      s.median_pitch_deg = pitch.median;
      s.mean_yaw_deg = yaw.mean;
      s.median_yaw_deg = yaw.median;
    }
    out.push_back(s);
  }
  return out;
}

nlohmann::json NearestGazeJson(const NearestGazeSummary& s) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  return {{"group", s.group},
          {"n", s.n},
          {"mean_pixel_error", num(s.mean_pixel_error)},
          {"mean_pitch_deg", num(s.mean_pitch_deg)},
          {"median_pitch_deg", num(s.median_pitch_deg)},
          {"mean_yaw_deg", num(s.mean_yaw_deg)},
          {"median_yaw_deg", num(s.median_yaw_deg)}};
}

}  // namespace gazebank::tracker
