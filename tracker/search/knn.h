// SPDX-License-Identifier: MIT
// Nearest neighbours of eye descriptors in a bank by mean absolute difference (the paper's
// eq. 7), exact or approximate.
//
// ExactIndex scans every bank row with SIMD sums of absolute differences (AVX-512BW, AVX2 or SSE2,
// the widest this CPU runs, chosen at start-up), on several threads, and scores a batch of
// queries (e.g. the two eyes of a frame) in one pass over the bank: the scan is memory-bound, so a
// batch costs about one query. The approximate indexes are in tracker/search/ann.h.
//
// Results are sorted by (distance, row): ties go to the lower row, whatever the thread count.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/bank.h"
#include "core/status.h"

namespace gazebank::tracker {

struct Neighbor {
  uint64_t row = 0;
  uint32_t sad = 0;    // sum of absolute differences of the u8 descriptors
  float distance = 0;  // mean absolute difference in normalised units (sad / (pixels * scale))
  bool operator==(const Neighbor&) const = default;
};

// A batch of queries: each points at DescriptorStride(bank.crop()) bytes (padding zero).
using QueryBatch = std::span<const uint8_t* const>;

class KnnIndex {
 public:
  virtual ~KnnIndex() = default;
  // Fills out[q] with the k nearest rows of query q, nearest first (fewer when the bank is
  // smaller than k).
  virtual void Search(QueryBatch queries, int k, std::vector<std::vector<Neighbor>>* out) const = 0;
  virtual std::string Describe() const = 0;
  virtual size_t memory_bytes() const = 0;  // beyond the mapped bank
};

// The SAD of two descriptor rows of `bytes` bytes (a multiple of 64), SIMD.
uint32_t DescriptorSad(const uint8_t* a, const uint8_t* b, size_t bytes);
// Which SIMD path DescriptorSad uses ("avx512bw", "avx2" or "sse2").
const char* SadKernelName();

// Every SAD kernel this CPU can run, by name ("scalar" first, the reference the others must
// equal), for tests and benchmarks.
using SadKernel = uint32_t (*)(const uint8_t*, const uint8_t*, size_t);
struct NamedSadKernel {
  const char* name;
  SadKernel fn;
};
std::vector<NamedSadKernel> AvailableSadKernels();

// Sorts candidates by (sad, row), keeps the first k and fills their distances.
void FinaliseNeighbors(std::vector<Neighbor>* v, int k, int pixels);

// Lifetime: keeps a reference to `bank`, which must outlive the index.
class ExactIndex final : public KnnIndex {
 public:
  // threads <= 0: all hardware threads.
  explicit ExactIndex(const Bank& bank, int threads = 0);
  void Search(QueryBatch queries, int k, std::vector<std::vector<Neighbor>>* out) const override;
  std::string Describe() const override;
  size_t memory_bytes() const override { return 0; }

 private:
  const Bank& bank_;
  int threads_;
};

// A thread count: `threads`, or all hardware threads when it is <= 0.
int ResolveThreadCount(int threads);

// Mean absolute difference in normalised units for a SAD over a crop of `pixels` pixels.
float SadToDistance(uint32_t sad, int pixels);

}  // namespace gazebank::tracker
