// SPDX-License-Identifier: MIT
// Which eye: the subject's left or right. One type for every layer (crop alignment, scene
// sampling, sample metadata); files spell it "left" / "right".
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace gazebank {

enum class Eye : uint8_t { kLeft = 0, kRight = 1 };  // the subject's left or right eye

const char* EyeName(Eye eye);  // "left" or "right"
// "left" or "right"; anything else gives nothing.
std::optional<Eye> EyeFromName(std::string_view name);
inline Eye OtherEye(Eye eye) { return eye == Eye::kLeft ? Eye::kRight : Eye::kLeft; }

}  // namespace gazebank
