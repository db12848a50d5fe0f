// SPDX-License-Identifier: MIT
// Google Benchmark of the exact scan's pieces: each SAD kernel this CPU runs (scalar, SSE2, AVX2,
// AVX-512BW) over 100k in-memory rows of the paper crop's stride, and a plain streaming read of
// the same bytes (the memory floor under any scan). Run: build/bench/gazebank_kernels_bench.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <new>
#include <random>
#include <vector>

#include "core/eye_crop.h"
#include "tracker/search/knn.h"

namespace {

constexpr size_t kRows = 100000;

// 64-byte aligned, as a bank's rows are in its mapping.
template <typename T>
struct Aligned64 {
  using value_type = T;
  Aligned64() = default;
  template <typename U>
  Aligned64(const Aligned64<U>&) {}
  T* allocate(size_t n) {
    return static_cast<T*>(::operator new[](n * sizeof(T), std::align_val_t{64}));
  }
  void deallocate(T* p, size_t) { ::operator delete[](p, std::align_val_t{64}); }
  bool operator==(const Aligned64&) const { return true; }
};
using Bytes = std::vector<uint8_t, Aligned64<uint8_t>>;

const Bytes& Rows() {
  static const Bytes rows = [] {
    const size_t stride = gazebank::DescriptorStride(gazebank::CropGeometry::Paper());
    Bytes v(kRows * stride);
    std::mt19937 rng(7);
    for (auto& b : v) b = static_cast<uint8_t>(rng());
    return v;
  }();
  return rows;
}

void BM_ScanRows(benchmark::State& state) {
  const auto kernels = gazebank::tracker::AvailableSadKernels();
  if (state.range(0) >= static_cast<int64_t>(kernels.size())) {
    state.SkipWithError("kernel not available on this CPU");
    return;
  }
  const auto& k = kernels[state.range(0)];
  state.SetLabel(k.name);
  const size_t stride = gazebank::DescriptorStride(gazebank::CropGeometry::Paper());
  const Bytes& rows = Rows();
  const uint8_t* query = rows.data() + 17 * stride;
  for (auto _ : state) {
    uint32_t best = UINT32_MAX;
    for (size_t r = 0; r < kRows; ++r)
      best = std::min(best, k.fn(query, rows.data() + r * stride, stride));
    benchmark::DoNotOptimize(best);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * rows.size());
}
BENCHMARK(BM_ScanRows)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

void BM_StreamingRead(benchmark::State& state) {
  const Bytes& rows = Rows();
  using Block = uint64_t __attribute__((vector_size(64)));
  const auto* blocks = reinterpret_cast<const Block*>(rows.data());
  const size_t n = rows.size() / sizeof(Block);
  for (auto _ : state) {
    Block acc = {};
    for (size_t i = 0; i < n; ++i) acc ^= blocks[i];
    benchmark::DoNotOptimize(acc);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * rows.size());
}
BENCHMARK(BM_StreamingRead)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
