// SPDX-License-Identifier: MIT
#include "tracker/search/knn.h"

#include "tracker/search/ann.h"
#include "tracker/search/index_key.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <xxhash.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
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

TEST_F(KnnTest, EverySimdSadKernelEqualsTheScalarReference) {
  std::mt19937 rng(1);
  const auto kernels = AvailableSadKernels();
  ASSERT_GE(kernels.size(), 2u);
  EXPECT_STREQ(kernels[0].name, "scalar");
  bool chosen_listed = false;
  for (const auto& k : kernels) chosen_listed |= std::string(k.name) == SadKernelName();
  EXPECT_TRUE(chosen_listed) << SadKernelName();
  for (size_t bytes : {size_t{64}, size_t{128}, size_t{2304}, size_t{4096}}) {
    std::vector<uint8_t> a(bytes), b(bytes);
    for (int trial = 0; trial < 20; ++trial) {
      for (size_t i = 0; i < a.size(); ++i) a[i] = rng() & 0xFF, b[i] = rng() & 0xFF;
      // The extremes: every byte 255 apart (the largest sum), and equal rows.
      if (trial == 0) std::fill(a.begin(), a.end(), 255), std::fill(b.begin(), b.end(), 0);
      if (trial == 1) b = a;
      uint32_t ref = 0;
      for (size_t i = 0; i < a.size(); ++i) ref += std::abs(int(a[i]) - int(b[i]));
      for (const auto& k : kernels)
        EXPECT_EQ(k.fn(a.data(), b.data(), bytes), ref) << k.name << " " << bytes << " bytes";
      EXPECT_EQ(DescriptorSad(a.data(), b.data(), bytes), ref);
    }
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

// Every approximate kind, with settings that make it visit everything and re-rank every row,
// returns exactly what the exact scan does.
TEST_F(KnnTest, EveryApproximateIndexWithExhaustiveSettingsIsExact) {
  ExactIndex exact(*bank_, 2);
  const auto batch = Batch();
  std::vector<std::vector<Neighbor>> want;
  exact.Search(batch, 4, &want);
  for (const std::string& kind : AnnKinds()) {
    AnnOptions o;
    o.kind = kind;
    o.pca_dims = 16;
    o.checks = -1;
    o.nprobe = 1 << 20;  // clamped to the cell count
    o.ef_search = static_cast<int>(kRows);
    o.rerank = static_cast<int>(kRows);
    o.pq_m = 8;
    auto index = AnnIndex::Build(*bank_, o);
    ASSERT_TRUE(index.ok()) << kind << ": " << index.message();
    std::vector<std::vector<Neighbor>> got;
    (*index)->Search(batch, 4, &got);
    EXPECT_EQ(got, want) << kind;
  }
}

// With their defaults, each finds the true nearest row of (almost) every query that is a
// perturbed bank row.
TEST_F(KnnTest, EveryApproximateIndexFindsTheNeighbourOfPerturbedRows) {
  ExactIndex exact(*bank_, 2);
  const auto batch = Batch();
  std::vector<std::vector<Neighbor>> want;
  exact.Search(batch, 1, &want);
  for (const std::string& kind : AnnKinds()) {
    AnnOptions o;
    o.kind = kind;
    auto index = AnnIndex::Build(*bank_, o);
    ASSERT_TRUE(index.ok()) << kind << ": " << index.message();
    std::vector<std::vector<Neighbor>> got;
    (*index)->Search(batch, 1, &got);
    int hits = 0;
    for (size_t q = 0; q < 8; ++q) hits += !got[q].empty() && got[q][0] == want[q][0];
    EXPECT_GE(hits, 7) << kind;
  }
}

std::vector<std::vector<Neighbor>> SearchWith(const KnnIndex& index,
                                              const std::vector<const uint8_t*>& batch) {
  std::vector<std::vector<Neighbor>> out;
  index.Search(batch, 5, &out);
  return out;
}

// The same seed gives the same index, whatever the thread count of the build or the search.
TEST_F(KnnTest, ApproximateBuildsAreReproducibleAcrossRunsAndThreadCounts) {
  const auto batch = Batch();
  for (const std::string& kind : AnnKinds()) {
    AnnOptions o;
    o.kind = kind;
    o.rerank = 8;  // few candidates: a different index would show
    o.checks = o.nprobe = o.ef_search = 8;
    o.threads = 1;
    auto a = AnnIndex::Build(*bank_, o);
    o.threads = 2;
    auto b = AnnIndex::Build(*bank_, o);
    auto c = AnnIndex::Build(*bank_, o);
    ASSERT_TRUE(a.ok() && b.ok() && c.ok()) << kind;
    const auto ra = SearchWith(**a, batch);
    EXPECT_EQ(ra, SearchWith(**b, batch)) << kind << ": 1 vs 2 build threads";
    EXPECT_EQ(ra, SearchWith(**c, batch)) << kind << ": two builds";
    o.threads = 3;
    EXPECT_EQ(ra, SearchWith(*(*b)->WithSearchOptions(o), batch)) << kind << ": 3 search threads";
  }
}

// Not only the same answers: the same index bytes from builds on 1 and 2 threads (#32).
TEST_F(KnnTest, ApproximateBuildsGiveTheSameBytesOnOneAndTwoThreads) {
  for (const std::string& kind : AnnKinds()) {
    AnnOptions o;
    o.kind = kind;
    o.pq_m = 8;
    o.threads = 1;
    auto a = AnnIndex::Build(*bank_, o);
    o.threads = 2;
    auto b = AnnIndex::Build(*bank_, o);
    ASSERT_TRUE(a.ok() && b.ok()) << kind;
    auto bytes_a = (*a)->BackendBytes();
    auto bytes_b = (*b)->BackendBytes();
    ASSERT_TRUE(bytes_a.ok() && bytes_b.ok()) << kind;
    EXPECT_FALSE(bytes_a->empty()) << kind;
    EXPECT_TRUE(*bytes_a == *bytes_b) << kind << ": the index bytes depend on the thread count";
  }
}

TEST_F(KnnTest, ASavedIndexLoadsToTheSameResults) {
  const auto batch = Batch();
  for (const std::string& kind : AnnKinds()) {
    AnnOptions o;
    o.kind = kind;
    o.rerank = 8;
    o.checks = o.nprobe = o.ef_search = 8;
    auto built = AnnIndex::Build(*bank_, o);
    ASSERT_TRUE(built.ok()) << kind;
    const fs::path file = DefaultIndexPath(path_, kind);
    ASSERT_TRUE((*built)->Save(file).ok()) << kind;
    auto loaded = AnnIndex::Load(*bank_, file, o);
    ASSERT_TRUE(loaded.ok()) << kind << ": " << loaded.message();
    EXPECT_EQ((*loaded)->options().BuildKey(), o.BuildKey());
    EXPECT_EQ(SearchWith(**built, batch), SearchWith(**loaded, batch)) << kind;
    fs::remove(file);
  }
}

TEST_F(KnnTest, ASavedIndexIsRefusedForAnotherBankACorruptFileOrAnotherKind) {
  AnnOptions o;
  o.kind = "faiss-ivf";
  auto built = AnnIndex::Build(*bank_, o);
  ASSERT_TRUE(built.ok());
  const fs::path file = DefaultIndexPath(path_, o.kind);
  ASSERT_TRUE((*built)->Save(file).ok());
  // Another bank: fewer rows of the same file.
  const std::unique_ptr<Bank> prefix = bank_->Prefix(kRows - 1);
  auto other = AnnIndex::Load(*prefix, file, o);
  ASSERT_FALSE(other.ok());
  EXPECT_NE(other.message().find("built for another bank"), std::string::npos) << other.message();
  // Another descriptor of the same bank.
  auto bandpass = bank_->WithDescriptor(*DescriptorSpec::Parse("bandpass:1.5,4"));
  ASSERT_TRUE(bandpass.ok());
  EXPECT_FALSE(AnnIndex::Load(**bandpass, file, o).ok());
  // Another kind.
  AnnOptions hnsw = o;
  hnsw.kind = "faiss-hnsw";
  auto wrong = AnnIndex::Load(*bank_, file, hnsw);
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.message().find("holds a faiss-ivf index"), std::string::npos) << wrong.message();
  // One flipped byte in the payload, then a truncated file.
  std::string bytes;
  {
    std::ifstream in(file, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::string flipped = bytes;
  flipped[flipped.size() - 100] ^= 0x20;
  std::ofstream(file, std::ios::binary | std::ios::trunc) << flipped;
  auto corrupt = AnnIndex::Load(*bank_, file, o);
  ASSERT_FALSE(corrupt.ok());
  EXPECT_NE(corrupt.message().find("corrupt"), std::string::npos) << corrupt.message();
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
  EXPECT_FALSE(AnnIndex::Load(*bank_, file, o).ok());
  std::ofstream(file, std::ios::binary | std::ios::trunc) << "not an index";
  EXPECT_FALSE(AnnIndex::Load(*bank_, file, o).ok());
  fs::remove(file);
  EXPECT_FALSE(AnnIndex::Load(*bank_, file, o).ok());  // missing
}

// A saved index reaches FAISS or FLANN only when signed with this user's key: a file crafted to
// pass the payload hash, or one signed with another key, is refused before they parse it.
TEST_F(KnnTest, AnIndexIsLoadedOnlyWhenSignedWithThisUsersKey) {
  const fs::path dir =
      fs::temp_directory_path() / ("gazebank_key_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const fs::path key_a = dir / "a" / "index.key", key_b = dir / "b" / "index.key";
  setenv("GAZEBANK_INDEX_KEY_FILE", key_a.c_str(), 1);
  AnnOptions o;
  o.kind = "faiss-hnsw";
  auto built = AnnIndex::Build(*bank_, o);
  ASSERT_TRUE(built.ok());
  const fs::path file = dir / "bank.faiss-hnsw";
  ASSERT_TRUE((*built)->Save(file).ok());
  // The key was made on first use, 32 bytes that only the user may read.
  ASSERT_TRUE(fs::exists(key_a));
  EXPECT_EQ(fs::file_size(key_a), kIndexKeyBytes);
  EXPECT_EQ(fs::status(key_a).permissions() & (fs::perms::group_all | fs::perms::others_all),
            fs::perms::none);
  ASSERT_TRUE(AnnIndex::Load(*bank_, file, o).ok());

  // Crafted: a payload byte changed and the payload hash recomputed to match.
  std::string bytes;
  {
    std::ifstream in(file, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  uint64_t hlen = 0;
  std::memcpy(&hlen, bytes.data() + 8, 8);
  const size_t hash_at = 8 + 8 + hlen + 8, payload_at = hash_at + 8 + kIndexMacBytes;
  std::string crafted = bytes;
  crafted[crafted.size() - 100] ^= 0x20;
  const uint64_t hash = XXH3_64bits(crafted.data() + payload_at, crafted.size() - payload_at);
  std::memcpy(crafted.data() + hash_at, &hash, 8);
  const fs::path crafted_file = dir / "crafted.faiss-hnsw";
  std::ofstream(crafted_file, std::ios::binary | std::ios::trunc) << crafted;
  auto refused = AnnIndex::Load(*bank_, crafted_file, o);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.message().find("not written with this user's index signing key"),
            std::string::npos)
      << refused.message();

  // Another user's key: the untouched file is refused the same way.
  setenv("GAZEBANK_INDEX_KEY_FILE", key_b.c_str(), 1);
  auto foreign = AnnIndex::Load(*bank_, file, o);
  ASSERT_FALSE(foreign.ok());
  EXPECT_NE(foreign.message().find("not written with this user's index signing key"),
            std::string::npos)
      << foreign.message();

  // A key others may read, or of the wrong size, is not used at all.
  fs::permissions(key_b, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  auto readable = IndexSigningKey();
  ASSERT_FALSE(readable.ok());
  EXPECT_NE(readable.message().find("may be read by others"), std::string::npos)
      << readable.message();
  fs::permissions(key_b, fs::perms::owner_read | fs::perms::owner_write);
  std::ofstream(key_b, std::ios::binary | std::ios::trunc) << "short";
  auto short_key = IndexSigningKey();
  ASSERT_FALSE(short_key.ok());
  EXPECT_NE(short_key.message().find("holds 32 bytes, not 5"), std::string::npos)
      << short_key.message();
  unsetenv("GAZEBANK_INDEX_KEY_FILE");
  fs::remove_all(dir);
}

TEST_F(KnnTest, ApproximateIndexesRefuseBadOptions) {
  auto refused = [&](auto edit) {
    AnnOptions o;
    edit(o);
    auto r = AnnIndex::Build(*bank_, o);
    return !r.ok() && !r.message().empty();
  };
  EXPECT_TRUE(refused([](AnnOptions& o) { o.kind = "annoy"; }));
  EXPECT_TRUE(refused([](AnnOptions& o) { o.checks = 0; }));
  EXPECT_TRUE(refused([](AnnOptions& o) { o.branching = 1; }));
  EXPECT_TRUE(refused([](AnnOptions& o) { o.kind = "faiss-ivf", o.nprobe = 0; }));
  EXPECT_TRUE(refused([](AnnOptions& o) { o.kind = "faiss-ivf", o.nlist = -1; }));
  EXPECT_TRUE(refused([](AnnOptions& o) { o.kind = "faiss-hnsw", o.hnsw_m = 1; }));
  EXPECT_TRUE(refused([](AnnOptions& o) { o.kind = "faiss-hnsw", o.ef_search = 0; }));
  EXPECT_TRUE(refused([](AnnOptions& o) { o.kind = "faiss-ivfpq", o.pq_m = 7; }));
  EXPECT_TRUE(refused([](AnnOptions& o) { o.rerank = 0; }));
  EXPECT_TRUE(refused([](AnnOptions& o) { o.pca_dims = 0; }));
}

}  // namespace
}  // namespace gazebank::tracker
