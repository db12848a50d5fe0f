// SPDX-License-Identifier: MIT
#include "tracker/screen/heatmap.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <opencv2/core.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/angles.h"
#include "core/file_io.h"
#include "tracker/face/head_pose.h"
#include "tracker/outputs/track_outputs.h"

namespace gazebank::tracker {
namespace {

constexpr double kFps = 30;

// Samples at 30 fps: `seconds` at `px` with Gaussian noise of `noise_px` per axis.
void Dwell(std::vector<ScreenSample>* s, glm::dvec2 px, double seconds, double noise_px,
           std::mt19937* rng) {
  std::normal_distribution<double> n(0, noise_px);
  const int frames = static_cast<int>(std::lround(seconds * kFps));
  for (int i = 0; i < frames; ++i) {
    const double t = s->empty() ? 0 : s->back().timestamp_s + 1 / kFps;
    s->push_back({t, px + glm::dvec2(n(*rng), n(*rng)), 600});
  }
}
void Missing(std::vector<ScreenSample>* s, double seconds) {
  const int frames = static_cast<int>(std::lround(seconds * kFps));
  for (int i = 0; i < frames; ++i) s->push_back({s->back().timestamp_s + 1 / kFps, {}, 0});
}

TEST(Heatmap, PixelsPerDegreeAtTheViewingDistance) {
  ScreenGeometry s;  // 344 x 194 mm, 1920 x 1080 px: 5.58 and 5.57 px/mm
  // 600 mm: 10.47 mm per degree.
  EXPECT_NEAR(PxPerDegree(s, 600),
              600 * std::tan(DegToRad(1.0)) * 0.5 * (1920 / 344.0 + 1080 / 194.0), 1e-9);
  EXPECT_NEAR(PxPerDegree(s, 600), 58.4, 0.1);
  EXPECT_NEAR(PxPerDegree(s, 300), PxPerDegree(s, 600) / 2, 1e-9);
}

// Two dwells joined by a saccade, then a third broken by a blink longer than max_gap_s: four
// fixations where the eye dwelt, with their durations; the saccade's samples join none.
TEST(Heatmap, FixationsAreFoundWhereTheEyeDwelt) {
  ScreenGeometry s;
  std::mt19937 rng(3);
  std::vector<ScreenSample> samples;
  Dwell(&samples, {500, 300}, 0.5, 4, &rng);
  for (int i = 1; i <= 4; ++i)  // a saccade: 4 frames, 180 px apart
    Dwell(&samples, glm::mix(glm::dvec2(500, 300), glm::dvec2(1400, 800), i / 5.0), 1 / kFps, 0,
          &rng);
  Dwell(&samples, {1400, 800}, 0.3, 4, &rng);
  Dwell(&samples, {900, 600}, 0.4, 4, &rng);
  Missing(&samples, 0.2);  // a blink
  Dwell(&samples, {900, 600}, 0.4, 4, &rng);
  FixationOptions o;
  const double dispersion = o.dispersion_deg * PxPerDegree(s, 600);  // 88 px
  const auto f = DetectFixations(samples, dispersion, o, s);
  ASSERT_EQ(f.size(), 4u);
  const glm::dvec2 want[] = {{500, 300}, {1400, 800}, {900, 600}, {900, 600}};
  const double dwell[] = {0.5, 0.3, 0.4, 0.4};
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_LT(glm::distance(f[i].px, want[i]), 3.0) << i;
    // A dwell of n frames lasts (n - 1) frame intervals; the saccade's first and last frames
    // may join the fixations beside them.
    EXPECT_NEAR(f[i].duration_s(), dwell[i] - 1 / kFps, 1.01 / kFps) << i;
    EXPECT_TRUE(f[i].on_screen);
  }
  EXPECT_LT(f[2].end_s, f[3].start_s - 0.2);
}

// Dwells shorter than the minimum, and noise wider than the dispersion, give no fixation.
TEST(Heatmap, ShortDwellsAndScatterAreNotFixations) {
  ScreenGeometry s;
  std::mt19937 rng(4);
  std::vector<ScreenSample> samples;
  Dwell(&samples, {500, 300}, 0.07, 2, &rng);    // 2 frames
  Dwell(&samples, {1500, 300}, 0.07, 2, &rng);   // 2 frames
  Dwell(&samples, {1000, 500}, 1.0, 150, &rng);  // scatter of 150 px per axis
  FixationOptions o;
  EXPECT_TRUE(DetectFixations(samples, 88, o, s).empty());
  o.min_duration_s = 0.03;  // the two short dwells now count
  EXPECT_GE(DetectFixations(samples, 88, o, s).size(), 2u);
}

// Samples without a point, NaNs and off-screen dwells: no crash, no NaN; an off-screen
// fixation is flagged.
TEST(Heatmap, MissingAndOffScreenSamples) {
  ScreenGeometry s;
  std::mt19937 rng(5);
  std::vector<ScreenSample> samples;
  Dwell(&samples, {-300, 200}, 0.5, 2, &rng);
  samples.push_back({samples.back().timestamp_s + 1 / kFps, glm::dvec2(NAN, 3), 600});
  Dwell(&samples, {960, 540}, 0.5, 2, &rng);
  const auto f = DetectFixations(samples, 88, FixationOptions{}, s);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_FALSE(f[0].on_screen);
  EXPECT_TRUE(f[1].on_screen);
  EXPECT_TRUE(DetectFixations({}, 88, FixationOptions{}, s).empty());
  EXPECT_NEAR(ViewingDistanceMm(samples, FixationOptions{}), 600, 1e-9);
  EXPECT_NEAR(ViewingDistanceMm({}, FixationOptions{}), FixationOptions{}.default_distance_mm,
              1e-9);
}

// The heat peaks at each fixation, in proportion to its duration.
TEST(Heatmap, HeatPeaksAtFixationsByDuration) {
  ScreenGeometry s;
  std::vector<Fixation> f(2);
  f[0] = {.start_s = 0, .end_s = 1.0, .px = {400, 300}, .samples = 30, .on_screen = true};
  f[1] = {.start_s = 2, .end_s = 2.5, .px = {1500, 800}, .samples = 15, .on_screen = true};
  const int down = 4;
  const cv::Mat d = HeatDensity(s, f, 60, down);
  ASSERT_EQ(d.cols, 1920 / down);
  ASSERT_EQ(d.rows, 1080 / down);
  cv::Point peak;
  double max = 0;
  cv::minMaxLoc(d, nullptr, &max, nullptr, &peak);
  EXPECT_NEAR((peak.x + 0.5) * down, 400, down);
  EXPECT_NEAR((peak.y + 0.5) * down, 300, down);
  const float second = d.at<float>(800 / down, 1500 / down);
  EXPECT_NEAR(second / max, 0.5, 0.03);
  EXPECT_LT(d.at<float>(540 / down, 960 / down), 1e-3 * max);  // far from both
}

// A face 600 mm away looking at `target_mm` on the screen, as the pipeline reports it.
GazeResult Looking(const ScreenGeometry& s, int64_t frame, glm::dvec2 target_mm) {
  GazeResult r;
  r.frame = frame;
  r.timestamp_s = frame / kFps;
  FaceResult f;
  f.has_gaze = true;
  f.has_head_pose = true;
  f.head_pose.rx_rad = 0.1, f.head_pose.ry_rad = -0.2, f.head_pose.rz_rad = 0.05;
  f.head_pose.rotation = RotationFromEulerXYZ(0.1, -0.2, 0.05);
  f.head_pose.translation_mm = {20, 80, 600};
  f.eye_centres_mm = EyeballCentresInCamera(f.head_pose);
  std::array<std::optional<glm::dvec3>, 2> gaze;
  for (int e = 0; e < 2; ++e) {
    f.eyes[e].has_gaze = f.eyes[e].measured = true;
    f.eyes[e].gaze = glm::normalize(s.PointInCamera(target_mm) - f.eye_centres_mm[e]);
    gaze[e] = f.eyes[e].gaze;
  }
  f.point_of_gaze = ComputePointOfGaze(s, f.eye_centres_mm, gaze);
  r.faces.push_back(f);
  return r;
}

class HeatmapCsv : public ::testing::Test {
 protected:
  std::filesystem::path dir_ = std::filesystem::path(::testing::TempDir()) / "heatmap_csv";
  void SetUp() override { std::filesystem::create_directories(dir_); }
  std::filesystem::path Write(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    EXPECT_TRUE(WriteFileAtomic(p, text).ok());
    return p;
  }
};

// A CSV with the screen columns gives its points as they are (by mm, so onto a screen of other
// pixels too); one without them gets them from its gaze and head pose through the profile, and
// the profile's correction moves them.
TEST_F(HeatmapCsv, PointsFromScreenColumnsOrFromGazeAndPose) {
  ScreenGeometry s;
  const glm::dvec2 target_mm(250, 120);
  std::string with = CsvHeader(true), without = CsvHeader(false);
  for (int i = 0; i < 5; ++i) {
    with += CsvRows(Looking(s, i, target_mm), true);
    without += CsvRows(Looking(s, i, target_mm), false);
  }
  GazeResult no_face;
  no_face.frame = 5;
  no_face.timestamp_s = 5 / kFps;
  with += CsvRows(no_face, true);
  const auto a = ReadTrackCsvPoints(Write("with.csv", with), s, nullptr);
  ASSERT_TRUE(a.ok()) << a.message();
  EXPECT_TRUE(a->from_screen_columns);
  ASSERT_EQ(a->samples.size(), 6u);
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(a->samples[i].px);
    EXPECT_NEAR(a->samples[i].px->x, s.MmToPx(target_mm).x, 0.2);
    EXPECT_NEAR(a->samples[i].px->y, s.MmToPx(target_mm).y, 0.2);
    EXPECT_NEAR(a->samples[i].distance_mm, 600, 1e-9);  // pose_Tz
  }
  EXPECT_FALSE(a->samples[5].px);
  ScreenGeometry half = s;
  half.width_px = 960, half.height_px = 540;
  const auto h = ReadTrackCsvPoints(dir_ / "with.csv", half, nullptr);
  ASSERT_TRUE(h.ok());
  EXPECT_NEAR(h->samples[0].px->x, s.MmToPx(target_mm).x / 2, 0.1);

