// SPDX-License-Identifier: MIT
#include "tracker/knn.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <random>

namespace gazebank::tracker {
namespace {
namespace fs = std::filesystem;

// A random bank of `n` rows built around `centres` clusters, so neighbours are meaningful.
class KnnTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    path_ = fs::temp_directory_path() / ("gazebank_knn_test_" + std::to_string(::getpid()));
    auto w = BankWriter::Create(path_, crop_);
    ASSERT_TRUE(w.ok());
    std::mt19937 rng(42);
    const int d = crop_.descriptor_length(), stride = DescriptorStride(crop_);
    std::vector<std::vector<uint8_t>> centres(50, std::vector<uint8_t>(d));
    for (auto& c : centres)
      for (auto& v : c) v = rng() & 0xFF;
    std::vector<uint8_t> row(stride, 0);
    for (uint64_t i = 0; i < kRows; ++i) {
      const auto& c = centres[rng() % centres.size()];
      for (int j = 0; j < d; ++j)
        row[j] =
            static_cast<uint8_t>(std::clamp<int>(c[j] + static_cast<int>(rng() % 61) - 30, 0, 255));
      BankRecord r{};
      r.index = i;
      ASSERT_TRUE((*w)->Add(row, r).ok());
    }
    ASSERT_TRUE((*w)->Finish({}).ok());
    auto b = Bank::Open(path_);
    ASSERT_TRUE(b.ok());
    bank_ = std::move(b).value().release();
    // Queries: perturbed bank rows and fresh random rows.
    for (int q = 0; q < 12; ++q) {
      std::vector<uint8_t> v(stride, 0);
      const uint8_t* src = bank_->descriptor(rng() % kRows);
      for (int j = 0; j < d; ++j)
        v[j] = q < 8 ? static_cast<uint8_t>(
                           std::clamp<int>(src[j] + static_cast<int>(rng() % 21) - 10, 0, 255))
                     : static_cast<uint8_t>(rng() & 0xFF);
      queries_.push_back(v);
    }
  }
  static void TearDownTestSuite() {
    delete bank_;
    fs::remove(path_);
  }

  static std::vector<const uint8_t*> Batch() {
    std::vector<const uint8_t*> b;
    for (const auto& q : queries_) b.push_back(q.data());
    return b;
  }

  // The plain scalar reference: every row, sorted by (sad, row).
  static std::vector<Neighbor> Reference(const uint8_t* q, int k) {
    std::vector<Neighbor> all;
    for (uint64_t r = 0; r < bank_->size(); ++r) {
      uint32_t sad = 0;
      for (int j = 0; j < crop_.descriptor_length(); ++j)
        sad += static_cast<uint32_t>(std::abs(int(q[j]) - int(bank_->descriptor(r)[j])));
      all.push_back({r, sad, SadToDistance(sad, crop_.descriptor_length())});
    }
    std::sort(all.begin(), all.end(), [](const Neighbor& a, const Neighbor& b) {
      return a.sad != b.sad ? a.sad < b.sad : a.row < b.row;
    });
    all.resize(k);
    return all;
  }

  static constexpr uint64_t kRows = 3000;
  static inline CropGeometry crop_ = CropGeometry::Paper();
  static inline fs::path path_;
  static inline Bank* bank_ = nullptr;
  static inline std::vector<std::vector<uint8_t>> queries_;
};

TEST_F(KnnTest, SimdSadEqualsScalarSad) {
  std::mt19937 rng(1);
  std::vector<uint8_t> a(2304), b(2304);
  for (int trial = 0; trial < 20; ++trial) {
    for (size_t i = 0; i < a.size(); ++i) a[i] = rng() & 0xFF, b[i] = rng() & 0xFF;
    if (trial == 0) std::fill(a.begin(), a.end(), 255), std::fill(b.begin(), b.end(), 0);
    uint32_t ref = 0;
    for (size_t i = 0; i < a.size(); ++i) ref += std::abs(int(a[i]) - int(b[i]));
    EXPECT_EQ(DescriptorSad(a.data(), b.data(), a.size()), ref);
  }
}

TEST_F(KnnTest, ExactEqualsTheScalarReferenceForAnyThreadCount) {
  const auto batch = Batch();
  for (int threads : {1, 2, 3}) {
    ExactIndex index(*bank_, threads);
    for (int k : {1, 5, 10}) {
      std::vector<std::vector<Neighbor>> got;
      index.Search(batch, k, &got);
      ASSERT_EQ(got.size(), batch.size());
      for (size_t q = 0; q < batch.size(); ++q)
        EXPECT_EQ(got[q], Reference(batch[q], k)) << "threads " << threads << " k " << k;
    }
  }
}

TEST_F(KnnTest, BatchEqualsOneQueryAtATime) {
  ExactIndex index(*bank_, 2);
  const auto batch = Batch();
  std::vector<std::vector<Neighbor>> together;
  index.Search(batch, 3, &together);
  for (size_t q = 0; q < batch.size(); ++q) {
    std::vector<std::vector<Neighbor>> alone;
    index.Search(QueryBatch(&batch[q], 1), 3, &alone);
    EXPECT_EQ(alone[0], together[q]);
  }
}

TEST_F(KnnTest, KLargerThanTheBankReturnsEveryRow) {
  ExactIndex index(*bank_, 2);
  const auto batch = Batch();
  std::vector<std::vector<Neighbor>> got;
  index.Search(QueryBatch(batch.data(), 1), static_cast<int>(kRows) + 5, &got);
  EXPECT_EQ(got[0].size(), kRows);
}

TEST_F(KnnTest, FlannWithUnlimitedChecksAndFullRerankIsExact) {
  FlannOptions o;
  o.pca_dims = 16;
  o.trees = 1;  // FLANN searches one tree when checks are unlimited
  o.checks = -1;
  o.rerank = static_cast<int>(kRows);
  auto flann = FlannIndex::Build(*bank_, o);
  ASSERT_TRUE(flann.ok()) << flann.message();
  ExactIndex exact(*bank_, 2);
  const auto batch = Batch();
  std::vector<std::vector<Neighbor>> a, b;
  (*flann)->Search(batch, 4, &a);
  exact.Search(batch, 4, &b);
  EXPECT_EQ(a, b);
}

TEST_F(KnnTest, FlannDefaultsFindTheExactNeighbourOfPerturbedRows) {
  auto flann = FlannIndex::Build(*bank_, FlannOptions{});
  ASSERT_TRUE(flann.ok()) << flann.message();
  ExactIndex exact(*bank_, 2);
  const auto batch = Batch();
  std::vector<std::vector<Neighbor>> a, b;
  (*flann)->Search(batch, 1, &a);
  exact.Search(batch, 1, &b);
  int hits = 0;
  for (size_t q = 0; q < 8; ++q) hits += a[q][0] == b[q][0];  // the perturbed-row queries
  EXPECT_GE(hits, 7);
}

TEST_F(KnnTest, FlannRefusesBadOptions) {
  FlannOptions o;
  o.trees = 0;
  EXPECT_FALSE(FlannIndex::Build(*bank_, o).ok());
  o = {};
  o.checks = 0;
  EXPECT_FALSE(FlannIndex::Build(*bank_, o).ok());
}

}  // namespace
}  // namespace gazebank::tracker
