// SPDX-License-Identifier: MIT
// The V4L2 camera source against a fake device with the kernel's ioctl semantics. These machines
// have no V4L2 devices (no media support in the kernel), so the real device path is exercised
// only on hardware; everything above the five system calls is tested here.
#include "tracker/sources/v4l2_source.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <fstream>

#include "tests/tracker/fake_v4l2_device.h"

namespace gazebank::tracker {
namespace {
using testing::FakeCameraConfig;
using testing::FakeV4l2Device;

// Frames that differ: a bright square whose position encodes the frame number.
std::vector<cv::Mat> NumberedFrames(int n) {
  std::vector<cv::Mat> out;
  for (int i = 0; i < n; ++i) {
    cv::Mat f(480, 640, CV_8UC3, cv::Scalar(40, 80, 120));
    cv::rectangle(f, cv::Rect(20 + 40 * (i % 14), 200, 30, 30), cv::Scalar(250, 250, 250), -1);
    cv::putText(f, std::to_string(i), {300, 400}, cv::FONT_HERSHEY_SIMPLEX, 2, {0, 255, 0}, 3);
    out.push_back(f);
  }
  return out;
}

struct Opened {
  FakeV4l2Device* device = nullptr;
  StatusOr<std::unique_ptr<FrameSource>> source = Status::Error("not opened");
};

Opened Open(FakeCameraConfig c, const V4l2Options& o = {}) {
  if (c.frames.empty()) c.frames = NumberedFrames(14);
  auto d = std::make_unique<FakeV4l2Device>(std::move(c));
  Opened r;
  r.device = d.get();
  r.source = OpenV4l2Camera(std::move(d), "/dev/video7", o);
  return r;
}

double MeanAbsDiff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  return cv::mean(d)[0];
}

TEST(V4l2, PicksTheNearestOfferedModeAndFormat) {
  V4l2Options o;
  auto a = Open({}, o);
  ASSERT_TRUE(a.source.ok()) << a.source.message();
  EXPECT_NE((*a.source)->Describe().find("YUYV 640x480"), std::string::npos)
      << (*a.source)->Describe();
  o.size = {1280, 720};
  auto b = Open({}, o);
  ASSERT_TRUE(b.source.ok());
  EXPECT_NE((*b.source)->Describe().find("MJPG 1280x720"), std::string::npos);
  o.size = {640, 480};
  o.format = "mjpeg";
  auto c = Open({}, o);
  ASSERT_TRUE(c.source.ok());
  EXPECT_NE((*c.source)->Describe().find("MJPG 640x480"), std::string::npos);
  o.format = "auto";
  o.size = {300, 200};
  auto d = Open({}, o);
  ASSERT_TRUE(d.source.ok());
  EXPECT_NE((*d.source)->Describe().find("YUYV 320x240"), std::string::npos);
  EXPECT_EQ((*d.source)->nominal_fps(), 30);
}

TEST(V4l2, StreamsFramesInOrderAsYuyvAndMjpeg) {
  for (const char* format : {"yuyv", "mjpeg"}) {
    V4l2Options o;
    o.format = format;
    auto cam = Open({}, o);
    ASSERT_TRUE(cam.source.ok()) << cam.source.message();
    for (int i = 0; i < 20; ++i) {
      Frame f;
      auto more = (*cam.source)->Next(&f);
      ASSERT_TRUE(more.ok()) << more.message();
      ASSERT_TRUE(*more);
      EXPECT_EQ(f.index, i);
      ASSERT_EQ(f.bgr.size(), cv::Size(640, 480));
      // The frame sent, within what 4:2:2 chroma or JPEG at quality 90 lose.
      EXPECT_LT(MeanAbsDiff(f.bgr, cam.device->Source(i)), 6.0) << format << " frame " << i;
      EXPECT_GT(MeanAbsDiff(f.bgr, cam.device->Source(i + 1)), 1.0);  // and not its neighbour
    }
  }
}

TEST(V4l2, DeliversTheNewestFrameAndDropsStaleOnes) {
  FakeCameraConfig c;
  c.frames_per_poll = 3;  // three frames arrive per read: the reader is slower than the camera
  auto cam = Open(c);
  ASSERT_TRUE(cam.source.ok());
  Frame f;
  ASSERT_TRUE((*cam.source)->Next(&f).value());
  // The first read finds frames 0-2 waiting and returns 2.
  EXPECT_LT(MeanAbsDiff(f.bgr, cam.device->Source(2)), 6.0);
  ASSERT_TRUE((*cam.source)->Next(&f).value());
  EXPECT_LT(MeanAbsDiff(f.bgr, cam.device->Source(5)), 6.0);
}

TEST(V4l2, MissingBusyAndUnsuitableDevicesAreClearErrors) {
  FakeCameraConfig missing;
  missing.open_errno = ENOENT;
  auto a = Open(missing);
  ASSERT_FALSE(a.source.ok());
  EXPECT_NE(a.source.message().find("no such camera"), std::string::npos);
  FakeCameraConfig busy;
  busy.open_errno = EBUSY;
  auto b = Open(busy);
  ASSERT_FALSE(b.source.ok());
  EXPECT_NE(b.source.message().find("busy"), std::string::npos);
  FakeCameraConfig output_only;
  output_only.capture = false;
  auto c = Open(output_only);
  ASSERT_FALSE(c.source.ok());
  EXPECT_NE(c.source.message().find("not a streaming capture device"), std::string::npos);
  FakeCameraConfig grey;
  grey.modes = {{V4L2_PIX_FMT_GREY, 640, 480, {30}}};
  auto d = Open(grey);
  ASSERT_FALSE(d.source.ok());
  EXPECT_NE(d.source.message().find("offers no YUYV or MJPEG mode"), std::string::npos);
  V4l2Options bad;
  bad.format = "h264";
  EXPECT_FALSE(Open({}, bad).source.ok());
}

TEST(V4l2, AStalledCameraTimesOut) {
  FakeCameraConfig c;
  c.stall = true;
  V4l2Options o;
  o.timeout_ms = 50;
  auto cam = Open(c, o);
  ASSERT_TRUE(cam.source.ok());
  Frame f;
  auto r = (*cam.source)->Next(&f);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("no frame within 50 ms"), std::string::npos);
}

