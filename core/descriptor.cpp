// SPDX-License-Identifier: MIT
#include "core/descriptor.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>

namespace gazebank {

DescriptorSpec DescriptorSpec::BandPass(double low_sigma_px, double high_sigma_px) {
  DescriptorSpec s;
  s.kind = Kind::kBandPass;
  s.low_sigma_px = low_sigma_px;
  s.high_sigma_px = high_sigma_px;
  return s;
}

Status DescriptorSpec::Check() const {
  if (kind == Kind::kRaw) return Status::Ok();
  if (!std::isfinite(low_sigma_px) || !std::isfinite(high_sigma_px) || low_sigma_px < 0 ||
      high_sigma_px > 64)
    return Status::Error(
        fmt::format("band-pass sigmas {} and {} px: expected 0 <= low < high <= 64", low_sigma_px,
                    high_sigma_px));
  if (!(high_sigma_px > low_sigma_px) || high_sigma_px < 0.5)
    return Status::Error(fmt::format(
        "band-pass sigmas {} and {} px: the coarse sigma must exceed the fine one and be at "
        "least 0.5 px",
        low_sigma_px, high_sigma_px));
  return Status::Ok();
}

StatusOr<DescriptorSpec> DescriptorSpec::Parse(const std::string& text) {
  if (text == "raw") return Raw();
  const auto bad = [&] {
    return Status::Error(fmt::format(
        "descriptor '{}': expected 'raw', 'bandpass:H' or 'bandpass:L,H' (Gaussian sigmas in "
        "crop pixels, e.g. bandpass:0.5,3)",
        text));
  };
  constexpr const char* kPrefix = "bandpass:";
  if (text.rfind(kPrefix, 0) != 0) return bad();
  const std::string args = text.substr(std::string(kPrefix).size());
  double a = 0, b = 0;
  char tail = 0;
  DescriptorSpec s;
  if (std::sscanf(args.c_str(), "%lf,%lf%c", &a, &b, &tail) == 2)
    s = BandPass(a, b);
  else if (std::sscanf(args.c_str(), "%lf%c", &a, &tail) == 1)
    s = BandPass(0.0, a);
  else
    return bad();
  GB_RETURN_IF_ERROR(s.Check().WithContext(fmt::format("descriptor '{}'", text)));
  return s;
}

StatusOr<DescriptorSpec> DescriptorSpec::FromMetadata(const nlohmann::json& metadata) {
  if (!metadata.is_object() || !metadata.contains("descriptor")) return Raw();
  const auto& d = metadata["descriptor"];
  if (!d.is_string()) return Status::Error("bank metadata: 'descriptor' is not a string");
  return Parse(d.get<std::string>()).WithContext("bank metadata");
}

std::string DescriptorSpec::ToString() const {
  if (kind == Kind::kRaw) return "raw";
  if (low_sigma_px == 0) return fmt::format("bandpass:{}", high_sigma_px);
  return fmt::format("bandpass:{},{}", low_sigma_px, high_sigma_px);
}

cv::Mat1f ApplyDescriptor(const cv::Mat1f& normalised, const DescriptorSpec& spec) {
  if (spec.is_raw()) return normalised;
  // Fresh outputs: `normalised` is the caller's crop and must not be blurred in place.
  cv::Mat1f fine, coarse;
  if (spec.low_sigma_px > 0)
    cv::GaussianBlur(normalised, fine, cv::Size(), spec.low_sigma_px, spec.low_sigma_px,
                     cv::BORDER_REFLECT_101);
  else
    fine = normalised;
  cv::GaussianBlur(normalised, coarse, cv::Size(), spec.high_sigma_px, spec.high_sigma_px,
                   cv::BORDER_REFLECT_101);
  cv::Mat1f d = fine - coarse;
  cv::Scalar mean, stddev;
  cv::meanStdDev(d, mean, stddev);
  // Unit variance like the raw crop, so distances keep their scale; a crop with no contrast at
  // these scales (a flat one) stays all zeros rather than amplifying rounding noise.
  if (!(stddev[0] > 1e-6)) return cv::Mat1f::zeros(normalised.size());
  return cv::Mat1f((d - mean[0]) / stddev[0]);
}

}  // namespace gazebank
