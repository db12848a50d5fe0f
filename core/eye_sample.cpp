// SPDX-License-Identifier: MIT
#include "core/eye_sample.h"

#include <glm/geometric.hpp>
#include <opencv2/imgcodecs.hpp>

#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "core/angles.h"
#include "core/file_io.h"
#include "core/json_limits.h"

namespace gazebank {
namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

// Error helpers that name the key a user must look at.
Status KeyError(const std::string& key, const std::string& what) {
  return Status::Error(fmt::format("key '{}': {}", key, what));
}

StatusOr<const json*> Child(const json& obj, const std::string& parent, const char* name) {
  const std::string key = parent.empty() ? name : parent + "." + name;
  if (!obj.is_object()) return KeyError(parent, "expected an object");
  auto it = obj.find(name);
  if (it == obj.end()) return Status::Error(fmt::format("missing key '{}'", key));
  return &*it;
}

StatusOr<std::string> GetString(const json& obj, const std::string& parent, const char* name) {
  GB_ASSIGN_OR_RETURN(auto child, Child(obj, parent, name));
  const std::string key = parent.empty() ? name : parent + "." + name;
  if (!child->is_string()) return KeyError(key, "expected a string");
  return child->get<std::string>();
}

StatusOr<double> NumberAt(const json& value, const std::string& key) {
  if (value.is_number()) {
    const double v = value.get<double>();
    if (!std::isfinite(v)) return KeyError(key, "value is not finite");
    return v;
  }
  if (!value.is_string()) return KeyError(key, "expected a number written as a string");
  auto v = ParseNumber(value.get<std::string>());
  if (!v.ok()) return KeyError(key, v.message());
  return *v;
}

StatusOr<double> GetNumber(const json& obj, const std::string& parent, const char* name) {
  GB_ASSIGN_OR_RETURN(auto child, Child(obj, parent, name));
  return NumberAt(*child, parent.empty() ? name : parent + "." + name);
}

StatusOr<std::vector<double>> GetTuple(const json& obj, const std::string& parent, const char* name,
                                       size_t n) {
  GB_ASSIGN_OR_RETURN(auto s, GetString(obj, parent, name));
  auto t = ParseTuple(s, n);
  if (!t.ok()) return KeyError(parent.empty() ? name : parent + "." + name, t.message());
  return t;
}

StatusOr<std::vector<ImageLandmark>> GetLandmarks(const json& root, const char* name,
                                                  size_t expected, int height) {
  GB_ASSIGN_OR_RETURN(auto arr, Child(root, "", name));
  if (!arr->is_array()) return KeyError(name, "expected an array");
  if (arr->size() != expected)
    return KeyError(name, fmt::format("expected {} landmarks, found {}", expected, arr->size()));
  std::vector<ImageLandmark> out;
  out.reserve(expected);
  for (size_t i = 0; i < expected; ++i) {
    const std::string key = fmt::format("{}[{}]", name, i);
    const json& item = (*arr)[i];
    if (!item.is_string()) return KeyError(key, "expected a string \"(x, y, z)\"");
    auto t = ParseTuple(item.get<std::string>(), 3);
    if (!t.ok()) return KeyError(key, t.message());
    ImageLandmark lm;
    lm.px = {(*t)[0] - 0.5, height - (*t)[1] - 0.5};
    lm.depth_mm = (*t)[2] * 10.0;
    out.push_back(lm);
  }
  return out;
}

std::string FormatVec(const std::vector<double>& v, int decimals) {
  std::string s = "(";
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) s += ", ";
    s += FormatFixed(v[i], decimals);
  }
  return s + ")";
}

ordered_json LandmarksToJson(const std::vector<ImageLandmark>& lms, int height) {
  ordered_json arr = ordered_json::array();
  for (const auto& lm : lms) {
    arr.push_back(FormatVec({lm.px.x + 0.5, height - lm.px.y - 0.5, lm.depth_mm / 10.0}, 4));
  }
  return arr;
}

json Vec(const glm::dvec2& v) { return json::array({v.x, v.y}); }
json Vec(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }

