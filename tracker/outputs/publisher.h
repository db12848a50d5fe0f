// SPDX-License-Identifier: MIT
// Gaze streamed to other programs: one message per frame on a ZeroMQ PUB socket (`--publish
// ENDPOINT` on `track` and `live`). Each message is one frame: the topic "gaze", a space, then a
// JSON object: {"format": "gazebank-gaze", "version": 1} and the frame as the JSONL output writes
// it (tracker/outputs/track_outputs.h: frame, timestamp_s, timings_ms, faces with gaze, per-eye
// gaze, confidence, head pose, landmarks and, with --screen or --profile, the point of gaze).
// Subscribers filter on the prefix "gaze".
//
// The tracker never waits for a subscriber: sends never block; a subscriber that falls more than
// kSendHighWaterMark messages (about a second of frames) behind misses the frames beyond that
// (ZeroMQ's PUB socket drops them for that subscriber alone), and closing waits at most kLingerMs
// for what is queued. A reader that wants the current gaze rather than every frame keeps only
// the newest message on its side (GazeSubscriber's newest_only, ZMQ_CONFLATE).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/status.h"
#include "tracker/gaze/pipeline.h"

namespace gazebank::tracker {

inline constexpr int kGazeMessageVersion = 1;
inline constexpr int kLingerMs = 200;
inline constexpr int kSendHighWaterMark = 30;
inline constexpr char kGazeTopic[] = "gaze";

// The message body of a frame.
nlohmann::json GazeMessage(const GazeResult& result);

class GazePublisher {
 public:
  ~GazePublisher();
  // Binds a PUB socket to `endpoint` (tcp://HOST:PORT, ipc://PATH, ...); an error says why
  // (a bad endpoint, a port in use).
  static StatusOr<std::unique_ptr<GazePublisher>> Bind(const std::string& endpoint);
  void Publish(const GazeResult& result);
  uint64_t sent() const { return sent_; }
  uint64_t dropped() const { return dropped_; }
  const std::string& endpoint() const { return endpoint_; }

 private:
  struct Impl;
  explicit GazePublisher(std::unique_ptr<Impl> impl, std::string endpoint);
  std::unique_ptr<Impl> impl_;
  std::string endpoint_;
  uint64_t sent_ = 0, dropped_ = 0;
};

// The other end, for `gazebank subscribe` and tests: a SUB socket on the "gaze" topic.
class GazeSubscriber {
 public:
  ~GazeSubscriber();
  // `newest_only`: keep just the newest unread message (ZMQ_CONFLATE), for a reader that wants
  // the current gaze rather than every frame; else every message is queued (up to ZeroMQ's
  // receive high-water mark, 1000).
  static StatusOr<std::unique_ptr<GazeSubscriber>> Connect(const std::string& endpoint,
                                                           bool newest_only = false);
  // The next message's JSON body, or none when `timeout_ms` passes first; an error for a message
  // that is not a gaze message.
  StatusOr<std::optional<nlohmann::json>> Receive(int timeout_ms);

 private:
  struct Impl;
  explicit GazeSubscriber(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace gazebank::tracker