  // Without the columns: needs a profile.
  const auto none = ReadTrackCsvPoints(Write("without.csv", without), s, nullptr);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.message().find("--profile"), std::string::npos) << none.message();
  CalibrationProfile identity;
  identity.screen = s;
  const auto b = ReadTrackCsvPoints(dir_ / "without.csv", s, &identity);
  ASSERT_TRUE(b.ok()) << b.message();
  EXPECT_FALSE(b->from_screen_columns);
  ASSERT_EQ(b->samples.size(), 5u);
  for (const auto& x : b->samples) {
    ASSERT_TRUE(x.px);
    // The CSV's rounding (gaze to 1e-5, rotation to 1e-4 rad, position to 0.1 mm) moves it little.
    EXPECT_LT(glm::distance(*x.px, s.MmToPx(target_mm)), 1.0);
  }
  // 3 degrees more yaw (to the camera's +x) move the point about 600 tan(3) = 31 mm right.
  CalibrationProfile shifted = identity;
  for (auto& e : shifted.eyes) e.a[0][2] = 3;
  const auto c = ReadTrackCsvPoints(dir_ / "without.csv", s, &shifted);
  ASSERT_TRUE(c.ok());
  const double moved_mm = (c->samples[0].px->x - b->samples[0].px->x) * s.width_mm / s.width_px;
  EXPECT_GT(std::abs(moved_mm), 25);
  EXPECT_LT(std::abs(moved_mm), 45);
}