StatusOr<glm::dvec2> ReadVec2(const json& obj, const char* name) {
  const std::string key = std::string("gazebank.") + name;
  auto it = obj.find(name);
  if (it == obj.end()) return Status::Error(fmt::format("missing key '{}'", key));
  if (!it->is_array() || it->size() != 2) return KeyError(key, "expected [x, y]");
  GB_ASSIGN_OR_RETURN(const double x, NumberAt((*it)[0], key));
  GB_ASSIGN_OR_RETURN(const double y, NumberAt((*it)[1], key));
  return glm::dvec2(x, y);
}

StatusOr<glm::dvec3> ReadVec3(const json& obj, const char* name) {
  const std::string key = std::string("gazebank.") + name;
  auto it = obj.find(name);
  if (it == obj.end()) return Status::Error(fmt::format("missing key '{}'", key));
  if (!it->is_array() || it->size() != 3) return KeyError(key, "expected [x, y, z]");
  glm::dvec3 v;
  for (int i = 0; i < 3; ++i) {
    GB_ASSIGN_OR_RETURN(auto c, NumberAt((*it)[i], key));
    v[i] = c;
  }
  return v;
}

StatusOr<SampleExtras> ParseExtras(const json& g) {
  SampleExtras e;
  if (!g.is_object()) return KeyError("gazebank", "expected an object");
  double version = 0, seed = 0, index = 0;
  GB_ASSIGN_OR_RETURN(version, GetNumber(g, "gazebank", "version"));
  if (version != 1)
    return KeyError("gazebank.version", fmt::format("unsupported version {}", version));
  e.version = 1;
  // seed and index are stored as numbers; JSON numbers hold integers exactly up to 2^53, and
  // nlohmann keeps 64-bit integers exact, so read them as integers where possible.
  if (auto it = g.find("seed"); it != g.end() && it->is_number_unsigned()) {
    e.seed = it->get<uint64_t>();
  } else {
    GB_ASSIGN_OR_RETURN(seed, GetNumber(g, "gazebank", "seed"));
    if (!(seed >= 0 && seed < 0x1p64 && seed == std::floor(seed)))
      return KeyError("gazebank.seed", "is not a non-negative whole number");
    e.seed = static_cast<uint64_t>(seed);
  }
  if (auto it = g.find("index"); it != g.end() && it->is_number_unsigned()) {
    e.index = it->get<uint64_t>();
  } else {
    GB_ASSIGN_OR_RETURN(index, GetNumber(g, "gazebank", "index"));
    if (!(index >= 0 && index < 0x1p64 && index == std::floor(index)))
      return KeyError("gazebank.index", "is not a non-negative whole number");
    e.index = static_cast<uint64_t>(index);
  }
  GB_ASSIGN_OR_RETURN(auto side, GetString(g, "gazebank", "eye_side"));
  const std::optional<Eye> eye = EyeFromName(side);
  if (!eye)
    return KeyError("gazebank.eye_side", fmt::format("'{}' is neither 'left' nor 'right'", side));
  e.eye_side = *eye;
  if (auto it = g.find("model_pack"); it != g.end() && it->is_string()) e.model_pack = *it;
  GB_ASSIGN_OR_RETURN(e.medial_corner_px, ReadVec2(g, "medial_corner_px"));
  GB_ASSIGN_OR_RETURN(e.lateral_corner_px, ReadVec2(g, "lateral_corner_px"));
  if (g.contains("medial_canthus_px")) {
    GB_ASSIGN_OR_RETURN(e.medial_canthus_px, ReadVec2(g, "medial_canthus_px"));
  }
  GB_ASSIGN_OR_RETURN(e.medial_corner_in_camera_mm, ReadVec3(g, "medial_corner_in_camera_mm"));
  GB_ASSIGN_OR_RETURN(e.lateral_corner_in_camera_mm, ReadVec3(g, "lateral_corner_in_camera_mm"));
  GB_ASSIGN_OR_RETURN(e.eyeball_center_px, ReadVec2(g, "eyeball_center_px"));
  GB_ASSIGN_OR_RETURN(e.eyeball_center_in_camera_mm, ReadVec3(g, "eyeball_center_in_camera_mm"));
  GB_ASSIGN_OR_RETURN(e.eyeball_radius_mm, GetNumber(g, "gazebank", "eyeball_radius_mm"));
  GB_ASSIGN_OR_RETURN(e.iris_radius_mm, GetNumber(g, "gazebank", "iris_radius_mm"));
  GB_ASSIGN_OR_RETURN(e.pupil_radius_mm, GetNumber(g, "gazebank", "pupil_radius_mm"));
  GB_ASSIGN_OR_RETURN(e.pixels_per_mm, GetNumber(g, "gazebank", "pixels_per_mm"));
  if (auto it = g.find("shape_coeffs_sigma"); it != g.end()) {
    if (!it->is_array()) return KeyError("gazebank.shape_coeffs_sigma", "expected an array");
    for (const auto& v : *it) {
      GB_ASSIGN_OR_RETURN(auto n, NumberAt(v, "gazebank.shape_coeffs_sigma"));
      e.shape_coeffs_sigma.push_back(n);
    }
  }
  if (auto it = g.find("details"); it != g.end()) e.details = *it;
  return e;
}

}  // namespace

