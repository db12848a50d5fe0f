// SPDX-License-Identifier: MIT
// Per-user calibration: a small correction of each eye's gaze angles, fitted while the user looks
// at known targets on the screen, checked on other targets, and kept in a versioned profile.
//
// The person-independent gaze keeps biases of its own (a common lean, a gain) that differ from
// person to person; the correction maps each eye's measured (yaw, pitch), in degrees, to
//   yaw'   = a00 yaw + a01 pitch + a02
//   pitch' = a10 yaw + a11 pitch + a12
// where the linear part is pulled towards the identity (ridge, `ridge` times the fit's size) and
// the offsets are free. Three models are fitted, none, offset (identity + offset) and affine, and
// the one with the lowest validation error is kept; when that is "none", the fit is refused (the
// correction would not help). Targets are fitted on their per-target mean gaze, so each target
// weighs the same whatever the samples it gave.
//
// Samples are rejected when an eye was not measured that frame (a blink, a held gaze), its
// confidence is under `min_confidence`, there is no head pose (no eye centre), or it lies more
// than `outlier_deg` from its target's median gaze for that eye (a glance away, a bad fit).
//
// Figures, on the validation targets, before and after the correction: accuracy is the mean
// angle between the gaze and the direction from the eye's centre to the target (deg) and the
// mean distance of the point of gaze from the target (px); precision is the RMS of the angles
// between successive samples of one target (deg). "combined" is the two eyes' mean gaze from the
// midpoint of their centres.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/status.h"
#include "tracker/screen/screen.h"

namespace gazebank::tracker {

struct CalibrationTarget {
  glm::dvec2 mm{0.0};  // on the screen, from its top-left corner
  bool validation = false;
};

// 9 fit targets on a 3 x 3 grid (10%, 50%, 90% of each side) in an order drawn from `seed`, then
// 4 validation targets between them (30% and 70% of each side), also shuffled.
std::vector<CalibrationTarget> DefaultCalibrationTargets(const ScreenGeometry& screen,
                                                         uint64_t seed);

// One frame while a target was shown and the eye had settled on it.
struct CalibrationSample {
  int target = 0;  // index into the targets
  double timestamp_s = 0;
  bool has_pose = false;
  std::array<glm::dvec3, 2> eye_centre_mm{};  // camera frame (EyeballCentresInCamera)
  std::array<bool, 2> measured{};             // from this frame's crop (not held, not closed)
  std::array<glm::dvec3, 2> gaze{};           // camera frame, unit
  std::array<float, 2> confidence{};
};

enum class CalibrationModel { kNone, kOffset, kAffine };
const char* CalibrationModelName(CalibrationModel model);  // "none", "offset", "affine"

struct EyeCorrection {
  // Rows: yaw', pitch' (deg) from (yaw, pitch, 1).
  std::array<std::array<double, 3>, 2> a{{{1, 0, 0}, {0, 1, 0}}};
  glm::dvec3 Apply(const glm::dvec3& gaze) const;  // on a unit gaze vector, camera frame
};

// A correction a person can have: linear terms within +-3, offsets within +-60 deg, finite.
// Fits outside it are not offered, and profiles holding one are refused as damaged.
Status CheckCorrection(const EyeCorrection& correction);

struct CalibrationOptions {
  // The tracker's own confidence (tracker/gaze/error_model.h: 1 for an expected error of 6 deg or
  // less, 0 at 26 deg): by default only eyes it expects to be off by 25.8 deg or more are dropped
  // (their neighbours disagree wildly); `--min-confidence 0.5` keeps those expected within 16 deg.
  float min_confidence = 0.01f;
  double outlier_deg = 5.0;
  int min_samples_per_target = 5;  // usable samples, per eye
  int min_fit_targets = 5;         // fit targets with enough samples, per eye
  int min_validation_targets = 2;
  double min_spread_deg = 2.0;  // the fit targets' gazes must spread at least this much
  double ridge = 0.05;
  Status Check() const;
};

struct AccuracyFigures {
  double accuracy_deg = 0, accuracy_px = 0, precision_deg = 0;
  int samples = 0;
};
struct ValidationReport {
  std::array<AccuracyFigures, 3> eyes;  // eye 0, eye 1, combined
};

struct CalibrationResult {
  CalibrationModel model = CalibrationModel::kNone;
  std::array<EyeCorrection, 2> eyes;
  ValidationReport before, after;  // without and with the correction
  // Validation accuracy (combined, deg) of each model tried: none, offset, affine.
  std::array<double, 3> model_accuracy_deg{};
  int samples = 0, rejected_unmeasured = 0, rejected_confidence = 0, rejected_outlier = 0;
};

StatusOr<CalibrationResult> FitCalibration(const ScreenGeometry& screen,
                                           const std::vector<CalibrationTarget>& targets,
                                           const std::vector<CalibrationSample>& samples,
                                           const CalibrationOptions& options = {});

// The screen as JSON ({"size_mm", "size_px", "top_centre_mm", "tilt_deg"}) and back (checked).
nlohmann::json ScreenToJson(const ScreenGeometry& screen);
StatusOr<ScreenGeometry> ScreenFromJson(const nlohmann::json& json);

// The profile file (versioned JSON, docs/formats.md).
inline constexpr int kProfileVersion = 1;
struct CalibrationProfile {
  ScreenGeometry screen;
  CalibrationModel model = CalibrationModel::kNone;
  std::array<EyeCorrection, 2> eyes;
  nlohmann::json bank;    // the bank's identity (BankIdentity) it was made with
  nlohmann::json camera;  // the intrinsics' description
  ValidationReport before, after;
  std::string created;  // UTC, ISO 8601
  glm::dvec3 Correct(int eye, const glm::dvec3& gaze) const { return eyes[eye].Apply(gaze); }
};
nlohmann::json ProfileToJson(const CalibrationProfile& profile);
StatusOr<CalibrationProfile> ProfileFromJson(const nlohmann::json& json);
Status SaveProfile(const std::filesystem::path& path, const CalibrationProfile& profile);
StatusOr<CalibrationProfile> LoadProfile(const std::filesystem::path& path);

}  // namespace gazebank::tracker
