// SPDX-License-Identifier: MIT
#include "tracker/gaze/domain_hubs.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "tests/tracker/row_bank.h"

namespace gazebank::tracker {
namespace {
namespace fs = std::filesystem;

const CropGeometry kCrop = CropGeometry::Paper();

fs::path TempPath(const std::string& name) {
  return gazebank::testing::ProcessTempPath("domain_hubs_test", name);
}

std::vector<uint8_t> Flat(int v) { return gazebank::testing::FlatRow(kCrop, v); }

class BankFile {
 public:
  BankFile(const std::string& name, const std::vector<std::vector<uint8_t>>& rows)
      : path_(TempPath(name)), bank_(gazebank::testing::WriteRowBank(path_, kCrop, rows)) {}
  ~BankFile() {
    bank_.reset();
    fs::remove(path_);
  }
  const Bank& bank() const { return *bank_; }

 private:
  fs::path path_;
  std::unique_ptr<Bank> bank_;
};

// A domain eye whose match row is `row` (raw descriptor, as the test banks are).
PreparedEye DomainEye(const std::vector<uint8_t>& row) {
  PreparedEye e;
  e.descriptor = row;
  return e;
}

TEST(DomainHubs, ScalesAreTheMeanDistanceToTheKNearestDomainEyesForAnyThreadCount) {
  BankFile f("scales", {Flat(100), Flat(110), Flat(200)});
  const std::vector<PreparedEye> domain = {DomainEye(Flat(100)), DomainEye(Flat(102)),
                                           DomainEye(Flat(130))};
  const float unit = SadToDistance(kCrop.descriptor_length(), kCrop.size.area());
  auto one = ComputeDomainScales(f.bank(), domain, 2, 1);
  ASSERT_TRUE(one.ok()) << one.message();
  EXPECT_EQ(one->reference_rows, 3u);
  EXPECT_FLOAT_EQ(one->scale[0], std::max(kMinLocalScale, unit * (0 + 2) / 2.0f));
  EXPECT_FLOAT_EQ(one->scale[1], unit * (10 + 8) / 2.0f);
  EXPECT_FLOAT_EQ(one->scale[2], unit * (70 + 98) / 2.0f);
  auto many = ComputeDomainScales(f.bank(), domain, 2, 3);
  ASSERT_TRUE(many.ok());
  EXPECT_EQ(one->scale, many->scale);
  EXPECT_FALSE(ComputeDomainScales(f.bank(), domain, 0).ok());
  EXPECT_FALSE(ComputeDomainScales(f.bank(), domain, 4).ok());
  std::vector<PreparedEye> other = domain;
  other[1].spec = DescriptorSpec::BandPass(1.5, 4);
  EXPECT_FALSE(ComputeDomainScales(f.bank(), other, 2).ok());
}

// Row 0 sits where the domain's eyes crowd (a hub for them), row 1 a little farther from the
// query but away from them: corrected, row 1 comes first; the distances reported stay raw.
TEST(DomainHubs, ARowTheDomainCrowdsIsPushedBehindOneItAvoids) {
  BankFile f("rerank", {Flat(103), Flat(96), Flat(20)});
  std::vector<PreparedEye> domain;
  for (int v : {104, 105, 106, 107}) domain.push_back(DomainEye(Flat(v)));
  auto scales = ComputeDomainScales(f.bank(), domain, 2);
  ASSERT_TRUE(scales.ok());
  const std::vector<uint8_t> query = Flat(100);
  std::vector<const uint8_t*> batch = {query.data()};
  std::vector<std::vector<Neighbor>> raw, corrected;
  ExactIndex(f.bank()).Search(batch, 2, &raw);
  HubCorrectedIndex hub(f.bank(), std::make_unique<ExactIndex>(f.bank()),
                        std::make_shared<const LocalScales>(*scales), 3);
  hub.Search(batch, 2, &corrected);
  ASSERT_EQ(raw[0].size(), 2u);
  ASSERT_EQ(corrected[0].size(), 2u);
  EXPECT_EQ(raw[0][0].row, 0u);
  EXPECT_EQ(corrected[0][0].row, 1u);
  EXPECT_EQ(corrected[0][1].distance, raw[0][0].distance);
  EXPECT_NE(hub.Describe().find("2 nearest of 4 domain eyes"), std::string::npos) << hub.Describe();
}

// MPIIGaze-style crops (60x36, corners at (14, 20) and (45, 20)) are carried by their corners into
// the bank's paper geometry (60x38, corners one row lower) and taken mirrored too: a dot at the
// medial corner lands on the paper crop's medial corner, and on the lateral one in the mirror.
TEST(DomainHubs, CropsAreWarpedByTheirCornersIntoTheBanksGeometryAndMirrored) {
  const fs::path dir = TempPath("crops");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const CropGeometry mpii = CropGeometry::MpiiGaze();
  cv::Mat img(mpii.size, CV_8U, cv::Scalar(60));
  img.at<uint8_t>(20, 14) = 250;
  ASSERT_TRUE(cv::imwrite((dir / "0001.png").string(), img));
  std::ofstream(dir / "0002.png") << "not an image";
  BankFile f("warp", {Flat(100)});
  size_t skipped = 0;
  auto eyes = LoadDomainEyes(dir, f.bank(), mpii, &skipped);
  ASSERT_TRUE(eyes.ok()) << eyes.message();
  EXPECT_EQ(skipped, 1u);
  ASSERT_EQ(eyes->size(), 2u);
  cv::Point at[2];
  for (int i = 0; i < 2; ++i) {
    ASSERT_EQ((*eyes)[i].crop.size(), kCrop.size);
    cv::minMaxLoc((*eyes)[i].crop, nullptr, nullptr, nullptr, &at[i]);
  }
  // The mirror first, then the crop as it is.
  EXPECT_EQ(at[1], cv::Point(14, 21));
  EXPECT_EQ(at[0], cv::Point(kCrop.size.width - 1 - 14, 21));
  fs::remove_all(dir);
  EXPECT_FALSE(LoadDomainEyes(dir, f.bank(), mpii).ok());  // no folder
}

}  // namespace
}  // namespace gazebank::tracker
