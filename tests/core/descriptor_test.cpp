// SPDX-License-Identifier: MIT
// The match descriptor (core/descriptor.h): parsing, what the band-pass keeps and removes, and
// that a bank matched with it holds exactly what a query gets.
#include "core/descriptor.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <cstring>
#include <filesystem>

#include "core/bank.h"
#include "core/eye_crop.h"

namespace gazebank {
namespace {

// A dark disc (an iris) on a lighter field: the crop the matcher must recognise.
cv::Mat1f IrisCrop(cv::Size size, double cx) {
  cv::Mat1f img(size, 180.0f);
  cv::circle(img, {static_cast<int>(cx), size.height / 2}, 8, cv::Scalar(60), cv::FILLED,
             cv::LINE_AA);
  auto n = NormaliseCrop(img);
  EXPECT_TRUE(n.ok()) << n.message();
  return *n;
}

double Mad(const cv::Mat1f& a, const cv::Mat1f& b) {
  return cv::norm(a, b, cv::NORM_L1) / a.total();
}

TEST(DescriptorSpecTest, ParsesPrintsAndRefuses) {
  EXPECT_TRUE(DescriptorSpec::Parse("raw")->is_raw());
  auto hp = DescriptorSpec::Parse("bandpass:3");
  ASSERT_TRUE(hp.ok()) << hp.message();
  EXPECT_EQ(hp->low_sigma_px, 0.0);
  EXPECT_EQ(hp->high_sigma_px, 3.0);
  EXPECT_EQ(hp->ToString(), "bandpass:3");
  auto bp = DescriptorSpec::Parse("bandpass:1.5,4");
  ASSERT_TRUE(bp.ok()) << bp.message();
  EXPECT_EQ(bp->ToString(), "bandpass:1.5,4");
  EXPECT_EQ(*DescriptorSpec::Parse(bp->ToString()), *bp);
  for (const char* bad : {"", "bandpass", "bandpass:", "bandpass:4,2", "bandpass:-1,3",
                          "bandpass:nan", "bandpass:3x", "bandpass:0.2", "bandpass:1,100", "dog:3"})
    EXPECT_FALSE(DescriptorSpec::Parse(bad).ok()) << bad;
}

TEST(DescriptorSpecTest, ComesFromTheBankMetadataAndDefaultsToRaw) {
  EXPECT_TRUE(DescriptorSpec::FromMetadata(nlohmann::json::object())->is_raw());
  auto s = DescriptorSpec::FromMetadata({{"descriptor", "bandpass:1,4"}});
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(*s, DescriptorSpec::BandPass(1, 4));
  EXPECT_FALSE(DescriptorSpec::FromMetadata({{"descriptor", 3}}).ok());
  EXPECT_FALSE(DescriptorSpec::FromMetadata({{"descriptor", "bandpass:9,1"}}).ok());
}

TEST(DescriptorTest, RawIsTheNormalisedCrop) {
  const cv::Mat1f v = IrisCrop({60, 38}, 30);
  EXPECT_EQ(cv::norm(ApplyDescriptor(v, DescriptorSpec::Raw()), v, cv::NORM_INF), 0.0);
}

// The reason for the band-pass: a brightness slope across the crop (a lamp on one side) moves the
// raw descriptor more than the iris does, and the band-pass descriptor much less.
TEST(DescriptorTest, BandPassIgnoresAShadingSlopeButSeesTheIris) {
  const cv::Size size{60, 38};
  cv::Mat1f plain(size, 180.0f), lit(size);
  cv::circle(plain, {30, 19}, 8, cv::Scalar(60), cv::FILLED, cv::LINE_AA);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) lit(y, x) = plain(y, x) * (0.6f + 0.8f * x / size.width);
  const cv::Mat1f a = *NormaliseCrop(plain), b = *NormaliseCrop(lit), moved = IrisCrop(size, 34);
  const DescriptorSpec bp = DescriptorSpec::BandPass(1.0, 4.0);
  const double raw_slope = Mad(a, b), raw_iris = Mad(a, moved);
  const double bp_slope = Mad(ApplyDescriptor(a, bp), ApplyDescriptor(b, bp));
  const double bp_iris = Mad(ApplyDescriptor(a, bp), ApplyDescriptor(moved, bp));
  // Raw pixels: the slope looks about as different as an iris moved by 4 px.
  EXPECT_GT(raw_slope, 0.5 * raw_iris);
  // Band-pass: the slope is a small fraction of what the iris shift is.
  EXPECT_LT(bp_slope, 0.3 * bp_iris);
  EXPECT_LT(bp_slope / bp_iris, 0.5 * raw_slope / raw_iris);
}

TEST(DescriptorTest, LeavesItsInputAlone) {
  const cv::Mat1f v = IrisCrop({60, 38}, 30), before = v.clone();
  (void)ApplyDescriptor(v, DescriptorSpec::BandPass(1.5, 4));
  EXPECT_EQ(cv::norm(v, before, cv::NORM_INF), 0.0);
}

TEST(DescriptorTest, BandPassOfAFlatCropIsZeroAndResultsAreNormalised) {
  const cv::Mat1f flat = cv::Mat1f::zeros(38, 60);
  const DescriptorSpec bp = DescriptorSpec::BandPass(0.5, 3);
  EXPECT_EQ(cv::countNonZero(ApplyDescriptor(flat, bp)), 0);
  cv::Scalar mean, sd;
  cv::meanStdDev(ApplyDescriptor(IrisCrop({60, 38}, 25), bp), mean, sd);
  EXPECT_NEAR(mean[0], 0.0, 1e-5);
  EXPECT_NEAR(sd[0], 1.0, 1e-4);
}

// Bank::WithDescriptor: rows derived from the stored crops, crops and records untouched, and the
// same bytes whatever the thread count.
TEST(DescriptorTest, BankWithDescriptorDerivesRowsAndKeepsTheCrops) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("gb_descriptor_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const CropGeometry crop = CropGeometry::Paper();
  {
    auto w = BankWriter::Create(dir / "d.bank", crop);
    ASSERT_TRUE(w.ok());
    for (int i = 0; i < 40; ++i) {
      BankRecord r{};
      r.index = i;
      ASSERT_TRUE((*w)->Add(IrisCrop(crop.size, 15 + i), r).ok());
    }
    ASSERT_TRUE((*w)->Finish({{"descriptor", "bandpass:1,4"}}).ok());
  }
  auto bank = Bank::Open(dir / "d.bank");
  ASSERT_TRUE(bank.ok()) << bank.message();
  EXPECT_TRUE((*bank)->descriptor_spec().is_raw());  // as stored, until derived
  const DescriptorSpec spec = DescriptorSpec::BandPass(1, 4);
  cv::setNumThreads(1);
  auto one = (*bank)->WithDescriptor(spec);
  cv::setNumThreads(-1);
  auto many = (*bank)->WithDescriptor(spec);
  ASSERT_TRUE(one.ok() && many.ok());
  const Bank& b = **many;
  EXPECT_EQ(b.descriptor_spec(), spec);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(b.descriptors()) % 64, 0u);
  EXPECT_EQ(std::memcmp((*one)->descriptors(), b.descriptors(), b.size() * b.stride()), 0);
  std::vector<uint8_t> expected(b.stride());
  for (uint64_t i = 0; i < b.size(); ++i) {
    EXPECT_EQ(b.crop_row(i), (*bank)->descriptor(i));  // the stored crop, shared
    EXPECT_EQ(b.record(i).index, i);
    QuantiseDescriptor(ApplyDescriptor(DequantiseDescriptor(b.crop_row(i), crop.size), spec),
                       expected.data(), b.stride());
    EXPECT_EQ(std::memcmp(expected.data(), b.descriptor(i), b.stride()), 0) << i;
  }
  // A prefix of a derived bank keeps the derived rows alive after the bank goes.
  const std::vector<uint8_t> row9(b.descriptor(9), b.descriptor(9) + b.stride());
  auto prefix = b.Prefix(10);
  many->reset();
  EXPECT_EQ(std::memcmp(prefix->descriptor(9), row9.data(), row9.size()), 0);
  EXPECT_EQ(prefix->descriptor_spec(), spec);
  EXPECT_FALSE((*bank)->WithDescriptor(DescriptorSpec::BandPass(5, 1)).ok());
  // Derived rows that would not fit in the memory left are refused with what to do instead
  // (40 rows of 2304 bytes need 92 KB, 115 KB with an index; a budget of 105 KB is too little),
  // and raw matching, which copies nothing, still works.
  ::setenv("GAZEBANK_AVAILABLE_MEMORY_MB", "0.1", 1);
  auto refused = (*bank)->WithDescriptor(spec);
  auto raw = (*bank)->WithDescriptor(DescriptorSpec::Raw());
  ::setenv("GAZEBANK_AVAILABLE_MEMORY_MB", "1", 1);
  auto fits = (*bank)->WithDescriptor(spec);
  ::unsetenv("GAZEBANK_AVAILABLE_MEMORY_MB");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.message().find("--descriptor raw"), std::string::npos) << refused.message();
  EXPECT_NE(refused.message().find("more than the"), std::string::npos) << refused.message();
  EXPECT_TRUE(raw.ok()) << raw.message();
  EXPECT_TRUE(fits.ok()) << fits.message();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gazebank
