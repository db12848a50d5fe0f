// SPDX-License-Identifier: MIT
#include "tracker/scene/scene.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "core/angles.h"
#include "core/default_bank.h"
#include "core/eye_crop.h"
#include "core/json_limits.h"
#include "core/random.h"
#include "tracker/face/head_pose.h"
#include "tracker/gaze/pose_match.h"
#include "tracker/sources/dataset.h"

namespace gazebank::tracker {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

double Percentile(const std::vector<double>& sorted, double q) {
  const double at = q * static_cast<double>(sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(at));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (at - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

StatusOr<double> Number(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number())
    return Status::Error(fmt::format("'{}' is missing or not a number", key));
  const double v = j[key].get<double>();
  if (!std::isfinite(v)) return Status::Error(fmt::format("'{}' is not finite", key));
  return v;
}

StatusOr<SceneSpread> SpreadAt(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key)) return Status::Error(fmt::format("'{}' is missing", key));
  return SceneSpread::FromJson(j[key]).WithContext(key);
}

// The light around one eye: a plane a + b u + c v fitted to the grey levels of a square of twice
// the eye's width, with u, v in eye widths from its centre (least squares on a grid of at most
// 32 x 32 points). Returns false when the square is too small or dark to say.
struct EyeLight {
  double gradient_deg = 0, gradient = 0, contrast = 0, brightness = 0;
};
bool MeasureEyeLight(const cv::Mat& image, const cv::Point2d& medial, const cv::Point2d& lateral,
                     EyeLight* out) {
  const double w = cv::norm(lateral - medial);
  if (!(w >= 4)) return false;
  const cv::Point2d c = 0.5 * (medial + lateral);
  const cv::Rect box =
      cv::Rect(
          cv::Point(static_cast<int>(std::lround(c.x - w)), static_cast<int>(std::lround(c.y - w))),
          cv::Size(static_cast<int>(std::lround(2 * w)), static_cast<int>(std::lround(2 * w)))) &
      cv::Rect(0, 0, image.cols, image.rows);
  if (box.width < 8 || box.height < 8) return false;
  cv::Mat grey;  // of the square alone
  if (image.channels() == 1)
    grey = image(box);
  else
    cv::cvtColor(image(box), grey, cv::COLOR_BGR2GRAY);
  const int step = std::max(1, std::max(box.width, box.height) / 32);
  cv::Matx33d ata = cv::Matx33d::zeros();
  cv::Vec3d atb(0, 0, 0);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int y = box.y; y < box.y + box.height; y += step) {
    const uint8_t* row = grey.ptr<uint8_t>(y - box.y);
    for (int x = box.x; x < box.x + box.width; x += step) {
      const double v = row[x - box.x];
      const cv::Vec3d a(1.0, (x - c.x) / w, (y - c.y) / w);
      ata += a * a.t();
      atb += a * v;
      sum += v, sum2 += v * v;
      ++n;
    }
  }
  const double mean = sum / n;
  if (n < 16 || mean < 1) return false;
  if (!(cv::determinant(ata) > 1e-9 * n * n * n)) return false;
  const cv::Vec3d p = ata.solve(atb, cv::DECOMP_CHOLESKY);
  out->brightness = mean;
  out->contrast = std::sqrt(std::max(0.0, sum2 / n - mean * mean)) / mean;
  out->gradient = std::hypot(p[1], p[2]) / mean;
  out->gradient_deg = RadToDeg(std::atan2(p[2], p[1]));
  return true;
}

}  // namespace

SceneSpread SceneSpread::Of(std::vector<double> v) {
  SceneSpread s;
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.n = static_cast<int>(v.size());
  s.median = Percentile(v, 0.5);
  s.p10 = Percentile(v, 0.1);
  s.p90 = Percentile(v, 0.9);
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / s.n;
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  s.sd = std::sqrt(ss / s.n);
  return s;
}

json SceneSpread::ToJson() const {
  return {{"n", n}, {"median", median}, {"p10", p10}, {"p90", p90}, {"sd", sd}};
}