std::string FormatFixed(double v, int decimals) {
  std::string s = fmt::format("{:.{}f}", v, decimals);
  // C# prints negative zero as "0.0000"; match it so round trips are stable.
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

std::string FormatGeneral(double v) { return fmt::format("{:.7G}", v); }

StatusOr<double> ParseNumber(const std::string& text) {
  const std::string t = Trim(text);
  if (t.empty()) return Status::Error("empty string where a number was expected");
  double v = 0.0;
  const char* first = t.data();
  const char* last = t.data() + t.size();
  if (*first == '+') ++first;  // from_chars rejects a leading '+'
  auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || ptr != last)
    return Status::Error(fmt::format("'{}' is not a number", text));
  if (!std::isfinite(v)) return Status::Error(fmt::format("'{}' is not a finite number", text));
  return v;
}

StatusOr<std::vector<double>> ParseTuple(const std::string& text, size_t expected_count) {
  const std::string t = Trim(text);
  if (t.size() < 2 || t.front() != '(' || t.back() != ')')
    return Status::Error(fmt::format("'{}' is not a \"(a, b, ...)\" tuple", text));
  std::vector<double> out;
  size_t start = 1;
  while (start <= t.size() - 1) {
    size_t comma = t.find(',', start);
    if (comma == std::string::npos) comma = t.size() - 1;
    auto v = ParseNumber(t.substr(start, comma - start));
    if (!v.ok()) return Status::Error(fmt::format("in '{}': {}", text, v.message()));
    out.push_back(*v);
    start = comma + 1;
  }
  if (out.size() != expected_count)
    return Status::Error(
        fmt::format("'{}' has {} values, expected {}", text, out.size(), expected_count));
  return out;
}

