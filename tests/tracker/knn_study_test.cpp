// SPDX-License-Identifier: MIT
// The jittered bank that `gazebank bench knn` studies search at scale on (#15, item 5).
#include "tracker/studies/knn_study.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "tests/tracker/row_bank.h"
#include "tracker/search/reduction.h"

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

// The reduced space's recall bound (issue 32) is what an exact search there, re-ranking its R
// nearest rows by the SAD, would reach: computed here by sorting every row, independently of
// RerankBounds' counting. It rises with R and is 1 once R covers the bank.
TEST(RerankBound, IsTheRecallOfAnExactSearchInTheReducedSpaceReRankedBySad) {
  const fs::path src_path = testing::ProcessTempPath("bound", "src.bank");
  const fs::path jit_path = testing::ProcessTempPath("bound", "jit.bank");
  const auto src = RampBank(src_path, 40);
  JitterOptions jo;
  jo.seed = 3;
  ASSERT_TRUE(WriteJitteredBank(*src, 400, jo, jit_path, false).ok());
  auto opened = Bank::Open(jit_path);
  ASSERT_TRUE(opened.ok()) << opened.message();
  const Bank& bank = **opened;
  // Queries: other jittered variants of the source rows (seed 4), none of them a bank row.
  const fs::path q_path = testing::ProcessTempPath("bound", "queries.bank");
  jo.seed = 4;
  ASSERT_TRUE(WriteJitteredBank(*src, 100, jo, q_path, false).ok());
  auto qbank = Bank::Open(q_path);
  ASSERT_TRUE(qbank.ok());
  GazeQueries q;
  for (uint64_t i = 40; i < (*qbank)->size(); ++i) {
    PreparedEye e;
    e.descriptor.assign((*qbank)->descriptor(i), (*qbank)->descriptor(i) + bank.stride());
    q.eyes.push_back(std::move(e));
  }
  const int pixels = bank.crop().descriptor_length();
  auto sad = [&](const uint8_t* a, uint64_t row) {
    uint32_t s = 0;
    for (int p = 0; p < pixels; ++p) s += std::abs(int(a[p]) - int(bank.descriptor(row)[p]));
    return s;
  };
  std::vector<uint64_t> nearest;
  std::vector<uint32_t> best;
  for (const PreparedEye& e : q.eyes) {
    uint64_t arg = 0;
    for (uint64_t r = 1; r < bank.size(); ++r)
      if (sad(e.match_data(), r) < sad(e.match_data(), arg)) arg = r;
    nearest.push_back(arg);
    best.push_back(sad(e.match_data(), arg));
  }
  const std::vector<int> reranks = {1, 2, 4, 8, 32, 400};
  const auto bounds = RerankBounds(bank, q, nearest, 8, 400, reranks);
  ASSERT_EQ(bounds.size(), reranks.size());
  // The reference: every row sorted by reduced distance, the first R re-ranked by SAD.
  const Reduction red = Reduction::Fit(bank, 8, 400);
  std::vector<float> rows(bank.size() * red.dims());
  red.ProjectRows(bank, 0, bank.size(), rows.data());
  std::vector<const uint8_t*> ptrs;
  for (const auto& e : q.eyes) ptrs.push_back(e.match_data());
  const cv::Mat1f qr = red.ProjectQueries(ptrs.data(), ptrs.size());
  for (size_t b = 0; b < reranks.size(); ++b) {
    int hits = 0;
    for (size_t i = 0; i < q.eyes.size(); ++i) {
      std::vector<std::pair<float, uint64_t>> order;
      for (uint64_t r = 0; r < bank.size(); ++r) {
        float d = 0;
        const float* a = qr.ptr<float>(static_cast<int>(i));
        const float* c = rows.data() + r * red.dims();
        for (int j = 0; j < red.dims(); ++j) d += (a[j] - c[j]) * (a[j] - c[j]);  // as RerankBounds
        order.push_back({d, r});
      }
      std::sort(order.begin(), order.end());
      uint32_t found = UINT32_MAX;
      for (int k = 0; k < reranks[b]; ++k)
        found = std::min(found, sad(q.eyes[i].match_data(), order[k].second));
      hits += found == best[i];
    }
    EXPECT_EQ(bounds[b].rerank, reranks[b]);
    EXPECT_DOUBLE_EQ(bounds[b].recall_bound, static_cast<double>(hits) / q.eyes.size())
        << "R = " << reranks[b];
    if (b > 0) {
      EXPECT_GE(bounds[b].recall_bound, bounds[b - 1].recall_bound);
    }
  }
  EXPECT_LT(bounds.front().recall_bound, 1.0) << "8 dimensions lose some nearest rows";
  EXPECT_EQ(bounds.back().recall_bound, 1.0);
  for (const auto& p : {src_path, jit_path, q_path}) fs::remove(p);
}

}  // namespace
}  // namespace gazebank::tracker
