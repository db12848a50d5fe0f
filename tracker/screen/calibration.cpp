// SPDX-License-Identifier: MIT
#include "tracker/screen/calibration.h"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <numeric>
#include <random>

#include <fmt/format.h>

#include "core/angles.h"
#include "core/file_io.h"
#include "core/json_limits.h"

namespace gazebank::tracker {

namespace {

glm::dvec2 YawPitchDeg(const glm::dvec3& g) {
  const PitchYaw py = PitchYawFromVector(g);
  return {RadToDeg(py.yaw_rad), RadToDeg(py.pitch_rad)};
}

glm::dvec3 FromYawPitchDeg(const glm::dvec2& yp) {
  return VectorFromPitchYaw(PitchYaw{DegToRad(yp.y), DegToRad(yp.x)});
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// A usable (eye, sample) pair after rejection.
struct Usable {
  int sample;
  int eye;
};

struct Candidate {
  CalibrationModel model;
  std::array<EyeCorrection, 2> eyes;
};

// Ridge fit of one output row of the affine map: minimises sum (a.x - y)^2 + lambda (a_lin -
// prior_lin)^2 over the per-target means.
std::array<double, 3> FitRow(const std::vector<glm::dvec2>& x, const std::vector<double>& y,
                             const std::array<double, 3>& prior, double lambda) {
  glm::dmat3 m(0.0);  // column-major: m[col][row]
  glm::dvec3 b(0.0);
  for (size_t i = 0; i < x.size(); ++i) {
    const glm::dvec3 xi(x[i].x, x[i].y, 1.0);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) m[c][r] += xi[r] * xi[c];
      b[r] += xi[r] * y[i];
    }
  }
  for (int d = 0; d < 2; ++d) {
    m[d][d] += lambda;
    b[d] += lambda * prior[d];
  }
  const glm::dvec3 a = glm::inverse(m) * b;
  return {a.x, a.y, a.z};
}

}  // namespace

Status CheckCorrection(const EyeCorrection& c) {
  for (int r = 0; r < 2; ++r)
    for (int k = 0; k < 3; ++k) {
      const double v = c.a[r][k];
      const double limit = k < 2 ? 3.0 : 60.0;
      if (!std::isfinite(v) || std::abs(v) > limit)
        return Status::Error(fmt::format("a[{}][{}] = {} is out of range (+-{})", r, k, v, limit));
    }
  return Status::Ok();
}

const char* CalibrationModelName(CalibrationModel model) {
  switch (model) {
    case CalibrationModel::kNone:
      return "none";
    case CalibrationModel::kOffset:
      return "offset";
    case CalibrationModel::kAffine:
      return "affine";
  }
  return "?";
}

glm::dvec3 EyeCorrection::Apply(const glm::dvec3& gaze) const {
  const glm::dvec2 yp = YawPitchDeg(gaze);
  const glm::dvec2 out(a[0][0] * yp.x + a[0][1] * yp.y + a[0][2],
                       a[1][0] * yp.x + a[1][1] * yp.y + a[1][2]);
  return FromYawPitchDeg(out);
}

std::vector<CalibrationTarget> DefaultCalibrationTargets(const ScreenGeometry& screen,
                                                         uint64_t seed) {
  std::vector<CalibrationTarget> fit, val;
  for (double fy : {0.1, 0.5, 0.9})
    for (double fx : {0.1, 0.5, 0.9})
      fit.push_back({{fx * screen.width_mm, fy * screen.height_mm}});
  for (double fy : {0.3, 0.7})
    for (double fx : {0.3, 0.7})
      val.push_back({{fx * screen.width_mm, fy * screen.height_mm}, true});
  std::mt19937_64 rng(seed);
  // Fisher-Yates with our own draws: std::shuffle's use of the engine is not specified.
  auto shuffle = [&](std::vector<CalibrationTarget>* v) {
    for (size_t i = v->size(); i > 1; --i) std::swap((*v)[i - 1], (*v)[rng() % i]);
  };
  shuffle(&fit);
  shuffle(&val);
  fit.insert(fit.end(), val.begin(), val.end());
  return fit;
}

Status CalibrationOptions::Check() const {
  if (!(min_confidence >= 0 && min_confidence <= 1))
    return Status::Error("min_confidence must be within 0..1");
  if (!(outlier_deg > 0)) return Status::Error("outlier_deg must be positive");
  if (min_samples_per_target < 1 || min_fit_targets < 3 || min_validation_targets < 1)
    return Status::Error(
        "min_samples_per_target >= 1, min_fit_targets >= 3, "
        "min_validation_targets >= 1");
  if (!(min_spread_deg >= 0) || !(ridge >= 0))
    return Status::Error("spread and ridge must be >= 0");
  return Status::Ok();
}

