// SPDX-License-Identifier: MIT
// The jittered bank that `gazebank bench knn` studies search at scale on (#15, item 5).
#include "tracker/studies/knn_study.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "tests/tracker/row_bank.h"

namespace gazebank::tracker {
namespace {
namespace fs = std::filesystem;

// A bank of `n` rows, each smooth stripes of its own phase and a dark "pupil" (eyes' crops are
// smooth too), labelled with a gaze of its own.
std::unique_ptr<Bank> RampBank(const fs::path& path, int n) {
  const CropGeometry crop = CropGeometry::Paper();
  auto w = BankWriter::Create(path, crop);
  EXPECT_TRUE(w.ok());
  for (int i = 0; i < n; ++i) {
    std::vector<uint8_t> row(DescriptorStride(crop), 0);
    for (int y = 0; y < crop.size.height; ++y)
      for (int x = 0; x < crop.size.width; ++x) {
        const bool pupil = std::abs(x - 20 - i % 20) < 4 && std::abs(y - 19) < 4;
        row[y * crop.size.width + x] =
            static_cast<uint8_t>(pupil ? 20 : 110 + 60 * std::sin(x / 8.0 + i));
      }
    BankRecord r{};
    r.index = i;
    r.gaze_yaw_rad = 0.01f * i;
    EXPECT_TRUE((*w)->Add(row, r).ok());
  }
  EXPECT_TRUE((*w)->Finish({{"seed", 7}, {"indices", {{"first", 0}}}}).ok());
  auto b = Bank::Open(path);
  EXPECT_TRUE(b.ok()) << b.message();
  return std::move(b).value();
}

double MeanAbsDiff(const uint8_t* a, const uint8_t* b, int pixels) {
  double sum = 0;
  for (int i = 0; i < pixels; ++i) sum += std::abs(int(a[i]) - int(b[i]));
  return sum / pixels;
}

TEST(JitteredBank, KeepsTheSourceRowsThenAddsNearbyDistinctVariantsWithTheirLabels) {
  const fs::path src_path = testing::ProcessTempPath("jitter", "src.bank");
  const fs::path out_path = testing::ProcessTempPath("jitter", "out.bank");
  const auto src = RampBank(src_path, 40);
  ASSERT_TRUE(WriteJitteredBank(*src, 200, JitterOptions{}, out_path, false).ok());
  auto out = Bank::Open(out_path);
  ASSERT_TRUE(out.ok()) << out.message();
  const Bank& b = **out;
  ASSERT_EQ(b.size(), 200u);
  const int pixels = b.crop().descriptor_length();
  for (uint64_t i = 0; i < b.size(); ++i) {
    const uint64_t s = i % src->size();
    EXPECT_EQ(b.record(i).index, i);
    EXPECT_EQ(b.record(i).gaze_yaw_rad, src->record(s).gaze_yaw_rad);
    const double d = MeanAbsDiff(b.crop_row(i), src->crop_row(s), pixels);
    if (i < src->size()) {
      EXPECT_EQ(d, 0) << "row " << i << " is the source's own";
    } else {
      EXPECT_GT(d, 0.5) << "row " << i << " is a copy, not a variant";
      // Nearer its source than the source's neighbours are to it (a variant of that eye).
      EXPECT_LT(d, MeanAbsDiff(src->crop_row(s), src->crop_row((s + 1) % src->size()), pixels))
          << "row " << i;
    }
    for (uint32_t p = pixels; p < b.stride(); ++p) ASSERT_EQ(b.crop_row(i)[p], 0) << "padding";
  }
  // Two variants of one source row differ from each other.
  EXPECT_GT(MeanAbsDiff(b.crop_row(40), b.crop_row(80), pixels), 0.5);
  EXPECT_TRUE(b.info().metadata.contains("jitter"));
  EXPECT_FALSE(b.info().metadata.contains("indices")) << "its rows are not rendered indices";
  EXPECT_EQ(b.info().metadata.value("seed", 0), 7) << "the source's metadata is kept";
  fs::remove(src_path);
  fs::remove(out_path);
}

TEST(JitteredBank, IsTheSameOnEveryThreadCountAndDiffersWithTheSeed) {
  const fs::path src_path = testing::ProcessTempPath("jitter_threads", "src.bank");
  const auto src = RampBank(src_path, 30);
  auto hash = [&](int threads, uint64_t seed) {
    const fs::path p = testing::ProcessTempPath("jitter_threads", "t.bank");
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    JitterOptions o;
    o.seed = seed;
    EXPECT_TRUE(WriteJitteredBank(*src, 3000, o, p, false).ok());
    omp_set_num_threads(saved);
    auto b = Bank::Open(p);
    EXPECT_TRUE(b.ok());
    const uint64_t h = (*b)->info().payload_hash;
    fs::remove(p);
    return h;
  };
  EXPECT_EQ(hash(1, 1), hash(2, 1));
  EXPECT_EQ(hash(1, 1), hash(3, 1));
  EXPECT_NE(hash(1, 1), hash(1, 2));
  fs::remove(src_path);
}

TEST(JitteredBank, RefusesBadSettingsAndAnEmptyBank) {
  for (auto bad : {JitterOptions{1, -1, 0.1, 6, 2}, JitterOptions{1, 1, 0.9, 6, 2},
                   JitterOptions{1, 1, 0.1, NAN, 2}, JitterOptions{1, 1, 0.1, 6, 100}})
    EXPECT_FALSE(bad.Check().ok());
  EXPECT_TRUE(JitterOptions{}.Check().ok());
  const fs::path empty_path = testing::ProcessTempPath("jitter_bad", "empty.bank");
  {
    auto w = BankWriter::Create(empty_path, CropGeometry::Paper());
    ASSERT_TRUE(w.ok());
    ASSERT_TRUE((*w)->Finish({}).ok());
  }
  auto empty = Bank::Open(empty_path);
  ASSERT_TRUE(empty.ok());
  const fs::path out = testing::ProcessTempPath("jitter_bad", "out.bank");
  const Status s = WriteJitteredBank(**empty, 10, JitterOptions{}, out, false);
  EXPECT_FALSE(s.ok());
  EXPECT_FALSE(fs::exists(out)) << "nothing is left behind";
  fs::remove(empty_path);
}

}  // namespace
}  // namespace gazebank::tracker
