// SPDX-License-Identifier: MIT
#include "tracker/search/knn.h"

#include <immintrin.h>
#include <omp.h>

#include <algorithm>
#include <limits>
#include <string_view>
#include <thread>

#include <fmt/format.h>

namespace gazebank::tracker {

namespace {

uint32_t SadScalar(const uint8_t* a, const uint8_t* b, size_t bytes) {
  uint32_t sum = 0;
  for (size_t i = 0; i < bytes; ++i)
    sum += static_cast<uint32_t>(a[i] > b[i] ? a[i] - b[i] : b[i] - a[i]);
  return sum;
}

uint32_t SadSse2(const uint8_t* a, const uint8_t* b, size_t bytes) {
  __m128i acc = _mm_setzero_si128();
  for (size_t i = 0; i < bytes; i += 16) {
    const __m128i a0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(a + i));
    const __m128i b0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(b + i));
    acc = _mm_add_epi64(acc, _mm_sad_epu8(a0, b0));
  }
  return static_cast<uint32_t>(_mm_cvtsi128_si64(acc) +
                               _mm_cvtsi128_si64(_mm_unpackhi_epi64(acc, acc)));
}

__attribute__((target("avx2"))) uint32_t SadAvx2(const uint8_t* a, const uint8_t* b, size_t bytes) {
  __m256i acc = _mm256_setzero_si256();
  for (size_t i = 0; i < bytes; i += 64) {
    const __m256i a0 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(a + i));
    const __m256i b0 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(b + i));
    const __m256i a1 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(a + i + 32));
    const __m256i b1 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(b + i + 32));
    acc = _mm256_add_epi64(acc, _mm256_sad_epu8(a0, b0));
    acc = _mm256_add_epi64(acc, _mm256_sad_epu8(a1, b1));
  }
  const __m128i s = _mm_add_epi64(_mm256_castsi256_si128(acc), _mm256_extracti128_si256(acc, 1));
  return static_cast<uint32_t>(_mm_cvtsi128_si64(s) + _mm_extract_epi64(s, 1));
}

// 64-byte vpsadbw, two independent sums (rows are 64-byte multiples; 128 per step where they
// can be).
__attribute__((target("avx512f,avx512bw"))) uint32_t SadAvx512(const uint8_t* a, const uint8_t* b,
                                                               size_t bytes) {
  __m512i acc0 = _mm512_setzero_si512(), acc1 = _mm512_setzero_si512();
  size_t i = 0;
  for (; i + 128 <= bytes; i += 128) {
    acc0 = _mm512_add_epi64(acc0,
                            _mm512_sad_epu8(_mm512_loadu_si512(a + i), _mm512_loadu_si512(b + i)));
    acc1 = _mm512_add_epi64(
        acc1, _mm512_sad_epu8(_mm512_loadu_si512(a + i + 64), _mm512_loadu_si512(b + i + 64)));
  }
  if (i < bytes)
    acc0 = _mm512_add_epi64(acc0,
                            _mm512_sad_epu8(_mm512_loadu_si512(a + i), _mm512_loadu_si512(b + i)));
  const __m512i acc = _mm512_add_epi64(acc0, acc1);
  // Through memory: GCC 12 warns on the undefined vectors its lane-extract intrinsics use.
  alignas(64) uint64_t lanes[8];
  _mm512_store_si512(lanes, acc);
  uint64_t sum = 0;
  for (uint64_t v : lanes) sum += v;
  return static_cast<uint32_t>(sum);
}

struct ChosenKernel {
  NamedSadKernel k;
  ChosenKernel() {
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512f"))
      k = {"avx512bw", SadAvx512};
    else if (__builtin_cpu_supports("avx2"))
      k = {"avx2", SadAvx2};
    else
      k = {"sse2", SadSse2};
  }
};
const NamedSadKernel& Chosen() {
  static const ChosenKernel chosen;
  return chosen.k;
}

}  // namespace

uint32_t DescriptorSad(const uint8_t* a, const uint8_t* b, size_t bytes) {
  return Chosen().fn(a, b, bytes);
}

const char* SadKernelName() { return Chosen().name; }