StatusOr<SceneSpread> SceneSpread::FromJson(const json& j) {
  SceneSpread s;
  if (!j.is_object() || !j.contains("n")) return Status::Error("'n' is missing");
  GB_ASSIGN_OR_RETURN(const int64_t n, JsonInteger(j["n"], 0, INT32_MAX).WithContext("'n'"));
  s.n = static_cast<int>(n);
  if (s.n == 0) return s;
  GB_ASSIGN_OR_RETURN(s.median, Number(j, "median"));
  GB_ASSIGN_OR_RETURN(s.p10, Number(j, "p10"));
  GB_ASSIGN_OR_RETURN(s.p90, Number(j, "p90"));
  GB_ASSIGN_OR_RETURN(s.sd, Number(j, "sd"));
  if (!(s.p10 <= s.median && s.median <= s.p90) || s.sd < 0)
    return Status::Error("the percentiles are out of order or the deviation negative");
  return s;
}

json SceneDescription::ToJson() const {
  json j;
  j["version"] = version;
  j["source"] = source;
  j["source_kind"] = source_kind;
  j["frames"] = frames;
  j["frames_with_face"] = frames_with_face;
  j["views_deg"] = json::array();
  for (const SceneView& v : views)
    j["views_deg"].push_back({{"pitch", v.pitch_deg.ToJson()}, {"yaw", v.yaw_deg.ToJson()}});
  j["eye_px"] = eye_px.ToJson();
  j["camera"] = {{"image_size", {image_size.width, image_size.height}},
                 {"fx", fx},
                 {"fy", fy},
                 {"cx", cx},
                 {"cy", cy},
                 {"from", intrinsics}};
  j["pose_noise_deg"] = pose_noise_deg;
  j["pose_noise_seed"] = pose_noise_seed;
  j["light"] = {{"gradient_deg", light.gradient_deg.ToJson()},
                {"gradient", light.gradient.ToJson()},
                {"contrast", light.contrast.ToJson()},
                {"brightness", light.brightness.ToJson()}};
  return j;
}

StatusOr<SceneDescription> SceneDescription::FromJson(const json& j) {
  SceneDescription d;
  if (!j.is_object()) return Status::Error("a scene description is a JSON object");
  GB_ASSIGN_OR_RETURN(const double version, Number(j, "version"));
  if (version != kSceneDescriptionVersion)
    return Status::Error(fmt::format("scene description version {} (this build reads {})", version,
                                     kSceneDescriptionVersion));
  d.source = j.value("source", "");
  d.source_kind = j.value("source_kind", "");
  auto count = [&](const char* key, int* out) -> Status {
    if (!j.contains(key)) return Status::Ok();
    GB_ASSIGN_OR_RETURN(const int64_t v, JsonInteger(j[key], 0, INT32_MAX).WithContext(key));
    *out = static_cast<int>(v);
    return Status::Ok();
  };
  GB_RETURN_IF_ERROR(count("frames", &d.frames));
  GB_RETURN_IF_ERROR(count("frames_with_face", &d.frames_with_face));
  const json& views = j.contains("views_deg") ? j["views_deg"] : json();
  if (!views.is_array() || views.size() != 2)
    return Status::Error("'views_deg' must list the two eyes' views");
  for (int e = 0; e < 2; ++e) {
    GB_ASSIGN_OR_RETURN(d.views[e].pitch_deg,
                        SpreadAt(views[e], "pitch").WithContext(fmt::format("eye {}", e)));
    GB_ASSIGN_OR_RETURN(d.views[e].yaw_deg,
                        SpreadAt(views[e], "yaw").WithContext(fmt::format("eye {}", e)));
  }
  GB_ASSIGN_OR_RETURN(d.eye_px, SpreadAt(j, "eye_px"));
  if (j.contains("camera") && j["camera"].is_object()) {
    const json& c = j["camera"];
    if (c.contains("image_size") && c["image_size"].is_array() && c["image_size"].size() == 2) {
      GB_ASSIGN_OR_RETURN(
          const int64_t w,
          JsonInteger(c["image_size"][0], 0, kMaxSampleImageSide).WithContext("image_size"));
      GB_ASSIGN_OR_RETURN(
          const int64_t h,
          JsonInteger(c["image_size"][1], 0, kMaxSampleImageSide).WithContext("image_size"));
      d.image_size = {static_cast<int>(w), static_cast<int>(h)};
    }
    d.fx = c.value("fx", 0.0), d.fy = c.value("fy", 0.0);
    d.cx = c.value("cx", 0.0), d.cy = c.value("cy", 0.0);
    d.intrinsics = c.value("from", "");
  }
  d.pose_noise_deg = j.value("pose_noise_deg", 0.0);
  if (j.contains("pose_noise_seed")) {
    GB_ASSIGN_OR_RETURN(d.pose_noise_seed,
                        JsonUnsigned(j["pose_noise_seed"]).WithContext("pose_noise_seed"));
  }
  if (j.contains("light") && j["light"].is_object()) {
    const json& l = j["light"];
    GB_ASSIGN_OR_RETURN(d.light.gradient_deg, SpreadAt(l, "gradient_deg"));
    GB_ASSIGN_OR_RETURN(d.light.gradient, SpreadAt(l, "gradient"));
    GB_ASSIGN_OR_RETURN(d.light.contrast, SpreadAt(l, "contrast"));
    GB_ASSIGN_OR_RETURN(d.light.brightness, SpreadAt(l, "brightness"));
  }
  return d;
}

