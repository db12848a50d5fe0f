// SPDX-License-Identifier: MIT
#include "tracker/gaze/eye_size_match.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "tracker/gaze/neighbor_preferences.h"

namespace gazebank::tracker {
namespace {

namespace fs = std::filesystem;

// A bank of empty crops whose rows record these sensor eye widths (0: none).
std::unique_ptr<Bank> BankOfSizes(const std::string& name, const std::vector<uint8_t>& sizes) {
  const fs::path path = fs::path(::testing::TempDir()) / name;
  const CropGeometry crop = CropGeometry::Paper();
  auto w = BankWriter::Create(path, crop);
  EXPECT_TRUE(w.ok()) << w.message();
  const std::vector<uint8_t> row(DescriptorStride(crop), 0);
  for (size_t i = 0; i < sizes.size(); ++i) {
    BankRecord r{};
    r.sensor_eye_px = sizes[i];
    r.index = i;
    EXPECT_TRUE((*w)->Add(row, r).ok());
  }
  EXPECT_TRUE((*w)->Finish({}).ok());
  auto bank = Bank::Open(path);
  EXPECT_TRUE(bank.ok()) << bank.message();
  return std::move(bank).value();
}

// The ratio is symmetric (an eye 1.5x larger or smaller is as far), inclusive at its ends, and a
// row without a size or a query without one never matches.
TEST(EyeSizeMatch, WithinTheRatioEitherWay) {
  BankRecord r{};
  r.sensor_eye_px = 30;
  EXPECT_TRUE(EyeSizeCompatible(r, 20, 1.5));
  EXPECT_TRUE(EyeSizeCompatible(r, 45, 1.5));
  EXPECT_FALSE(EyeSizeCompatible(r, 19.9, 1.5));
  EXPECT_FALSE(EyeSizeCompatible(r, 45.1, 1.5));
  EXPECT_TRUE(EyeSizeCompatible(r, 30, 1.01));
  EXPECT_FALSE(EyeSizeCompatible(r, 0, 1.5));
  EXPECT_FALSE(EyeSizeCompatible(r, -30, 1.5));
  r.sensor_eye_px = 0;
  EXPECT_FALSE(EyeSizeCompatible(r, 30, 100));
}

// Compatible rows first in their order of distance, then the nearest others up to k; never more
// than k, and fewer only when the candidates run out.
TEST(EyeSizeMatch, CompatibleRowsFirstThenTheRest) {
  auto bank = BankOfSizes("eye_size_order.bank", {40, 18, 0, 20, 48, 17, 12});
  std::vector<Neighbor> nb;
  for (uint64_t i = 0; i < bank->size(); ++i)
    nb.push_back({.row = i, .distance = static_cast<float>(i)});
  const auto keep = [&](int k) {
    const auto kept = KeepCompatible(
        nb, k, [&](const Neighbor& n) { return EyeSizeCompatible(bank->record(n.row), 18, 1.25); });
    std::vector<uint64_t> rows;
    for (const Neighbor& n : kept) rows.push_back(n.row);
    return rows;
  };
  EXPECT_EQ(keep(2), (std::vector<uint64_t>{1, 3}));
  EXPECT_EQ(keep(3), (std::vector<uint64_t>{1, 3, 5}));
  EXPECT_EQ(keep(5), (std::vector<uint64_t>{1, 3, 5, 0, 2}));
  EXPECT_EQ(keep(10).size(), 7u);
  EXPECT_TRUE(keep(0).empty());
}

TEST(EyeSizeMatch, ABankWithoutSizesIsRefusedWithWhatToDo) {
  auto none = BankOfSizes("eye_size_none.bank", {0, 0, 0});
  EXPECT_EQ(RowsWithEyeSize(*none), 0u);
  const Status st = CheckBankHasEyeSizes(*none);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("--capture"), std::string::npos) << st.message();
  auto some = BankOfSizes("eye_size_some.bank", {0, 25, 0});
  EXPECT_EQ(RowsWithEyeSize(*some), 1u);
  EXPECT_TRUE(CheckBankHasEyeSizes(*some).ok());
}

TEST(EyeSizeMatch, OptionsCheck) {
  EyeSizeMatchOptions o;
  EXPECT_TRUE(o.Check().ok());  // off
  EXPECT_FALSE(o.enabled());
  o.max_ratio = 1.4;
  EXPECT_TRUE(o.Check().ok());
  EXPECT_TRUE(o.enabled());
  for (double bad : {1.0, 0.5, -2.0, std::nan(""), HUGE_VAL}) {
    o.max_ratio = bad;
    EXPECT_FALSE(o.Check().ok()) << bad;
  }
  o.max_ratio = 1.4;
  o.candidates = 0;
  EXPECT_FALSE(o.Check().ok());
}

}  // namespace
}  // namespace gazebank::tracker
