// SPDX-License-Identifier: MIT
#include "tracker/studies/corner_noise_study.h"

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>

#include "core/angles.h"
#include "core/eye_crop.h"
#include "core/eye_sample.h"
#include "core/progress.h"
#include "core/random.h"
#include "tracker/gaze/gaze.h"
#include "tracker/sources/dataset.h"

namespace gazebank::tracker {

Status CornerNoiseOptions::Check() const {
  if (!(sigma >= 0) || !std::isfinite(sigma) || sigma > 1)
    return Status::Error("corner noise must be within 0..1 corner distances");
  if (frames < 1 || frames > 10000) return Status::Error("frames must be within 1..10000");
  if (!(fps > 0) || !std::isfinite(fps)) return Status::Error("fps must be positive");
  if (!std::isfinite(motion) || std::abs(motion) > 100)
    return Status::Error("motion must be within +-100 corner distances per second");
  if (!(sensor_eye_px >= 0) || !std::isfinite(sensor_eye_px) ||
      (sensor_eye_px > 0 && sensor_eye_px < 4))
    return Status::Error("the sensor eye size must be 0 (no rounding) or at least 4 pixels");
  if (!(face_scale > 0) || !std::isfinite(face_scale))
    return Status::Error("face scale must be positive");
  if (k < 1) return Status::Error("k must be >= 1");
  return corner_filter.Check();
}

StatusOr<CornerNoiseResult> EvaluateGazeUnderCornerNoise(const Bank& bank, const KnnIndex& index,
                                                         const std::filesystem::path& dataset,
                                                         const CornerNoiseOptions& o) {
  GB_RETURN_IF_ERROR(o.Check());
  if (bank.size() == 0) return Status::Error("the bank is empty");
  GB_ASSIGN_OR_RETURN(const CornerConvention convention, bank.corner_convention());
  GB_ASSIGN_OR_RETURN(auto files, ListSamples(dataset));
  if (files.empty())
    return Status::Error(fmt::format("{}: no UnityEyes .json samples in it", dataset.string()));
  CornerNoiseResult result;
  std::vector<double> errors, jitters;
  double corner_error_sum = 0;
  size_t corner_error_n = 0;
  ProgressReporter progress(files.size(), {.label = "corner noise", .enabled = o.progress});
  for (size_t s = 0; s < files.size(); ++s) {
    progress.Add();
    const SampleFiles& f = files[s];
    auto sample = ReadEyeSampleFile(f.json);
    if (!sample.ok()) {
      result.invalid.push_back({f.json, sample.message()});
      continue;
    }
    const cv::Mat image = f.image.empty() ? cv::Mat() : cv::imread(f.image.string());
    auto corners = AlignmentCorners(*sample, convention);
    if (image.empty() || !corners.ok()) {
      result.invalid.push_back(
          {f.json, image.empty() ? "no readable image beside it" : corners.message()});
      continue;
    }
    const glm::dvec3 truth = sample->gaze_in_camera;
    const cv::Point2d medial = corners->medial, lateral = corners->lateral;
    const double dist = cv::norm(lateral - medial);
    CornerFilter corner_filter(o.corner_filter);
    GazeFilter gaze_filter(o.gaze_filter);
    // Keyed by the sample's place in the sorted listing: the same folder draws the same noise.
    RandomStream noise(o.seed, s, "corner-noise");
    RandomStream grid_offset(o.seed, s, "corner-grid");
    const double grid = o.sensor_eye_px > 0 ? dist / o.sensor_eye_px : 0.0;  // image px per pixel
    const cv::Point2d offset(grid_offset.Uniform(0, grid), grid_offset.Uniform(0, grid));
    const auto round_to_grid = [&](cv::Point2d p) {
      if (grid <= 0) return p;
      p += offset;
      return cv::Point2d(std::floor(p.x / grid + 0.5) * grid, std::floor(p.y / grid + 0.5) * grid) -
             offset;
    };
    bool have_previous = false;
    glm::dvec3 previous(0, 0, -1);
    for (int t = 0; t < o.frames; ++t) {
      const double time = t / o.fps;
      const cv::Point2d drift(o.motion * dist * time, 0);
      std::array<cv::Point2d, 2> seen;
      for (int c = 0; c < 2; ++c) {
        const cv::Point2d truth_c = (c == 0 ? medial : lateral) + drift;
        seen[c] =
            round_to_grid(truth_c + cv::Point2d(noise.Normal(), noise.Normal()) * (o.sigma * dist));
      }
      if (o.filter_corners) seen = corner_filter.Filter(seen, o.face_scale * dist, time);
      // The drift moved the eye and its corners together; in the still image only the corners'
      // error relative to the eye remains.
      const cv::Point2d m = seen[0] - drift, l = seen[1] - drift;
      corner_error_sum += 0.5 * (cv::norm(m - medial) + cv::norm(l - lateral)) / dist;
      ++corner_error_n;
      auto eye = PrepareEye(image, m, l, corners->eye, bank.crop());
      if (!eye.ok()) continue;  // a corner far off can leave no usable crop: no measurement
      SetMatchDescriptor(bank.descriptor_spec(), &*eye);
      std::vector<std::vector<Neighbor>> found;
      const uint8_t* query = eye->match_data();
      index.Search(QueryBatch(&query, 1), o.k, &found);
      if (found.empty() || found[0].empty()) continue;
      const GazeEstimate est = EstimateGaze(bank, eye->transform, found[0]);
      const glm::dvec3 gaze =
          o.filter_gaze ? gaze_filter.Filter(est.gaze_in_camera, time) : est.gaze_in_camera;
      errors.push_back(RadToDeg(AngularDistanceRad(gaze, truth)));
      if (have_previous) jitters.push_back(RadToDeg(AngularDistanceRad(gaze, previous)));
      previous = gaze;
      have_previous = true;
    }
  }
  progress.Done();
  result.error = Summarise(std::move(errors));
  result.jitter = Summarise(std::move(jitters));
  result.mean_corner_error = corner_error_n ? corner_error_sum / corner_error_n : 0.0;
  return result;
}

}  // namespace gazebank::tracker