std::string SceneDescription::Summary() const {
  auto view = [](const SceneView& v) {
    if (v.yaw_deg.n == 0) return std::string("not seen");
    return fmt::format("pitch {:+.1f} ({:+.1f}..{:+.1f}), yaw {:+.1f} ({:+.1f}..{:+.1f})",
                       v.pitch_deg.median, v.pitch_deg.p10, v.pitch_deg.p90, v.yaw_deg.median,
                       v.yaw_deg.p10, v.yaw_deg.p90);
  };
  return fmt::format(
      "{} frames ({} with a face); eye {:.1f} px ({:.1f}..{:.1f}); right eye's camera {}; left "
      "eye's camera {}; light: gradient {:.2f} towards {:.0f} deg, contrast {:.2f}",
      frames, frames_with_face, eye_px.median, eye_px.p10, eye_px.p90, view(views[0]),
      view(views[1]), light.gradient.median, light.gradient_deg.median, light.contrast.median);
}

SceneMeter::SceneMeter(std::string source, std::string source_kind)
    : source_(std::move(source)), kind_(std::move(source_kind)) {}

void SceneMeter::AddLight(const cv::Mat& image, const cv::Point2d& medial,
                          const cv::Point2d& lateral) {
  EyeLight light;
  if (!MeasureEyeLight(image, medial, lateral, &light)) return;
  gradient_deg_.push_back(light.gradient_deg);
  gradient_.push_back(light.gradient);
  contrast_.push_back(light.contrast);
  brightness_.push_back(light.brightness);
}

void SceneMeter::AddFrame(const cv::Mat& bgr, const GazeResult& result,
                          const CameraIntrinsics& intrinsics) {
  ++frames_;
  size_ = {intrinsics.width_px, intrinsics.height_px};
  fx_ = intrinsics.fx_px, fy_ = intrinsics.fy_px, cx_ = intrinsics.cx_px, cy_ = intrinsics.cy_px;
  const FaceResult* face = nullptr;
  for (const FaceResult& f : result.faces)
    if (!face || f.box.area() > face->box.area()) face = &f;
  if (!face) return;
  ++with_face_;
  std::array<glm::dvec3, 2> centres{};
  if (face->has_head_pose) centres = EyeballCentresInCamera(face->head_pose);
  for (int e = 0; e < 2; ++e) {
    const EyeResult& er = face->eyes[e];
    // Eyes whose crop was cut (open, corners usable); a closed eye's corners are still dlib's.
    if (er.status != EyeStatus::kOk && er.status != EyeStatus::kNoNeighbour) continue;
    eye_px_.push_back(cv::norm(cv::Point2d(er.lateral) - cv::Point2d(er.medial)));
    if (face->has_head_pose) {
      const glm::dvec2 v =
          EyeCameraPose(face->head_pose, centres[e], e == 0 ? Eye::kRight : Eye::kLeft);
      pitch_[e].push_back(RadToDeg(v.x));
      yaw_[e].push_back(RadToDeg(v.y));
    }
    AddLight(bgr, er.medial, er.lateral);
  }
}