std::vector<NamedSadKernel> AvailableSadKernels() {
  __builtin_cpu_init();
  std::vector<NamedSadKernel> v = {{"scalar", SadScalar}, {"sse2", SadSse2}};
  if (__builtin_cpu_supports("avx2")) v.push_back({"avx2", SadAvx2});
  if (__builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512f"))
    v.push_back({"avx512bw", SadAvx512});
  return v;
}

int ResolveThreadCount(int threads) {
  if (threads > 0) return threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

float SadToDistance(uint32_t sad, int pixels) {
  return static_cast<float>(sad) / (static_cast<float>(pixels) * kDescriptorQuantScale);
}

namespace {

bool Closer(const Neighbor& a, const Neighbor& b) {
  return a.sad != b.sad ? a.sad < b.sad : a.row < b.row;
}

// The k best of a stream of candidates, kept sorted (k is small).
class TopK {
 public:
  explicit TopK(int k) : k_(k) { items_.reserve(k + 1); }
  uint32_t worst() const {
    return static_cast<int>(items_.size()) < k_ ? std::numeric_limits<uint32_t>::max()
                                                : items_.back().sad;
  }
  void Offer(uint64_t row, uint32_t sad) {
    if (static_cast<int>(items_.size()) == k_ && sad >= items_.back().sad) return;
    Neighbor n{row, sad, 0.0f};
    auto it = std::upper_bound(items_.begin(), items_.end(), n, Closer);
    items_.insert(it, n);
    if (static_cast<int>(items_.size()) > k_) items_.pop_back();
  }
  const std::vector<Neighbor>& items() const { return items_; }

 private:
  int k_;
  std::vector<Neighbor> items_;
};

// Every row against every query of the batch, each thread keeping its own k best.
template <SadKernel Sad>
void ScanRows(const uint8_t* base, uint64_t n, size_t stride, QueryBatch queries, int threads,
              std::vector<std::vector<TopK>>* partial) {
  const size_t nq = queries.size();
#pragma omp parallel num_threads(threads)
  {
    std::vector<TopK>& mine = (*partial)[omp_get_thread_num()];
    std::vector<uint32_t> worst(nq);
    for (size_t q = 0; q < nq; ++q) worst[q] = mine[q].worst();
#pragma omp for schedule(static, 2048)
    for (int64_t r = 0; r < static_cast<int64_t>(n); ++r) {
      const uint8_t* row = base + static_cast<size_t>(r) * stride;
      for (size_t q = 0; q < nq; ++q) {
        const uint32_t sad = Sad(queries[q], row, stride);
        if (sad < worst[q]) {
          mine[q].Offer(static_cast<uint64_t>(r), sad);
          worst[q] = mine[q].worst();
        }
      }
    }
  }
}

}  // namespace

void FinaliseNeighbors(std::vector<Neighbor>* v, int k, int pixels) {
  std::sort(v->begin(), v->end(), Closer);
  if (static_cast<int>(v->size()) > k) v->resize(k);
  for (Neighbor& n : *v) n.distance = SadToDistance(n.sad, pixels);
}

ExactIndex::ExactIndex(const Bank& bank, int threads)
    : bank_(bank), threads_(ResolveThreadCount(threads)) {}

std::string ExactIndex::Describe() const {
  return fmt::format("exact ({} SAD, {} threads)", SadKernelName(), threads_);
}

void ExactIndex::Search(QueryBatch queries, int k, std::vector<std::vector<Neighbor>>* out) const {
  GB_CHECK(k >= 1);
  const size_t nq = queries.size();
  out->assign(nq, {});
  const uint64_t n = bank_.size();
  if (nq == 0 || n == 0) return;
  const size_t stride = bank_.stride();
  const uint8_t* base = bank_.descriptors();
  std::vector<std::vector<TopK>> partial(threads_, std::vector<TopK>(nq, TopK(k)));
  // The kernel is a template argument so the compiler can inline it into the scan.
  const std::string_view kernel = SadKernelName();
  if (kernel == "avx512bw")
    ScanRows<SadAvx512>(base, n, stride, queries, threads_, &partial);
  else if (kernel == "avx2")
    ScanRows<SadAvx2>(base, n, stride, queries, threads_, &partial);
  else
    ScanRows<SadSse2>(base, n, stride, queries, threads_, &partial);
  const int pixels = bank_.crop().descriptor_length();
  for (size_t q = 0; q < nq; ++q) {
    std::vector<Neighbor>& v = (*out)[q];
    for (const auto& p : partial) v.insert(v.end(), p[q].items().begin(), p[q].items().end());
    FinaliseNeighbors(&v, k, pixels);
  }
}

}  // namespace gazebank::tracker
