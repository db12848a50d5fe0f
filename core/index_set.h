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

// Bounds on what a job may ask for: more samples than this in one job, or more shards, is a typo
// or an attack, not a plan (a 10M bank is 1/1000 of the count).
inline constexpr uint64_t kMaxJobSamples = 10'000'000'000ULL;
inline constexpr int kMaxShards = 1'000'000;
inline constexpr uint64_t kMaxSampleIndex = uint64_t{1} << 53;  // exact in a JSON double

// "K/N" (0 <= K < N <= kMaxShards): a shard as the CLI's --shard gives it. Sets shard_index and
// shard_count.
Status ParseShard(const std::string& text, IndexSet* set);

// A non-negative decimal integer of at most `max`: digits only (no sign, no spaces), so that
// "-1" is refused rather than read as 2^64 - 1 and "99999999999999999999" rather than saturated.
StatusOr<uint64_t> ParseUnsigned(const std::string& text, uint64_t max);

}  // namespace gazebank