void SceneMeter::AddSample(const EyeSample& sample, const cv::Mat& image) {
  const uint64_t index = sample.extras ? sample.extras->index : static_cast<uint64_t>(frames_);
  ++frames_;
  auto corners = AlignmentCorners(sample);
  if (!corners.ok()) return;
  ++with_face_;
  size_ = sample.image_size;
  const int e = corners->eye == Eye::kRight ? 0 : 1;
  RandomStream noise(pose_noise_seed_, index, "scene-pose-noise");
  const double dp = noise.Normal() * pose_noise_deg_, dy = noise.Normal() * pose_noise_deg_;
  const glm::dvec2 v =
      StoredCameraPose(sample.camera_pitch_rad, sample.camera_yaw_rad, corners->eye);
  pitch_[e].push_back(RadToDeg(v.x) + dp);
  yaw_[e].push_back(RadToDeg(v.y) + dy);
  const double sensor = SensorEyeWidthPx(sample);
  eye_px_.push_back(sensor > 0 ? sensor : cv::norm(corners->lateral - corners->medial));
  if (!image.empty()) AddLight(image, corners->medial, corners->lateral);
}

StatusOr<SceneDescription> SceneMeter::Finish() const {
  if (eye_px_.empty())
    return Status::Error(fmt::format("no eye measured in {} ({} frames, {} with a face)", source_,
                                     frames_, with_face_));
  SceneDescription d;
  d.source = source_;
  d.source_kind = kind_;
  d.frames = frames_;
  d.frames_with_face = with_face_;
  for (int e = 0; e < 2; ++e) {
    d.views[e].pitch_deg = SceneSpread::Of(pitch_[e]);
    d.views[e].yaw_deg = SceneSpread::Of(yaw_[e]);
  }
  d.eye_px = SceneSpread::Of(eye_px_);
  d.image_size = size_;
  d.fx = fx_, d.fy = fy_, d.cx = cx_, d.cy = cy_;
  d.intrinsics = intrinsics_;
  d.pose_noise_deg = pose_noise_deg_;
  d.pose_noise_seed = pose_noise_seed_;
  d.light.gradient_deg = SceneSpread::Of(gradient_deg_);
  d.light.gradient = SceneSpread::Of(gradient_);
  d.light.contrast = SceneSpread::Of(contrast_);
  d.light.brightness = SceneSpread::Of(brightness_);
  return d;
}

StatusOr<SceneDescription> MeasureRenderedScene(const fs::path& dir, double pose_noise_deg,
                                                uint64_t seed) {
  if (!(pose_noise_deg >= 0) || !std::isfinite(pose_noise_deg))
    return Status::Error("the pose noise must be an angle >= 0");
  GB_ASSIGN_OR_RETURN(const auto files, ListSamples(dir));
  if (files.empty()) return Status::Error(fmt::format("no rendered samples in {}", dir.string()));
  SceneMeter meter(dir.string(), "renders");
  meter.set_intrinsics_source("renders (orthographic eye cameras; no intrinsics)");
  meter.set_pose_noise(pose_noise_deg, seed);
  for (const SampleFiles& f : files) {
    GB_ASSIGN_OR_RETURN(const EyeSample sample, ReadEyeSampleFile(f.json).WithContext(f.json));
    cv::Mat image;
    if (!f.image.empty()) image = cv::imread(f.image.string(), cv::IMREAD_COLOR);
    meter.AddSample(sample, image);
  }
  return meter.Finish();
}

Status AdaptOptions::ParseAdapted(const std::string& text) {
  pitch = yaw = eye = false;
  size_t from = 0;
  while (from <= text.size()) {
    const size_t comma = std::min(text.find(',', from), text.size());
    const std::string part = text.substr(from, comma - from);
    if (part == "pitch")
      pitch = true;
    else if (part == "yaw")
      yaw = true;
    else if (part == "eye")
      eye = true;
    else
      return Status::Error(
          fmt::format("'{}': what to adapt is a list of pitch, yaw and eye", text));
    from = comma + 1;
  }
  return Status::Ok();
}

std::string AdaptOptions::Adapted() const {
  std::string s;
  for (auto [on, name] : {std::pair{pitch, "pitch"}, {yaw, "yaw"}, {eye, "eye"}})
    if (on) s += (s.empty() ? "" : ",") + std::string(name);
  return s;
}

