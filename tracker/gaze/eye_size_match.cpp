// SPDX-License-Identifier: MIT
#include "tracker/gaze/eye_size_match.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace gazebank::tracker {

Status EyeSizeMatchOptions::Check() const {
  if (!std::isfinite(max_ratio) || (max_ratio != 0 && !(max_ratio > 1)))
    return Status::Error(fmt::format(
        "the eye-size ratio must be above 1 (e.g. 1.4), or 0 for off; got {}", max_ratio));
  if (candidates < 1) return Status::Error("the eye-size match needs at least one candidate");
  return Status::Ok();
}

nlohmann::json EyeSizeMatchOptions::ToJson() const {
  return {{"max_ratio", max_ratio}, {"candidates", candidates}};
}

uint64_t RowsWithEyeSize(const Bank& bank) {
  uint64_t n = 0;
  for (uint64_t i = 0; i < bank.size(); ++i) n += bank.record(i).sensor_eye_px > 0;
  return n;
}

Status CheckBankHasEyeSizes(const Bank& bank) {
  if (RowsWithEyeSize(bank) > 0) return Status::Ok();
  return Status::Error(fmt::format(
      "{}: no row records its eye's pixel size, so it cannot be matched by size: render a bank "
      "with the capture model's eye size (gazebank-synth bank --capture webcam, or --scene "
      "webcam; banks made before rows recorded the size must be rendered again)",
      bank.path().string()));
}

bool EyeSizeCompatible(const BankRecord& record, double query_eye_px, double max_ratio) {
  if (record.sensor_eye_px == 0 || !(query_eye_px > 0)) return false;
  const double ratio = record.sensor_eye_px / query_eye_px;
  return ratio <= max_ratio && ratio * max_ratio >= 1.0;
}

}  // namespace gazebank::tracker
