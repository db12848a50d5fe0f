// SPDX-License-Identifier: MIT
// The pipeline's parts that need no recording: the One Euro filter, the eye aspect ratio, bad
// input to the pipeline, and the result files.
#include "tracker/pipeline.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/file_io.h"
#include "tracker/track_outputs.h"

namespace gazebank::tracker {
namespace {
namespace fs = std::filesystem;

TEST(OneEuro, SmoothsJitterOfAStillSignalAndFollowsAStep) {
  OneEuroFilter f;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.02);
  double raw_var = 0, out_var = 0;
  for (int i = 0; i < 300; ++i) {
    const double x = 0.5 + noise(rng);
    const double y = f.Filter(x, i / 30.0);
    if (i > 30) raw_var += (x - 0.5) * (x - 0.5), out_var += (y - 0.5) * (y - 0.5);
  }
  EXPECT_LT(out_var, 0.25 * raw_var);  // at 30 Hz the default cutoff removes most jitter
  // A step of 0.5: the filter gets most of the way within 0.2 s thanks to beta.
  double y = 0;
  for (int i = 300; i < 306; ++i) y = f.Filter(1.0, i / 30.0);
  EXPECT_GT(y, 0.9);
  // NaN does not poison the state; a reset makes the next sample pass unchanged.
  EXPECT_TRUE(std::isfinite(f.Filter(std::nan(""), 11.0)));
  f.Reset();
  EXPECT_EQ(f.Filter(-3.0, 12.0), -3.0);
}

TEST(OneEuro, GazeFilterKeepsUnitLength) {
  GazeFilter g;
  for (int i = 0; i < 20; ++i) {
    const glm::dvec3 out =
        g.Filter(glm::normalize(glm::dvec3(0.1 * std::sin(i), 0.2, -1.0)), i / 30.0);
    EXPECT_NEAR(glm::length(out), 1.0, 1e-9);
  }
}

TEST(EyeAspectRatio, OpenClosedAndDegenerate) {
  std::array<cv::Point2f, 68> p{};
  auto eye = [&](float open) {
    p[36] = {0, 0}, p[39] = {30, 0};
    p[37] = {10, -open}, p[38] = {20, -open}, p[41] = {10, open}, p[40] = {20, open};
  };
  eye(5);
  EXPECT_NEAR(EyeAspectRatio(p, 36), 10.0 / 30.0, 1e-6);
  eye(0.5);
  EXPECT_LT(EyeAspectRatio(p, 36), 0.15);
  p.fill({7, 7});  // all points coincide
  EXPECT_EQ(EyeAspectRatio(p, 36), 0.0);
}

class PipelineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gazebank_pipeline_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    auto w = BankWriter::Create(dir_ / "tiny.bank", CropGeometry::Paper());
    ASSERT_TRUE(w.ok());
    std::vector<uint8_t> d(DescriptorStride(CropGeometry::Paper()), 0);
    for (int i = 0; i < 10; ++i) {
      for (int j = 0; j < CropGeometry::Paper().descriptor_length(); ++j) d[j] = (i * 37 + j) & 255;
      BankRecord r{};
      r.gaze_in_crop[2] = -1;
      r.index = i;
      ASSERT_TRUE((*w)->Add(d, r).ok());
    }
    ASSERT_TRUE((*w)->Finish({}).ok());
    auto b = Bank::Open(dir_ / "tiny.bank");
    ASSERT_TRUE(b.ok());
    bank_ = std::move(b).value();
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  std::unique_ptr<Bank> bank_;
};

TEST_F(PipelineTest, AFrameWithoutFacesGivesNoFaces) {
  if (!fs::exists(kDefaultShapePredictor)) GTEST_SKIP() << "needs Debian libdlib-data";
  auto p = Pipeline::Create(*bank_, std::make_unique<ExactIndex>(*bank_), {});
  ASSERT_TRUE(p.ok()) << p.message();
  Frame f;
  f.bgr = cv::Mat(240, 320, CV_8UC3, cv::Scalar(90, 120, 150));
  for (int i = 0; i < 3; ++i) {
    f.index = i;
    f.timestamp_s = i / 30.0;
    const GazeResult r = (*p)->Process(f);
    EXPECT_TRUE(r.faces.empty());
    EXPECT_GE(r.timings.total_ms, 0.0);
  }
  // An empty row in the CSV for such a frame, with as many columns as the header.
  const GazeResult none = (*p)->Process(f);
  const std::string row = CsvRows(none), header = CsvHeader();
  EXPECT_EQ(std::count(row.begin(), row.end(), ','), std::count(header.begin(), header.end(), ','));
  EXPECT_NE(row.find(",0,0,"), std::string::npos);
}

TEST_F(PipelineTest, AMissingOrForeignLandmarkModelIsAClearError) {
  PipelineOptions o;
  o.landmarks.model_path = (dir_ / "nope.dat").string();
  auto p = Pipeline::Create(*bank_, std::make_unique<ExactIndex>(*bank_), o);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.message().find("libdlib-data"), std::string::npos);
  std::ofstream(dir_ / "junk.dat") << "not a model";
  o.landmarks.model_path = (dir_ / "junk.dat").string();
  p = Pipeline::Create(*bank_, std::make_unique<ExactIndex>(*bank_), o);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.message().find("not a dlib shape predictor"), std::string::npos);
  o = {};
  o.k = 0;
  EXPECT_FALSE(Pipeline::Create(*bank_, std::make_unique<ExactIndex>(*bank_), o).ok());
}

TEST_F(PipelineTest, OutputsAppearOnlyWhenFinished) {
  const TrackOutputPaths paths{dir_ / "r.csv", dir_ / "r.jsonl", dir_ / "r.avi"};
  {
    auto out = TrackOutputs::Open(paths, 25, {64, 48});
    ASSERT_TRUE(out.ok()) << out.message();
    GazeResult r;
    cv::Mat frame(48, 64, CV_8UC3, cv::Scalar(1, 2, 3));
    ASSERT_TRUE((*out)->Write(r, &frame).ok());
    EXPECT_FALSE(fs::exists(paths.csv));  // still a temporary
    // Abandoned (a crash would be the same): nothing appears, temporaries go.
  }
  EXPECT_FALSE(fs::exists(paths.csv) || fs::exists(paths.jsonl) || fs::exists(paths.video));
  auto out = TrackOutputs::Open(paths, 25, {64, 48});
  ASSERT_TRUE(out.ok());
  GazeResult r;
  cv::Mat frame(48, 64, CV_8UC3, cv::Scalar(1, 2, 3));
  for (int i = 0; i < 5; ++i) {
    r.frame = i;
    ASSERT_TRUE((*out)->Write(r, &frame).ok());
  }
  ASSERT_TRUE((*out)->Finish().ok());
  auto csv = ReadFile(paths.csv);
  ASSERT_TRUE(csv.ok());
  EXPECT_EQ(std::count(csv->begin(), csv->end(), '\n'), 6);  // header + 5 frames
  EXPECT_EQ(csv->rfind("frame,face_id,timestamp,confidence,success,gaze_0_x", 0), 0u);
  EXPECT_GT(fs::file_size(paths.video), 0u);
  EXPECT_FALSE(TrackOutputs::Open({dir_, {}, {}}, 25, {64, 48}).ok());  // a folder as output
}

}  // namespace
}  // namespace gazebank::tracker