Status AdaptOptions::Check() const {
  if (!pitch && !yaw && !eye) return Status::Error("nothing to adapt: name pitch, yaw or eye");
  if (count < 1) return Status::Error("an adapted bank needs at least one sample");
  auto angle = [](double v, const char* what) {
    return std::isfinite(v) && v >= 0 && v <= 45
               ? Status::Ok()
               : Status::Error(fmt::format("{} must be in 0..45 deg", what));
  };
  GB_RETURN_IF_ERROR(angle(pose_margin_deg, "the pose margin"));
  GB_RETURN_IF_ERROR(angle(min_half_range_deg, "the smallest half range"));
  if (!(eye_margin >= 0 && eye_margin <= 2))
    return Status::Error("the eye size margin must be in 0..2");
  return Status::Ok();
}

StatusOr<AdaptedBankPlan> PlanAdaptedBank(const SceneDescription& scene, const AdaptOptions& o) {
  GB_RETURN_IF_ERROR(o.Check());
  if (scene.eye_px.n == 0) return Status::Error("the scene has no measured eye");
  AdaptedBankPlan plan;
  // Centre: the middle of the 10th-90th percentile range (the median, for a symmetric spread);
  // half range: half of it, at least min_half_range_deg, plus the pose margin; clamped to the
  // hemisphere the renderer accepts.
  auto range = [&](const SceneSpread& s, double* centre, double* half) {
    *centre = 0.5 * (s.p10 + s.p90);
    *half = std::max(0.5 * (s.p90 - s.p10), o.min_half_range_deg) + o.pose_margin_deg;
    *centre = std::clamp(*centre, -80.0, 80.0);
    *half = std::min(*half, 89.0 - std::abs(*centre));
  };
  if (o.pitch || o.yaw) {
    for (int e = 0; e < 2; ++e) {
      if (!scene.has_view(e)) continue;
      CameraRangeDeg c{o.generic_pitch, o.generic_yaw, o.generic_dpitch, o.generic_dyaw};
      if (o.pitch) range(scene.views[e].pitch_deg, &c.pitch, &c.dpitch);
      if (o.yaw) range(scene.views[e].yaw_deg, &c.yaw, &c.dyaw);
      plan.cameras.push_back(c);
    }
    if (plan.cameras.empty())
      return Status::Error("the scene has no head pose: no eye's view was measured");
  }
  if (o.eye) {
    plan.eye_px_lo = std::clamp(scene.eye_px.p10 / (1 + o.eye_margin), 4.0, 250.0);
    plan.eye_px_hi = std::clamp(scene.eye_px.p90 * (1 + o.eye_margin), plan.eye_px_lo, 255.0);
  }
  return plan;
}

std::string AdaptedBankPlan::CameraFlag() const {
  std::string s;
  for (const CameraRangeDeg& c : cameras)
    s += fmt::format("{}{:.2f},{:.2f},{:.2f},{:.2f}", s.empty() ? "" : ";", c.pitch, c.yaw,
                     c.dpitch, c.dyaw);
  return s;
}

std::string AdaptedBankPlan::CaptureFlag() const {
  if (eye_px_hi <= 0) return "webcam";
  return fmt::format("webcam,eye={:.1f}:{:.1f}", eye_px_lo, eye_px_hi);
}

std::vector<std::string> AdaptedBankArgs(const AdaptedBankPlan& plan, const AdaptOptions& o,
                                         const fs::path& out, const fs::path& scene_json,
                                         const std::string& assets) {
  const BankRecipe recipe = DefaultBankRecipe();
  std::vector<std::string> args = {"bank",
                                   "--out",
                                   out.string(),
                                   "--count",
                                   std::to_string(o.count),
                                   "--seed",
                                   std::to_string(o.seed),
                                   "--scene",
                                   recipe.scene,
                                   "--preset",
                                   recipe.preset,
                                   "--crop",
                                   recipe.crop,
                                   "--chunk",
                                   std::to_string(recipe.chunk),
                                   "--capture",
                                   plan.CaptureFlag(),
                                   "--scene-description",
                                   scene_json.string()};
  if (!plan.cameras.empty()) args.insert(args.end(), {"--camera", plan.CameraFlag()});
  if (!assets.empty()) args.insert(args.end(), {"--assets", assets});
  return args;
}

}  // namespace gazebank::tracker
