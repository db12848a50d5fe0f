// SPDX-License-Identifier: MIT
// Counter-based random numbers: every draw is a pure function of (seed, sample index, purpose,
// draw number), so sample i renders identically in any shard, in any order, after a resume, and
// adding a draw for one purpose never shifts the draws of another.
//
// Generator: Philox4x32-10 (Salmon, Moraes, Dror, Shaw, "Parallel random numbers: as easy as
// 1, 2, 3", SC 2011). Key = the 64-bit seed; the 128-bit counter = (draw number, purpose,
// sample index low, sample index high). Each block gives four 32-bit words.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace gazebank {

// Philox4x32 with 10 rounds. Exposed for its known-answer test.
std::array<uint32_t, 4> Philox4x32(const std::array<uint32_t, 4>& counter,
                                   const std::array<uint32_t, 2>& key);

// A stable 32-bit id for a purpose name (FNV-1a), so purposes can be spelled as strings.
constexpr uint32_t PurposeId(std::string_view name) {
  uint32_t h = 2166136261u;
  for (char c : name) {
    h ^= static_cast<uint8_t>(c);
    h *= 16777619u;
  }
  return h;
}

// A stream of draws for one (seed, index, purpose). Cheap to construct; construct one per purpose
// per sample rather than sharing one across purposes.
class RandomStream {
 public:
  RandomStream(uint64_t seed, uint64_t sample_index, uint32_t purpose);
  RandomStream(uint64_t seed, uint64_t sample_index, std::string_view purpose)
      : RandomStream(seed, sample_index, PurposeId(purpose)) {}

  uint32_t NextU32();
  uint64_t NextU64();
  // Uniform in [0, 1), 53 bits of resolution.
  double Uniform();
  // Uniform in [lo, hi). lo == hi gives lo.
  double Uniform(double lo, double hi);
  // Uniform integer in [0, n) without modulo bias. n must be > 0.
  uint32_t UniformInt(uint32_t n);
  // Standard normal (Box-Muller on two fresh uniforms; no cached second value, so the number of
  // words consumed per call is fixed).
  double Normal();

  uint64_t draws_used() const { return block_ * 4 + word_; }

 private:
  void Refill();
  std::array<uint32_t, 2> key_;
  uint32_t purpose_;
  uint64_t index_;
  uint32_t block_ = 0;
  uint32_t word_ = 4;  // forces a refill on first use
  std::array<uint32_t, 4> buffer_{};
};

}  // namespace gazebank
