// SPDX-License-Identifier: MIT
// libFuzzer target: the UnityEyes sample JSON reader (core/eye_sample.h), with and without an
// image size; an accepted sample is written back out, as `render --from-json` does.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/eye_sample.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const auto& image_size : {std::optional<cv::Size>(), std::optional<cv::Size>({800, 600})}) {
    auto sample = gazebank::ParseEyeSampleJson(text, image_size);
    if (sample.ok()) (void)gazebank::EyeSampleToJson(*sample);
  }
  return 0;
}
