// SPDX-License-Identifier: MIT
// `gazebank heatmap --csv F (--profile P | --screen ...) --out PNG [--background IMG]`: where a
// recording looked, as fixation heat over the screen (tracker/screen/heatmap.h). The picture (and
// the fixations, with --fixations) are written whole or not at all.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <string>

#include <fmt/format.h>

#include "app/camera_flags.h"
#include "app/commands.h"
#include "core/exit_code.h"
#include "core/file_io.h"
#include "core/image_io.h"
#include "core/log.h"
#include "tracker/screen/heatmap.h"

namespace gazebank::app {
namespace {

// The picture: `background` (BGR, resized to the screen's pixels; empty: dark grey with the
// camera's place marked when it is on the screen) with the heat over it, colour-mapped and
// translucent where it is faint, and `caption` written along the bottom.
cv::Mat RenderHeatmap(const tracker::ScreenGeometry& s, const cv::Mat& density,
                      const cv::Mat& background, const std::string& caption) {
  const cv::Size size(s.width_px, s.height_px);
  cv::Mat picture;
  if (!background.empty()) {
    cv::resize(background, picture, size, 0, 0, cv::INTER_AREA);
  } else {
    picture = cv::Mat(size, CV_8UC3, cv::Scalar(48, 48, 48));
    // The lens, where the camera sits in the screen's plane (on its top edge by default).
    const glm::dvec2 lens = s.MmToPx(s.MmOf(glm::dvec3(0.0)));
    const cv::Point c(static_cast<int>(std::lround(lens.x)),
                      std::clamp(static_cast<int>(std::lround(lens.y)), 0, size.height - 1));
    if (c.x >= 0 && c.x < size.width) {
      // A triangle pointing at the lens (from inside the screen), and its name.
      const int r = std::max(6, size.width / 120), d = c.y > size.height / 2 ? -2 * r : 2 * r;
      const std::vector<cv::Point> tri = {c, c + cv::Point(-r, d), c + cv::Point(r, d)};
      cv::polylines(picture, tri, true, cv::Scalar(200, 200, 200), 2, cv::LINE_AA);
      cv::putText(picture, "camera", c + cv::Point(r + 6, d), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                  cv::Scalar(200, 200, 200), 1, cv::LINE_AA);
    }
  }
  double max_heat = 0;
  if (!density.empty()) cv::minMaxLoc(density, nullptr, &max_heat);
  if (max_heat > 0) {
    cv::Mat heat;
    cv::resize(density, heat, size, 0, 0, cv::INTER_LINEAR);
    heat /= max_heat;
    cv::Mat heat8, colour;
    heat.convertTo(heat8, CV_8U, 255.0);
    cv::applyColorMap(heat8, colour, cv::COLORMAP_JET);
    for (int y = 0; y < size.height; ++y) {
      const float* hrow = heat.ptr<float>(y);
      const cv::Vec3b* crow = colour.ptr<cv::Vec3b>(y);
      cv::Vec3b* prow = picture.ptr<cv::Vec3b>(y);
      for (int x = 0; x < size.width; ++x) {
        // Faint heat fades out, so the background shows where little was looked at.
        const float a = hrow[x] < 0.03f ? 0.f : 0.75f * std::min(1.f, std::sqrt(hrow[x]) * 1.2f);
        for (int ch = 0; ch < 3; ++ch)
          prow[x][ch] = cv::saturate_cast<uint8_t>((1 - a) * prow[x][ch] + a * crow[x][ch]);
      }
    }
  }
  if (!caption.empty()) {
    const double scale = std::max(0.4, size.height / 1080.0 * 0.8);
    const cv::Point at(10, size.height - static_cast<int>(14 * scale));
    cv::putText(picture, caption, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3,
                cv::LINE_AA);
    cv::putText(picture, caption, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 1,
                cv::LINE_AA);
  }
  return picture;
}

struct HeatmapFlags {
  std::string csv, profile, out, background, fixations;
  ScreenFlags screen;
  tracker::FixationOptions fixation;
  double sigma_deg = 1.5, min_fixation_ms = 100;
};

StatusOr<ExitCode> RunHeatmap(const HeatmapFlags& f) {
  bool usage = false;
  auto choice = ChooseScreen(f.screen, f.profile, &usage);
  if (!choice.ok()) {
    if (usage) return UsageError(choice.status());
    return choice.status();
  }
  if (!choice->screen)
    return UsageError(Status::Error(
        "which screen? give --profile (a calibration profile) or --screen with its geometry"));
  tracker::FixationOptions fixation = f.fixation;
  fixation.min_duration_s = f.min_fixation_ms / 1000;
  if (Status s = fixation.Check(); !s.ok()) return UsageError(s);
  if (!(f.sigma_deg > 0)) return UsageError(Status::Error("--sigma-deg must be positive"));
  const std::string ext = std::filesystem::path(f.out).extension().string();
  if (ext != ".png" && ext != ".PNG")
    return UsageError(Status::Error("--out: expected a .png file"));
  const tracker::ScreenGeometry& screen = *choice->screen;
  cv::Mat background;
  if (!f.background.empty()) {
    GB_ASSIGN_OR_RETURN(background, ReadImageFile(f.background, cv::IMREAD_COLOR));
  }

  const tracker::CalibrationProfile* profile = choice->profile ? &*choice->profile : nullptr;
  GB_ASSIGN_OR_RETURN(const tracker::TrackCsvPoints points,
                      tracker::ReadTrackCsvPoints(f.csv, screen, profile));
  int with_point = 0, on_screen = 0;
  for (const auto& s : points.samples) {
    with_point += s.px.has_value();
    on_screen += s.px && screen.ContainsPx(*s.px);
  }
  GB_LOG_INFO("{}: {} frames, {} with a point of gaze ({} on the screen), {}", f.csv,
              points.samples.size(), with_point, on_screen,
              points.from_screen_columns ? "from its screen columns"
                                         : "computed from its gaze and head pose with the profile");
  if (with_point == 0)
    return Status::Error(f.csv +
                         ": no frame has a point of gaze (no face, or no gaze ray meets "
                         "the screen's plane): nothing to draw");
  const double distance = tracker::ViewingDistanceMm(points.samples, fixation);
  const double px_per_deg = tracker::PxPerDegree(screen, distance);
  const auto fixations = tracker::DetectFixations(
      points.samples, fixation.dispersion_deg * px_per_deg, fixation, screen);
  double total_s = 0, shown_s = 0;
  int shown = 0;
  for (const auto& x : fixations) {
    total_s += x.duration_s();
    if (x.on_screen) shown_s += x.duration_s(), ++shown;
  }
  GB_LOG_INFO(
      "viewing distance {:.0f} mm ({:.1f} px/deg): {} fixations ({} on the screen, {:.1f} s of "
      "{:.1f} s fixating)",
      distance, px_per_deg, fixations.size(), shown, shown_s, total_s);
  if (shown < static_cast<int>(fixations.size()))
    GB_LOG_WARN("{} of {} fixations lie off the screen and are not drawn", fixations.size() - shown,
                fixations.size());

  const cv::Mat density = tracker::HeatDensity(screen, fixations, f.sigma_deg * px_per_deg);
  const std::string caption = fmt::format("{}: {} fixations on screen ({:.1f} s), {} off", f.csv,
                                          shown, shown_s, fixations.size() - shown);
  const cv::Mat picture = RenderHeatmap(screen, density, background, caption);
  std::vector<uchar> png;
  if (!cv::imencode(".png", picture, png)) return Status::Error("could not encode the PNG");
  if (!f.fixations.empty())
    GB_RETURN_IF_ERROR(WriteFileAtomic(f.fixations, tracker::FixationsCsv(fixations)));
  GB_RETURN_IF_ERROR(WriteFileAtomic(f.out, std::as_bytes(std::span(png.data(), png.size()))));
  GB_LOG_INFO("wrote {} ({} x {} px)", f.out, picture.cols, picture.rows);
  return kExitOk;
}

}  // namespace

Runner RegisterHeatmap(CLI::App& app) {
  auto f = std::make_shared<HeatmapFlags>();
  auto* cmd = app.add_subcommand(
      "heatmap", "draw where a recording looked (a track CSV) as fixation heat over the screen");
  cmd->add_option("--csv", f->csv, "the CSV of `gazebank track`")->required();
  cmd->add_option("--profile", f->profile,
                  "a calibration profile: its screen, and its correction for a CSV tracked "
                  "without one");
  cmd->add_option("--out", f->out, "the picture (.png), the screen's size in pixels")->required();
  cmd->add_option("--background", f->background,
                  "an image of what was on the screen (resized to it; default dark grey)");
  cmd->add_option("--fixations", f->fixations, "also write the fixations as CSV here");
  cmd->add_option("--dispersion-deg", f->fixation.dispersion_deg,
                  "the widest a fixation may spread, deg of visual angle")
      ->capture_default_str();
  cmd->add_option("--min-fixation-ms", f->min_fixation_ms, "shortest fixation, ms")
      ->capture_default_str();
  cmd->add_option("--sigma-deg", f->sigma_deg, "the heat's spread around a fixation, deg")
      ->capture_default_str();
  f->screen.Add(cmd);
  return [f] { return ExitCodeOf(RunHeatmap(*f)); };
}

}  // namespace gazebank::app
