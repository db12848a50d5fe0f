// SPDX-License-Identifier: MIT
// The paper's two measures (section 7), over a bank and a kNN index.
//
// Realism: each real eye image (already an aligned crop of the bank's geometry, e.g. MPIIGaze's
// normalised eyes) is normalised and matched; its pixel error is the mean absolute difference to
// its nearest bank crop, the query exact and the bank side as stored (8-bit). The MPIIGaze eyes
// mix left and right eyes with no label saying which, and a bank holds left eyes only, so each
// image is also matched mirrored and the closer of the two counts: the same as a bank holding
// both eyes.
//
// Gaze: each sample of a labelled folder (UnityEyes layout) is aligned by its own corner
// landmarks, matched, and its gaze error is the angle between the estimate and the label.
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include "core/bank.h"
#include "tracker/gaze/gaze.h"
#include "tracker/search/knn.h"

#include "tracker/gaze/eye_size_match.h"
#include "tracker/gaze/pose_match.h"

namespace gazebank::tracker {

struct RealismOptions {
  bool match_mirrored = true;  // also match each image mirrored; keep the closer
  int batch = 32;              // images per pass over the bank
  bool progress = true;
};

struct RealismPair {
  std::filesystem::path image;
  float pixel_error = 0;  // exact query vs stored neighbour
  uint64_t row = 0;
  bool mirrored = false;
};

struct ErrorSummary {
  uint64_t n = 0;
  double mean = 0, median = 0, p90 = 0;
};
ErrorSummary Summarise(std::vector<double> values);

struct RealismResult {
  std::vector<RealismPair> pairs;
  std::vector<std::pair<std::filesystem::path, std::string>> invalid;  // image, reason
  ErrorSummary summary;
};

StatusOr<RealismResult> EvaluateRealism(const Bank& bank, const KnnIndex& index,
                                        const std::vector<std::filesystem::path>& images,
                                        const RealismOptions& options);

// A contact sheet like the paper's figure 13: rows of (real eye | nearest bank crop) pairs,
// `pairs` of them spread evenly over the results sorted by pixel error (best first), each
// labelled with its error.
cv::Mat RealismSheet(const Bank& bank, const RealismResult& result, int pairs = 24, int scale = 2);

// Head pose in the match (tracker/gaze/pose_match.h), as a study with known truth: each query's own
// head pose (the render's camera pitch and yaw in its stored frame) plus Gaussian noise of
// `noise_deg` per axis, as a pose estimate would have. What this gains is the most that a
// head-pose estimate of that accuracy can add to matching.
struct PoseFilterOptions {
  PoseMatchOptions match;
  double noise_deg = 0;
  uint64_t seed = 1;
};

struct GazeEvalOptions {
  int k = 1;
  int batch = 32;
  PoseFilterOptions pose;
  // The eye's pixel size in the match (tracker/gaze/eye_size_match.h), each query's size being its
  // capture's eye width (sample JSON gazebank.details.capture.eye_px): what a tracker measures
  // from the corners in the frame.
  EyeSizeMatchOptions eye_size;
  std::optional<cv::Size> image_size;  // for original UnityEyes files without extras
  bool progress = true;
};

struct GazeEvalSample {
  std::filesystem::path json;
  double error_deg = 0;
  float pixel_error = 0;
  double true_pitch_deg = 0, true_yaw_deg = 0, est_pitch_deg = 0, est_yaw_deg = 0;
  // What the tracker knows of its own error (tracker/gaze/error_model.h): the neighbours' spread,
  // the eye's width at the sensor (the capture's; 0 when none is recorded) and the prediction.
  double spread_deg = 0, eye_px = 0, expected_error_deg = 0;
};

struct GazeEvalResult {
  std::vector<GazeEvalSample> samples;
  std::vector<std::pair<std::filesystem::path, std::string>> invalid;
  ErrorSummary summary;
};

StatusOr<GazeEvalResult> EvaluateGaze(const Bank& bank, const KnnIndex& index,
                                      const std::filesystem::path& dataset,
                                      const GazeEvalOptions& options);

// The two halves of EvaluateGaze, for studies that score one query set many times: the
// dataset's eyes aligned and prepared once, then matched.
struct GazeQueries {
  std::vector<PreparedEye> eyes;
  std::vector<glm::dvec3> truth;     // gaze_in_camera labels
  std::vector<glm::dvec2> pose_rad;  // camera (pitch, yaw), yaw negated for right eyes (mirrored)
  std::vector<double> eye_px;        // the capture's eye width at the sensor; 0: none recorded
  std::vector<std::filesystem::path> json;
  std::vector<std::pair<std::filesystem::path, std::string>> invalid;
};
// `spec` and `corners`: the descriptor and corner convention of the bank the queries will be
// scored against (Bank::descriptor_spec, Bank::corner_convention).
StatusOr<GazeQueries> LoadGazeQueries(const std::filesystem::path& dataset,
                                      const CropGeometry& crop, const DescriptorSpec& spec,
                                      CornerConvention corners, const GazeEvalOptions& options);
// The eye-size study needs a bank whose rows record their size and queries that record theirs.
Status CheckEyeSizeStudy(const Bank& bank, const GazeQueries& queries);
GazeEvalResult ScoreGaze(const Bank& bank, const KnnIndex& index, const GazeQueries& queries,
                         const GazeEvalOptions& options);

}  // namespace gazebank::tracker
