// SPDX-License-Identifier: MIT
// Where a recording looked on the screen: the per-frame points of gaze of a `track` CSV, grouped
// into fixations, drawn as heat over the screen (`gazebank heatmap`).
//
// Fixations by dispersion threshold (I-DT; Salvucci and Goldberg, ETRA 2000): a run of samples
// lasting at least `min_duration_s` whose dispersion, (max x - min x) + (max y - min y) in screen
// pixels, stays within `dispersion_deg` of visual angle at the viewing distance is one fixation,
// grown while the next sample keeps it within; a sample that fits no such run is a saccade (or
// noise) and is dropped. A frame without a point (no face, a blink past the hold, a ray that
// misses the screen's plane) or a gap over `max_gap_s` ends a run. The heat is the sum over
// fixations of a Gaussian of `sigma_deg` centred on each, weighted by its duration. The picture
// is drawn by `gazebank heatmap` (app/heatmap_command.cpp).
#pragma once

#include <glm/vec2.hpp>
#include <opencv2/core/mat.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/status.h"
#include "tracker/screen/calibration.h"
#include "tracker/screen/screen.h"

namespace gazebank::tracker {

// One frame's point of gaze on the screen (px from its top-left corner; may lie off the screen).
struct ScreenSample {
  double timestamp_s = 0;
  std::optional<glm::dvec2> px;  // none: no point this frame
  double distance_mm = 0;        // from the eyes to the point (0: unknown)
};

// The points of gaze of a `track` CSV (one per frame: the first face listed with a point). A CSV
// with the screen columns (`track --screen` or `--profile`) gives its points as they are, mapped
// from its pixels by mm onto `screen` (so a CSV tracked for one screen size draws on another);
// a CSV without them needs `profile`: each eye's gaze is corrected by it and carried from the
// eyeball centres of the CSV's head pose to the profile's screen. An error names the file and
// line (missing columns, a cell that is not a number).
struct TrackCsvPoints {
  std::vector<ScreenSample> samples;
  bool from_screen_columns = false;
  int rows = 0;  // data rows read
};
StatusOr<TrackCsvPoints> ReadTrackCsvPoints(const std::filesystem::path& csv,
                                            const ScreenGeometry& screen,
                                            const CalibrationProfile* profile);

struct FixationOptions {
  double dispersion_deg = 1.5;  // webcam gaze is noisier than a lab tracker's (1 deg there)
  double min_duration_s = 0.1;
  double max_gap_s = 0.1;
  double default_distance_mm = 600;  // when the samples carry none
  Status Check() const;
};

struct Fixation {
  double start_s = 0, end_s = 0;
  glm::dvec2 px{0.0};  // the mean of its samples
  int samples = 0;
  bool on_screen = false;
  double duration_s() const { return end_s - start_s; }
};

// Screen pixels per degree of visual angle at `distance_mm` (the mean of the two axes).
double PxPerDegree(const ScreenGeometry& screen, double distance_mm);

// The viewing distance of the samples (median of those that carry one, else the default).
double ViewingDistanceMm(const std::vector<ScreenSample>& samples, const FixationOptions& options);

// Fixations in time order (`dispersion_px` is the threshold in screen pixels).
std::vector<Fixation> DetectFixations(const std::vector<ScreenSample>& samples,
                                      double dispersion_px, const FixationOptions& options,
                                      const ScreenGeometry& screen);

// The heat over the screen (CV_32F, screen px / `downscale` in each axis): each fixation's
// duration spread as a Gaussian of `sigma_px` screen pixels.
cv::Mat HeatDensity(const ScreenGeometry& screen, const std::vector<Fixation>& fixations,
                    double sigma_px, int downscale = 4);

// The fixations as CSV: start_s, end_s, duration_ms, x_px, y_px, samples, on_screen.
std::string FixationsCsv(const std::vector<Fixation>& fixations);

}  // namespace gazebank::tracker
