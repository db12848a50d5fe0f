// SPDX-License-Identifier: MIT
#include "tracker/screen/heatmap.h"

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <numbers>
#include <string_view>

#include "core/file_io.h"
#include "tracker/face/head_pose.h"

namespace gazebank::tracker {

namespace {

std::vector<std::string_view> SplitCells(std::string_view line) {
  std::vector<std::string_view> cells;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    cells.push_back(line.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

std::optional<double> ParseNumber(std::string_view cell) {
  while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.remove_suffix(1);
  while (!cell.empty() && cell.front() == ' ') cell.remove_prefix(1);
  if (cell.empty()) return std::nullopt;
  double v = 0;
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (ec != std::errc() || end != cell.data() + cell.size()) return std::nullopt;
  return v;
}

using Columns = std::map<std::string, size_t, std::less<>>;
using RowValues = std::map<std::string_view, double, std::less<>>;

// The columns a track CSV must have for its points: its screen columns, or (with a profile) the
// gaze and head pose to compute them from. `*from_screen` says which.
StatusOr<Columns> PointColumns(const Columns& column, const std::string& name,
                               const CalibrationProfile* profile, bool* from_screen) {
  *from_screen = column.count("screen_x_mm") && column.count("screen_y_mm");
  Columns at;
  auto need = [&](std::initializer_list<const char*> names) -> Status {
    std::string missing;
    for (const char* c : names) {
      if (auto it = column.find(c); it != column.end())
        at[c] = it->second;
      else
        missing += (missing.empty() ? "" : ", ") + std::string(c);
    }
    if (missing.empty()) return Status::Ok();
    return Status::Error(
        fmt::format("{}: not a `gazebank track` CSV (no column {})", name, missing));
  };
  GB_RETURN_IF_ERROR(need({"frame", "timestamp", "success", "pose_Tx", "pose_Ty", "pose_Tz"}));
  if (*from_screen) {
    GB_RETURN_IF_ERROR(need({"screen_x_mm", "screen_y_mm"}));
  } else {
    if (!profile)
      return Status::Error(
          name +
          ": has no point-of-gaze columns (tracked without --screen or --profile); give "
          "--profile to compute them from its gaze and head pose");
    GB_RETURN_IF_ERROR(need({"gaze_0_x", "gaze_0_y", "gaze_0_z", "gaze_1_x", "gaze_1_y", "gaze_1_z",
                             "pose_Rx", "pose_Ry", "pose_Rz"}));
  }
  return at;
}

// A face row's point of gaze into its frame's sample: from the screen columns, or from each
// eye's gaze (corrected by `profile`) and the head pose's eyeball centres.
void AddRowPoint(const RowValues& v, const ScreenGeometry& screen,
                 const CalibrationProfile* profile, bool from_screen, ScreenSample* s) {
  auto val = [&v](std::string_view c) { return v.find(c)->second; };
  const glm::dvec3 t(val("pose_Tx"), val("pose_Ty"), val("pose_Tz"));
  const bool has_pose = t != glm::dvec3(0.0) && std::isfinite(glm::length(t));
  if (from_screen) {
    const glm::dvec2 mm(val("screen_x_mm"), val("screen_y_mm"));
    if (!std::isfinite(mm.x) || !std::isfinite(mm.y)) return;
    s->px = screen.MmToPx(mm);
    if (has_pose) s->distance_mm = t.z;
    return;
  }
  if (!has_pose) return;
  HeadPose pose;
  pose.translation_mm = t;
  pose.rotation = RotationFromEulerXYZ(val("pose_Rx"), val("pose_Ry"), val("pose_Rz"));
  const std::array<glm::dvec3, 2> centres = EyeballCentresInCamera(pose);
  std::array<std::optional<glm::dvec3>, 2> gaze;
  for (int e = 0; e < 2; ++e) {
    const std::string p = fmt::format("gaze_{}_", e);
    const glm::dvec3 g(val(p + "x"), val(p + "y"), val(p + "z"));
    const double len = glm::length(g);
    if (len > 0.5 && std::isfinite(len)) gaze[e] = profile->Correct(e, g / len);
  }
  const PointOfGaze pog = ComputePointOfGaze(screen, centres, gaze);
  if (pog.combined) {
    s->px = pog.combined->px;
    s->distance_mm = pog.combined->distance_mm;
  }
}

}  // namespace

StatusOr<TrackCsvPoints> ReadTrackCsvPoints(const std::filesystem::path& csv,
                                            const ScreenGeometry& screen,
                                            const CalibrationProfile* profile) {
  GB_RETURN_IF_ERROR(screen.Check().WithContext("screen"));
  GB_ASSIGN_OR_RETURN(const std::string text, ReadFile(csv));
  const std::string name = csv.string();
  std::string_view rest(text);
  auto next_line = [&]() -> std::optional<std::string_view> {
    if (rest.empty()) return std::nullopt;
    const size_t nl = rest.find('\n');
    std::string_view line = rest.substr(0, nl);
    rest = nl == std::string_view::npos ? std::string_view() : rest.substr(nl + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return line;
  };
  const auto header_line = next_line();
  if (!header_line || header_line->empty())
    return Status::Error(name + ": empty, expected a `gazebank track` CSV");
  Columns column;
  {
    const auto cells = SplitCells(*header_line);
    for (size_t i = 0; i < cells.size(); ++i) column.emplace(std::string(cells[i]), i);
  }
  TrackCsvPoints out;
  GB_ASSIGN_OR_RETURN(const Columns at,
                      PointColumns(column, name, profile, &out.from_screen_columns));
  int line_no = 1;
  double last_frame = -1;
  while (auto line = next_line()) {
    ++line_no;
    if (line->empty()) continue;
    const auto cells = SplitCells(*line);
    if (cells.size() != column.size())
      return Status::Error(fmt::format("{}:{}: {} cells, the header has {}", name, line_no,
                                       cells.size(), column.size()));
    RowValues v;
    for (const auto& [c, i] : at) {
      const auto x = ParseNumber(cells[i]);
      if (!x)
        return Status::Error(
            fmt::format("{}:{}: {} is not a number ({:?})", name, line_no, c, cells[i]));
      v[c] = *x;
    }
    ++out.rows;
    const double frame = v.find("frame")->second, timestamp = v.find("timestamp")->second;
    if (frame != last_frame) {
      if (!std::isfinite(timestamp) ||
          (!out.samples.empty() && timestamp < out.samples.back().timestamp_s))
        return Status::Error(
            fmt::format("{}:{}: timestamps must be finite and not go back", name, line_no));
      out.samples.push_back({.timestamp_s = timestamp, .px = std::nullopt});
      last_frame = frame;
    }
    ScreenSample& s = out.samples.back();
    if (s.px || v.find("success")->second == 0)
      continue;  // one face per frame: the first with a point
    AddRowPoint(v, screen, profile, out.from_screen_columns, &s);
  }
  if (out.rows == 0) return Status::Error(name + ": no rows after the header");
  return out;
}

Status FixationOptions::Check() const {
  if (!(dispersion_deg > 0) || !std::isfinite(dispersion_deg))
    return Status::Error("the fixation dispersion must be a positive angle");
  if (!(min_duration_s >= 0) || !std::isfinite(min_duration_s))
    return Status::Error("the minimum fixation duration must be >= 0");
  if (!(max_gap_s >= 0) || !std::isfinite(max_gap_s))
    return Status::Error("the largest gap must be >= 0");
  if (!(default_distance_mm > 0) || !std::isfinite(default_distance_mm))
    return Status::Error("the viewing distance must be positive");
  return Status::Ok();
}

double PxPerDegree(const ScreenGeometry& s, double distance_mm) {
  const double mm_per_deg = distance_mm * std::tan(std::numbers::pi / 180.0);
  return 0.5 * mm_per_deg * (s.width_px / s.width_mm + s.height_px / s.height_mm);
}

double ViewingDistanceMm(const std::vector<ScreenSample>& samples, const FixationOptions& o) {
  std::vector<double> d;
  for (const ScreenSample& s : samples)
    if (s.px && s.distance_mm > 0 && std::isfinite(s.distance_mm)) d.push_back(s.distance_mm);
  if (d.empty()) return o.default_distance_mm;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

std::vector<Fixation> DetectFixations(const std::vector<ScreenSample>& samples,
                                      double dispersion_px, const FixationOptions& o,
                                      const ScreenGeometry& screen) {
  std::vector<Fixation> out;
  // Runs of consecutive frames with a finite point and no gap over max_gap_s.
  size_t i = 0;
  const size_t n = samples.size();
  auto usable = [&](size_t k) {
    return samples[k].px && std::isfinite(samples[k].px->x) && std::isfinite(samples[k].px->y);
  };
  while (i < n) {
    if (!usable(i)) {
      ++i;
      continue;
    }
    size_t end = i + 1;
    while (end < n && usable(end) &&
           samples[end].timestamp_s - samples[end - 1].timestamp_s <= o.max_gap_s)
      ++end;
    // I-DT over samples [i, end).
    size_t a = i;
    while (a < end) {
      // The smallest window lasting min_duration_s.
      size_t b = a;
      while (b < end && samples[b].timestamp_s - samples[a].timestamp_s < o.min_duration_s) ++b;
      if (b == end) break;
      glm::dvec2 lo = *samples[a].px, hi = lo;
      for (size_t k = a; k <= b; ++k) {
        lo = glm::min(lo, *samples[k].px);
        hi = glm::max(hi, *samples[k].px);
      }
      if ((hi.x - lo.x) + (hi.y - lo.y) > dispersion_px) {
        ++a;
        continue;
      }
      while (b + 1 < end) {
        const glm::dvec2 p = *samples[b + 1].px;
        const glm::dvec2 l = glm::min(lo, p), h = glm::max(hi, p);
        if ((h.x - l.x) + (h.y - l.y) > dispersion_px) break;
        lo = l, hi = h, ++b;
      }
      Fixation f;
      f.start_s = samples[a].timestamp_s;
      f.end_s = samples[b].timestamp_s;
      f.samples = static_cast<int>(b - a + 1);
      for (size_t k = a; k <= b; ++k) f.px += *samples[k].px;
      f.px /= static_cast<double>(f.samples);
      f.on_screen = screen.ContainsPx(f.px);
      out.push_back(f);
      a = b + 1;
    }
    i = end;
  }
  return out;
}

cv::Mat HeatDensity(const ScreenGeometry& s, const std::vector<Fixation>& fixations,
                    double sigma_px, int downscale) {
  downscale = std::max(1, downscale);
  const int w = std::max(1, s.width_px / downscale), h = std::max(1, s.height_px / downscale);
  cv::Mat density(h, w, CV_32F, cv::Scalar(0));
  const double sx = static_cast<double>(w) / s.width_px, sy = static_cast<double>(h) / s.height_px;
  const double sigma = std::max(0.5, sigma_px * 0.5 * (sx + sy));
  const int reach = static_cast<int>(std::ceil(3 * sigma));
  for (const Fixation& f : fixations) {
    const double cx = f.px.x * sx - 0.5, cy = f.px.y * sy - 0.5;  // pixel centres at +0.5
    if (!std::isfinite(cx) || !std::isfinite(cy) || f.duration_s() <= 0) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(cx)) - reach),
              x1 = std::min(w - 1, static_cast<int>(std::ceil(cx)) + reach),
              y0 = std::max(0, static_cast<int>(std::floor(cy)) - reach),
              y1 = std::min(h - 1, static_cast<int>(std::ceil(cy)) + reach);
    for (int y = y0; y <= y1; ++y) {
      float* row = density.ptr<float>(y);
      for (int x = x0; x <= x1; ++x) {
        const double r2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
        row[x] += static_cast<float>(f.duration_s() * std::exp(-0.5 * r2 / (sigma * sigma)));
      }
    }
  }
  return density;
}

std::string FixationsCsv(const std::vector<Fixation>& fixations) {
  std::string out = "start_s,end_s,duration_ms,x_px,y_px,samples,on_screen\n";
  for (const Fixation& f : fixations)
    out += fmt::format("{:.3f},{:.3f},{:.0f},{:.1f},{:.1f},{},{}\n", f.start_s, f.end_s,
                       f.duration_s() * 1000, f.px.x, f.px.y, f.samples, f.on_screen ? 1 : 0);
  return out;
}

}  // namespace gazebank::tracker
