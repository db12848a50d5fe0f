// SPDX-License-Identifier: MIT
#include "synth/scene.h"

#include "core/log.h"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/angles.h"
#include "core/geometry.h"
#include "core/random.h"
#include "synth/unity_frame.h"

namespace gazebank::synth {
namespace {

glm::dvec3 HsvToRgb(double h, double s, double v) {
  const double hh = std::fmod(h, 1.0) * 6.0;
  const int i = static_cast<int>(hh);
  const double f = hh - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (i) {
    case 0:
      return {v, t, p};
    case 1:
      return {q, v, p};
    case 2:
      return {p, v, t};
    case 3:
      return {p, q, v};
    case 4:
      return {t, p, v};
    default:
      return {v, p, q};
  }
}

}  // namespace

SceneOptions SceneOptions::Webcam() {
  SceneOptions o;
  o.gaze_pitch_deg = -5, o.gaze_yaw_deg = 0, o.gaze_dpitch_deg = 25, o.gaze_dyaw_deg = 30;
  o.camera_pitch_deg = 5, o.camera_yaw_deg = 0, o.camera_dpitch_deg = 15, o.camera_dyaw_deg = 25;
  o.capture = CaptureOptions::Webcam();
  return o;
}

SceneOptions::CameraRange SceneOptions::CameraRangeOf(uint64_t index) const {
  if (!camera_mixture.empty()) return camera_mixture[index % camera_mixture.size()];
  return {camera_pitch_deg, camera_yaw_deg, camera_dpitch_deg, camera_dyaw_deg};
}

std::vector<SceneOptions::CameraRange> SceneOptions::CameraRanges() const {
  if (!camera_mixture.empty()) return camera_mixture;
  return {CameraRangeOf(0)};
}

nlohmann::json SceneOptions::CameraJson() const {
  auto one = [](const CameraRange& c) {
    return nlohmann::json::array({c.pitch_deg, c.yaw_deg, c.dpitch_deg, c.dyaw_deg});
  };
  const auto ranges = CameraRanges();
  if (camera_mixture.empty()) return one(ranges[0]);
  nlohmann::json list = nlohmann::json::array();
  for (const auto& c : ranges) list.push_back(one(c));
  return list;
}

Status SceneOptions::Check() const {
  GB_RETURN_IF_ERROR(capture.Check());
  auto range = [](const char* what, double c, double spread, double limit) -> Status {
    if (!std::isfinite(c) || !std::isfinite(spread))
      return Status::Error(fmt::format("{}: values must be finite", what));
    if (spread < 0)
      return Status::Error(fmt::format("{}: the spread {} must not be negative", what, spread));
    if (std::abs(c) + spread > limit)
      return Status::Error(
          fmt::format("{}: {} +- {} reaches past +-{} degrees", what, c, spread, limit));
    return Status::Ok();
  };
  GB_RETURN_IF_ERROR(range("gaze pitch", gaze_pitch_deg, gaze_dpitch_deg, 60));
  GB_RETURN_IF_ERROR(range("gaze yaw", gaze_yaw_deg, gaze_dyaw_deg, 60));
  for (const CameraRange& c : CameraRanges()) {
    GB_RETURN_IF_ERROR(range("camera pitch", c.pitch_deg, c.dpitch_deg, 90));
    GB_RETURN_IF_ERROR(range("camera yaw", c.yaw_deg, c.dyaw_deg, 90));
  }
  if (!std::isfinite(pca_scale) || pca_scale < 0 || pca_scale > 5)
    return Status::Error(fmt::format("shape coefficient scale {} must be in [0, 5]", pca_scale));
  return Status::Ok();
}

SceneParams SampleScene(const SceneOptions& o, const EyeModelPack& pack, uint64_t seed,
                        uint64_t index, const std::vector<std::string>& environment_names) {
  SceneParams s;
  s.seed = seed;
  s.index = index;
  RandomStream side(seed, index, "side");
  s.eye = o.eye == EyeSide::kRight || (o.eye == EyeSide::kBoth && side.Uniform() < 0.5)
              ? Eye::kRight
              : Eye::kLeft;

  RandomStream gaze(seed, index, "gaze");
  const double pitch =
      gaze.Uniform(o.gaze_pitch_deg - o.gaze_dpitch_deg, o.gaze_pitch_deg + o.gaze_dpitch_deg);
  const double yaw =
      gaze.Uniform(o.gaze_yaw_deg - o.gaze_dyaw_deg, o.gaze_yaw_deg + o.gaze_dyaw_deg);
  RandomStream cam(seed, index, "camera");
  const SceneOptions::CameraRange c = o.CameraRangeOf(index);
  const double cp = cam.Uniform(c.pitch_deg - c.dpitch_deg, c.pitch_deg + c.dpitch_deg);
  const double cy = cam.Uniform(c.yaw_deg - c.dyaw_deg, c.yaw_deg + c.dyaw_deg);
  // A right eye is rendered as the mirror image of a left eye: yaws change sign in the model.
  const double mirror = s.eye == Eye::kRight ? -1.0 : 1.0;
  s.eye_euler_x_deg = -pitch;
  s.eye_euler_y_deg = mirror * yaw;
  s.camera_pitch_deg = cp;
  s.camera_yaw_deg = mirror * cy;

  RandomStream shape(seed, index, "shape");
  for (size_t j = 0; j < pack.shape.num_components(); ++j) {
    const double z = shape.Normal() * o.pca_scale;
    s.shape_coeffs_sigma.push_back(z);
    s.shape_coeffs.push_back(pack.shape.coeff_mean[j] + z * pack.shape.coeff_std[j]);
  }

  RandomStream look(seed, index, "appearance");
  s.skin = static_cast<int>(look.UniformInt(static_cast<uint32_t>(pack.skins.size())));
  s.iris_scale = look.Uniform(0.9, 1.0);
  s.pupil = look.Normal() / 5.0;
  // The original: brown with probability 1/2, else any of the textures uniformly.
  int brown = 0;
  for (size_t i = 0; i < pack.irises.size(); ++i)
    if (pack.irises[i].name == "eyeball_brown") brown = static_cast<int>(i);
  const bool pick_brown = look.Uniform() < 0.5;
  const int any = static_cast<int>(look.UniformInt(static_cast<uint32_t>(pack.irises.size())));
  s.iris = pick_brown ? brown : any;

  RandomStream light(seed, index, "lighting");
  LightingParams& l = s.lighting;
  const uint32_t n_env = static_cast<uint32_t>(environment_names.size());
  const uint32_t env_draw = light.NextU32();
  l.environment = n_env ? static_cast<int>(env_draw % n_env) : -1;
  l.environment_name = n_env ? environment_names[l.environment] : "none";
  l.exposure = light.Uniform(1.0, 1.2);
  l.rotation_deg = light.UniformInt(360);
  l.ambient_intensity = light.Uniform(0.8, 1.2);
  l.light_color = HsvToRgb(light.Uniform(), 0.0745, 1.0);
  l.light_intensity = light.Uniform(0.6, 1.2);
  l.light_elevation_deg = light.Uniform(-10, 90);
  l.light_azimuth_deg = light.Uniform(-90, 90);
  const double te = DegToRad(l.light_elevation_deg), ta = DegToRad(l.light_azimuth_deg);
  l.light_dir_u = {std::sin(ta) * std::cos(te), std::sin(te), std::cos(ta) * std::cos(te)};
  return s;
}

glm::dvec3 EyeCamera::ToCameraUnity(const glm::dvec3& p_local_m) const {
  return glm::transpose(rotation) * (kWorldPerMetre * p_local_m - position_world);
}

ImageLandmark EyeCamera::Project(const glm::dvec3& p_local_m) const {
  const glm::dvec3 pc = ToCameraUnity(p_local_m);
  const double k = pixels_per_cm();
  // Unity pixels (bottom-left origin, pixel i spans [i, i+1)) -> OpenCV pixels.
  const double xu = image_size.width / 2.0 + pc.x * k;
  const double yu = image_size.height / 2.0 + pc.y * k;
  return {{xu - 0.5, image_size.height - yu - 0.5}, 10.0 * pc.z};
}

glm::dvec3 EyeCamera::DirectionToOpenCv(const glm::dvec3& d_u) const {
  const glm::dvec3 c = glm::transpose(rotation) * d_u;
  return {c.x, -c.y, c.z};
}

EyeGeometry BuildSceneGeometry(const EyeModelPack& pack, const SceneParams& scene, bool lashes) {
  return BuildEyeGeometry(pack, {scene.shape_coeffs, scene.eye_euler_x_deg, scene.eye_euler_y_deg,
                                 scene.iris_scale, lashes});
}

EyeCamera MakeCamera(double camera_pitch_deg, double camera_yaw_deg, cv::Size image_size,
                     double ortho_half_height_cm) {
  EyeCamera c;
  const double t = DegToRad(camera_pitch_deg), p = DegToRad(camera_yaw_deg);
  c.position_world =
      10.0 * glm::dvec3(std::sin(p) * std::cos(t), std::sin(t), std::cos(p) * std::cos(t));
  c.rotation = EulerXYToMatrix(camera_pitch_deg, 180.0 + camera_yaw_deg);
  c.image_size = image_size;
  c.ortho_half_height_cm = ortho_half_height_cm;
  return c;
}

EyeSample DescribeScene(const EyeModelPack& pack, const SceneParams& scene, const EyeGeometry& geo,
                        const EyeCamera& camera) {
  const EyeTopology& topo = pack.topology;
  EyeSample s;
  s.image_size = camera.image_size;
  for (int v : topo.interior_margin) s.interior_margin.push_back(camera.Project(geo.region[v]));
  for (int v : topo.caruncle) s.caruncle.push_back(camera.Project(geo.region[v]));
  for (int v : topo.iris) s.iris.push_back(camera.Project(geo.eyeball[v]));
  s.gaze_in_camera =
      glm::normalize(camera.DirectionToOpenCv(geo.eye_rotation * glm::dvec3(0, 0, 1)));
  s.pupil_size = scene.pupil;
  s.iris_size = scene.iris_scale;
  s.iris_texture = pack.irises[scene.iris].name;
  const LightingParams& l = scene.lighting;
  s.lighting.skybox_texture = l.environment_name;
  s.lighting.skybox_exposure = l.exposure;
  s.lighting.skybox_rotation_deg = l.rotation_deg;
  s.lighting.ambient_intensity = l.ambient_intensity;
  s.lighting.light_rotation_deg = {Wrap360Deg(l.light_elevation_deg),
                                   Wrap360Deg(180.0 + l.light_azimuth_deg), 0.0};
  s.lighting.light_intensity = l.light_intensity;
  s.pca_shape_coeffs = scene.shape_coeffs;
  s.primary_skin_texture = pack.skins[scene.skin].id + "_color";
  s.camera_pitch_rad = DegToRad(scene.camera_pitch_deg);
  s.camera_yaw_rad = DegToRad(scene.camera_yaw_deg);

  SampleExtras e;
  e.seed = scene.seed;
  e.index = scene.index;
  e.eye_side = Eye::kLeft;
  e.model_pack = pack.name;
  auto to_cv_mm = [&](const glm::dvec3& p) {
    const glm::dvec3 pc = camera.ToCameraUnity(p);
    return glm::dvec3(10 * pc.x, -10 * pc.y, 10 * pc.z);
  };
  const int medial = topo.interior_margin[0],
            lateral = topo.interior_margin[kLateralCornerMarginIndex];
  // interior_margin_2d keeps the original's control-mesh vertices (compatibility); the rendered
  // skin is the subdivided surface, where those vertices moved by up to several pixels (SPEC.md
  // section 11). The corners in our extras, and the rendered margin, come from that surface.
  const Subdivision& sub = pack.eye_region_subdivision;
  e.medial_corner_px = camera.Project(sub.PositionOf(geo.region, medial)).px;
  e.lateral_corner_px = camera.Project(sub.PositionOf(geo.region, lateral)).px;
  // The medial canthus (core/eye_crop.h): the lid-margin ring's column 0, where its upper and
  // lower halves meet, medial of the caruncle; on the rendered surface too.
  e.medial_canthus_px = camera.Project(sub.PositionOf(geo.region, topo.loops[0][0])).px;
  nlohmann::json rendered = nlohmann::json::array();
  for (int v : topo.interior_margin) {
    const glm::dvec2 p = camera.Project(sub.PositionOf(geo.region, v)).px;
    rendered.push_back({p.x, p.y});
  }
  e.medial_corner_in_camera_mm = to_cv_mm(geo.region[medial]);
  e.lateral_corner_in_camera_mm = to_cv_mm(geo.region[lateral]);
  e.eyeball_center_px = camera.Project(glm::dvec3(0.0)).px;
  e.eyeball_center_in_camera_mm = to_cv_mm(glm::dvec3(0.0));
  e.eyeball_radius_mm = pack.sclera_radius_m * 1000.0;
  glm::dvec3 centroid(0.0);
  for (int v : topo.iris) centroid += geo.eyeball[v];
  centroid /= static_cast<double>(topo.iris.size());
  double r = 0;
  for (int v : topo.iris) r += glm::length(geo.eyeball[v] - centroid);
  e.iris_radius_mm = 1000.0 * r / topo.iris.size();
  // The pupil as seen head-on through the cornea: the texture's disc (24 UV per metre, SPEC.md
  // section 2.3), magnified by the dilation at the cornea apex (height 0.21 above the iris plane,
  // uv'' = uv' + 3 rho h (0.5 - uv'), section 6).
  const double magnify = 1.0 - 3.0 * scene.pupil * 0.21;
  e.pupil_radius_mm =
      magnify > 0.05 ? 1000.0 * pack.irises[scene.iris].pupil_radius_uv / 24.0 / magnify : 0.0;
  e.pixels_per_mm = camera.pixels_per_cm() / 10.0;
  e.shape_coeffs_sigma = scene.shape_coeffs_sigma;
  e.details = {
      {"light_direction_in_camera", {0, 0, 0}},
      {"light_color", {l.light_color.x, l.light_color.y, l.light_color.z}},
      {"environment", l.environment_name},
      {"eye_euler_deg", {scene.eye_euler_x_deg, scene.eye_euler_y_deg}},
  };
  const glm::dvec3 ld = camera.DirectionToOpenCv(l.light_dir_u);
  e.details["light_direction_in_camera"] = {ld.x, ld.y, ld.z};
  e.details["interior_margin_rendered_px"] = rendered;
  s.extras = std::move(e);
  if (scene.eye == Eye::kRight) MirrorSample(&s);
  return s;
}

void MirrorSample(EyeSample* s) {
  const double w = s->image_size.width;
  auto flip = [w](glm::dvec2 p) { return glm::dvec2(w - 1.0 - p.x, p.y); };
  for (auto* list : {&s->interior_margin, &s->caruncle, &s->iris})
    for (auto& lm : *list) lm.px = flip(lm.px);
  s->gaze_in_camera.x = -s->gaze_in_camera.x;
  s->camera_yaw_rad = -s->camera_yaw_rad;
  if (s->extras) {
    SampleExtras& e = *s->extras;
    e.eye_side = OtherEye(e.eye_side);
    e.medial_corner_px = flip(e.medial_corner_px);
    e.lateral_corner_px = flip(e.lateral_corner_px);
    if (e.medial_canthus_px) e.medial_canthus_px = flip(*e.medial_canthus_px);
    e.eyeball_center_px = flip(e.eyeball_center_px);
    for (auto* p : {&e.medial_corner_in_camera_mm, &e.lateral_corner_in_camera_mm,
                    &e.eyeball_center_in_camera_mm})
      p->x = -p->x;
    if (e.details.contains("light_direction_in_camera"))
      e.details["light_direction_in_camera"][0] =
          -e.details["light_direction_in_camera"][0].get<double>();
    if (e.details.contains("interior_margin_rendered_px"))
      for (auto& p : e.details["interior_margin_rendered_px"]) p[0] = w - 1.0 - p[0].get<double>();
  }
}

StatusOr<SceneParams> SceneFromSample(const EyeSample& sample, const EyeModelPack& pack,
                                      const std::vector<std::string>& environment_names) {
  SceneParams s;
  s.eye = sample.extras ? sample.extras->eye_side : Eye::kLeft;
  const double mirror = s.eye == Eye::kRight ? -1.0 : 1.0;
  if (sample.extras) {
    s.seed = sample.extras->seed;
    s.index = sample.extras->index;
  }
  s.camera_pitch_deg = RadToDeg(sample.camera_pitch_rad);
  s.camera_yaw_deg = mirror * RadToDeg(sample.camera_yaw_rad);
  // Gaze back into the head: g_U = R_cam * look_vec (Unity camera space).
  const EyeCamera cam = MakeCamera(s.camera_pitch_deg, s.camera_yaw_deg, sample.image_size);
  const glm::dvec3 g = sample.gaze_in_camera;
  const glm::dvec3 look(mirror * g.x, -g.y, g.z);
  const glm::dvec3 g_u = glm::normalize(cam.rotation * look);
  s.eye_euler_x_deg = RadToDeg(-std::asin(std::clamp(g_u.y, -1.0, 1.0)));
  s.eye_euler_y_deg = RadToDeg(std::atan2(g_u.x, g_u.z));
  s.shape_coeffs = sample.pca_shape_coeffs;
  if (s.shape_coeffs.size() > pack.shape.num_components())
    return Status::Error(fmt::format("the file has {} shape coefficients, the '{}' pack {}",
                                     s.shape_coeffs.size(), pack.name,
                                     pack.shape.num_components()));
  for (size_t j = 0; j < s.shape_coeffs.size(); ++j)
    s.shape_coeffs_sigma.push_back(pack.shape.coeff_std[j] > 1e-12
                                       ? (s.shape_coeffs[j] - pack.shape.coeff_mean[j]) /
                                             pack.shape.coeff_std[j]
                                       : 0.0);
  s.iris_scale = sample.iris_size;
  s.pupil = sample.pupil_size;
  // A texture this pack lacks (a sample of another pack) is replaced by its first, and said so.
  s.skin = -1;
  for (size_t i = 0; i < pack.skins.size(); ++i)
    if (pack.skins[i].id + "_color" == sample.primary_skin_texture) s.skin = static_cast<int>(i);
  if (s.skin < 0) {
    s.skin = 0;
    GB_LOG_WARN("skin texture '{}' is not in the {} pack; using '{}_color'",
                sample.primary_skin_texture, pack.name, pack.skins.empty() ? "" : pack.skins[0].id);
  }
  s.iris = -1;
  for (size_t i = 0; i < pack.irises.size(); ++i)
    if (pack.irises[i].name == sample.iris_texture) s.iris = static_cast<int>(i);
  if (s.iris < 0) {
    s.iris = 0;
    GB_LOG_WARN("iris texture '{}' is not in the {} pack; using '{}'", sample.iris_texture,
                pack.name, pack.irises.empty() ? "" : pack.irises[0].name);
  }
  LightingParams& l = s.lighting;
  l.environment = environment_names.empty() ? -1 : 0;
  l.environment_name = environment_names.empty() ? "none" : environment_names[0];
  for (size_t i = 0; i < environment_names.size(); ++i)
    if (environment_names[i] == sample.lighting.skybox_texture) {
      l.environment = static_cast<int>(i);
      l.environment_name = environment_names[i];
    }
  l.exposure = sample.lighting.skybox_exposure;
  l.rotation_deg = sample.lighting.skybox_rotation_deg;
  l.ambient_intensity = sample.lighting.ambient_intensity;
  l.light_intensity = sample.lighting.light_intensity;
  l.light_elevation_deg = WrapAngleDeg(sample.lighting.light_rotation_deg.x);
  l.light_azimuth_deg = WrapAngleDeg(sample.lighting.light_rotation_deg.y - 180.0);
  const double te = DegToRad(l.light_elevation_deg), ta = DegToRad(l.light_azimuth_deg);
  l.light_dir_u = {std::sin(ta) * std::cos(te), std::sin(te), std::cos(ta) * std::cos(te)};
  l.light_color = glm::dvec3(1.0);
  if (sample.extras && sample.extras->details.contains("light_color")) {
    const auto& c = sample.extras->details["light_color"];
    if (c.is_array() && c.size() == 3 && c[0].is_number() && c[1].is_number() && c[2].is_number())
      l.light_color = {c[0].get<double>(), c[1].get<double>(), c[2].get<double>()};
    for (int k = 0; k < 3; ++k)
      if (!(l.light_color[k] >= 0 && l.light_color[k] <= kMaxLightValue))
        return Status::Error(
            fmt::format("gazebank.details.light_color: component {} is outside "
                        "[0, {}]",
                        l.light_color[k], kMaxLightValue));
  }
  return s;
}

}  // namespace gazebank::synth
