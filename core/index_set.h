// SPDX-License-Identifier: MIT
// Which sample indices a job renders, or a bank holds: {i in [start, start + count) :
// i mod shard_count == shard_index}. Render jobs, bank jobs and bank metadata ("indices") all
// describe their samples with one of these, so shards and resumed chunks line up by construction.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <string>

#include "core/status.h"

namespace gazebank {

struct IndexSet {
  uint64_t start = 0, count = 0;
  int shard_index = 0, shard_count = 1;

  uint64_t end() const { return start + count; }  // one past the last index of the range
  bool Contains(uint64_t i) const {
    return i >= start && i < end() &&
           i % static_cast<uint64_t>(shard_count) == static_cast<uint64_t>(shard_index);
  }
  uint64_t size() const;  // how many indices it contains
  // OK when the shard is valid (0 <= shard_index < shard_count) and the range does not wrap.
  Status Check() const;
  nlohmann::json ToJson() const;
  static StatusOr<IndexSet> FromJson(const nlohmann::json& j);
};

// "K/N" (0 <= K < N): a shard as the CLI's --shard gives it. Sets shard_index and shard_count.
Status ParseShard(const std::string& text, IndexSet* set);

}  // namespace gazebank
