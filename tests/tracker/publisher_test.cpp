// SPDX-License-Identifier: MIT
#include "tracker/outputs/publisher.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>

namespace gazebank::tracker {
namespace {
namespace fs = std::filesystem;

std::string IpcEndpoint(const std::string& name) {
  return "ipc://" +
         (fs::temp_directory_path() / ("gazebank_pub_" + std::to_string(::getpid()) + "_" + name))
             .string();
}

GazeResult AFrame(int64_t n) {
  GazeResult r;
  r.frame = n;
  r.timestamp_s = n / 30.0;
  r.faces.resize(1);
  r.faces[0].has_gaze = true;
  r.faces[0].gaze = {0.1, 0.0, -0.99};
  r.faces[0].eyes[0].has_gaze = r.faces[0].eyes[0].measured = true;
  r.faces[0].eyes[0].confidence = 0.8f;
  return r;
}

TEST(Publisher, ASubscriberReceivesFramesWithEveryField) {
  const std::string ep = IpcEndpoint("a");
  auto pub = GazePublisher::Bind(ep);
  ASSERT_TRUE(pub.ok()) << pub.message();
  auto sub = GazeSubscriber::Connect(ep);
  ASSERT_TRUE(sub.ok()) << sub.message();
  // ZeroMQ's subscriptions take a moment to reach the publisher: publish until one arrives.
  std::optional<nlohmann::json> got;
  for (int i = 0; i < 200 && !got; ++i) {
    (*pub)->Publish(AFrame(i));
    auto m = (*sub)->Receive(10);
    ASSERT_TRUE(m.ok()) << m.message();
    got = *m;
  }
  ASSERT_TRUE(got);
  EXPECT_EQ((*got)["format"], "gazebank-gaze");
  EXPECT_EQ((*got)["version"], kGazeMessageVersion);
  for (const char* key : {"frame", "timestamp_s", "timings_ms", "faces"})
    EXPECT_TRUE(got->contains(key)) << key;
  const auto& face = (*got)["faces"][0];
  for (const char* key :
       {"gaze", "gaze_angle_rad", "confidence", "head_pose", "eyes", "landmarks", "point_of_gaze"})
    EXPECT_TRUE(face.contains(key)) << key;
  EXPECT_EQ(face["eyes"].size(), 2u);
  EXPECT_EQ(face["eyes"][0]["measured"], true);
  // Later frames come in order.
  const int64_t first = (*got)["frame"];
  for (int i = 0; i < 5; ++i) (*pub)->Publish(AFrame(1000 + i));
  int64_t last = first;
  for (int i = 0; i < 5; ++i) {
    auto m = (*sub)->Receive(500);
    ASSERT_TRUE(m.ok() && *m);
    EXPECT_GT((**m)["frame"].get<int64_t>(), last);
    last = (**m)["frame"];
  }
}

TEST(Publisher, PublishingNeverWaitsForAbsentOrStalledSubscribers) {
  const std::string ep = IpcEndpoint("b");
  auto pub = GazePublisher::Bind(ep);
  ASSERT_TRUE(pub.ok());
  auto stalled = GazeSubscriber::Connect(ep, /*newest_only=*/true);  // connected, not reading
  ASSERT_TRUE(stalled.ok());
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 20000; ++i) (*pub)->Publish(AFrame(i));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ((*pub)->sent() + (*pub)->dropped(), 20000u);
  // Not a timing test: 20000 sends would take minutes if each waited for the reader; this only
  // fails when publishing blocks.
  EXPECT_LT(s, 60.0);
  // The stalled subscriber, reading at last, holds one message from late in the run, not a backlog
  // from its start (with ZMQ_CONFLATE its queue keeps only the newest to arrive; which one that
  // is depends on how far ZeroMQ's I/O thread had drained the pipe when the sends ended, so only
  // "late" is asserted: a backlog would begin at frame 0).
  auto first = (*stalled)->Receive(2000);
  ASSERT_TRUE(first.ok());
  ASSERT_TRUE(*first);
  EXPECT_GE((**first)["frame"].get<int64_t>(), 10000);
  // And a frame sent now reaches it.
  std::optional<int64_t> got;
  for (int i = 0; i < 300 && got != 20000; ++i) {
    (*pub)->Publish(AFrame(20000));
    auto r = (*stalled)->Receive(10);
    ASSERT_TRUE(r.ok());
    if (*r) got = (**r)["frame"].get<int64_t>();
  }
  EXPECT_EQ(got, 20000);
}

TEST(Publisher, BadOrBusyEndpointsAreClearErrors) {
  EXPECT_FALSE(GazePublisher::Bind("nonsense").ok());
  EXPECT_FALSE(GazePublisher::Bind("tcp://no-such-host-xyz:1").ok());
  const std::string ep = IpcEndpoint("c");
  auto a = GazePublisher::Bind("tcp://127.0.0.1:*");
  ASSERT_TRUE(a.ok()) << a.message();
  auto b = GazePublisher::Bind(ep);
  ASSERT_TRUE(b.ok());
  EXPECT_FALSE(GazeSubscriber::Connect("nonsense").ok());
}

}  // namespace
}  // namespace gazebank::tracker
