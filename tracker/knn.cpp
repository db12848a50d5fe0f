// SPDX-License-Identifier: MIT
#include "tracker/knn.h"

#include <immintrin.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <thread>

#include <fmt/format.h>
#include <flann/flann.hpp>
#include <opencv2/core.hpp>

namespace gazebank::tracker {

uint32_t DescriptorSad(const uint8_t* a, const uint8_t* b, size_t bytes) {
#if defined(__AVX2__)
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
#else
  __m128i acc = _mm_setzero_si128();
  for (size_t i = 0; i < bytes; i += 16) {
    const __m128i a0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(a + i));
    const __m128i b0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(b + i));
    acc = _mm_add_epi64(acc, _mm_sad_epu8(a0, b0));
  }
  return static_cast<uint32_t>(_mm_cvtsi128_si64(acc) +
                               _mm_cvtsi128_si64(_mm_unpackhi_epi64(acc, acc)));
#endif
}

const char* SadKernelName() {
#if defined(__AVX2__)
  return "avx2";
#else
  return "sse2";
#endif
}

float SadToDistance(uint32_t sad, int pixels) {
  return static_cast<float>(sad) / (static_cast<float>(pixels) * kDescriptorQuantScale);
}

namespace {

int ResolveThreads(int threads) {
  if (threads > 0) return threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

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

void Finalise(std::vector<Neighbor>* v, int k, int pixels) {
  std::sort(v->begin(), v->end(), Closer);
  if (static_cast<int>(v->size()) > k) v->resize(k);
  for (Neighbor& n : *v) n.distance = SadToDistance(n.sad, pixels);
}

}  // namespace

ExactIndex::ExactIndex(const Bank& bank, int threads)
    : bank_(bank), threads_(ResolveThreads(threads)) {}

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
#pragma omp parallel num_threads(threads_)
  {
    std::vector<TopK>& mine = partial[omp_get_thread_num()];
    std::vector<uint32_t> worst(nq);
    for (size_t q = 0; q < nq; ++q) worst[q] = mine[q].worst();
#pragma omp for schedule(static, 2048)
    for (int64_t r = 0; r < static_cast<int64_t>(n); ++r) {
      const uint8_t* row = base + static_cast<size_t>(r) * stride;
      for (size_t q = 0; q < nq; ++q) {
        const uint32_t sad = DescriptorSad(queries[q], row, stride);
        if (sad < worst[q]) {
          mine[q].Offer(static_cast<uint64_t>(r), sad);
          worst[q] = mine[q].worst();
        }
      }
    }
  }
  const int pixels = bank_.crop().descriptor_length();
  for (size_t q = 0; q < nq; ++q) {
    std::vector<Neighbor>& v = (*out)[q];
    for (const auto& p : partial) v.insert(v.end(), p[q].items().begin(), p[q].items().end());
    Finalise(&v, k, pixels);
  }
}

// ---------------------------------------------------------------------------------------------

Status FlannOptions::Check() const {
  if (pca_dims < 1 || pca_dims > 4096) return Status::Error("pca_dims must be in 1..4096");
  if (trees < 1 || trees > 64) return Status::Error("trees must be in 1..64");
  if (checks != -1 && checks < 1) return Status::Error("checks must be >= 1, or -1 for unlimited");
  if (rerank < 1) return Status::Error("rerank must be >= 1");
  if (pca_sample < 2) return Status::Error("pca_sample must be >= 2");
  return Status::Ok();
}

struct FlannIndex::Impl {
  cv::PCA pca;
  std::vector<float> reduced;  // bank rows in PCA space, row-major
  int dims = 0;
  std::unique_ptr<flann::Index<flann::L2<float>>> index;
};

FlannIndex::FlannIndex(const Bank& bank, const FlannOptions& options)
    : bank_(bank), options_(options), impl_(std::make_unique<Impl>()) {}
FlannIndex::~FlannIndex() = default;

namespace {
// A descriptor's 2x2 block means (a quarter of the dimensions: the kd-trees only need the coarse
// structure, the exact re-ranking sees every pixel), as float in u8 units.
void BlockMeans(const uint8_t* src, cv::Size s, float* dst) {
  const cv::Size h(s.width / 2, s.height / 2);
  for (int y = 0; y < h.height; ++y) {
    const uint8_t* r0 = src + 2 * y * s.width;
    const uint8_t* r1 = r0 + s.width;
    for (int x = 0; x < h.width; ++x)
      dst[y * h.width + x] = 0.25f * (r0[2 * x] + r0[2 * x + 1] + r1[2 * x] + r1[2 * x + 1]);
  }
}
int BlockMeanCount(cv::Size s) { return (s.width / 2) * (s.height / 2); }

cv::Mat1f ReducedRows(const Bank& bank, uint64_t begin, uint64_t end) {
  cv::Mat1f m(static_cast<int>(end - begin), BlockMeanCount(bank.crop().size));
  for (uint64_t i = begin; i < end; ++i)
    BlockMeans(bank.descriptor(i), bank.crop().size, m.ptr<float>(static_cast<int>(i - begin)));
  return m;
}
cv::Mat1f ReducedQueries(QueryBatch queries, cv::Size s) {
  cv::Mat1f m(static_cast<int>(queries.size()), BlockMeanCount(s));
  for (size_t i = 0; i < queries.size(); ++i)
    BlockMeans(queries[i], s, m.ptr<float>(static_cast<int>(i)));
  return m;
}
}  // namespace