TEST_F(HeatmapCsv, DamagedCsvsAreRefusedWithTheLine) {
  ScreenGeometry s;
  const std::string header = CsvHeader(true);
  const std::string row = CsvRows(Looking(s, 0, {100, 100}), true);
  auto fails = [&](const std::string& name, const std::string& text, const std::string& says) {
    const auto r = ReadTrackCsvPoints(Write(name, text), s, nullptr);
    ASSERT_FALSE(r.ok()) << name;
    EXPECT_NE(r.message().find(says), std::string::npos) << r.message();
  };
  fails("empty.csv", "", "empty");
  fails("header_only.csv", header, "no rows");
  fails("not_track.csv", "a,b,c\n1,2,3\n", "not a `gazebank track` CSV");
  fails("short_row.csv", header + row.substr(0, row.size() / 2) + "\n", ":2:");
  std::string bad_number = header + row;
  bad_number.replace(bad_number.find("\n") + 1, 1, "q");  // the frame number
  fails("bad_number.csv", bad_number, "frame is not a number");
  const auto missing = ReadTrackCsvPoints(dir_ / "no_such.csv", s, nullptr);
  EXPECT_FALSE(missing.ok());
}

TEST(Heatmap, FixationsCsvHasOneRowEach) {
  std::vector<Fixation> f(2);
  f[0] = {.start_s = 0, .end_s = 0.25, .px = {1, 2}, .samples = 8, .on_screen = true};
  const std::string csv = FixationsCsv(f);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_NE(csv.find("0.000,0.250,250,1.0,2.0,8,1"), std::string::npos) << csv;
}

}  // namespace
}  // namespace gazebank::tracker