namespace {

// A texture is named, not pathed: a name that could leave the pack's folder is refused.
Status CheckTextureName(const std::string& key, const std::string& name) {
  if (name.empty() || name.size() > kMaxTextureNameLength ||
      name.find_first_of("/\\") != std::string::npos || name.find("..") != std::string::npos ||
      name.find('\0') != std::string::npos)
    return KeyError(key, fmt::format("'{}' is not a texture name (no folders, at most {} "
                                     "characters)",
                                     name.substr(0, 64), kMaxTextureNameLength));
  return Status::Ok();
}

Status CheckPhysicalRanges(const EyeSample& s) {
  if (s.image_size.width > kMaxSampleImageSide || s.image_size.height > kMaxSampleImageSide)
    return Status::Error(fmt::format("image size {}x{} is beyond {} px", s.image_size.width,
                                     s.image_size.height, kMaxSampleImageSide));
  const double w = s.image_size.width, h = s.image_size.height;
  for (const auto* set : {&s.interior_margin, &s.caruncle, &s.iris})
    for (const ImageLandmark& lm : *set)
      if (std::abs(lm.px.x - w / 2) > (kMaxLandmarkOutsideImages + 0.5) * w ||
          std::abs(lm.px.y - h / 2) > (kMaxLandmarkOutsideImages + 0.5) * h ||
          std::abs(lm.depth_mm) > kMaxLandmarkDepthMm)
        return Status::Error(
            fmt::format("a landmark at ({}, {}) px, depth {} mm, is far outside "
                        "the {}x{} image",
                        lm.px.x, lm.px.y, lm.depth_mm, w, h));
  if (std::abs(s.pupil_size) > kMaxAbsPupil)
    return KeyError("eye_details.pupil_size",
                    fmt::format("{} is beyond +-{}", s.pupil_size, kMaxAbsPupil));
  if (!(s.iris_size >= kMinIrisSize && s.iris_size <= kMaxIrisSize))
    return KeyError("eye_details.iris_size",
                    fmt::format("{} is outside [{}, {}]", s.iris_size, kMinIrisSize, kMaxIrisSize));
  for (size_t i = 0; i < s.pca_shape_coeffs.size(); ++i)
    if (std::abs(s.pca_shape_coeffs[i]) > kMaxAbsShapeCoeffM)
      return KeyError(
          fmt::format("eye_region_details.pca_shape_coeffs[{}]", i),
          fmt::format("{} m is beyond +-{} m", s.pca_shape_coeffs[i], kMaxAbsShapeCoeffM));
  const auto& l = s.lighting;
  for (auto [v, key] : {std::pair{l.skybox_exposure, "skybox_exposure"},
                        std::pair{l.ambient_intensity, "ambient_intensity"},
                        std::pair{l.light_intensity, "light_intensity"}})
    if (!(v >= 0 && v <= kMaxLightValue))
      return KeyError(std::string("lighting_details.") + key,
                      fmt::format("{} is outside [0, {}]", v, kMaxLightValue));
  for (double a : {l.skybox_rotation_deg, l.light_rotation_deg.x, l.light_rotation_deg.y,
                   l.light_rotation_deg.z})
    if (std::abs(a) > kMaxAbsAngleDeg)
      return KeyError("lighting_details",
                      fmt::format("rotation {} deg is beyond +-{}", a, kMaxAbsAngleDeg));
  GB_RETURN_IF_ERROR(CheckTextureName("eye_details.iris_texture", s.iris_texture));
  GB_RETURN_IF_ERROR(CheckTextureName("lighting_details.skybox_texture", l.skybox_texture));
  GB_RETURN_IF_ERROR(
      CheckTextureName("eye_region_details.primary_skin_texture", s.primary_skin_texture));
  return Status::Ok();
}

}  // namespace

