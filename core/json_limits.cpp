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

StatusOr<int64_t> JsonInteger(const nlohmann::json& v, int64_t lo, int64_t hi) {
  if (v.is_number_unsigned()) {
    const uint64_t u = v.get<uint64_t>();
    if (hi < 0 || u > static_cast<uint64_t>(hi))
      return Status::Error(fmt::format("{} is outside [{}, {}]", u, lo, hi));
    const auto i = static_cast<int64_t>(u);
    if (i < lo) return Status::Error(fmt::format("{} is outside [{}, {}]", i, lo, hi));
    return i;
  }
  if (!v.is_number_integer()) return Status::Error(fmt::format("{} is not an integer", v.dump()));
  const int64_t i = v.get<int64_t>();
  if (i < lo || i > hi) return Status::Error(fmt::format("{} is outside [{}, {}]", i, lo, hi));
  return i;
}

StatusOr<uint64_t> JsonUnsigned(const nlohmann::json& v, uint64_t max) {
  if (!v.is_number_unsigned())
    return Status::Error(fmt::format("{} is not a non-negative integer", v.dump()));
  const uint64_t u = v.get<uint64_t>();
  if (u > max) return Status::Error(fmt::format("{} is more than {}", u, max));
  return u;
}

bool JsonNumbersAreIntegers(const nlohmann::json& v) {
  if (v.is_number()) return v.is_number_integer();
  if (v.is_structured())
    for (const auto& item : v)
      if (!JsonNumbersAreIntegers(item)) return false;
  return true;
}

}  // namespace gazebank