namespace {

// The fit's stages. Each sample's eyes are kept per target (sample indices, in time order).
using PerTarget = std::vector<std::array<std::vector<int>, 2>>;

// Stage 1: drops unmeasured, low-confidence and pose-less eyes.
StatusOr<PerTarget> UsableEyes(int nt, const std::vector<CalibrationSample>& samples,
                               const CalibrationOptions& o, CalibrationResult* result) {
  PerTarget per_target(nt);
  for (int i = 0; i < static_cast<int>(samples.size()); ++i) {
    const CalibrationSample& s = samples[i];
    if (s.target < 0 || s.target >= nt)
      return Status::Error(fmt::format("sample {} names target {} of {}", i, s.target, nt));
    for (int e = 0; e < 2; ++e) {
      const glm::dvec3& g = s.gaze[e];
      if (!s.measured[e] || !s.has_pose || !std::isfinite(g.x) || !std::isfinite(g.y) ||
          !std::isfinite(g.z) || glm::length(g) < 0.5) {
        ++result->rejected_unmeasured;
        continue;
      }
      if (!(s.confidence[e] >= o.min_confidence)) {
        ++result->rejected_confidence;
        continue;
      }
      per_target[s.target][e].push_back(i);
    }
  }
  return per_target;
}

// Stage 2: drops glances away, eyes far from their target's median gaze for that eye.
void DropOutliers(const std::vector<CalibrationSample>& samples, const CalibrationOptions& o,
                  PerTarget* per_target, CalibrationResult* result) {
  for (auto& eyes : *per_target)
    for (int e = 0; e < 2; ++e) {
      std::vector<int>& v = eyes[e];
      std::vector<double> yaw, pitch;
      for (int i : v) {
        const glm::dvec2 yp = YawPitchDeg(samples[i].gaze[e]);
        yaw.push_back(yp.x);
        pitch.push_back(yp.y);
      }
      const glm::dvec2 med(Median(yaw), Median(pitch));
      std::vector<int> kept;
      for (int i : v) {
        if (glm::length(YawPitchDeg(samples[i].gaze[e]) - med) <= o.outlier_deg)
          kept.push_back(i);
        else
          ++result->rejected_outlier;
      }
      v = kept;
    }
}

// One eye's fit targets: mean measured and mean true (yaw, pitch), deg.
struct FitPoints {
  std::vector<glm::dvec2> measured, truth;
};

// Stage 3a: the fit targets' mean angles for eye `e`, refused when too few targets or when they
// do not spread (the tracker did not follow the dots).
StatusOr<FitPoints> EyeFitPoints(int e, const ScreenGeometry& screen,
                                 const std::vector<CalibrationTarget>& targets,
                                 const std::vector<CalibrationSample>& samples,
                                 const PerTarget& per_target, const CalibrationOptions& o,
                                 CalibrationResult* result) {
  FitPoints p;
  for (size_t t = 0; t < targets.size(); ++t) {
    if (targets[t].validation) continue;
    const std::vector<int>& v = per_target[t][e];
    if (static_cast<int>(v.size()) < o.min_samples_per_target) continue;
    glm::dvec2 m(0.0), y(0.0);
    for (int i : v) {
      m += YawPitchDeg(samples[i].gaze[e]);
      y += YawPitchDeg(glm::normalize(screen.PointInCamera(targets[samples[i].target].mm) -
                                      samples[i].eye_centre_mm[e]));
    }
    p.measured.push_back(m / static_cast<double>(v.size()));
    p.truth.push_back(y / static_cast<double>(v.size()));
    result->samples += static_cast<int>(v.size());
  }
  if (static_cast<int>(p.measured.size()) < o.min_fit_targets)
    return Status::Error(fmt::format(
        "eye {}: only {} of the fit targets gave {} or more usable samples (need {}); "
        "rejected so far (both eyes): {} unmeasured (blinks, held gaze, no head pose), {} "
        "under confidence {}, {} glances away: calibrate again with the face well lit and the "
        "eyes on each dot",
        e, p.measured.size(), o.min_samples_per_target, o.min_fit_targets,
        result->rejected_unmeasured, result->rejected_confidence, o.min_confidence,
        result->rejected_outlier));
  glm::dvec2 lo = p.measured[0], hi = p.measured[0];
  for (const glm::dvec2& m : p.measured) {
    lo = glm::min(lo, m);
    hi = glm::max(hi, m);
  }
  if (std::max(hi.x - lo.x, hi.y - lo.y) < o.min_spread_deg)
    return Status::Error(fmt::format(
        "eye {}: every target gave about the same gaze (spread {:.2f} deg yaw, {:.2f} deg "
        "pitch, under {} deg): the tracker did not follow the dots, so there is nothing to fit",
        e, hi.x - lo.x, hi.y - lo.y, o.min_spread_deg));
  return p;
}

// Stage 3b: the offset and the ridge-pulled affine correction of one eye.
EyeCorrection OffsetFit(const FitPoints& p) {
  EyeCorrection offset;
  glm::dvec2 d(0.0);
  for (size_t i = 0; i < p.measured.size(); ++i) d += p.truth[i] - p.measured[i];
  d /= static_cast<double>(p.measured.size());
  offset.a[0][2] = d.x;
  offset.a[1][2] = d.y;
  return offset;
}

EyeCorrection AffineFit(const FitPoints& p, double ridge) {
  EyeCorrection affine;
  const double lambda = ridge * static_cast<double>(p.measured.size());
  std::vector<double> ty, tp;
  for (const glm::dvec2& t : p.truth) {
    ty.push_back(t.x);
    tp.push_back(t.y);
  }
  affine.a[0] = FitRow(p.measured, ty, {1, 0, 0}, lambda);
  affine.a[1] = FitRow(p.measured, tp, {0, 1, 0}, lambda);
  return affine;
}

// Stage 4a: enough validation targets with usable samples of both eyes.
Status CheckValidationTargets(const std::vector<CalibrationTarget>& targets,
                              const PerTarget& per_target, const CalibrationOptions& o) {
  int validation_targets = 0;
  for (size_t t = 0; t < targets.size(); ++t)
    if (targets[t].validation &&
        static_cast<int>(std::min(per_target[t][0].size(), per_target[t][1].size())) >=
            o.min_samples_per_target)
      ++validation_targets;
  if (validation_targets < o.min_validation_targets)
    return Status::Error(fmt::format(
        "only {} validation targets gave {} or more usable samples for both eyes (need {})",
        validation_targets, o.min_samples_per_target, o.min_validation_targets));
  return Status::Ok();
}

// Sums of one slot's validation figures (eye 0, eye 1, the two eyes' mean gaze).
struct SlotSums {
  double deg = 0, px = 0, sq_step = 0;
  int n = 0, n_px = 0, n_step = 0;
  std::optional<glm::dvec3> previous;  // the slot's last direction on this target

