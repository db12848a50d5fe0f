// SPDX-License-Identifier: MIT
#include "core/bank.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>
#include <xxhash.h>

#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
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

  static std::string ReadBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  // Writes `content` as a bank file and opens it: "ok", or the error message.
  std::string Reopen(const std::string& content) const {
    const fs::path q = dir_ / "mod.bank";
    std::ofstream(q, std::ios::binary) << content;
    auto b = Bank::Open(q);
    return b.ok() ? std::string("ok") : b.message();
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
  const std::string bytes = ReadBytes(p);
  auto reopen = [&](const std::string& content) { return Reopen(content); };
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

// Header field offsets (core/bank.cpp, HeaderV1).
constexpr size_t kCountOffset = 16, kRecordsOffsetOffset = 88, kMetadataOffsetOffset = 96,
                 kMetadataBytesOffset = 104, kFileBytesOffset = 112, kPayloadHashOffset = 120;

template <typename T>
T Field(const std::string& b, size_t at) {
  T v;
  std::memcpy(&v, &b[at], sizeof v);
  return v;
}
template <typename T>
void SetField(std::string* b, size_t at, T v) {
  std::memcpy(&(*b)[at], &v, sizeof v);
}
// Recomputes the payload and header hashes, as a crafted file would carry them.
void Rehash(std::string* b) {
  SetField<uint64_t>(b, kPayloadHashOffset,
                     XXH3_64bits(b->data() + kBankHeaderBytes, b->size() - kBankHeaderBytes));
  SetField<uint64_t>(b, kBankHeaderBytes - 8, XXH3_64bits(b->data(), kBankHeaderBytes - 8));
}
// The bank with its metadata replaced by `text` (sizes and hashes made consistent).
std::string WithMetadata(const std::string& bytes, const std::string& text) {
  const auto at = Field<uint64_t>(bytes, kMetadataOffsetOffset);
  std::string b = bytes.substr(0, at) + text;
  SetField<uint64_t>(&b, kMetadataBytesOffset, text.size());
  SetField<uint64_t>(&b, kFileBytesOffset, b.size());
  Rehash(&b);
  return b;
}

TEST_F(BankTest, RefusesHostileHeadersMetadataAndRecordsWithConsistentHashes) {
  const fs::path p = Write("a.bank", {1, 2, 3}, {1, 3, 0, 1});
  const std::string bytes = ReadBytes(p);
  auto reopen = [&](const std::string& content) { return Reopen(content); };
  ASSERT_EQ(reopen(WithMetadata(bytes, R"({"seed": 7})")), "ok");
  // A count whose size products wrap to small numbers (2^58 x 2112 = 0 mod 2^64).
  for (const uint64_t count : {uint64_t{1} << 58, uint64_t{1} << 40, ~uint64_t{0}}) {
    std::string big = bytes;
    SetField<uint64_t>(&big, kCountOffset, count);
    Rehash(&big);
    EXPECT_NE(reopen(big).find("does not fit"), std::string::npos) << count;
  }
  // Quantisation scales that are not numbers, zero or infinite.
  for (const float scale :
       {std::numeric_limits<float>::quiet_NaN(), 0.0f, std::numeric_limits<float>::infinity()}) {
    std::string q = bytes;
    SetField<float>(&q, kQuantScaleOffset, scale);
    Rehash(&q);
    EXPECT_NE(reopen(q).find("quantised with"), std::string::npos) << scale;
  }
  // Metadata that is not an object, is nested 100000 deep, or contradicts the header.
  EXPECT_NE(reopen(WithMetadata(bytes, "42")).find("not a JSON object"), std::string::npos);
  EXPECT_NE(reopen(WithMetadata(bytes, "null")).find("not a JSON object"), std::string::npos);
  EXPECT_NE(reopen(WithMetadata(bytes, std::string(100000, '[') + std::string(100000, ']')))
                .find("deeper than"),
            std::string::npos);
  EXPECT_NE(reopen(WithMetadata(bytes, R"({"crop": "60x36:10,20,50,20"})")).find("contradicts"),
            std::string::npos);
  EXPECT_EQ(reopen(WithMetadata(bytes, "{\"crop\": \"" + crop_.ToString() + "\"}")), "ok");
  // Records: a NaN gaze, an absurd angle, an eye that is neither.
  const auto records = Field<uint64_t>(bytes, kRecordsOffsetOffset);
  std::string nan_gaze = bytes;
  SetField<float>(&nan_gaze, records + 64 + 4, std::numeric_limits<float>::quiet_NaN());
  Rehash(&nan_gaze);
  EXPECT_NE(reopen(nan_gaze).find("record 1: a value is not finite"), std::string::npos);
  std::string far = bytes;
  SetField<float>(&far, records + offsetof(BankRecord, gaze_pitch_rad), 1e9f);
  Rehash(&far);
  EXPECT_NE(reopen(far).find("record 0: an angle"), std::string::npos);
  std::string eye = bytes;
  eye[records + 2 * 64 + offsetof(BankRecord, eye)] = 7;
  Rehash(&eye);
  EXPECT_NE(reopen(eye).find("record 2: eye 7"), std::string::npos);
}

TEST_F(BankTest, AFifoNamedLikeABankIsRefusedAtOnce) {
  const fs::path fifo = dir_ / "f.bank";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto b = Bank::Open(fifo);  // would block in open() without a writer, before the fix
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.message().find("not a regular file"), std::string::npos) << b.message();
}

