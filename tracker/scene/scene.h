// SPDX-License-Identifier: MIT
// The scene in front of the camera, measured so that a bank can be rendered for it (issue 31:
// "model only what a scene requires").
//
// One tracked person covers a small part of what the default bank covers: one face, one eye
// size, a head pose that moves a few degrees around its mean, one room's light. A SceneMeter
// collects, over frames (or rendered samples), what the renderer can use:
//   - each eye's view: where the camera sits on the sphere around that eyeball, in the frame
//     its crop is stored in (tracker/gaze/pose_match.h: pitch up, yaw to the eye's nasal side).
//     The two eyes' views differ (a right eye's crop is stored mirrored), so a bank for the
//     scene must hold both;
//   - the eye's width between the corners, in the frame's pixels (the sensor's, for a webcam);
//   - the camera intrinsics in use;
//   - what can be told of the light: the direction and strength of the brightness gradient
//     across each eye's surroundings, their contrast and brightness. Recorded, not rendered:
//     nothing yet shows that a measured light makes a better bank.
// Gaze is never read: a rendered sample's label stays unseen, and its head pose is read with
// `pose_noise_deg` of seeded noise added, standing in for an estimate.
//
// The description is versioned JSON (kSceneDescriptionVersion); AdaptedBankPlan turns it into
// the distributions of a bank centred on the scene, and AdaptedBankArgs into the flags of
// `gazebank-synth bank` that render it.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/eye_sample.h"
#include "core/geometry.h"
#include "core/status.h"
#include "tracker/gaze/pipeline.h"

namespace gazebank::tracker {

inline constexpr int kSceneDescriptionVersion = 1;

// A measured quantity over the frames: median, 10th and 90th percentiles, standard deviation.
struct SceneSpread {
  int n = 0;
  double median = 0, p10 = 0, p90 = 0, sd = 0;
  static SceneSpread Of(std::vector<double> values);  // n = 0 for none
  nlohmann::json ToJson() const;
  static StatusOr<SceneSpread> FromJson(const nlohmann::json& j);
};

struct SceneView {  // one eye's camera, degrees, in its crop's stored frame
  SceneSpread pitch_deg, yaw_deg;
};

struct SceneLight {
  // Brightness across a square of twice the eye's width around each eye, as a plane fitted to
  // its grey levels: the direction it rises towards (image degrees: 0 = towards the image's
  // right, 90 = down) and how much, as the change over one eye width relative to the mean.
  SceneSpread gradient_deg, gradient;
  SceneSpread contrast;    // standard deviation over mean of the same squares
  SceneSpread brightness;  // their mean grey level (0-255)
};

struct SceneDescription {
  int version = kSceneDescriptionVersion;
  std::string source;       // what was measured: a file, folder or device
  std::string source_kind;  // "video", "camera", "images" or "renders"
  int frames = 0;           // frames (or rendered samples) looked at
  int frames_with_face = 0;
  // Eye 0 is the subject's right eye (landmarks 36-41), eye 1 the left, as the pipeline has them.
  std::array<SceneView, 2> views;
  SceneSpread eye_px;  // corner-to-corner width in the frame, pixels, both eyes
  cv::Size image_size;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // the intrinsics the head pose used
  std::string intrinsics;                 // where they came from ("--fov 60", "renders", ...)
  double pose_noise_deg = 0;              // added to rendered samples' head pose
  uint64_t pose_noise_seed = 0;
  SceneLight light;

  bool has_view(int eye) const { return views[eye].yaw_deg.n > 0; }
  nlohmann::json ToJson() const;
  static StatusOr<SceneDescription> FromJson(const nlohmann::json& j);
  std::string Summary() const;  // one line for the log
};

// Collects a scene over frames or samples. Per frame, only the largest face counts (the person
// the bank is for).
class SceneMeter {
 public:
  SceneMeter(std::string source, std::string source_kind);
  // One tracked frame: its largest face's eyes (corners as the pipeline cut them), and with a
  // head pose, each eye's view. `intrinsics`: the camera model the pipeline used for this frame.
  void AddFrame(const cv::Mat& bgr, const GazeResult& result, const CameraIntrinsics& intrinsics);
  // One rendered sample and its image: the view from its head pose plus the pose noise (below;
  // seeded by its seed and the sample's index), the width from its corners, or the capture
  // model's sensor width when the sample records one (core/eye_crop.h SensorEyeWidthPx).
  void AddSample(const EyeSample& sample, const cv::Mat& image);
  // Gaussian noise (deg, per axis) that AddSample adds to each sample's head pose.
  void set_pose_noise(double deg, uint64_t seed) { pose_noise_deg_ = deg, pose_noise_seed_ = seed; }
  void set_intrinsics_source(std::string text) { intrinsics_ = std::move(text); }
  int frames() const { return frames_; }
  int frames_with_face() const { return with_face_; }
  // The description; an error when no eye was measured.
  StatusOr<SceneDescription> Finish() const;

