// SPDX-License-Identifier: MIT
#include "core/eye_crop.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>
#include <numbers>

#include <glm/geometric.hpp>

namespace gazebank {
namespace {

constexpr double kPi = std::numbers::pi;

// A test pattern whose content is not symmetric, so a wrong warp shows.
cv::Mat Pattern(cv::Size size) {
  cv::Mat img(size, CV_8UC1);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      img.at<uint8_t>(y, x) = static_cast<uint8_t>(
          127 + 60 * std::sin(x * 0.11) * std::cos(y * 0.07) + 40 * std::sin((x + 2 * y) * 0.031));
  return img;
}

TEST(CropGeometry, ParsesNamesAndExplicitForms) {
  EXPECT_EQ(CropGeometry::Parse("paper")->size, cv::Size(60, 38));
  EXPECT_EQ(CropGeometry::Parse("mpiigaze")->size, cv::Size(60, 36));
  auto g = CropGeometry::Parse("80x40:10,20,70,22");
  ASSERT_TRUE(g.ok()) << g.message();
  EXPECT_EQ(g->medial, cv::Point2d(10, 20));
  EXPECT_EQ(CropGeometry::Parse(g->ToString()).value(), *g);
  EXPECT_FALSE(CropGeometry::Parse("60x38").ok());
  EXPECT_FALSE(CropGeometry::Parse("0x38:1,1,5,1").ok());
  EXPECT_FALSE(CropGeometry::Parse("60x38:50,19,10,19").ok());  // lateral left of medial
  EXPECT_FALSE(CropGeometry::Parse("60x38:4,19,70,19").ok());   // outside
}

TEST(CropTransform, PutsTheCornersWhereTheGeometrySays) {
  const CropGeometry g = CropGeometry::Paper();
  for (Eye eye : {Eye::kLeft, Eye::kRight}) {
    for (double roll_deg : {-40.0, -5.0, 0.0, 17.0, 45.0}) {
      const double r = roll_deg * kPi / 180.0, d = 83.0;
      const cv::Point2d medial(200, 150);
      const double sx = eye == Eye::kLeft ? 1.0 : -1.0;
      const cv::Point2d lateral = medial + cv::Point2d(sx * d * std::cos(r), d * std::sin(r));
      auto t = CropTransformFromCorners(medial, lateral, eye, g, {400, 300});
      ASSERT_TRUE(t.ok()) << t.message();
      const cv::Point2d m = t->ToCrop(medial), l = t->ToCrop(lateral);
      EXPECT_NEAR(m.x, g.medial.x, 1e-9);
      EXPECT_NEAR(m.y, g.medial.y, 1e-9);
      EXPECT_NEAR(l.x, g.lateral.x, 1e-9);
      EXPECT_NEAR(l.y, g.lateral.y, 1e-9);
      EXPECT_NEAR(t->roll_rad(), r, 1e-9);
      EXPECT_NEAR(t->scale(), (g.lateral.x - g.medial.x) / d, 1e-12);
      // Round trip of a point.
      const cv::Point2d p(123.4, 56.7);
      const cv::Point2d back = t->ToImage(t->ToCrop(p));
      EXPECT_NEAR(back.x, p.x, 1e-9);
      EXPECT_NEAR(back.y, p.y, 1e-9);
    }
  }
}

TEST(CropTransform, RecoversAKnownSimilarityWarp) {
  // Warp a pattern by a known similarity, cut the crop from both images with corners carried
  // through the warp: the crops must agree.
  const CropGeometry g = CropGeometry::Paper();
  const cv::Mat src = Pattern({320, 240});
  const cv::Point2d medial(120, 110), lateral(190, 118);
  const double angle_deg = 23, scale = 1.3;
  const cv::Mat warp = cv::getRotationMatrix2D({160, 120}, angle_deg, scale);
  cv::Mat dst;
  cv::warpAffine(src, dst, warp, {420, 320}, cv::INTER_CUBIC, cv::BORDER_REPLICATE);
  auto move = [&](cv::Point2d p) {
    return cv::Point2d(
        warp.at<double>(0, 0) * p.x + warp.at<double>(0, 1) * p.y + warp.at<double>(0, 2),
        warp.at<double>(1, 0) * p.x + warp.at<double>(1, 1) * p.y + warp.at<double>(1, 2));
  };
  auto t0 = CropTransformFromCorners(medial, lateral, Eye::kLeft, g, src.size());
  auto t1 = CropTransformFromCorners(move(medial), move(lateral), Eye::kLeft, g, dst.size());
  ASSERT_TRUE(t0.ok() && t1.ok());
  EXPECT_NEAR(t1->roll_rad() - t0->roll_rad(), -angle_deg * kPi / 180.0, 1e-9);
  auto c0 = CutEyeCrop(src, *t0, g), c1 = CutEyeCrop(dst, *t1, g);
  ASSERT_TRUE(c0.ok() && c1.ok());
  cv::Mat diff;
  cv::absdiff(*c0, *c1, diff);
  EXPECT_LT(cv::mean(diff)[0], 2.0);  // grey levels: two resamplings of a smooth pattern
}

TEST(CropTransform, CarriesGazeBetweenFramesAndBack) {
  const CropGeometry g = CropGeometry::Paper();
  const glm::dvec3 gaze = glm::normalize(glm::dvec3(0.3, -0.2, -0.9));
  for (Eye eye : {Eye::kLeft, Eye::kRight}) {
    const double sx = eye == Eye::kLeft ? 1.0 : -1.0;
    const double r = 30 * kPi / 180;
    auto t = CropTransformFromCorners(
        {100, 100}, {100 + sx * 50 * std::cos(r), 100 + 50 * std::sin(r)}, eye, g);
    ASSERT_TRUE(t.ok());
    const glm::dvec3 c = t->GazeToCrop(gaze);
    EXPECT_NEAR(glm::length(c), 1.0, 1e-12);
    EXPECT_NEAR(c.z, gaze.z, 1e-12);
    const glm::dvec3 back = t->GazeToCamera(c);
    EXPECT_NEAR(glm::length(back - gaze), 0.0, 1e-12);
    // An eye rolled by r in the image: a gaze along the eye's own lateral direction becomes +x
    // (left eye) in the crop; for a right eye the mirror makes it +x too.
    const glm::dvec3 along(sx * std::cos(r), std::sin(r), 0.0);
    const glm::dvec3 a = t->GazeToCrop(along);
    EXPECT_NEAR(a.x, 1.0, 1e-12);
    EXPECT_NEAR(a.y, 0.0, 1e-12);
  }
}

TEST(CropTransform, RefusesDegenerateCorners) {
  const CropGeometry g = CropGeometry::Paper();
  const cv::Size img(400, 300);
  auto expect_error = [&](cv::Point2d m, cv::Point2d l, Eye eye, const char* word) {
    auto t = CropTransformFromCorners(m, l, eye, g, img);
    ASSERT_FALSE(t.ok());
    EXPECT_NE(t.message().find(word), std::string::npos) << t.message();
  };
  expect_error({100, 100}, {100, 100}, Eye::kLeft, "apart");     // coincident
  expect_error({100, 100}, {101, 100}, Eye::kLeft, "apart");     // 1 px
  expect_error({200, 100}, {100, 100}, Eye::kLeft, "swapped");   // swapped
  expect_error({100, 100}, {200, 100}, Eye::kRight, "swapped");  // right eye, swapped
  expect_error({-5, 100}, {50, 100}, Eye::kLeft, "outside");     // outside
  expect_error({100, 100}, {450, 100}, Eye::kLeft, "outside");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_error({nan, 100}, {150, 100}, Eye::kLeft, "finite");
  expect_error({100, 100}, {150, std::numeric_limits<double>::infinity()}, Eye::kLeft, "finite");
}

TEST(CropTransform, SupersampledKeepsPixelCentresAligned) {
  const CropGeometry g = CropGeometry::Paper();
  auto t = CropTransformFromCorners({100, 100}, {180, 104}, Eye::kLeft, g);
  ASSERT_TRUE(t.ok());
  const CropTransform s = t->Supersampled(3);
  // The centre of crop pixel (u, v) is the mean of its 3x3 canvas pixel centres.
  const cv::Point2d img(140, 101);
  const cv::Point2d c = t->ToCrop(img), cs = s.ToCrop(img);
  EXPECT_NEAR(cs.x, 3 * (c.x + 0.5) - 0.5, 1e-9);
  EXPECT_NEAR(cs.y, 3 * (c.y + 0.5) - 0.5, 1e-9);
  EXPECT_NEAR(s.scale(), 3 * t->scale(), 1e-12);
}

TEST(CutEyeCrop, DownscalesWithoutAliasing) {
  // A fine checkerboard (period 2 px) cut at scale ~0.3 must come out near uniform grey, not a
  // moire of black and white.
  cv::Mat img(300, 400, CV_8UC1);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) img.at<uint8_t>(y, x) = ((x + y) % 2) ? 255 : 0;
  const CropGeometry g = CropGeometry::Paper();
  auto t = CropTransformFromCorners({50, 150}, {350, 160}, Eye::kLeft, g, img.size());
  ASSERT_TRUE(t.ok());
  auto crop = CutEyeCrop(img, *t, g);
  ASSERT_TRUE(crop.ok());
  EXPECT_EQ(crop->size(), g.size);
  cv::Scalar mean, stddev;
  cv::meanStdDev(*crop, mean, stddev);
  EXPECT_NEAR(mean[0], 127.5, 4.0);
  EXPECT_LT(stddev[0], 12.0);
}

TEST(CutEyeCrop, TakesBgrAndRefusesOtherImages) {
  const CropGeometry g = CropGeometry::Paper();
  auto t = CropTransformFromCorners({100, 100}, {160, 100}, Eye::kLeft, g);
  cv::Mat bgr;
  cv::cvtColor(Pattern({300, 200}), bgr, cv::COLOR_GRAY2BGR);
  EXPECT_TRUE(CutEyeCrop(bgr, *t, g).ok());
  EXPECT_FALSE(CutEyeCrop(cv::Mat(), *t, g).ok());
  EXPECT_FALSE(CutEyeCrop(cv::Mat(200, 300, CV_16UC1), *t, g).ok());
}

TEST(NormaliseCrop, GivesZeroMeanUnitVariance) {
  cv::Mat crop = Pattern({60, 38});
  auto n = NormaliseCrop(crop);
  ASSERT_TRUE(n.ok()) << n.message();
  cv::Scalar mean, stddev;
  cv::meanStdDev(*n, mean, stddev);
  EXPECT_NEAR(mean[0], 0.0, 1e-5);
  EXPECT_NEAR(stddev[0], 1.0, 1e-5);
  EXPECT_TRUE(cv::checkRange(*n));
}

TEST(NormaliseCrop, FlagsFlatSaturatedAndNonFiniteCrops) {
  auto reason = [](const cv::Mat& m) {
    auto n = NormaliseCrop(m);
    return n.ok() ? std::string("ok") : n.message();
  };
  EXPECT_NE(reason(cv::Mat(38, 60, CV_8UC1, cv::Scalar(7))).find("flat"), std::string::npos);
  // Near flat: one grey level of noise (a closed eye in the dark).
  cv::Mat dark(38, 60, CV_8UC1);
  for (int i = 0; i < dark.rows * dark.cols; ++i) dark.data[i] = 10 + (i % 2);
  EXPECT_NE(reason(dark).find("flat"), std::string::npos);
  cv::Mat glare(38, 60, CV_8UC1, cv::Scalar(255));
  glare(cv::Rect(0, 0, 20, 38)) = 100;  // two thirds clipped
  EXPECT_NE(reason(glare).find("saturated"), std::string::npos);
  cv::Mat1f f = cv::Mat1f(Pattern({60, 38}));
  f(10, 10) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(reason(f).find("NaN"), std::string::npos);
  f(10, 10) = std::numeric_limits<float>::infinity();
  EXPECT_NE(reason(f).find("NaN"), std::string::npos);
  EXPECT_NE(reason(cv::Mat()).find("expected"), std::string::npos);
}

TEST(Descriptor, QuantisesWithinHalfAStepAndPadsWithZeros) {
  const CropGeometry g = CropGeometry::Paper();
  auto n = NormaliseCrop(Pattern(g.size));
  ASSERT_TRUE(n.ok());
  const int stride = DescriptorStride(g);
  EXPECT_EQ(stride % 64, 0);
  EXPECT_GE(stride, g.descriptor_length());
  std::vector<uint8_t> q(stride, 0xAB);
  QuantiseDescriptor(*n, q.data(), stride);
  for (int i = g.descriptor_length(); i < stride; ++i) EXPECT_EQ(q[i], 0);
  const cv::Mat1f back = DequantiseDescriptor(q.data(), g.size);
  for (int i = 0; i < g.descriptor_length(); ++i) {
    const float v = n->ptr<float>()[i];
    if (std::abs(v) < 3.9f) {
      EXPECT_LE(std::abs(back.ptr<float>()[i] - v), 0.5f / 32 + 1e-6f);
    }
  }
}

// Issue 29: a bank names its corner convention; the earlier names read as the lid margin.
TEST(EyeCropTest, BankCornerConventionsAreReadByName) {
  EXPECT_EQ(BankCornerConvention("canthi").value(), CornerConvention::kCanthi);
  EXPECT_EQ(BankCornerConvention("rendered-surface").value(), CornerConvention::kLidMargin);
  EXPECT_EQ(BankCornerConvention("").value(), CornerConvention::kLidMargin);
  auto bad = BankCornerConvention("ibug-2");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("ibug-2"), std::string::npos) << bad.message();
  EXPECT_STREQ(CornerConventionName(CornerConvention::kCanthi), "canthi");
}

}  // namespace
}  // namespace gazebank