TEST_F(BankTest, WriterRefusesRecordsItCouldNotReadBack) {
  auto w = BankWriter::Create(dir_ / "w.bank", crop_);
  ASSERT_TRUE(w.ok());
  std::vector<uint8_t> d(DescriptorStride(crop_), 1);
  BankRecord r{};
  r.gaze_in_crop[0] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE((*w)->Add(d, r).ok());
  r.gaze_in_crop[0] = 3.0f;
  EXPECT_FALSE((*w)->Add(d, r).ok());
  EXPECT_FALSE((*w)->Finish(nlohmann::json(42)).ok());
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

TEST(IndexSet, UnsignedValuesAndShardsAreReadStrictly) {
  EXPECT_EQ(ParseUnsigned("0", 10).value(), 0u);
  EXPECT_EQ(ParseUnsigned("18446744073709551615", UINT64_MAX).value(), UINT64_MAX);
  for (const char* bad : {"-1", "+1", " 1", "1 ", "", "1e3", "0x10", "18446744073709551616"})
    EXPECT_FALSE(ParseUnsigned(bad, UINT64_MAX).ok()) << bad;
  EXPECT_FALSE(ParseUnsigned("11", 10).ok());
  IndexSet set;
  ASSERT_TRUE(ParseShard("3/4", &set).ok());
  EXPECT_EQ(set.shard_index, 3);
  EXPECT_EQ(set.shard_count, 4);
  for (const char* bad : {"4/4", "1/0", "-1/4", "1/99999999999", "1/2x", "1", "/", "1/2/3"})
    EXPECT_FALSE(ParseShard(bad, &set).ok()) << bad;
  // Bank metadata 'indices' with floats or negatives: refused (fuzz_values found 4e92 read as an
  // integer, undefined behaviour; its input is a seed in tests/fuzz/corpus/values/).
  for (const char* bad : {R"({"start":1,"count":4e92,"shard_index":0,"shard_count":1})",
                          R"({"start":-1,"count":3,"shard_index":0,"shard_count":1})",
                          R"({"start":1,"count":3,"shard_index":0.5,"shard_count":1})",
                          R"({"start":1,"count":3,"shard_index":0,"shard_count":1e12})"})
    EXPECT_FALSE(IndexSet::FromJson(nlohmann::json::parse(bad)).ok()) << bad;
  EXPECT_TRUE(IndexSet::FromJson(
                  nlohmann::json::parse(R"({"start":1,"count":3,"shard_index":0,"shard_count":1})"))
                  .ok());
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
