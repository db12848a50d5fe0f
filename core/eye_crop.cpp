// SPDX-License-Identifier: MIT
#include "core/eye_crop.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fmt/format.h>

#include "core/angles.h"
#include "core/eye_sample.h"

namespace gazebank {

// The corner placements were derived by a grid search that minimised the realism error of
// MPIIGaze's eyes against rendered banks (docs/formats.md, "Eye crops"); the paper's 60x38 crop
// uses the same placement, with its two extra rows split above and below.
CropGeometry CropGeometry::MpiiGaze() {
  CropGeometry g;
  g.size = {60, 36};
  g.medial = {14.0, 20.0};
  g.lateral = {45.0, 20.0};
  return g;
}

CropGeometry CropGeometry::Paper() {
  CropGeometry g = MpiiGaze();
  g.size = {60, 38};
  g.medial.y += 1.0;
  g.lateral.y += 1.0;
  return g;
}

StatusOr<CropGeometry> CropGeometry::Parse(const std::string& text) {
  if (text == "paper") return Paper();
  if (text == "mpiigaze") return MpiiGaze();
  CropGeometry g;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%dx%d:%lf,%lf,%lf,%lf%c", &g.size.width, &g.size.height,
                  &g.medial.x, &g.medial.y, &g.lateral.x, &g.lateral.y, &tail) != 6)
    return Status::Error(
        fmt::format("crop geometry '{}': expected 'paper', 'mpiigaze' or WxH:mx,my,lx,ly (e.g. "
                    "60x38:4,18,55,18)",
                    text));
  GB_RETURN_IF_ERROR(g.Check().WithContext(fmt::format("crop geometry '{}'", text)));
  return g;
}

std::string CropGeometry::ToString() const {
  return fmt::format("{}x{}:{},{},{},{}", size.width, size.height, medial.x, medial.y, lateral.x,
                     lateral.y);
}

Status CropGeometry::Check() const {
  if (size.width < 8 || size.height < 8 || size.width > 512 || size.height > 512)
    return Status::Error(fmt::format("crop size {}x{} is not in 8..512", size.width, size.height));
  auto inside = [&](const cv::Point2d& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && p.x >= 0 && p.y >= 0 &&
           p.x <= size.width - 1 && p.y <= size.height - 1;
  };
  if (!inside(medial) || !inside(lateral)) return Status::Error("a corner lies outside the crop");
  if (lateral.x - medial.x < 4.0)
    return Status::Error("the lateral corner must lie at least 4 px right of the medial one");
  return Status::Ok();
}

Status CropOptions::Check() const {
  if (!(min_corner_distance_px >= 1.0)) return Status::Error("min_corner_distance_px must be >= 1");
  if (!(max_roll_deg > 0.0 && max_roll_deg < 180.0))
    return Status::Error("max_roll_deg must be in (0, 180)");
  return Status::Ok();
}

CropTransform::CropTransform(const cv::Matx23d& crop_from_image, Eye eye)
    : crop_from_image_(crop_from_image), eye_(eye) {
  const double a = crop_from_image(0, 0), b = crop_from_image(0, 1);
  const double c = crop_from_image(1, 0), d = crop_from_image(1, 1);
  scale_ = std::sqrt(std::abs(a * d - b * c));
  linear_unit_ = cv::Matx22d(a, b, c, d) * (1.0 / scale_);
  // The image direction that maps to the crop's +x axis, as an angle in the image (y down).
  roll_rad_ = std::atan2(linear_unit_(0, 1), linear_unit_(0, 0));
  if (eye == Eye::kRight) roll_rad_ = std::atan2(linear_unit_(0, 1), -linear_unit_(0, 0));
}

cv::Matx23d CropTransform::image_from_crop() const {
  cv::Matx23d inv;
  cv::invertAffineTransform(crop_from_image_, inv);
  return inv;
}

cv::Point2d CropTransform::ToCrop(const cv::Point2d& p) const {
  const cv::Matx23d& m = crop_from_image_;
  return {m(0, 0) * p.x + m(0, 1) * p.y + m(0, 2), m(1, 0) * p.x + m(1, 1) * p.y + m(1, 2)};
}

