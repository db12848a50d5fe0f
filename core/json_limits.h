// SPDX-License-Identifier: MIT
// Parsing JSON that comes from outside (bank metadata, sample JSON, pack.json, saved-index
// headers) with limits: nesting deeper than kMaxJsonDepth or text longer than kMaxJsonBytes is
// refused before it is parsed, so a hostile file cannot exhaust the stack (nlohmann::json's
// recursive dump and copy) or the memory. Our own files nest 4 levels at most.
#pragma once

#include <cstddef>
#include <cstdint>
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

// A JSON integer (not a float: nlohmann's get<int>() of 4e92 is undefined behaviour) within
// [lo, hi]; errors say why.
StatusOr<int64_t> JsonInteger(const nlohmann::json& value, int64_t lo, int64_t hi);
// A non-negative JSON integer of at most `max`.
StatusOr<uint64_t> JsonUnsigned(const nlohmann::json& value, uint64_t max = UINT64_MAX);

// True when every number inside `value` (recursively) is an integer: for objects that hold only
// integer options, checked before any get<int>().
bool JsonNumbersAreIntegers(const nlohmann::json& value);

}  // namespace gazebank
