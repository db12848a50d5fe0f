// SPDX-License-Identifier: MIT
#include "core/index_set.h"

#include "core/json_limits.h"

#include <charconv>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cstdio>

namespace gazebank {
using nlohmann::json;

uint64_t IndexSet::size() const {
  uint64_t n = 0;
  for (uint64_t i = start; i < end(); ++i) n += Contains(i);
  return n;
}

Status IndexSet::Check() const {
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count)
    return Status::Error(
        fmt::format("shard {}/{}: expected K/N with 0 <= K < N", shard_index, shard_count));
  if (end() < start)
    return Status::Error(fmt::format("the range {} + {} passes 2^64", start, count));
  return Status::Ok();
}

json IndexSet::ToJson() const {
  return {{"start", start},
          {"count", count},
          {"shard_index", shard_index},
          {"shard_count", shard_count}};
}

StatusOr<IndexSet> IndexSet::FromJson(const json& j) {
  IndexSet s;
  if (!j.is_object() || !j.contains("start") || !j.contains("count") ||
      !j.contains("shard_index") || !j.contains("shard_count"))
    return Status::Error("metadata 'indices' is missing start, count, shard_index or shard_count");
  // Integers only: a float such as 4e92 read with get<uint64_t>() is undefined behaviour (found
  // by fuzz_values).
  auto start = JsonUnsigned(j.at("start"), kMaxSampleIndex);
  auto count = JsonUnsigned(j.at("count"), kMaxSampleIndex);
  auto index = JsonInteger(j.at("shard_index"), 0, kMaxShards);
  auto shards = JsonInteger(j.at("shard_count"), 1, kMaxShards);
  for (const Status* st : {&start.status(), &count.status(), &index.status(), &shards.status()})
    if (!st->ok()) return st->WithContext("metadata 'indices'");
  s.start = *start;
  s.count = *count;
  s.shard_index = static_cast<int>(*index);
  s.shard_count = static_cast<int>(*shards);
  GB_RETURN_IF_ERROR(s.Check().WithContext("metadata 'indices'"));
  return s;
}

StatusOr<uint64_t> ParseUnsigned(const std::string& text, uint64_t max) {
  uint64_t v = 0;
  const char* first = text.data();
  const char* last = first + text.size();
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (text.empty() || text[0] == '-' || text[0] == '+' || ec == std::errc::invalid_argument ||
      ptr != last)
    return Status::Error(fmt::format("'{}' is not a non-negative whole number", text));
  if (ec == std::errc::result_out_of_range || v > max)
    return Status::Error(fmt::format("'{}' is more than {}", text, max));
  return v;
}

Status ParseShard(const std::string& text, IndexSet* set) {
  const auto bad = [&] {
    return Status::Error(
        fmt::format("'{}': expected K/N with 0 <= K < N <= {}, e.g. 0/4", text, kMaxShards));
  };
  const size_t slash = text.find('/');
  if (slash == std::string::npos) return bad();
  auto k = ParseUnsigned(text.substr(0, slash), kMaxShards);
  auto n = ParseUnsigned(text.substr(slash + 1), kMaxShards);
  if (!k.ok() || !n.ok() || *n < 1 || *k >= *n) return bad();
  set->shard_index = static_cast<int>(*k);
  set->shard_count = static_cast<int>(*n);
  return Status::Ok();
}

}  // namespace gazebank
