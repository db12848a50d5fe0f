// SPDX-License-Identifier: MIT
// `gazebank-synth bank`: crops rendered straight into a bank against crops cut from full-size
// renders of the same samples; sharding, resuming and merging.
#include "synth/bank_job.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <fstream>

#include "synth/capture.h"
#include "synth/render_job.h"
#include "tests/synth/shared_pack.h"
#include "tests/test_paths.h"

namespace gazebank::synth {
namespace {
namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("gazebank_bank_job_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(BankCrops, EqualCropsCutFromFullSizeRendersOfTheSameSamples) {
  GB_REQUIRE_TEST_PACK();
  const EyeModelPack& pack = *testing_support::TestPack();
  auto envs = LoadEnvironments(DefaultHdrDir(), 64);
  ASSERT_TRUE(envs.ok()) << envs.message();
  auto r = Renderer::Create(pack, std::move(*envs), RenderOptions::FromPreset(Preset::kFast));
  ASSERT_TRUE(r.ok()) << r.message();
  Renderer& renderer = **r;
  BankJobOptions o;
  o.crop = CropGeometry::Paper();
  o.supersample = 3;
  o.seed = 11;
  const auto names = renderer.environment_names();
  double worst = 0;
  for (uint64_t index = 1; index <= 6; ++index) {
    auto s = RenderBankSample(renderer, pack, o, index, names);
    ASSERT_TRUE(s.ok()) << s.message();
    ASSERT_EQ(s->crop.size(), o.crop.size);
    // The same scene as a full 800x600 image, cut the way the tracker cuts real eyes.
    SceneOptions so = o.scene;
    const SceneParams scene = SampleScene(so, pack, o.seed, index, names);
    const EyeGeometry geo = BuildSceneGeometry(pack, scene, renderer.options().lashes);
    const EyeCamera cam = MakeCamera(scene.camera_pitch_deg, scene.camera_yaw_deg, {800, 600});
    auto full = renderer.Render(scene, geo, cam);
    ASSERT_TRUE(full.ok()) << full.message();
    const EyeSample sample = DescribeScene(pack, scene, geo, cam);
    auto corners = AlignmentCorners(sample);
    ASSERT_TRUE(corners.ok());
    auto t = CropTransformFromCorners(corners->medial, corners->lateral, Eye::kLeft, o.crop,
                                      full->size());
    ASSERT_TRUE(t.ok()) << t.message();
    auto cut = CutEyeCrop(*full, *t, o.crop);
    ASSERT_TRUE(cut.ok());
    // Same labels: the crop-frame gaze does not depend on the image size.
    const glm::dvec3 g = t->GazeToCrop(sample.gaze_in_camera);
    EXPECT_NEAR(g.x, s->record.gaze_in_crop[0], 1e-5);
    EXPECT_NEAR(g.y, s->record.gaze_in_crop[1], 1e-5);
    EXPECT_NEAR(t->roll_rad(), s->record.roll_rad, 1e-5);
    auto a = NormaliseCrop(s->crop), b = NormaliseCrop(*cut);
    ASSERT_TRUE(a.ok() && b.ok());
    const double mad = cv::mean(cv::abs(*a - *b))[0];
    worst = std::max(worst, mad);
    // Two area-averaged samplings of one scene (3x3 supersampling vs a 4.3x image-space
    // reduction) differ by resampling only: far below the ~0.5 that separates different eyes.
    EXPECT_LT(mad, 0.08) << "sample " << index;
  }
  RecordProperty("worst_mean_abs_diff", std::to_string(worst));
}

class BankJobTest : public ::testing::Test {
 protected:
  void SetUp() override {
    GB_REQUIRE_TEST_PACK();
    dir_ = TempDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    o_.assets_dir = testing_support::TestPackAssets();
    o_.indices.count = 10;
    o_.indices.start = 3;
    o_.seed = 5;
    o_.chunk = 4;
    o_.progress = false;
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  fs::path dir_;
  BankJobOptions o_;
};

TEST_F(BankJobTest, ShardsMergedEqualOneRunAndResumeKeepsFinishedChunks) {
  o_.out = dir_ / "one.bank";
  auto one = RunBankJob(o_);
  ASSERT_TRUE(one.ok()) << one.message();
  EXPECT_EQ(one->rendered, 10u);
  EXPECT_FALSE(fs::exists(dir_ / "one.bank.parts"));
  std::vector<fs::path> shards;
  for (int k = 0; k < 2; ++k) {
    BankJobOptions s = o_;
    s.indices.shard_index = k;
    s.indices.shard_count = 2;
    s.out = dir_ / ("shard" + std::to_string(k) + ".bank");
    auto r = RunBankJob(s);
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_EQ(r->rendered, 5u);
    shards.push_back(s.out);
  }
  auto merged = MergeBanks(shards, dir_ / "merged.bank", {3, 10, 0, 1});
  ASSERT_TRUE(merged.ok()) << merged.message();
  auto a = Bank::Open(dir_ / "one.bank"), b = Bank::Open(dir_ / "merged.bank");
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ((*a)->size(), 10u);
  EXPECT_EQ(std::memcmp((*a)->descriptors(), (*b)->descriptors(), 10 * (*a)->stride()), 0);
  for (uint64_t i = 0; i < 10; ++i) {
    EXPECT_EQ((*a)->record(i).index, 3 + i);
    EXPECT_EQ(std::memcmp(&(*a)->record(i), &(*b)->record(i), sizeof(BankRecord)), 0);
  }

  // Resume: a run stopped after one chunk (as a time-limited job would be) and left a
  // half-written temporary behind; the next run keeps the chunk and redoes the rest.
  BankJobOptions again = o_;
  again.out = dir_ / "again.bank";
  again.max_chunks = 1;
  auto part = RunBankJob(again);
  ASSERT_TRUE(part.ok()) << part.message();
  EXPECT_FALSE(part->complete);
  EXPECT_EQ(part->rendered, 4u);
  EXPECT_FALSE(fs::exists(again.out));
  std::ofstream(dir_ / "again.bank.parts" / ".chunk-7.bank.tmp") << "half";
  again.max_chunks = 0;
  auto whole = RunBankJob(again);
  ASSERT_TRUE(whole.ok()) << whole.message();
  EXPECT_TRUE(whole->complete);
  EXPECT_EQ(whole->rendered, 6u);
  EXPECT_EQ(whole->reused, 4u);
  auto c = Bank::Open(again.out);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(std::memcmp((*a)->descriptors(), (*c)->descriptors(), 10 * (*a)->stride()), 0);
  // A second run finds the bank complete and renders nothing.
  auto rerun = RunBankJob(again);
  ASSERT_TRUE(rerun.ok()) << rerun.message();
  EXPECT_EQ(rerun->rendered, 0u);
  EXPECT_EQ(rerun->reused, 10u);
}

// Render processes (one GL context each, synth/bank_workers.h) hand their samples back in index
// order: the bank is the same bytes as one rendered on the calling thread. Once this process has
// an EGL context it can no longer fork working renderers, and renders on its own thread.
TEST_F(BankJobTest, RenderProcessesGiveTheSameBankAsOneThread) {
  BankJobOptions two = o_;
  two.out = dir_ / "two.bank";
  two.processes = 2;
  auto a = RunBankJob(two);  // first: no EGL in this test's process yet
  ASSERT_TRUE(a.ok()) << a.message();
  EXPECT_EQ(a->processes, 2);
  EXPECT_EQ(a->rendered, 10u);
  BankJobOptions one = o_;
  one.out = dir_ / "one.bank";
  auto b = RunBankJob(one);
  ASSERT_TRUE(b.ok()) << b.message();
  EXPECT_EQ(b->processes, 1);
  auto x = Bank::Open(two.out), y = Bank::Open(one.out);
  ASSERT_TRUE(x.ok() && y.ok());
  ASSERT_EQ((*x)->size(), 10u);
  EXPECT_EQ(std::memcmp((*x)->descriptors(), (*y)->descriptors(), 10 * (*x)->stride()), 0);
  for (uint64_t i = 0; i < 10; ++i)
    EXPECT_EQ(std::memcmp(&(*x)->record(i), &(*y)->record(i), sizeof(BankRecord)), 0) << i;
  two.out = dir_ / "after.bank";
  auto c = RunBankJob(two);
  ASSERT_TRUE(c.ok()) << c.message();
  EXPECT_EQ(c->processes, 1);
}

// A render process that cannot open its renderer (here: a corrupt panorama, which only the
// render processes read) fails the job with its message; no bank is written.
TEST_F(BankJobTest, ARenderProcessFailureFailsTheJobWithItsMessage) {
  const fs::path hdr = dir_ / "hdr";
  fs::create_directories(hdr);
  std::ofstream(hdr / "broken.exr") << "not an OpenEXR file";
  o_.hdr_dir = hdr;
  o_.out = dir_ / "x.bank";
  o_.processes = 2;
  auto r = RunBankJob(o_);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("broken.exr"), std::string::npos) << r.message();
  EXPECT_FALSE(fs::exists(o_.out));
}

TEST_F(BankJobTest, RefusesAFolderAsOutputAndBadOptions) {
  o_.out = dir_;
  auto r = RunBankJob(o_);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("folder"), std::string::npos);
  o_.out = dir_ / "x.bank";
  o_.supersample = 0;
  EXPECT_FALSE(RunBankJob(o_).ok());
  o_.supersample = 3;
  o_.scene.gaze_dpitch_deg = 200;
  EXPECT_FALSE(RunBankJob(o_).ok());
  o_.scene.gaze_dpitch_deg = 30;
  o_.processes = -1;
  EXPECT_FALSE(RunBankJob(o_).ok());
  EXPECT_FALSE(fs::exists(dir_ / "x.bank"));
}

// A bank made through the capture model's eye size records each row's sensor eye width (what
// the tracker's eye-size match compares with a query's): the draw of that row, rounded, never
// above the canvas's eye (the capture only shrinks); without an eye size rows record 0.
TEST_F(BankJobTest, CapturedRowsRecordTheirSensorEyeWidth) {
  auto capture = CaptureOptions::Parse("eye=12:120");
  ASSERT_TRUE(capture.ok()) << capture.message();
  o_.scene.capture = *capture;
  o_.out = dir_ / "captured.bank";
  ASSERT_TRUE(RunBankJob(o_).ok());
  auto bank = Bank::Open(o_.out);
  ASSERT_TRUE(bank.ok()) << bank.message();
  const double canvas_eye = cv::norm(o_.crop.lateral - o_.crop.medial) * o_.supersample;
  int capped = 0;
  for (uint64_t i = 0; i < (*bank)->size(); ++i) {
    const BankRecord& r = (*bank)->record(i);
    const double drawn = SampleCapture(*capture, o_.seed, r.index).eye_px;
    EXPECT_EQ(r.sensor_eye_px, std::lround(std::min(drawn, canvas_eye))) << r.index;
    capped += drawn > canvas_eye;
  }
  RecordProperty("rows_capped_at_the_canvas", capped);

  o_.scene.capture = CaptureOptions{};
  o_.out = dir_ / "sharp.bank";
  ASSERT_TRUE(RunBankJob(o_).ok());
  auto sharp = Bank::Open(o_.out);
  ASSERT_TRUE(sharp.ok());
  for (uint64_t i = 0; i < (*sharp)->size(); ++i) EXPECT_EQ((*sharp)->record(i).sensor_eye_px, 0);
}

}  // namespace
}  // namespace gazebank::synth
