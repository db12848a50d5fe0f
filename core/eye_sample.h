// SPDX-License-Identifier: MIT
// EyeSample: the metadata of one rendered eye image, and its reader/writer for the UnityEyes JSON
// schema (../shared/unityeyes/SPEC.md section 10).
//
// The file is in Unity's conventions: pixel origin at the bottom-left, y up, every leaf value a
// string, look_vec in Unity's left-handed camera space (x right, y up, z = viewing direction).
// Everything is converted at this boundary; an EyeSample in memory uses the project frame:
//   - pixels: OpenCV, origin at the centre of the top-left pixel, y down:
//       x_cv = x_unity - 0.5,   y_cv = H - y_unity - 0.5
//     (Unity's pixel i spans [i, i+1), OpenCV's spans [i-0.5, i+0.5)). GazeML's (x, H - y) differs
//     from this by half a pixel;
//   - gaze: a unit vector in the OpenCV camera frame, gaze = (lx, -ly, lz);
//   - depth: millimetres (the file stores Unity world units, 1 = 1 cm);
//   - head pose: the camera's position on its sphere around the eyeball, pitch/yaw in radians
//     (the file stores the camera's Unity Euler angles (theta_c, 180 + phi_c, 0) in degrees).
// Our own fields sit under one key, "gazebank", with plain JSON numbers, so GazeML's and
// UnityEyes' visualize.py readers see a file they already know.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/core/types.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/eye.h"
#include "core/status.h"

namespace gazebank {

inline constexpr int kInteriorMarginCount = 16;
inline constexpr int kCaruncleCount = 7;
inline constexpr int kIrisCount = 32;
// Index in interior_margin of the lateral (outer) eye corner; element 0 is the medial corner.
inline constexpr int kLateralCornerMarginIndex = 8;

struct ImageLandmark {
  glm::dvec2 px{0.0};     // OpenCV pixel coordinates
  double depth_mm = 0.0;  // camera-space depth (distance along the viewing direction)
};

struct EyeLighting {
  std::string skybox_texture;
  double skybox_exposure = 1.0;
  double skybox_rotation_deg = 0.0;
  double ambient_intensity = 1.0;
  glm::dvec3 light_rotation_deg{0.0};  // Unity Euler angles of the directional light, as stored
  double light_intensity = 1.0;
};

// Fields gazebank adds under the "gazebank" key. Geometry in the OpenCV camera frame, mm.
struct SampleExtras {
  int version = 1;
  uint64_t seed = 0;
  uint64_t index = 0;
  Eye eye_side = Eye::kLeft;  // the subject's; "left" or "right" in the file
  std::string model_pack;     // which eye model pack rendered it
  // The lid margin's medial end (interior_margin[0]) and the lateral canthus ([8]), on the
  // rendered (subdivided) surface.
  glm::dvec2 medial_corner_px{0.0};
  glm::dvec2 lateral_corner_px{0.0};
  // The medial canthus on the rendered surface, where the lids meet medial of the caruncle
  // (core/eye_crop.h, CornerConvention::kCanthi); none in files written before issue 29.
  std::optional<glm::dvec2> medial_canthus_px;
  glm::dvec3 medial_corner_in_camera_mm{0.0};
  glm::dvec3 lateral_corner_in_camera_mm{0.0};
  glm::dvec2 eyeball_center_px{0.0};
  glm::dvec3 eyeball_center_in_camera_mm{0.0};
  double eyeball_radius_mm = 0.0;
  double iris_radius_mm = 0.0;
  double pupil_radius_mm = 0.0;
  double pixels_per_mm = 0.0;              // orthographic scale of the image
  std::vector<double> shape_coeffs_sigma;  // PCA coefficients in units of each component's sigma
  nlohmann::json details;  // anything else the renderer records (lighting vectors, preset, ...)
};

struct EyeSample {
  cv::Size image_size;                         // needed to convert pixel coordinates
  std::vector<ImageLandmark> interior_margin;  // 16; [0] medial corner, [8] lateral corner
  std::vector<ImageLandmark> caruncle;         // 7
  std::vector<ImageLandmark> iris;             // 32, the geometric (unrefracted) limbus
  glm::dvec3 gaze_in_camera{0.0, 0.0, -1.0};   // unit, OpenCV camera frame
  double pupil_size = 0.0;  // UnityEyes' pupil parameter rho (dilation), unitless
  double iris_size = 1.0;   // UnityEyes' iris scale sigma, unitless
  std::string iris_texture;
  EyeLighting lighting;
  std::vector<double> pca_shape_coeffs;  // raw coefficients c_j in metres, as UnityEyes writes
  std::string primary_skin_texture;
  double camera_pitch_rad = 0.0;  // theta_c: positive = camera above the eye, looking down
  double camera_yaw_rad = 0.0;    // phi_c
  std::optional<SampleExtras> extras;
  // The eye corners a sample is aligned by are AlignmentCorners (core/eye_crop.h): one rule for
  // banks, the tracker and `gazebank inspect`.
};

// What ParseEyeSampleJson accepts: the ranges physics and the generator allow, generously (values
// outside them are corrupt or hostile, and would render NaNs or nonsense without a warning).
inline constexpr int kMaxSampleImageSide = 16384;                // pixels
inline constexpr double kMaxLandmarkOutsideImages = 4.0;         // image sizes beyond the frame
inline constexpr double kMaxLandmarkDepthMm = 10000.0;           // |depth|
inline constexpr double kLookVecNormTolerance = 0.01;            // | |look_vec| - 1 |
inline constexpr double kMaxAbsPupil = 2.0;                      // rho = N(0,1)/5: 10 sigma
inline constexpr double kMinIrisSize = 0.5, kMaxIrisSize = 1.5;  // UnityEyes draws [0.9, 1.0]
inline constexpr double kMaxAbsShapeCoeffM = 0.5;     // metres; UnityEyes' are within 0.02
inline constexpr double kMaxAbsAngleDeg = 720.0;      // head_pose, light and skybox rotations
inline constexpr double kMaxLightValue = 100.0;       // exposure and intensities, >= 0
inline constexpr size_t kMaxTextureNameLength = 128;  // texture names: no '/', '\\' or ".."

// Parses UnityEyes JSON text. The image size comes from the "gazebank" extras when present, else
// from `image_size` (original UnityEyes files do not record it); with neither, an error says so.
StatusOr<EyeSample> ParseEyeSampleJson(const std::string& text,
                                       std::optional<cv::Size> image_size = std::nullopt);

// Reads a file. Without extras or `image_size`, the size is read from the image beside the JSON
// (same stem, .jpg or .png), as UnityEyes writes them.
StatusOr<EyeSample> ReadEyeSampleFile(const std::filesystem::path& path,
                                      std::optional<cv::Size> image_size = std::nullopt);

// Serialises in the UnityEyes key order and string formats, then the "gazebank" key (if any).
std::string EyeSampleToJson(const EyeSample& sample);

// Writes atomically (temp + rename).
Status WriteEyeSampleFile(const std::filesystem::path& path, const EyeSample& sample);

// Formatting helpers of the schema, exposed for tests: C#'s "F4"/"F1" and "G" (7 significant
// digits), and "(a, b, c)" vectors.
std::string FormatFixed(double v, int decimals);
std::string FormatGeneral(double v);
StatusOr<std::vector<double>> ParseTuple(const std::string& text, size_t expected_count);
StatusOr<double> ParseNumber(const std::string& text);

}  // namespace gazebank