cv::Point2d CropTransform::ToImage(const cv::Point2d& p) const {
  const cv::Matx23d m = image_from_crop();
  return {m(0, 0) * p.x + m(0, 1) * p.y + m(0, 2), m(1, 0) * p.x + m(1, 1) * p.y + m(1, 2)};
}

glm::dvec3 CropTransform::GazeToCrop(const glm::dvec3& g) const {
  const cv::Matx22d& l = linear_unit_;
  return {l(0, 0) * g.x + l(0, 1) * g.y, l(1, 0) * g.x + l(1, 1) * g.y, g.z};
}

glm::dvec3 CropTransform::GazeToCamera(const glm::dvec3& g) const {
  const cv::Matx22d& l = linear_unit_;  // orthonormal: the inverse is the transpose
  return {l(0, 0) * g.x + l(1, 0) * g.y, l(0, 1) * g.x + l(1, 1) * g.y, g.z};
}

CropTransform CropTransform::Supersampled(int factor) const {
  // canvas = factor * (crop + 0.5) - 0.5
  const double f = factor;
  cv::Matx23d m = crop_from_image_ * f;
  m(0, 2) += 0.5 * (f - 1.0);
  m(1, 2) += 0.5 * (f - 1.0);
  return CropTransform(m, eye_);
}

StatusOr<CropTransform> CropTransformFromCorners(const cv::Point2d& medial_px,
                                                 const cv::Point2d& lateral_px, Eye eye,
                                                 const CropGeometry& geometry, cv::Size image_size,
                                                 const CropOptions& options) {
  GB_CHECK_MSG(geometry.Check().ok(), geometry.Check().message());
  GB_CHECK_MSG(options.Check().ok(), options.Check().message());
  if (!std::isfinite(medial_px.x) || !std::isfinite(medial_px.y) || !std::isfinite(lateral_px.x) ||
      !std::isfinite(lateral_px.y))
    return Status::Error("an eye corner is not a finite number");
  const cv::Point2d v = lateral_px - medial_px;
  const double dist = std::hypot(v.x, v.y);
  if (dist < options.min_corner_distance_px)
    return Status::Error(fmt::format("the eye corners are {:.2f} px apart (at least {} needed)",
                                     dist, options.min_corner_distance_px));
  if (!image_size.empty()) {
    auto inside = [&](const cv::Point2d& p) {
      return p.x >= 0 && p.y >= 0 && p.x <= image_size.width - 1 && p.y <= image_size.height - 1;
    };
    if (!inside(medial_px) || !inside(lateral_px))
      return Status::Error(fmt::format("an eye corner lies outside the {}x{} image",
                                       image_size.width, image_size.height));
  }
  // In the image a left eye's lateral corner is right of its medial one; a right eye's is left.
  const double sign = eye == Eye::kLeft ? 1.0 : -1.0;
  const double roll = std::atan2(v.y * sign, v.x * sign);
  const double max_roll = DegToRad(options.max_roll_deg);
  if (std::abs(roll) > max_roll)
    return Status::Error(fmt::format(
        "the {} eye's corners are rolled {:.0f} deg from upright (limit {:.0f}): swapped corners "
        "or a face upside down",
        EyeName(eye), RadToDeg(roll), options.max_roll_deg));

  // Solve crop = s * R * F * image + t, with F = reflection in x for a right eye.
  const cv::Point2d w = geometry.lateral - geometry.medial;
  const double s = std::hypot(w.x, w.y) / dist;
  const double angle = std::atan2(w.y, w.x) - std::atan2(v.y, sign * v.x);
  const double c = std::cos(angle) * s, sn = std::sin(angle) * s;
  // Linear part L = s R F, F = diag(sign, 1).
  const double a = c * sign, b = -sn, cc = sn * sign, d = c;
  cv::Matx23d m(a, b, 0, cc, d, 0);
  m(0, 2) = geometry.medial.x - (a * medial_px.x + b * medial_px.y);
  m(1, 2) = geometry.medial.y - (cc * medial_px.x + d * medial_px.y);
  return CropTransform(m, eye);
}