StatusOr<std::unique_ptr<FlannIndex>> FlannIndex::Build(const Bank& bank,
                                                        const FlannOptions& options) {
  GB_RETURN_IF_ERROR(options.Check().WithContext("FLANN"));
  if (bank.size() < 2) return Status::Error("FLANN: the bank needs at least 2 samples");
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<FlannIndex> self(new FlannIndex(bank, options));
  Impl& m = *self->impl_;
  const int d = BlockMeanCount(bank.crop().size);
  const uint64_t n = bank.size();
  const int dims = std::min<int>(
      {options.pca_dims, d, static_cast<int>(std::min<uint64_t>(n, options.pca_sample))});
  m.dims = dims;
  // Fit the basis on evenly spaced rows.
  const uint64_t sample = std::min<uint64_t>(n, options.pca_sample);
  cv::Mat1f fit(static_cast<int>(sample), d);
  for (uint64_t j = 0; j < sample; ++j) {
    const uint64_t i = j * n / sample;
    ReducedRows(bank, i, i + 1).copyTo(fit.row(static_cast<int>(j)));
  }
  m.pca = cv::PCA(fit, cv::noArray(), cv::PCA::DATA_AS_ROW, dims);
  m.reduced.resize(n * dims);
  constexpr uint64_t kBlock = 4096;
  for (uint64_t b = 0; b < n; b += kBlock) {
    const uint64_t e = std::min(n, b + kBlock);
    cv::Mat1f proj(static_cast<int>(e - b), dims, m.reduced.data() + b * dims);
    m.pca.project(ReducedRows(bank, b, e), proj);
  }
  flann::Matrix<float> data(m.reduced.data(), n, dims);
  m.index = std::make_unique<flann::Index<flann::L2<float>>>(
      data, flann::KDTreeIndexParams(options.trees));
  m.index->buildIndex();
  self->build_seconds_ =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return self;
}

std::string FlannIndex::DescribeWith(const FlannOptions& o) const {
  return fmt::format("flann (pca {}, {} trees, {} checks, re-rank {})", impl_->dims, options_.trees,
                     o.checks < 0 ? std::string("unlimited") : std::to_string(o.checks), o.rerank);
}

std::string FlannIndex::Describe() const { return DescribeWith(options_); }

namespace {
class FlannView final : public KnnIndex {
 public:
  FlannView(const FlannIndex& index, const FlannOptions& o) : index_(index), options_(o) {}
  void Search(QueryBatch q, int k, std::vector<std::vector<Neighbor>>* out) const override {
    index_.SearchWithOptions(options_, q, k, out);
  }
  std::string Describe() const override { return index_.DescribeWith(options_); }
  size_t memory_bytes() const override { return index_.memory_bytes(); }

 private:
  const FlannIndex& index_;
  FlannOptions options_;
};
}  // namespace

std::unique_ptr<KnnIndex> FlannIndex::WithSearchOptions(const FlannOptions& search) const {
  return std::make_unique<FlannView>(*this, search);
}

size_t FlannIndex::memory_bytes() const {
  // Reduced rows plus the trees (about one node per row per tree, ~32 bytes each).
  return impl_->reduced.size() * sizeof(float) +
         static_cast<size_t>(options_.trees) * bank_.size() * 32;
}

void FlannIndex::Search(QueryBatch queries, int k, std::vector<std::vector<Neighbor>>* out) const {
  SearchWithOptions(options_, queries, k, out);
}

void FlannIndex::SearchWithOptions(const FlannOptions& options, QueryBatch queries, int k,
                                   std::vector<std::vector<Neighbor>>* out) const {
  GB_CHECK(k >= 1);
  const Impl& m = *impl_;
  const size_t nq = queries.size();
  out->assign(nq, {});
  if (nq == 0) return;
  const int d = bank_.crop().descriptor_length();
  const int candidates =
      static_cast<int>(std::min<uint64_t>(bank_.size(), std::max(options.rerank, k)));
  cv::Mat1f qr = m.pca.project(ReducedQueries(queries, bank_.crop().size));
  std::vector<std::vector<size_t>> idx;
  std::vector<std::vector<float>> dist;
  flann::Matrix<float> qm(qr.ptr<float>(), nq, m.dims);
  flann::SearchParams params(options.checks < 0 ? flann::FLANN_CHECKS_UNLIMITED : options.checks);
  params.cores = ResolveThreads(options.threads);
  m.index->knnSearch(qm, idx, dist, candidates, params);
  for (size_t i = 0; i < nq; ++i) {
    std::vector<Neighbor>& v = (*out)[i];
    for (size_t row : idx[i])
      v.push_back({row, DescriptorSad(queries[i], bank_.descriptor(row), bank_.stride()), 0.0f});
    Finalise(&v, k, d);
  }
}

}  // namespace gazebank::tracker
