// SPDX-License-Identifier: MIT
// Nearest neighbours of eye descriptors in a bank by mean absolute difference (the paper's
// eq. 7), exact or approximate.
//
// ExactIndex scans every bank row with SIMD sums of absolute differences (AVX2 where the build
// has it, else SSE2), on several threads, and scores a batch of queries (e.g. the two eyes of a
// frame) in one pass over the bank: the scan is memory-bound, so a batch costs about one query.
//
// FlannIndex reduces descriptors (2x2 block means, then PCA), searches a FLANN kd-tree forest for
// candidates under L2, and re-ranks them by the exact distance. With unlimited checks and every row
// as a candidate it returns the exact answer.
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
// Which SIMD path DescriptorSad uses ("avx2" or "sse2").
const char* SadKernelName();

// Lifetime: keeps a reference to `bank`, which must outlive the index (as for FlannIndex).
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

struct FlannOptions {
  int pca_dims = 64;      // descriptor dimensions kept
  int trees = 4;          // randomised kd-trees
  int checks = 128;       // leaves visited per query; -1 = unlimited (exact in PCA space)
  int rerank = 32;        // candidates re-ranked by exact distance (>= k)
  int pca_sample = 5000;  // bank rows the PCA basis is fitted on
  int threads = 0;        // <= 0: all hardware threads
  Status Check() const;   // OK, or what is wrong
};

// Lifetime: keeps a reference to `bank` (and searches its mapped rows): the bank must outlive it.
class FlannIndex final : public KnnIndex {
 public:
  ~FlannIndex() override;
  static StatusOr<std::unique_ptr<FlannIndex>> Build(const Bank& bank, const FlannOptions& options);
  void Search(QueryBatch queries, int k, std::vector<std::vector<Neighbor>>* out) const override;
  std::string Describe() const override;
  size_t memory_bytes() const override;
  double build_seconds() const { return build_seconds_; }

  // The same trees searched with other checks / rerank (the build options are ignored): for
  // sweeping search settings without rebuilding. The view must not outlive this index.
  std::unique_ptr<KnnIndex> WithSearchOptions(const FlannOptions& search) const;
  void SearchWithOptions(const FlannOptions& search, QueryBatch queries, int k,
                         std::vector<std::vector<Neighbor>>* out) const;
  std::string DescribeWith(const FlannOptions& search) const;

 private:
  struct Impl;
  FlannIndex(const Bank& bank, const FlannOptions& options);
  const Bank& bank_;
  FlannOptions options_;
  std::unique_ptr<Impl> impl_;
  double build_seconds_ = 0;
};

// Mean absolute difference in normalised units for a SAD over a crop of `pixels` pixels.
float SadToDistance(uint32_t sad, int pixels);

}  // namespace gazebank::tracker