StatusOr<EyeSample> ParseEyeSampleJson(const std::string& text,
                                       std::optional<cv::Size> image_size) {
  GB_ASSIGN_OR_RETURN(json root, ParseJsonLimited(text, "sample JSON"));
  if (!root.is_object()) return Status::Error("expected a JSON object at the top level");

  EyeSample s;
  if (auto it = root.find("gazebank"); it != root.end()) {
    GB_ASSIGN_OR_RETURN(auto extras, ParseExtras(*it));
    s.extras = std::move(extras);
    if (auto sz = it->find("image_size"); sz != it->end() && sz->is_array() && sz->size() == 2 &&
                                          JsonInteger((*sz)[0], 1, kMaxSampleImageSide).ok() &&
                                          JsonInteger((*sz)[1], 1, kMaxSampleImageSide).ok()) {
      s.image_size = cv::Size((*sz)[0].get<int>(), (*sz)[1].get<int>());
    } else {
      return KeyError("gazebank.image_size", "expected [width, height] in pixels");
    }
  } else if (image_size) {
    s.image_size = *image_size;
  } else {
    return Status::Error(
        "the image size is unknown: original UnityEyes files do not record it; pass it "
        "(e.g. --size 800x600) or keep the image beside the JSON");
  }
  if (s.image_size.width <= 0 || s.image_size.height <= 0)
    return Status::Error(
        fmt::format("image size {}x{} is not positive", s.image_size.width, s.image_size.height));
  const int h = s.image_size.height;

  GB_ASSIGN_OR_RETURN(auto margin,
                      GetLandmarks(root, "interior_margin_2d", kInteriorMarginCount, h));
  GB_ASSIGN_OR_RETURN(auto caruncle, GetLandmarks(root, "caruncle_2d", kCaruncleCount, h));
  GB_ASSIGN_OR_RETURN(auto iris, GetLandmarks(root, "iris_2d", kIrisCount, h));
  s.interior_margin = std::move(margin);
  s.caruncle = std::move(caruncle);
  s.iris = std::move(iris);

  GB_ASSIGN_OR_RETURN(auto eye, Child(root, "", "eye_details"));
  GB_ASSIGN_OR_RETURN(auto look, GetTuple(*eye, "eye_details", "look_vec", 4));
  // Each component first, so that the length cannot overflow (1e308 would pass as infinite).
  for (int i = 0; i < 3; ++i)
    if (!(std::abs(look[i]) <= 1.0 + kLookVecNormTolerance))
      return KeyError("eye_details.look_vec", "is not a unit vector");
  const glm::dvec3 look_unity(look[0], look[1], look[2]);
  if (!(std::abs(glm::length(look_unity) - 1.0) <= kLookVecNormTolerance))
    return KeyError("eye_details.look_vec", "is not a unit vector");
  s.gaze_in_camera = glm::normalize(glm::dvec3(look_unity.x, -look_unity.y, look_unity.z));
  GB_ASSIGN_OR_RETURN(auto pupil, GetNumber(*eye, "eye_details", "pupil_size"));
  GB_ASSIGN_OR_RETURN(auto iris_size, GetNumber(*eye, "eye_details", "iris_size"));
  GB_ASSIGN_OR_RETURN(auto iris_tex, GetString(*eye, "eye_details", "iris_texture"));
  s.pupil_size = pupil;
  s.iris_size = iris_size;
  s.iris_texture = iris_tex;

  GB_ASSIGN_OR_RETURN(auto light, Child(root, "", "lighting_details"));
  const std::string lp = "lighting_details";
  GB_ASSIGN_OR_RETURN(auto sky, GetString(*light, lp, "skybox_texture"));
  s.lighting.skybox_texture = sky;
  for (auto [field, name] : {std::pair{&s.lighting.skybox_exposure, "skybox_exposure"},
                             std::pair{&s.lighting.skybox_rotation_deg, "skybox_rotation"},
                             std::pair{&s.lighting.ambient_intensity, "ambient_intensity"},
                             std::pair{&s.lighting.light_intensity, "light_intensity"}}) {
    GB_ASSIGN_OR_RETURN(auto v, GetNumber(*light, lp, name));
    *field = v;
  }
  GB_ASSIGN_OR_RETURN(auto lrot, GetTuple(*light, lp, "light_rotation", 3));
  s.lighting.light_rotation_deg = {lrot[0], lrot[1], lrot[2]};

  GB_ASSIGN_OR_RETURN(auto region, Child(root, "", "eye_region_details"));
  GB_ASSIGN_OR_RETURN(auto coeffs, Child(*region, "eye_region_details", "pca_shape_coeffs"));
  if (!coeffs->is_array())
    return KeyError("eye_region_details.pca_shape_coeffs", "expected an array");
  for (size_t i = 0; i < coeffs->size(); ++i) {
    GB_ASSIGN_OR_RETURN(
        auto v, NumberAt((*coeffs)[i], fmt::format("eye_region_details.pca_shape_coeffs[{}]", i)));
    s.pca_shape_coeffs.push_back(v);
  }
  GB_ASSIGN_OR_RETURN(auto skin, GetString(*region, "eye_region_details", "primary_skin_texture"));
  s.primary_skin_texture = skin;

  GB_ASSIGN_OR_RETURN(auto head, GetTuple(root, "", "head_pose", 3));
  for (size_t i = 0; i < head.size(); ++i)
    if (std::abs(head[i]) > kMaxAbsAngleDeg)
      return KeyError("head_pose",
                      fmt::format("angle {} deg is beyond +-{}", head[i], kMaxAbsAngleDeg));
  s.camera_pitch_rad = DegToRad(WrapAngleDeg(head[0]));
  s.camera_yaw_rad = DegToRad(WrapAngleDeg(head[1] - 180.0));
  GB_RETURN_IF_ERROR(CheckPhysicalRanges(s));
  return s;
}

StatusOr<EyeSample> ReadEyeSampleFile(const fs::path& path, std::optional<cv::Size> image_size) {
  GB_ASSIGN_OR_RETURN(auto text, ReadFile(path));
  const bool has_extras = text.find("\"gazebank\"") != std::string::npos;
  if (!has_extras && !image_size) {
    for (const char* ext : {".jpg", ".png", ".jpeg"}) {
      fs::path img = path;
      img.replace_extension(ext);
      std::error_code ec;
      if (fs::exists(img, ec)) {
        const cv::Mat m = cv::imread(img.string(), cv::IMREAD_UNCHANGED);
        if (!m.empty()) image_size = m.size();
        break;
      }
    }
  }
  auto sample = ParseEyeSampleJson(text, image_size);
  if (!sample.ok()) return sample.status().WithContext(path.string());
  return sample;
}