  void Add(const ScreenGeometry& screen, const CalibrationTarget& target, const glm::dvec3& origin,
           const glm::dvec3& dir) {
    const glm::dvec3 want = glm::normalize(screen.PointInCamera(target.mm) - origin);
    deg += RadToDeg(AngularDistanceRad(dir, want));
    ++n;
    if (auto p = IntersectScreen(screen, origin, dir)) {
      px += glm::length(p->px - screen.MmToPx(target.mm));
      ++n_px;
    }
    if (previous) {
      const double step = RadToDeg(AngularDistanceRad(dir, *previous));
      sq_step += step * step;
      ++n_step;
    }
    previous = dir;
  }
};

// Stage 4b: a candidate correction's accuracy and precision on the validation targets.
ValidationReport Validate(const Candidate& c, const ScreenGeometry& screen,
                          const std::vector<CalibrationTarget>& targets,
                          const std::vector<CalibrationSample>& samples,
                          const PerTarget& per_target) {
  std::array<SlotSums, 3> sums;
  for (size_t t = 0; t < targets.size(); ++t) {
    if (!targets[t].validation) continue;
    for (SlotSums& s : sums) s.previous.reset();
    // Samples where each eye is usable, in time order (the samples' order).
    std::vector<int> order;
    for (int e = 0; e < 2; ++e)
      order.insert(order.end(), per_target[t][e].begin(), per_target[t][e].end());
    std::sort(order.begin(), order.end());
    order.erase(std::unique(order.begin(), order.end()), order.end());
    for (int i : order) {
      const CalibrationSample& s = samples[i];
      std::array<std::optional<glm::dvec3>, 2> g;
      for (int e = 0; e < 2; ++e)
        if (std::binary_search(per_target[t][e].begin(), per_target[t][e].end(), i))
          g[e] = c.eyes[e].Apply(s.gaze[e]);
      for (int e = 0; e < 2; ++e)
        if (g[e]) sums[e].Add(screen, targets[t], s.eye_centre_mm[e], *g[e]);
      if (g[0] && g[1])
        sums[2].Add(screen, targets[t], 0.5 * (s.eye_centre_mm[0] + s.eye_centre_mm[1]),
                    glm::normalize(*g[0] + *g[1]));
    }
  }
  ValidationReport r;
  for (int slot = 0; slot < 3; ++slot) {
    const SlotSums& s = sums[slot];
    AccuracyFigures& f = r.eyes[slot];
    f.samples = s.n;
    f.accuracy_deg = s.n ? s.deg / s.n : NAN;
    f.accuracy_px = s.n_px ? s.px / s.n_px : NAN;
    f.precision_deg = s.n_step ? std::sqrt(s.sq_step / s.n_step) : NAN;
  }
  return r;
}

}  // namespace

