// SPDX-License-Identifier: MIT
// Where frames come from: a video file or an image folder (OpenCV, FFmpeg backend) or a V4L2
// camera (tracker/sources/v4l2_source.h), behind one interface.
#pragma once

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "core/geometry.h"
#include "core/status.h"

namespace gazebank::tracker {

struct Frame {
  cv::Mat bgr;             // 8-bit BGR
  double timestamp_s = 0;  // presentation time (files) or capture time (cameras)
  int64_t index = 0;       // 0-based frame number in the stream
  std::optional<CameraIntrinsics> intrinsics;  // when the source knows them
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The next frame: true with *frame filled, false at the end of the stream, or an error (a
  // camera unplugged, a read failure) after which the source is finished.
  virtual StatusOr<bool> Next(Frame* frame) = 0;
  virtual std::string Describe() const = 0;
  // Frames the stream says it holds (files); empty for live sources.
  virtual std::optional<int64_t> frame_count() const { return std::nullopt; }
  virtual double nominal_fps() const { return 0; }
  // Set when a file ended before the frame count its header promised (damage or truncation).
  virtual std::optional<std::string> damage() const { return std::nullopt; }
  virtual int64_t dropped() const { return 0; }  // frames skipped to stay live
};

struct SourceOptions {
  cv::Size camera_size{640, 480};  // requested camera mode (nearest offered is used)
  double camera_fps = 30;
  int reconnect_attempts = 0;  // cameras: reopen after an unplug this many times
  // Files and FIFOs: deliver frames as a live source would. A reader thread decodes at the
  // stream's pace (a FIFO's writer sets it; a plain file is paced by its timestamps) and keeps
  // only the newest frame, so a slow consumer gets the latest frame instead of a growing backlog;
  // Frame::index then skips the dropped frames. For FIFOs the FFmpeg probe is kept minimal so the
  // first frame arrives without reading ahead.
  bool live = false;
};

// A video file through OpenCV's FFmpeg backend. Timestamps are the stream's presentation times.
StatusOr<std::unique_ptr<FrameSource>> OpenVideoFile(const std::filesystem::path& path,
                                                     const SourceOptions& options = {});
// The .jpg/.jpeg/.png files of a folder in name order (numbers numerically), one frame each,
// timestamps index / 30 s.
StatusOr<std::unique_ptr<FrameSource>> OpenImageFolder(const std::filesystem::path& dir);
// "/dev/videoN" (V4L2), a folder, or a video file (or a FIFO, for live streams).
StatusOr<std::unique_ptr<FrameSource>> OpenSource(const std::string& spec,
                                                  const SourceOptions& options = {});

}  // namespace gazebank::tracker