std::string EyeSampleToJson(const EyeSample& s) {
  const int h = s.image_size.height;
  ordered_json root;
  root["interior_margin_2d"] = LandmarksToJson(s.interior_margin, h);
  root["caruncle_2d"] = LandmarksToJson(s.caruncle, h);
  root["iris_2d"] = LandmarksToJson(s.iris, h);
  const glm::dvec3 g = s.gaze_in_camera;
  root["eye_details"]["look_vec"] = FormatVec({g.x, -g.y, g.z, 0.0}, 4);
  root["eye_details"]["pupil_size"] = FormatGeneral(s.pupil_size);
  root["eye_details"]["iris_size"] = FormatGeneral(s.iris_size);
  root["eye_details"]["iris_texture"] = s.iris_texture;
  auto& l = root["lighting_details"];
  l["skybox_texture"] = s.lighting.skybox_texture;
  l["skybox_exposure"] = FormatGeneral(s.lighting.skybox_exposure);
  l["skybox_rotation"] = FormatGeneral(s.lighting.skybox_rotation_deg);
  l["ambient_intensity"] = FormatGeneral(s.lighting.ambient_intensity);
  const glm::dvec3 lr = s.lighting.light_rotation_deg;
  l["light_rotation"] = FormatVec({lr.x, lr.y, lr.z}, 1);
  l["light_intensity"] = FormatGeneral(s.lighting.light_intensity);
  auto& r = root["eye_region_details"];
  r["pca_shape_coeffs"] = ordered_json::array();
  for (double c : s.pca_shape_coeffs) r["pca_shape_coeffs"].push_back(FormatGeneral(c));
  r["primary_skin_texture"] = s.primary_skin_texture;
  root["head_pose"] = FormatVec({Wrap360Deg(RadToDeg(s.camera_pitch_rad)),
                                 Wrap360Deg(180.0 + RadToDeg(s.camera_yaw_rad)), 0.0},
                                4);
  if (s.extras) {
    const SampleExtras& e = *s.extras;
    ordered_json g2;
    g2["version"] = e.version;
    g2["image_size"] = {s.image_size.width, s.image_size.height};
    g2["seed"] = e.seed;
    g2["index"] = e.index;
    g2["eye_side"] = EyeName(e.eye_side);
    g2["model_pack"] = e.model_pack;
    g2["gaze_in_camera"] = Vec(s.gaze_in_camera);
    const PitchYaw py = PitchYawFromVector(s.gaze_in_camera);
    g2["gaze_pitch_deg"] = RadToDeg(py.pitch_rad);
    g2["gaze_yaw_deg"] = RadToDeg(py.yaw_rad);
    g2["camera_pitch_deg"] = RadToDeg(s.camera_pitch_rad);
    g2["camera_yaw_deg"] = RadToDeg(s.camera_yaw_rad);
    g2["medial_corner_px"] = Vec(e.medial_corner_px);
    g2["lateral_corner_px"] = Vec(e.lateral_corner_px);
    if (e.medial_canthus_px) g2["medial_canthus_px"] = Vec(*e.medial_canthus_px);
    g2["medial_corner_in_camera_mm"] = Vec(e.medial_corner_in_camera_mm);
    g2["lateral_corner_in_camera_mm"] = Vec(e.lateral_corner_in_camera_mm);
    g2["eyeball_center_px"] = Vec(e.eyeball_center_px);
    g2["eyeball_center_in_camera_mm"] = Vec(e.eyeball_center_in_camera_mm);
    g2["eyeball_radius_mm"] = e.eyeball_radius_mm;
    g2["iris_radius_mm"] = e.iris_radius_mm;
    g2["pupil_radius_mm"] = e.pupil_radius_mm;
    g2["pixels_per_mm"] = e.pixels_per_mm;
    g2["shape_coeffs_sigma"] = e.shape_coeffs_sigma;
    if (!e.details.is_null()) g2["details"] = e.details;
    root["gazebank"] = std::move(g2);
  }
  return root.dump(2) + "\n";
}

Status WriteEyeSampleFile(const fs::path& path, const EyeSample& sample) {
  return WriteFileAtomic(path, EyeSampleToJson(sample));
}

}  // namespace gazebank
