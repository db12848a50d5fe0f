// SPDX-License-Identifier: MIT
// Scene parameters of one sample and their random distributions (paper sections 5-6; the
// original's values are in ../shared/unityeyes/SPEC.md sections 6 and 9), the orthographic
// camera on its sphere around the eyeball, and the metadata (landmarks, gaze) of a scene.
//
// Every draw is a pure function of (seed, sample index): see SampleScene.
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json_fwd.hpp>
#include <opencv2/core/matx.hpp>
#include <opencv2/core/types.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/eye_sample.h"
#include "synth/capture.h"
#include "synth/eye_geometry.h"
#include "synth/model_pack.h"

namespace gazebank::synth {

enum class EyeSide { kLeft, kRight, kBoth };

// The paper's distributions, in degrees as on the command line. Ranges are uniform:
// value ~ U(center - spread, center + spread).
struct SceneOptions {
  // Eyeball rotation relative to the head, MPIIGaze sense for a camera straight in front:
  // pitch positive = up, yaw positive = towards the camera's left. {theta_p, theta_y, dtheta_p,
  // dtheta_y} of the paper; UnityEyes' default is 0, 0, 30, 30.
  double gaze_pitch_deg = 0, gaze_yaw_deg = 0, gaze_dpitch_deg = 30, gaze_dyaw_deg = 30;
  // Camera position on its sphere around the eyeball centre (head pose): pitch positive = camera
  // above the eye, yaw positive = camera towards the subject's right. {phi_p, phi_y, dphi_p,
  // dphi_y}; UnityEyes' default is 0, 0, 20, 40.
  double camera_pitch_deg = 0, camera_yaw_deg = 0, camera_dpitch_deg = 20, camera_dyaw_deg = 40;
  // Several camera ranges instead of the one above (`--camera A;B`): sample i draws from
  // component i mod K, so the K views share a bank evenly and every shard or chunk holds all of
  // them. A bank adapted to a scene holds each eye's view so (a right eye's crop is stored
  // mirrored, so it sees the camera at another place than the left eye; issue 31). Empty: the
  // single range above, drawn exactly as before.
  struct CameraRange {
    double pitch_deg = 0, yaw_deg = 0, dpitch_deg = 0, dyaw_deg = 0;
    bool operator==(const CameraRange&) const = default;
  };
  std::vector<CameraRange> camera_mixture;
  // The camera ranges in use: camera_mixture, or the single range as one component.
  std::vector<CameraRange> CameraRanges() const;
  // The range sample `index` draws its camera from.
  CameraRange CameraRangeOf(uint64_t index) const;
  // As bank and dataset metadata record it: [pitch, yaw, dpitch, dyaw] for one range (as banks
  // made before mixtures have it), a list of those for a mixture.
  nlohmann::json CameraJson() const;
  double pca_scale = 1.0;  // kappa: PCA coefficients ~ N(0, (kappa sigma)^2)
  EyeSide eye = EyeSide::kLeft;
  // What the camera does to the image (synth/capture.h); off by default, as in UnityEyes.
  CaptureOptions capture;
  // People at a laptop or desktop webcam (`--scene webcam`): the camera sits above the screen
  // they look at, so the camera is above the eye line (head pitch 5 +- 15 deg) and the eyes look
  // down from it (eyeball pitch -5 +- 25 deg, reaching the bottom of a screen); heads turn within
  // about +-25 deg; the capture model of a webcam.
  static SceneOptions Webcam();
  Status Check() const;  // OK, or what is wrong
};

struct LightingParams {
  int environment = 0;              // index into the renderer's HDR list
  std::string environment_name;     // its file stem
  double exposure = 1.0;            // U(1.0, 1.2)
  double rotation_deg = 0.0;        // integer 0..359
  double ambient_intensity = 1.0;   // U(0.8, 1.2)
  glm::dvec3 light_dir_u{0, 0, 1};  // towards the light (the light travels along -this), frame U
  double light_elevation_deg = 0, light_azimuth_deg = 0;
  glm::dvec3 light_color{1.0};   // HSV(U(0,1), 0.0745, 1)
  double light_intensity = 1.0;  // U(0.6, 1.2)
};

struct SceneParams {
  uint64_t seed = 0;
  uint64_t index = 0;
  Eye eye = Eye::kLeft;  // a right eye is rendered as the mirror image of a left eye
  // Eyeball and camera in the left-eye model's frame U (for a right eye, the mirrored values).
  double eye_euler_x_deg = 0, eye_euler_y_deg = 0;  // Unity Euler: x positive = looking down
  double camera_pitch_deg = 0, camera_yaw_deg = 0;  // theta_c, phi_c
  std::vector<double> shape_coeffs;                 // raw (metres)
  std::vector<double> shape_coeffs_sigma;           // in units of sigma
  int skin = 0;                                     // index into pack.skins
  int iris = 0;                                     // index into pack.irises
  double iris_scale = 1.0;                          // U(0.9, 1.0)
  double pupil = 0.0;                               // rho ~ N(0,1)/5: > 0 dilates
  LightingParams lighting;
};

// Draws the scene of sample `index`; each purpose (gaze, camera, shape, appearance, lighting,
// side) has its own random stream. `num_environments` is the size of the HDR list (0 = none).
SceneParams SampleScene(const SceneOptions& options, const EyeModelPack& pack, uint64_t seed,
                        uint64_t index, const std::vector<std::string>& environment_names);

// The deformed meshes of a scene (shape, eyelids following its eyeball, iris size, lashes).
EyeGeometry BuildSceneGeometry(const EyeModelPack& pack, const SceneParams& scene, bool lashes);

// Orthographic camera of UnityEyes: at distance 10 cm on a sphere around the eyeball, looking
// at its centre; `ortho_half_height_cm` = 4 in the original.
struct EyeCamera {
  glm::dmat3 rotation{1.0};  // R_cam: camera axes in U (x right, y up, z forward)
  glm::dvec3 position_world{0, 0, 10};
  double ortho_half_height_cm = 4.0;
  cv::Size image_size{800, 600};
  // Renders only a window of the image: output pixel = window_from_image * image pixel (OpenCV
  // pixels of the final image, mirrored for a right eye), at window_size. The bank renders each
  // eye's crop canvas this way; landmarks (Project) stay in image pixels.
  std::optional<cv::Matx23d> window_from_image;
  cv::Size window_size;
  double pixels_per_cm() const { return image_size.height / (2.0 * ortho_half_height_cm); }
  // A frame-U point (metres) into Unity camera space (world units: x right, y up, z forward).
  glm::dvec3 ToCameraUnity(const glm::dvec3& p_local_m) const;
  // ... and into OpenCV pixels (origin at the top-left pixel's centre) with depth in mm.
  ImageLandmark Project(const glm::dvec3& p_local_m) const;
  // A frame-U direction into the OpenCV camera frame.
  glm::dvec3 DirectionToOpenCv(const glm::dvec3& d_u) const;
};

EyeCamera MakeCamera(double camera_pitch_deg, double camera_yaw_deg, cv::Size image_size,
                     double ortho_half_height_cm = 4.0);

// The metadata of a scene (landmarks, gaze, poses, extras) as it will be written, for the left-eye
// model; MirrorSample turns it into the right-eye sample a horizontally flipped image shows.
EyeSample DescribeScene(const EyeModelPack& pack, const SceneParams& scene, const EyeGeometry& geo,
                        const EyeCamera& camera);
void MirrorSample(EyeSample* sample);

// Recovers the scene that an existing UnityEyes file describes (shape coefficients, eye and camera
// pose, iris/pupil sizes, textures and lighting by name where we have them).
StatusOr<SceneParams> SceneFromSample(const EyeSample& sample, const EyeModelPack& pack,
                                      const std::vector<std::string>& environment_names);

}  // namespace gazebank::synth