TEST(V4l2, AnUnplugEndsTheStreamCleanly) {
  for (int e : {ENODEV, EIO}) {
    FakeCameraConfig c;
    c.unplug_after = 5;
    c.unplug_errno = e;
    auto cam = Open(c);
    ASSERT_TRUE(cam.source.ok());
    Frame f;
    for (int i = 0; i < 5; ++i) ASSERT_TRUE((*cam.source)->Next(&f).value()) << i;
    auto r = (*cam.source)->Next(&f);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("unplugged"), std::string::npos) << r.message();
    EXPECT_NE(r.message().find("after 5 frames"), std::string::npos) << r.message();
    auto after = (*cam.source)->Next(&f);  // finished: no hang, no crash
    ASSERT_TRUE(after.ok());
    EXPECT_FALSE(*after);
  }
}

TEST(V4l2, ReconnectsAfterAnUnplugWhenAsked) {
  FakeCameraConfig c;
  c.unplug_after = 3;
  c.replug = true;
  V4l2Options o;
  o.reconnect_attempts = 1;
  auto cam = Open(c, o);
  ASSERT_TRUE(cam.source.ok());
  Frame f;
  for (int i = 0; i < 3; ++i) ASSERT_TRUE((*cam.source)->Next(&f).value());
  // Unplugged after 3 frames; the source reopens the device and goes on.
  auto r = (*cam.source)->Next(&f);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_TRUE(*r);
}

TEST(V4l2, ListsVideoDevicesInNumericOrder) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / "gazebank_v4l2_list";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const char* name : {"video10", "video2", "video0", "videox", "vbi0", "video"})
    std::ofstream(dir / name) << "";
  const std::vector<std::string> want = {(dir / "video0").string(), (dir / "video2").string(),
                                         (dir / "video10").string()};
  EXPECT_EQ(ListVideoDevices(dir), want);
  EXPECT_TRUE(ListVideoDevices(dir / "absent").empty());
  std::filesystem::remove_all(dir);
}

TEST(V4l2, TheFirstCameraIsTheFirstUsableCaptureDevice) {
  // A webcam's metadata node (not a capture device), a busy device and a grey-only one come
  // first; the fourth is a camera.
  std::vector<FakeCameraConfig> configs(4);
  configs[0].capture = false;
  configs[1].open_errno = EBUSY;
  configs[2].modes = {{V4L2_PIX_FMT_GREY, 640, 480, {30}}};
  size_t next = 0;
  auto make = [&]() -> std::unique_ptr<V4l2Device> {
    return std::make_unique<FakeV4l2Device>(configs.at(next++));
  };
  const std::vector<std::string> paths = {"/dev/video0", "/dev/video1", "/dev/video2",
                                          "/dev/video3"};
  auto first = FindFirstCamera(paths, make);
  ASSERT_TRUE(first.ok()) << first.message();
  EXPECT_EQ(*first, "/dev/video3");
  // Without the camera: an error that names each device's fault and what to pass instead.
  next = 0;
  auto none = FindFirstCamera({paths.begin(), paths.begin() + 3}, make);
  ASSERT_FALSE(none.ok());
  for (const char* want :
       {"/dev/video0", "not a capture device", "busy", "no YUYV or MJPEG", "--input"})
    EXPECT_NE(none.message().find(want), std::string::npos) << want << "\n" << none.message();
  auto empty = FindFirstCamera({}, make);
  ASSERT_FALSE(empty.ok());
  EXPECT_NE(empty.message().find("no camera"), std::string::npos) << empty.message();
  EXPECT_NE(empty.message().find("--input"), std::string::npos) << empty.message();
}

TEST(V4l2, TheKernelPathSaysWhenThereIsNoCamera) {
  auto s = OpenSource("/dev/video99");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("no such camera"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace gazebank::tracker
