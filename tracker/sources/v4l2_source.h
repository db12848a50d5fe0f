// SPDX-License-Identifier: MIT
// A V4L2 camera as a FrameSource: query capabilities, pick the offered mode (YUYV or MJPEG)
// nearest the requested size and rate, stream through mmap'ed buffers, poll with a timeout,
// convert YUYV or decode MJPEG to BGR. Live: when several frames are waiting, the newest is
// delivered and the older ones are handed back unread, so latency stays at one frame.
//
// Failures say what happened: no such device, busy, not a capture device, no YUYV/MJPEG mode, a
// timeout, and a camera unplugged mid-stream (ENODEV, EIO), which ends the stream cleanly (or,
// with `reconnect_attempts`, reopens it).
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tracker/sources/frame_source.h"
#include "tracker/sources/v4l2_device.h"

namespace gazebank::tracker {

struct V4l2Options {
  cv::Size size{640, 480};
  double fps = 30;
  std::string format = "auto";  // auto (YUYV when it offers the size, else MJPEG), yuyv, mjpeg
  int buffers = 4;
  int timeout_ms = 2000;       // no frame for this long is an error
  int reconnect_attempts = 0;  // after an unplug: reopen this many times, 500 ms apart
  Status Check() const;        // OK, or what is wrong
};

struct V4l2Mode {
  std::string format;  // "YUYV" or "MJPG" (others are listed but not used)
  cv::Size size;
  std::vector<double> fps;
};

struct V4l2Info {
  std::string path, card, driver, bus;
  bool capture = false, streaming = false;
  std::vector<V4l2Mode> modes;
};

// Capabilities and modes of one device.
StatusOr<V4l2Info> QueryV4l2Device(V4l2Device& device, const std::string& path);

StatusOr<std::unique_ptr<FrameSource>> OpenV4l2Camera(std::unique_ptr<V4l2Device> device,
                                                      const std::string& path,
                                                      const V4l2Options& options);
// The kernel device at `path`.
StatusOr<std::unique_ptr<FrameSource>> OpenV4l2Camera(const std::string& path,
                                                      const V4l2Options& options);

// The /dev/videoN entries of `dir`, in numeric order (video2 before video10).
std::vector<std::string> ListVideoDevices(const std::filesystem::path& dir = "/dev");

// The first of `paths` that is a streaming capture device with a YUYV or MJPEG mode (what
// `track` and `live` open when no --input is given; a webcam's metadata node, which is not a
// capture device, is passed over). An error says why each was passed over, or that there is none,
// and what to pass instead. `make` gives a device for each query (the kernel's, or a fake).
StatusOr<std::string> FindFirstCamera(
    const std::vector<std::string>& paths,
    const std::function<std::unique_ptr<V4l2Device>()>& make = MakeKernelV4l2Device);

}  // namespace gazebank::tracker
