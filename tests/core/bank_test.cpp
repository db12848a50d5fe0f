// SPDX-License-Identifier: MIT
#include "core/bank.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <xxhash.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/file_io.h"

namespace gazebank {
namespace {
namespace fs = std::filesystem;

// Byte offsets of the quantisation fields in the version-1 header (core/bank.cpp, HeaderV1):
// magic 8, version 4, header size 4, count 8, crop size 8, stride and record size 8.
constexpr size_t kQuantScaleOffset = 40, kQuantOffsetOffset = 44;

class BankTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("gazebank_bank_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes a bank of samples with indices in `indices`, descriptor bytes derived from the index.
  fs::path Write(const std::string& name, const std::vector<uint64_t>& indices, const IndexSet& set,
                 const nlohmann::json& extra = {}) {
    const fs::path p = dir_ / name;
    auto w = BankWriter::Create(p, crop_);
    EXPECT_TRUE(w.ok()) << w.message();
    const int stride = DescriptorStride(crop_);
    std::vector<uint8_t> d(stride, 0);
    for (uint64_t i : indices) {
      std::mt19937 rng(static_cast<uint32_t>(i));
      for (int j = 0; j < crop_.descriptor_length(); ++j) d[j] = rng() & 0xFF;
      BankRecord r{};
      r.gaze_in_crop[2] = -1.0f;
      r.gaze_pitch_rad = 0.001f * i;
      r.eye = static_cast<uint8_t>(i % 2);
      r.seed = 7;
      r.index = i;
      EXPECT_TRUE((*w)->Add(d, r).ok());
    }
    nlohmann::json meta = {{"seed", 7}, {"indices", set.ToJson()}};
    if (extra.is_object()) meta.update(extra);
    EXPECT_TRUE((*w)->Finish(meta).ok());
    return p;
  }

  fs::path dir_;
  CropGeometry crop_ = CropGeometry::Paper();
};

TEST_F(BankTest, RoundTripsDescriptorsRecordsAndMetadata) {
  std::vector<uint64_t> idx;
  for (uint64_t i = 1; i <= 50; ++i) idx.push_back(i);
  const fs::path p = Write("a.bank", idx, {1, 50, 0, 1});
  auto bank = Bank::Open(p);
  ASSERT_TRUE(bank.ok()) << bank.message();
  const Bank& b = **bank;
  EXPECT_EQ(b.size(), 50u);
  EXPECT_EQ(b.crop(), crop_);
  EXPECT_EQ(b.stride(), static_cast<uint32_t>(DescriptorStride(crop_)));
  EXPECT_EQ(reinterpret_cast<uintptr_t>(b.descriptors()) % 64, 0u);
  EXPECT_EQ(b.info().metadata.at("seed"), 7);
  for (uint64_t i = 0; i < 50; ++i) {
    std::mt19937 rng(static_cast<uint32_t>(i + 1));
    for (int j = 0; j < crop_.descriptor_length(); ++j) ASSERT_EQ(b.descriptor(i)[j], rng() & 0xFF);
    EXPECT_EQ(b.record(i).index, i + 1);
    EXPECT_FLOAT_EQ(b.record(i).gaze_pitch_rad, 0.001f * (i + 1));
  }
  EXPECT_FALSE(fs::exists(TempPathFor(p)));
}

TEST_F(BankTest, EmptyBankIsValid) {
  const fs::path p = Write("empty.bank", {}, {1, 0, 0, 1});
  auto bank = Bank::Open(p);
  ASSERT_TRUE(bank.ok()) << bank.message();
  EXPECT_EQ((*bank)->size(), 0u);
}

TEST_F(BankTest, AbandonedWriterLeavesNothingBehind) {
  const fs::path p = dir_ / "abandoned.bank";
  {
    auto w = BankWriter::Create(p, crop_);
    ASSERT_TRUE(w.ok());
    std::vector<uint8_t> d(DescriptorStride(crop_), 1);
    ASSERT_TRUE((*w)->Add(d, BankRecord{}).ok());
  }
  EXPECT_FALSE(fs::exists(p));
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(BankTest, RefusesTruncatedCorruptForeignAndWrongVersionFiles) {
  std::vector<uint64_t> idx = {1, 2, 3};
  const fs::path p = Write("a.bank", idx, {1, 3, 0, 1});
  std::string bytes;
  {
    std::ifstream in(p, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto reopen = [&](const std::string& content) {
    const fs::path q = dir_ / "mod.bank";
    std::ofstream(q, std::ios::binary) << content;
    auto b = Bank::Open(q);
    return b.ok() ? std::string("ok") : b.message();
  };
  EXPECT_EQ(reopen(bytes), "ok");
  EXPECT_NE(reopen(bytes.substr(0, bytes.size() - 10)).find("truncated"), std::string::npos);
  EXPECT_NE(reopen(bytes.substr(0, 100)).find("too short"), std::string::npos);
  std::string flipped = bytes;
  flipped[600] ^= 0x01;  // a descriptor byte
  EXPECT_NE(reopen(flipped).find("corrupt"), std::string::npos);
  std::string header = bytes;
  header[20] ^= 0x01;  // inside the count field
  EXPECT_NE(reopen(header).find("header is corrupt"), std::string::npos);
  std::string foreign = bytes;
  foreign.replace(0, 8, "PNG\r\n\x1a\n\0", 8);
  EXPECT_NE(reopen(foreign).find("magic"), std::string::npos);
  std::string version = bytes;
  version[8] = 9;
  EXPECT_NE(reopen(version).find("version 9"), std::string::npos);
  EXPECT_NE(reopen(bytes + "x").find("trailing"), std::string::npos);
  // Another quantisation, with a header hash that matches it: refused, not misread.
  for (const size_t field : {kQuantScaleOffset, kQuantOffsetOffset}) {
    std::string quant = bytes;
    const float other = 16.0f;
    std::memcpy(&quant[field], &other, sizeof other);
    const uint64_t hash = XXH3_64bits(quant.data(), kBankHeaderBytes - 8);
    std::memcpy(&quant[kBankHeaderBytes - 8], &hash, sizeof hash);
    EXPECT_NE(reopen(quant).find("quantised with"), std::string::npos) << field;
  }
  auto missing = Bank::Open(dir_ / "nope.bank");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("No such file"), std::string::npos);
}

TEST_F(BankTest, WriterRefusesADirectoryOrMissingFolder) {
  EXPECT_FALSE(BankWriter::Create(dir_, crop_).ok());
  EXPECT_FALSE(BankWriter::Create(dir_ / "no" / "such.bank", crop_).ok());
}

TEST_F(BankTest, MergeJoinsShardsInIndexOrderAndChecksCoverage) {
  // Indices 10..29 in 3 shards by i mod 3.
  std::vector<fs::path> shards;
  for (int k = 0; k < 3; ++k) {
    std::vector<uint64_t> idx;
    for (uint64_t i = 10; i < 30; ++i)
      if (i % 3 == static_cast<uint64_t>(k)) idx.push_back(i);
    shards.push_back(Write("s" + std::to_string(k) + ".bank", idx, {10, 20, k, 3}));
  }
  const fs::path out = dir_ / "merged.bank";
  auto r = MergeBanks(shards, out, {10, 20, 0, 1});
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->count, 20u);
  auto bank = Bank::Open(out);
  ASSERT_TRUE(bank.ok());
  for (uint64_t i = 0; i < 20; ++i) EXPECT_EQ((*bank)->record(i).index, 10 + i);
  // The merge equals a bank written in one go.
  std::vector<uint64_t> all;
  for (uint64_t i = 10; i < 30; ++i) all.push_back(i);
  auto one = Bank::Open(Write("one.bank", all, {10, 20, 0, 1}));
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(std::memcmp((*one)->descriptors(), (*bank)->descriptors(), 20 * (*one)->stride()), 0);

  // A missing shard, a duplicate and a foreign distribution are refused, and write nothing.
  const fs::path bad = dir_ / "bad.bank";
  auto missing = MergeBanks({shards[0], shards[2]}, bad, {10, 20, 0, 1});
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("missing"), std::string::npos);
  auto dup = MergeBanks({shards[0], shards[1], shards[2], shards[1]}, bad, {10, 20, 0, 1});
  ASSERT_FALSE(dup.ok());
  EXPECT_NE(dup.message().find("twice"), std::string::npos);
  const fs::path other = Write("other.bank", {11}, {10, 20, 1, 3}, {{"pca_scale", 2}});
  auto foreign = MergeBanks({shards[0], other}, bad, {10, 20, 0, 1});
  ASSERT_FALSE(foreign.ok());
  EXPECT_NE(foreign.message().find("settings"), std::string::npos);
  EXPECT_FALSE(fs::exists(bad));
  EXPECT_FALSE(fs::exists(TempPathFor(bad)));
}

TEST(IndexSet, CountsByTheShardRule) {
  EXPECT_EQ((IndexSet{10, 20, 0, 1}.size()), 20u);
  EXPECT_EQ((IndexSet{10, 20, 1, 3}.size()), 7u);  // 10, 13, ..., 28
  auto back = IndexSet::FromJson(IndexSet{5, 9, 2, 4}.ToJson());
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->shard_index, 2);
  EXPECT_FALSE(IndexSet::FromJson({{"start", 1}}).ok());
  EXPECT_FALSE(
      IndexSet::FromJson({{"start", 1}, {"count", 1}, {"shard_index", 3}, {"shard_count", 3}})
          .ok());
}

}  // namespace
}  // namespace gazebank