 private:
  // The light around one eye, from a square of `image` (BGR or grey) around its corners.
  void AddLight(const cv::Mat& image, const cv::Point2d& medial, const cv::Point2d& lateral);

  std::string source_, kind_, intrinsics_;
  int frames_ = 0, with_face_ = 0;
  std::array<std::vector<double>, 2> pitch_, yaw_;
  std::vector<double> eye_px_, gradient_deg_, gradient_, contrast_, brightness_;
  cv::Size size_;
  double fx_ = 0, fy_ = 0, cx_ = 0, cy_ = 0, pose_noise_deg_ = 0;
  uint64_t pose_noise_seed_ = 0;
};

// A folder of rendered samples (UnityEyes layout, tracker/sources/dataset.h) measured as above.
StatusOr<SceneDescription> MeasureRenderedScene(const std::filesystem::path& dir,
                                                double pose_noise_deg, uint64_t seed);

// What to render for a scene.
struct AdaptOptions {
  uint64_t count = 20000;
  uint64_t seed = 1;
  // Added to each side of a view's measured range (its 10th to 90th percentile): the head pose
  // estimate's error, which the measured spread cannot show (about 5 deg for a pose good enough
  // to help, docs/results/head-pose-match.md).
  double pose_margin_deg = 5;
  double min_half_range_deg = 2;  // a still head still gets a range this wide on each side
  double eye_margin = 0.15;       // eye widths drawn from p10 / (1 + m) to p90 * (1 + m)
  // What is centred on the scene; the rest keeps the default recipe's range (`--adapt`).
  bool pitch = true, yaw = true, eye = true;
  // The default recipe's camera (the webcam scene, synth/scene.cpp SceneOptions::Webcam:
  // pitch 5 +- 15, yaw 0 +- 25), for an axis not adapted.
  double generic_pitch = 5, generic_dpitch = 15, generic_yaw = 0, generic_dyaw = 25;
  // "pitch,yaw,eye" or a part of it, e.g. "eye" or "pitch,eye".
  Status ParseAdapted(const std::string& text);
  std::string Adapted() const;
  Status Check() const;
};

struct CameraRangeDeg {
  double pitch = 0, yaw = 0, dpitch = 0, dyaw = 0;
};
struct AdaptedBankPlan {
  // One per eye with a view (both when both were seen); empty when neither axis is adapted (the
  // recipe's camera).
  std::vector<CameraRangeDeg> cameras;
  double eye_px_lo = 0, eye_px_hi = 0;  // 0, 0: the recipe's eye sizes
  std::string CameraFlag() const;       // "p,y,dp,dy;p,y,dp,dy"; empty: the recipe's
  std::string CaptureFlag() const;      // "webcam,eye=lo:hi": the webcam model at the scene's size;
                                        // "webcam" when the eye is not adapted
};
StatusOr<AdaptedBankPlan> PlanAdaptedBank(const SceneDescription& scene, const AdaptOptions& o);

// The arguments of `gazebank-synth` that render the plan into `out`, with the scene described in
// `scene_json` (recorded in the bank's metadata): the default bank's recipe (core/default_bank.h)
// with the camera and the eye's size of the scene.
std::vector<std::string> AdaptedBankArgs(const AdaptedBankPlan& plan, const AdaptOptions& o,
                                         const std::filesystem::path& out,
                                         const std::filesystem::path& scene_json,
                                         const std::string& assets);

}  // namespace gazebank::tracker
