// SPDX-License-Identifier: MIT
// Live pacing: a source that delivers frames in real time and drops stale ones. Fed by a FIFO
// that `ffmpeg -re` writes at the clip's own rate as an MJPEG stream (as a capture pipe would;
// re-encoded because the clip's H.264 cannot be decoded from its first packets), read by a
// consumer slower than the stream: it must get recent frames (index gaps), not a backlog.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "tests/test_paths.h"
#include "tracker/sources/frame_source.h"

namespace gazebank::tracker {
namespace {
namespace fs = std::filesystem;

// Reads `n` frames, taking `work_ms` per frame, and returns the indices delivered.
std::vector<int64_t> ConsumeSlowly(FrameSource& s, int n, int work_ms) {
  std::vector<int64_t> indices;
  Frame f;
  for (int i = 0; i < n; ++i) {
    auto more = s.Next(&f);
    EXPECT_TRUE(more.ok()) << more.message();
    if (!more.ok() || !*more) break;
    EXPECT_EQ(f.bgr.size(), cv::Size(400, 300));
    indices.push_back(f.index);
    std::this_thread::sleep_for(std::chrono::milliseconds(work_ms));
  }
  return indices;
}

TEST(LiveSource, AFileIsPacedByItsTimestampsAndStaleFramesAreDropped) {
  GB_REQUIRE_RECORDING("cap13.mp4");
  SourceOptions o;
  o.live = true;
  auto s = OpenVideoFile(gazebank::testing::RecordingsDir() / "cap13.mp4", o);
  ASSERT_TRUE(s.ok()) << s.message();
  // 25 fps stream, 120 ms per frame of work: about every third frame reaches the consumer.
  const auto idx = ConsumeSlowly(**s, 15, 120);
  ASSERT_EQ(idx.size(), 15u);
  for (size_t i = 1; i < idx.size(); ++i) EXPECT_GT(idx[i], idx[i - 1]);
  EXPECT_GE(idx.back() - idx.front(), 2 * static_cast<int64_t>(idx.size() - 1));
  EXPECT_GT((*s)->dropped(), 10);
}

TEST(LiveSource, AFifoWrittenInRealTimeByFfmpegIsReadLive) {
  GB_REQUIRE_RECORDING("cap13.mp4");
  if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0) GTEST_SKIP() << "needs ffmpeg";
  const fs::path dir = fs::temp_directory_path() / ("gazebank_fifo_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path fifo = dir / "stream.nut", pid = dir / "ffmpeg.pid";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string cmd = "ffmpeg -v error -nostdin -re -i '" +
                          (gazebank::testing::RecordingsDir() / "cap13.mp4").string() +
                          "' -an -c:v mjpeg -q:v 3 -f nut -y '" + fifo.string() +
                          "' & echo $! > '" + pid.string() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  {
    SourceOptions o;
    o.live = true;
    const auto t0 = std::chrono::steady_clock::now();
    auto s = OpenVideoFile(fifo, o);
    ASSERT_TRUE(s.ok()) << s.message();
    Frame first;
    ASSERT_TRUE((*s)->Next(&first).value());
    const double first_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("first frame after %.2f s\n", first_s);
    // Not a speed test: a source that probed the stream's first seconds (FFmpeg's default) or
    // waited for the writer to finish would take 5 s or more; measured here: 0.3 s.
    EXPECT_LT(first_s, 5.0);
    const auto idx = ConsumeSlowly(**s, 12, 120);
    ASSERT_EQ(idx.size(), 12u);
    for (size_t i = 1; i < idx.size(); ++i) EXPECT_GT(idx[i], idx[i - 1]);
    // The writer runs at 25 fps; the consumer takes 120 ms a frame: frames were skipped.
    EXPECT_GE(idx.back() - idx.front(), 2 * static_cast<int64_t>(idx.size() - 1));
    EXPECT_GT((*s)->dropped(), 5);
    std::string p;
    std::ifstream(pid) >> p;
    std::system(("kill " + p + " 2>/dev/null").c_str());  // the reader then sees the end
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gazebank::tracker