StatusOr<cv::Mat> CutEyeCrop(const cv::Mat& image, const CropTransform& transform,
                             const CropGeometry& geometry) {
  if (image.empty()) return Status::Error("the image is empty");
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    return Status::Error("expected an 8-bit grey or BGR image");
  // The part of the image the crop sees, with a margin for the interpolation kernel.
  const cv::Matx23d inv = transform.image_from_crop();
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (double cx : {-0.5, geometry.size.width - 0.5})
    for (double cy : {-0.5, geometry.size.height - 0.5}) {
      const double x = inv(0, 0) * cx + inv(0, 1) * cy + inv(0, 2);
      const double y = inv(1, 0) * cx + inv(1, 1) * cy + inv(1, 2);
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  const int pad = static_cast<int>(std::ceil(2.0 / std::min(transform.scale(), 1.0)));
  cv::Rect roi(static_cast<int>(std::floor(x0)) - pad, static_cast<int>(std::floor(y0)) - pad, 0,
               0);
  roi.width = static_cast<int>(std::ceil(x1)) + pad - roi.x + 1;
  roi.height = static_cast<int>(std::ceil(y1)) + pad - roi.y + 1;
  const cv::Rect clipped = roi & cv::Rect(0, 0, image.cols, image.rows);
  if (clipped.empty()) return Status::Error("the eye crop lies entirely outside the image");

  cv::Mat grey;
  if (image.channels() == 3)
    cv::cvtColor(image(clipped), grey, cv::COLOR_BGR2GRAY);
  else
    grey = image(clipped);
  cv::Matx23d m = transform.crop_from_image();
  // Shift to the clipped region's origin.
  m(0, 2) += m(0, 0) * clipped.x + m(0, 1) * clipped.y;
  m(1, 2) += m(1, 0) * clipped.x + m(1, 1) * clipped.y;
  // Area-average down to the crop's scale first, so the warp itself only rotates: a bilinear warp
  // that minifies by more than 1 / kPreDownsampleBelowScale (1.25x) skips pixels and aliases.
  constexpr double kPreDownsampleBelowScale = 0.8;
  const double s = transform.scale();
  if (s < kPreDownsampleBelowScale) {
    const cv::Size small(std::max(1, static_cast<int>(std::lround(grey.cols * s))),
                         std::max(1, static_cast<int>(std::lround(grey.rows * s))));
    const double fx = static_cast<double>(small.width) / grey.cols;
    const double fy = static_cast<double>(small.height) / grey.rows;
    cv::Mat down;
    cv::resize(grey, down, small, 0, 0, cv::INTER_AREA);
    grey = down;
    // small_px = f * (px + 0.5) - 0.5  =>  px = (small_px + 0.5) / f - 0.5
    const cv::Matx33d up(1 / fx, 0, 0.5 / fx - 0.5, 0, 1 / fy, 0.5 / fy - 0.5, 0, 0, 1);
    const cv::Matx33d m3(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), 0, 0, 1);
    const cv::Matx33d r = m3 * up;
    m = cv::Matx23d(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2));
  }
  cv::Mat crop;
  cv::warpAffine(grey, crop, m, geometry.size, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return crop;
}

StatusOr<cv::Mat1f> NormaliseCrop(const cv::Mat& crop, const NormaliseOptions& options) {
  if (crop.empty() || crop.channels() != 1)
    return Status::Error("expected a non-empty single-channel crop");
  // Float crops are in grey levels too (0..255), like 8-bit ones.
  cv::Mat1f f;
  if (crop.depth() == CV_8U) {
    crop.convertTo(f, CV_32F);
  } else if (crop.depth() == CV_32F) {
    if (!cv::checkRange(crop, true)) return Status::Error("the crop has a NaN or infinite pixel");
    f = crop.clone();
  } else {
    return Status::Error("expected an 8-bit or float crop");
  }
  int clipped = 0;
  for (float v : f)
    if (v <= 1.0f || v >= 254.0f) ++clipped;
  if (clipped > options.max_clipped_fraction * f.total())
    return Status::Error(fmt::format("the crop is saturated ({:.0f}% of pixels clipped)",
                                     100.0 * clipped / f.total()));
  cv::Scalar mean, stddev;
  cv::meanStdDev(f, mean, stddev);
  if (!(stddev[0] >= options.min_stddev))
    return Status::Error(
        fmt::format("the crop is flat (standard deviation {:.2f} grey levels, at least {} needed)",
                    stddev[0], options.min_stddev));
  f = (f - mean[0]) / stddev[0];
  return f;
}