StatusOr<CalibrationResult> FitCalibration(const ScreenGeometry& screen,
                                           const std::vector<CalibrationTarget>& targets,
                                           const std::vector<CalibrationSample>& samples,
                                           const CalibrationOptions& o) {
  GB_RETURN_IF_ERROR(o.Check());
  GB_RETURN_IF_ERROR(screen.Check().WithContext("screen"));
  CalibrationResult result;
  GB_ASSIGN_OR_RETURN(PerTarget per_target,
                      UsableEyes(static_cast<int>(targets.size()), samples, o, &result));
  DropOutliers(samples, o, &per_target, &result);
  std::array<bool, 3> implausible{};  // a fit no person has (noise fitted): not offered
  std::array<Candidate, 3> candidates = {Candidate{CalibrationModel::kNone, {}},
                                         Candidate{CalibrationModel::kOffset, {}},
                                         Candidate{CalibrationModel::kAffine, {}}};
  for (int e = 0; e < 2; ++e) {
    GB_ASSIGN_OR_RETURN(const FitPoints points,
                        EyeFitPoints(e, screen, targets, samples, per_target, o, &result));
    candidates[1].eyes[e] = OffsetFit(points);
    candidates[2].eyes[e] = AffineFit(points, o.ridge);
    for (int m = 1; m < 3; ++m)
      if (!CheckCorrection(candidates[m].eyes[e]).ok()) implausible[m] = true;
  }
  GB_RETURN_IF_ERROR(CheckValidationTargets(targets, per_target, o));
  std::array<ValidationReport, 3> reports;
  for (int m = 0; m < 3; ++m) {
    reports[m] = Validate(candidates[m], screen, targets, samples, per_target);
    result.model_accuracy_deg[m] = implausible[m] ? NAN : reports[m].eyes[2].accuracy_deg;
  }
  int best = 0;
  for (int m = 1; m < 3; ++m)
    if (!implausible[m] && result.model_accuracy_deg[m] < result.model_accuracy_deg[best]) best = m;
  result.before = reports[0];
  if (best == 0)
    return Status::Error(fmt::format(
        "the correction does not help on the validation targets (combined accuracy {:.2f} deg "
        "without, {:.2f} with an offset, {:.2f} affine): no profile is written; calibrate again "
        "keeping the head still and the eyes on each dot",
        result.model_accuracy_deg[0], result.model_accuracy_deg[1], result.model_accuracy_deg[2]));
  result.model = candidates[best].model;
  result.eyes = candidates[best].eyes;
  result.after = reports[best];
  return result;
}

// Profiles.

namespace {

nlohmann::json FiguresJson(const ValidationReport& r) {
  nlohmann::json j;
  const char* names[3] = {"eye0", "eye1", "combined"};
  for (int s = 0; s < 3; ++s) {
    const AccuracyFigures& f = r.eyes[s];
    auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
    j[names[s]] = {{"accuracy_deg", num(f.accuracy_deg)},
                   {"accuracy_px", num(f.accuracy_px)},
                   {"precision_deg", num(f.precision_deg)},
                   {"samples", f.samples}};
  }
  return j;
}

ValidationReport FiguresFromJson(const nlohmann::json& j) {
  ValidationReport r;
  const char* names[3] = {"eye0", "eye1", "combined"};
  for (int s = 0; s < 3; ++s) {
    const nlohmann::json& f = j.at(names[s]);
    auto num = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; };
    r.eyes[s] = {num(f.at("accuracy_deg")), num(f.at("accuracy_px")), num(f.at("precision_deg")),
                 f.at("samples").get<int>()};
  }
  return r;
}

std::string UtcNow() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

