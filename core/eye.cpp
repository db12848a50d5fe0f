// SPDX-License-Identifier: MIT
#include "core/eye.h"

namespace gazebank {

const char* EyeName(Eye eye) { return eye == Eye::kLeft ? "left" : "right"; }

std::optional<Eye> EyeFromName(std::string_view name) {
  if (name == "left") return Eye::kLeft;
  if (name == "right") return Eye::kRight;
  return std::nullopt;
}

}  // namespace gazebank
