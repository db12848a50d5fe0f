// SPDX-License-Identifier: MIT
// What the matcher compares: the descriptor derived from a normalised eye crop.
//
// The paper matches the raw normalised pixels ("raw"). On real webcam eyes that lets a brightness
// slope across the eye socket (a lamp on one side) outweigh the iris, because the slope covers the
// whole crop while the iris is a small, soft blob. A band-pass descriptor takes the slow shading
// out: the crop blurred by a Gaussian of `low_sigma_px` (0 = none) minus the crop blurred by one
// of `high_sigma_px`, renormalised to zero mean and unit variance and quantised like the raw
// crop. Sigmas are in crop pixels.
//
// The bank file always stores the raw crops (the paper's realism is measured on them); the
// descriptor a bank is matched with is named in its metadata ("descriptor") and derived from the
// stored rows when the bank is loaded for matching (Bank::WithDescriptor), and queries are derived
// the same way, so the two cannot disagree. Banks without the key are matched raw.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <opencv2/core/mat.hpp>

#include <string>

#include "core/status.h"

namespace gazebank {

struct DescriptorSpec {
  enum class Kind { kRaw, kBandPass };
  Kind kind = Kind::kRaw;
  double low_sigma_px = 0.0;   // band-pass: the fine blur (0 = none; suppresses sensor noise)
  double high_sigma_px = 0.0;  // band-pass: the coarse blur subtracted (the shading removed)

  static DescriptorSpec Raw() { return {}; }
  static DescriptorSpec BandPass(double low_sigma_px, double high_sigma_px);
  // "raw", "bandpass:H" (no fine blur) or "bandpass:L,H".
  static StatusOr<DescriptorSpec> Parse(const std::string& text);
  // The bank metadata's "descriptor" key; absent means raw (banks made before it existed).
  static StatusOr<DescriptorSpec> FromMetadata(const nlohmann::json& metadata);
  std::string ToString() const;  // in Parse's form
  Status Check() const;          // OK, or what is wrong
  bool is_raw() const { return kind == Kind::kRaw; }
  bool operator==(const DescriptorSpec&) const = default;
};

// The descriptor of a normalised crop (zero mean, unit variance). Raw returns it unchanged. A
// band-pass result with no contrast left (a flat crop) is all zeros.
cv::Mat1f ApplyDescriptor(const cv::Mat1f& normalised, const DescriptorSpec& spec);

}  // namespace gazebank