nlohmann::json ScreenToJson(const ScreenGeometry& g) {
  return {{"size_mm", {g.width_mm, g.height_mm}},
          {"size_px", {g.width_px, g.height_px}},
          {"top_centre_mm", {g.top_centre_mm.x, g.top_centre_mm.y, g.top_centre_mm.z}},
          {"tilt_deg", g.tilt_deg}};
}

StatusOr<ScreenGeometry> ScreenFromJson(const nlohmann::json& j) {
  ScreenGeometry g;
  try {
    g.width_mm = j.at("size_mm").at(0).get<double>();
    g.height_mm = j.at("size_mm").at(1).get<double>();
    g.width_px = j.at("size_px").at(0).get<int>();
    g.height_px = j.at("size_px").at(1).get<int>();
    const auto& c = j.at("top_centre_mm");
    g.top_centre_mm = {c.at(0).get<double>(), c.at(1).get<double>(), c.at(2).get<double>()};
    g.tilt_deg = j.at("tilt_deg").get<double>();
  } catch (const nlohmann::json::exception& e) {
    return Status::Error(fmt::format("screen: {}", e.what()));
  }
  GB_RETURN_IF_ERROR(g.Check().WithContext("screen"));
  return g;
}

nlohmann::json ProfileToJson(const CalibrationProfile& p) {
  nlohmann::json eyes = nlohmann::json::array();
  for (const EyeCorrection& c : p.eyes) eyes.push_back({c.a[0], c.a[1]});
  return {{"format", "gazebank-calibration"},
          {"version", kProfileVersion},
          {"created", p.created.empty() ? UtcNow() : p.created},
          {"screen", ScreenToJson(p.screen)},
          {"model", CalibrationModelName(p.model)},
          {"eyes", eyes},
          {"bank", p.bank},
          {"camera", p.camera},
          {"validation", {{"before", FiguresJson(p.before)}, {"after", FiguresJson(p.after)}}}};
}

StatusOr<CalibrationProfile> ProfileFromJson(const nlohmann::json& j) {
  if (!j.is_object() || j.value("format", "") != "gazebank-calibration")
    return Status::Error("not a gazebank calibration profile (format)");
  if (j.value("version", 0) != kProfileVersion)
    return Status::Error(fmt::format("profile version {} is not supported (this build reads {})",
                                     j.value("version", nlohmann::json()).dump(), kProfileVersion));
  CalibrationProfile p;
  try {
    GB_ASSIGN_OR_RETURN(p.screen, ScreenFromJson(j.at("screen")));
    const std::string model = j.at("model").get<std::string>();
    if (model == "offset")
      p.model = CalibrationModel::kOffset;
    else if (model == "affine")
      p.model = CalibrationModel::kAffine;
    else if (model == "none")
      p.model = CalibrationModel::kNone;
    else
      return Status::Error(fmt::format("unknown model '{}'", model));
    const auto& eyes = j.at("eyes");
    if (!eyes.is_array() || eyes.size() != 2) return Status::Error("eyes: expected two eyes");
    for (int e = 0; e < 2; ++e) {
      for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 3; ++c) p.eyes[e].a[r][c] = eyes.at(e).at(r).at(c).get<double>();
      // Anything a person cannot have is a damaged file.
      GB_RETURN_IF_ERROR(CheckCorrection(p.eyes[e]).WithContext(fmt::format("eye {}", e)));
    }
    p.bank = j.value("bank", nlohmann::json::object());
    p.camera = j.value("camera", nlohmann::json::object());
    p.created = j.value("created", "");
    if (j.contains("validation")) {
      p.before = FiguresFromJson(j.at("validation").at("before"));
      p.after = FiguresFromJson(j.at("validation").at("after"));
    }
  } catch (const nlohmann::json::exception& e) {
    return Status::Error(fmt::format("bad profile: {}", e.what()));
  }
  return p;
}

Status SaveProfile(const std::filesystem::path& path, const CalibrationProfile& profile) {
  return WriteFileAtomic(path, ProfileToJson(profile).dump(2) + "\n");
}

StatusOr<CalibrationProfile> LoadProfile(const std::filesystem::path& path) {
  GB_ASSIGN_OR_RETURN(const std::string text, ReadFile(path));
  auto j = ParseJsonLimited(text, path.string());
  if (!j.ok()) return Status::Error(fmt::format("profile {}: {}", path.string(), j.message()));
  auto p = ProfileFromJson(*j);
  if (!p.ok()) return Status::Error(fmt::format("profile {}: {}", path.string(), p.message()));
  return p;
}

}  // namespace gazebank::tracker
