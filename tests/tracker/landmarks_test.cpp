// SPDX-License-Identifier: MIT
// The landmark tracker's points against dlib's own shape predictor on a recorded clip: in
// whole-pixel mode they are exactly dlib::shape_predictor's, and in the default sub-pixel mode they
// are the same cascade's output before its rounding.
#include "tracker/face/landmarks.h"

#include <dlib/image_processing.h>
#include <dlib/opencv/cv_image.h>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "tests/test_paths.h"
#include "tracker/sources/frame_source.h"

namespace gazebank::tracker {
namespace {

TEST(Landmarks, SubpixelPointsAreDlibsBeforeRounding) {
  if (!std::filesystem::exists(kDefaultShapePredictor)) GTEST_SKIP() << "needs libdlib-data";
  auto source = OpenVideoFile(gazebank::testing::RecordingsDir() / "cap12.mp4");
  ASSERT_TRUE(source.ok()) << source.message() << " (scripts/fetch-recordings fetches it)";
  LandmarkOptions o;
  o.redetect_every = 1;  // both trackers fit in the detector's box, so they see the same boxes
  auto sub = LandmarkTracker::Create(o);
  o.subpixel = false;
  auto whole = LandmarkTracker::Create(o);
  ASSERT_TRUE(sub.ok() && whole.ok());
  dlib::shape_predictor dlib_predictor;
  dlib::deserialize(kDefaultShapePredictor) >> dlib_predictor;
  int frames = 0, fractional = 0, points = 0;
  Frame frame;
  while (frames < 15) {
    auto more = (*source)->Next(&frame);
    ASSERT_TRUE(more.ok()) << more.message();
    if (!*more) break;
    const auto a = (*sub)->Process(frame.bgr), b = (*whole)->Process(frame.bgr);
    ASSERT_EQ(a.size(), b.size());
    if (a.empty()) continue;
    ++frames;
    ASSERT_EQ(a[0].box, b[0].box);
    cv::Mat grey;
    cv::cvtColor(frame.bgr, grey, cv::COLOR_BGR2GRAY);
    const cv::Rect2f& box = b[0].box;
    const dlib::rectangle r(std::lround(box.x), std::lround(box.y), std::lround(box.x + box.width),
                            std::lround(box.y + box.height));
    const dlib::full_object_detection d = dlib_predictor(dlib::cv_image<unsigned char>(grey), r);
    for (int i = 0; i < 68; ++i) {
      EXPECT_EQ(b[0].points[i].x, d.part(i).x()) << "point " << i;
      EXPECT_EQ(b[0].points[i].y, d.part(i).y()) << "point " << i;
      EXPECT_LE(std::abs(a[0].points[i].x - b[0].points[i].x), 0.5f + 1e-4f);
      EXPECT_LE(std::abs(a[0].points[i].y - b[0].points[i].y), 0.5f + 1e-4f);
      fractional += a[0].points[i].x != std::round(a[0].points[i].x);
      ++points;
    }
  }
  ASSERT_GE(frames, 10);
  EXPECT_GT(fractional, 0.9 * points);  // the fractions are kept
}

// On cap12 around frame 917 the tracked shape slides off the face, and each frame's box (from
// the last landmarks) carries it further until the next detection. A fit that jumps by more than
// max_track_jump of the face is detected afresh, so every jump that large is a detection's (which
// may confirm a real fast move), none a tracked fit's; with the check off the slide is there
// (which shows this clip tests it).
TEST(Landmarks, ATrackThatSlidesOffTheFaceIsDetectedAfresh) {
  if (!std::filesystem::exists(kDefaultShapePredictor)) GTEST_SKIP() << "needs libdlib-data";
  auto largest_jump = [](double max_track_jump) {
    auto source = OpenVideoFile(gazebank::testing::RecordingsDir() / "cap12.mp4");
    EXPECT_TRUE(source.ok()) << source.message() << " (scripts/fetch-recordings fetches it)";
    if (!source.ok()) return 0.0;
    LandmarkOptions o;
    o.max_track_jump = max_track_jump;
    auto tracker = LandmarkTracker::Create(o);
    EXPECT_TRUE(tracker.ok());
    double largest = 0;
    std::array<cv::Point2f, 68> last{};
    bool have_last = false;
    Frame frame;
    for (int i = 0; i < 930; ++i) {
      auto more = (*source)->Next(&frame);
      if (!more.ok() || !*more) break;
      const auto faces = (*tracker)->Process(frame.bgr);
      have_last = have_last && !faces.empty();
      if (faces.empty()) continue;
      const auto& p = faces[0].points;
      if (have_last && !faces[0].detected) {
        const double s0 = cv::norm(last[45] - last[36]);
        const double s1 = cv::norm(p[45] - p[36]);
        double moved = 0;  // mean displacement of the points
        for (int k = 0; k < 68; ++k) moved += cv::norm(p[k] - last[k]) / 68;
        largest = std::max({largest, std::abs(s1 / s0 - 1), moved / s0});
      }
      last = p;
      have_last = true;
    }
    return largest;
  };
  const double checked = largest_jump(0.2), unchecked = largest_jump(1000);
  std::printf("largest tracked frame-to-frame jump, in face sizes: %.2f checked, %.2f unchecked\n",
              checked, unchecked);
  EXPECT_GT(unchecked, 0.35);
  EXPECT_LE(checked, 0.2);
  LandmarkOptions bad;
  bad.max_track_jump = 0;
  EXPECT_FALSE(bad.Check().ok());
}

}  // namespace
}  // namespace gazebank::tracker
