// SPDX-License-Identifier: MIT
#include "core/json_limits.h"

#include <fmt/format.h>

namespace gazebank {

int JsonNestingDepth(std::string_view text, int limit) {
  int depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > deepest) deepest = depth;
      if (deepest > limit) return deepest;
    } else if (c == ']' || c == '}') {
      if (depth > 0) --depth;
    }
  }
  return deepest;
}

StatusOr<nlohmann::json> ParseJsonLimited(std::string_view text, const std::string& what) {
  if (text.size() > kMaxJsonBytes)
    return Status::Error(fmt::format("{}: {} bytes of JSON is more than the {} MiB allowed", what,
                                     text.size(), kMaxJsonBytes >> 20));
  if (JsonNestingDepth(text) > kMaxJsonDepth)
    return Status::Error(
        fmt::format("{}: JSON nested deeper than {} levels is refused", what, kMaxJsonDepth));
  nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return Status::Error(what + ": not valid JSON");
  return j;
}

}  // namespace gazebank
