// SPDX-License-Identifier: MIT
#include "tracker/search/hubness.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>

#include "tests/tracker/row_bank.h"

namespace gazebank::tracker {
namespace {
namespace fs = std::filesystem;

const CropGeometry kCrop = CropGeometry::Paper();

fs::path TempPath(const std::string& name) {
  return gazebank::testing::ProcessTempPath("hubness_test", name);
}

std::unique_ptr<Bank> WriteBank(const fs::path& path,
                                const std::vector<std::vector<uint8_t>>& rows) {
  return gazebank::testing::WriteRowBank(path, kCrop, rows);
}

std::vector<uint8_t> Flat(int v) { return gazebank::testing::FlatRow(kCrop, v); }

std::vector<std::vector<uint8_t>> RandomRows(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<std::vector<uint8_t>> rows;
  const int d = kCrop.descriptor_length();
  std::vector<std::vector<uint8_t>> centres(8, std::vector<uint8_t>(d));
  for (auto& c : centres)
    for (auto& v : c) v = rng() & 0xFF;
  for (int i = 0; i < n; ++i) {
    std::vector<uint8_t> row(DescriptorStride(kCrop), 0);
    const auto& c = centres[rng() % centres.size()];
    for (int j = 0; j < d; ++j)
      row[j] =
          static_cast<uint8_t>(std::clamp<int>(c[j] + static_cast<int>(rng() % 41) - 20, 0, 255));
    rows.push_back(row);
  }
  return rows;
}

class BankFile {
 public:
  BankFile(const std::string& name, const std::vector<std::vector<uint8_t>>& rows)
      : path_(TempPath(name)), bank_(WriteBank(path_, rows)) {}
  ~BankFile() {
    bank_.reset();
    fs::remove(path_);
    for (int k : {1, 2, 3, 5}) fs::remove(DefaultScalesPath(path_, k));
  }
  const Bank& bank() const { return *bank_; }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
  std::unique_ptr<Bank> bank_;
};

TEST(Hubness, LocalScalesAreTheMeanDistanceToTheKNearestOtherRowsForAnyThreadCount) {
  BankFile f("scales", RandomRows(400, 7));
  const Bank& bank = f.bank();
  const int k = 5;
  auto one = ComputeLocalScales(bank, k, 1);
  auto two = ComputeLocalScales(bank, k, 2);
  ASSERT_TRUE(one.ok() && two.ok());
  EXPECT_EQ(one->scale, two->scale);
  EXPECT_EQ(one->reference_rows, bank.size());
  const int d = kCrop.descriptor_length();
  for (uint64_t r = 0; r < bank.size(); r += 37) {
    std::vector<uint32_t> sads;
    for (uint64_t o = 0; o < bank.size(); ++o) {
      if (o == r) continue;
      uint32_t sad = 0;
      for (int j = 0; j < d; ++j)
        sad += static_cast<uint32_t>(
            std::abs(int(bank.descriptor(r)[j]) - int(bank.descriptor(o)[j])));
      sads.push_back(sad);
    }
    std::sort(sads.begin(), sads.end());
    double mean = 0;
    for (int i = 0; i < k; ++i) mean += SadToDistance(sads[i], d);
    mean /= k;
    EXPECT_NEAR(one->scale[r], mean, 1e-5 * mean) << "row " << r;
  }
}

TEST(Hubness, ARowWithADuplicateStillSkipsOnlyItself) {
  // Rows 0 and 1 are equal: row 1's nearest other row is row 0 at distance 0.
  BankFile f("dup", {Flat(100), Flat(100), Flat(110), Flat(130)});
  auto s = ComputeLocalScales(f.bank(), 1);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->scale[0], 0.0f);
  EXPECT_EQ(s->scale[1], 0.0f);
  EXPECT_GT(s->scale[2], 0.0f);
  // A zero scale is floored, so the key stays finite.
  EXPECT_TRUE(std::isfinite(HubCorrectedDistance(0.5f, 0.0f)));
}

TEST(Hubness, TooFewRowsOrKBelowOneIsRefused) {
  BankFile f("small", {Flat(1), Flat(2), Flat(3)});
  EXPECT_FALSE(ComputeLocalScales(f.bank(), 3).ok());
  EXPECT_FALSE(ComputeLocalScales(f.bank(), 0).ok());
  EXPECT_TRUE(ComputeLocalScales(f.bank(), 2).ok());
}

// The query sits at 100. A hub row at 103 lies in a dense run of rows (104, 105, 106): raw, it is
// nearest. A row at 96 lies alone (its nearest others are 7 and 8 away): corrected, it comes
// first, because its distance of 4 is small for its neighbourhood while the hub's 3 is not.
TEST(Hubness, ADenselySurroundedRowIsPushedBehindAnIsolatedOneAtASimilarDistance) {
  BankFile f("hub", {Flat(103), Flat(104), Flat(105), Flat(106), Flat(96), Flat(60), Flat(20)});
  const Bank& bank = f.bank();
  auto scales = ComputeLocalScales(bank, 2);
  ASSERT_TRUE(scales.ok());
  const std::vector<uint8_t> query = Flat(100);
  std::vector<const uint8_t*> batch = {query.data()};
  std::vector<std::vector<Neighbor>> raw, corrected;
  ExactIndex(bank).Search(batch, 2, &raw);
  HubCorrectedIndex hub(bank, std::make_unique<ExactIndex>(bank),
                        std::make_shared<const LocalScales>(*scales), 7);
  hub.Search(batch, 2, &corrected);
  ASSERT_EQ(raw[0].size(), 2u);
  ASSERT_EQ(corrected[0].size(), 2u);
  EXPECT_EQ(raw[0][0].row, 0u);        // the hub, at 3
  EXPECT_EQ(corrected[0][0].row, 4u);  // the isolated row, at 4
  EXPECT_EQ(corrected[0][1].row, 0u);
  // Distances stay the raw ones (the pixel error), only the order changes.
  EXPECT_EQ(corrected[0][1].distance, raw[0][0].distance);
  EXPECT_GT(corrected[0][0].distance, corrected[0][1].distance);
}

TEST(Hubness, EqualScalesLeaveTheInnerOrderUnchanged) {
  BankFile f("equal", RandomRows(500, 3));
  const Bank& bank = f.bank();
  LocalScales flat;
  flat.k = 3;
  flat.reference_rows = bank.size();
  flat.scale.assign(bank.size(), 0.37f);
  const auto queries = RandomRows(6, 99);
  std::vector<const uint8_t*> batch;
  for (const auto& q : queries) batch.push_back(q.data());
  std::vector<std::vector<Neighbor>> raw, corrected;
  ExactIndex(bank).Search(batch, 10, &raw);
  HubCorrectedIndex(bank, std::make_unique<ExactIndex>(bank),
                    std::make_shared<const LocalScales>(flat), 40)
      .Search(batch, 10, &corrected);
  EXPECT_EQ(raw, corrected);
}

TEST(Hubness, SavedScalesLoadBackAndAreRefusedForAnotherBankKOrACorruptFile) {
  BankFile f("save", RandomRows(300, 5));
  const Bank& bank = f.bank();
  auto s = ComputeLocalScales(bank, 3);
  ASSERT_TRUE(s.ok());
  const fs::path path = DefaultScalesPath(f.path(), 3);
  ASSERT_TRUE(SaveLocalScales(path, bank, *s).ok());
  auto back = LoadLocalScales(path, bank, 3);
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_EQ(back->scale, s->scale);
  EXPECT_EQ(back->k, 3);

  auto wrong_k = LoadLocalScales(path, bank, 5);
  EXPECT_FALSE(wrong_k.ok());
  EXPECT_NE(wrong_k.message().find("neighbours"), std::string::npos) << wrong_k.message();
  auto prefix = bank.Prefix(200);
  auto other = LoadLocalScales(path, *prefix, 3);
  EXPECT_FALSE(other.ok());
  EXPECT_NE(other.message().find("another bank"), std::string::npos) << other.message();
  EXPECT_FALSE(SaveLocalScales(TempPath("mismatch"), *prefix, *s).ok());

  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto write = [&](const std::string& b) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(b.data(), static_cast<std::streamsize>(b.size()));
  };
  std::string corrupt = bytes;
  corrupt[corrupt.size() - 3] ^= 0x40;
  write(corrupt);
  auto bad = LoadLocalScales(path, bank, 3);
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("corrupt"), std::string::npos) << bad.message();
  write(bytes.substr(0, bytes.size() - 8));
  EXPECT_FALSE(LoadLocalScales(path, bank, 3).ok());
  write("not a scales file at all");
  EXPECT_FALSE(LoadLocalScales(path, bank, 3).ok());
  fs::remove(path);
  EXPECT_FALSE(LoadLocalScales(path, bank, 3).ok());

  // LocalScalesFor computes and caches; the cache then gives the same scales.
  auto computed = LocalScalesFor(bank, 3, 1);
  ASSERT_TRUE(computed.ok());
  EXPECT_TRUE(fs::exists(path));
  auto cached = LocalScalesFor(bank, 3, 2);
  ASSERT_TRUE(cached.ok());
  EXPECT_EQ((*computed)->scale, (*cached)->scale);
}

}  // namespace
}  // namespace gazebank::tracker
