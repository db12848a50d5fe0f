// SPDX-License-Identifier: MIT
// Parsing JSON that comes from outside (bank metadata, sample JSON, pack.json, saved-index
// headers) with limits: nesting deeper than kMaxJsonDepth or text longer than kMaxJsonBytes is
// refused before it is parsed, so a hostile file cannot exhaust the stack (nlohmann::json's
// recursive dump and copy) or the memory. Our own files nest 4 levels at most.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/status.h"

namespace gazebank {

inline constexpr int kMaxJsonDepth = 64;
inline constexpr size_t kMaxJsonBytes = size_t{64} << 20;  // 64 MiB

// The deepest nesting of arrays and objects in `text` (brackets inside strings not counted),
// scanning no further than `limit` + 1 levels.
int JsonNestingDepth(std::string_view text, int limit = kMaxJsonDepth);

// Parses `text` as JSON within the limits; errors say what was refused. `what` names the text in
// messages ("bank metadata").
StatusOr<nlohmann::json> ParseJsonLimited(std::string_view text, const std::string& what);

}  // namespace gazebank
