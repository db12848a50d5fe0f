// SPDX-License-Identifier: MIT
#include "core/index_set.h"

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
  try {
    s.start = j.at("start").get<uint64_t>();
    s.count = j.at("count").get<uint64_t>();
    s.shard_index = j.at("shard_index").get<int>();
    s.shard_count = j.at("shard_count").get<int>();
  } catch (const json::exception&) {
    return Status::Error("metadata 'indices' has a value of the wrong type");
  }
  GB_RETURN_IF_ERROR(s.Check().WithContext("metadata 'indices'"));
  return s;
}

Status ParseShard(const std::string& text, IndexSet* set) {
  int index = 0, count = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &index, &slash, &count, &extra) != 3 || slash != '/' ||
      count < 1 || index < 0 || index >= count)
    return Status::Error(fmt::format("'{}': expected K/N with 0 <= K < N, e.g. 0/4", text));
  set->shard_index = index;
  set->shard_count = count;
  return Status::Ok();
}

}  // namespace gazebank