int DescriptorStride(const CropGeometry& geometry) {
  return (geometry.descriptor_length() + 63) / 64 * 64;
}

void QuantiseDescriptor(const cv::Mat1f& normalised, uint8_t* out, int stride) {
  GB_CHECK(normalised.isContinuous() && static_cast<int>(normalised.total()) <= stride);
  const float* v = normalised.ptr<float>();
  const int n = static_cast<int>(normalised.total());
  for (int i = 0; i < n; ++i) {
    const float q = std::nearbyint(kDescriptorQuantOffset + kDescriptorQuantScale * v[i]);
    out[i] = static_cast<uint8_t>(std::clamp(q, 0.0f, 255.0f));
  }
  std::fill(out + n, out + stride, uint8_t{0});
}

cv::Mat1f DequantiseDescriptor(const uint8_t* q, cv::Size size) {
  cv::Mat1f f(size);
  float* v = f.ptr<float>();
  for (int i = 0; i < size.area(); ++i)
    v[i] = (static_cast<float>(q[i]) - kDescriptorQuantOffset) / kDescriptorQuantScale;
  return f;
}

const char* CornerConventionName(CornerConvention convention) {
  return convention == CornerConvention::kCanthi ? "canthi" : "lid-margin";
}

StatusOr<CornerConvention> BankCornerConvention(const std::string& corners) {
  if (corners == "canthi") return CornerConvention::kCanthi;
  if (corners.empty() || corners == "rendered-surface") return CornerConvention::kLidMargin;
  return Status::Error(fmt::format(
      "corners '{}' is no convention this build knows (canthi, rendered-surface)", corners));
}

StatusOr<SampleCorners> AlignmentCorners(const EyeSample& sample, CornerConvention convention) {
  if (sample.interior_margin.size() <= kLateralCornerMarginIndex)
    return Status::Error("the sample has no interior-margin landmarks to align by");
  const bool canthi = convention == CornerConvention::kCanthi;
  if (canthi && sample.caruncle.size() <= kMedialCanthusCaruncleIndex &&
      !(sample.extras && sample.extras->medial_canthus_px))
    return Status::Error("the sample has no caruncle landmarks to find the medial canthus by");
  SampleCorners c;
  if (sample.extras) {
    // Ours: the corners on the rendered (subdivided) surface.
    const SampleExtras& e = *sample.extras;
    const glm::dvec2 medial = !canthi ? e.medial_corner_px
                              : e.medial_canthus_px
                                  ? *e.medial_canthus_px
                                  : sample.caruncle[kMedialCanthusCaruncleIndex].px;
    c.medial = {medial.x, medial.y};
    c.lateral = {e.lateral_corner_px.x, e.lateral_corner_px.y};
    c.eye = e.eye_side;
    return c;
  }
  const glm::dvec2& m =
      (canthi ? sample.caruncle[kMedialCanthusCaruncleIndex] : sample.interior_margin[0]).px;
  c.medial = {m.x, m.y};
  const auto& l = sample.interior_margin[kLateralCornerMarginIndex].px;
  c.lateral = {l.x, l.y};
  return c;
}

double SensorEyeWidthPx(const EyeSample& s) {
  if (!s.extras || !s.extras->details.is_object()) return 0;
  const nlohmann::json& d = s.extras->details;
  const auto c = d.find("capture");
  if (c == d.end() || !c->is_object()) return 0;
  const auto e = c->find("eye_px");
  if (e == c->end() || !e->is_number()) return 0;
  const double px = e->get<double>();
  if (!(px > 0) || !std::isfinite(px)) return 0;
  // The eye's width in the render, measured as the capture measured it (render_job.cpp).
  const auto corners = AlignmentCorners(s);
  if (!corners.ok()) return px;
  return std::min(px, cv::norm(corners->lateral - corners->medial));
}

}  // namespace gazebank
