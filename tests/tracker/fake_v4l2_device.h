// SPDX-License-Identifier: MIT
// A V4L2 device in memory with the kernel's ioctl semantics for what the camera source uses
// (QUERYCAP, ENUM_FMT/FRAMESIZES/FRAMEINTERVALS, S_FMT adjusting to an offered mode, S_PARM,
// REQBUFS, QUERYBUF, mmap, QBUF/DQBUF with EAGAIN, STREAMON/OFF) and the faults a real camera
// produces that these machines cannot (no device, busy, a stall, ENODEV/EIO after an unplug).
// It replays given BGR frames as YUYV or MJPEG.
#pragma once

#include <linux/videodev2.h>
#include <sys/mman.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <string>
#include <vector>

#include "tracker/sources/v4l2_device.h"

namespace gazebank::tracker::testing {

struct FakeMode {
  uint32_t fourcc;
  int width, height;
  std::vector<int> fps;
};

struct FakeCameraConfig {
  std::vector<FakeMode> modes = {{V4L2_PIX_FMT_YUYV, 640, 480, {30, 15}},
                                 {V4L2_PIX_FMT_YUYV, 320, 240, {30}},
                                 {V4L2_PIX_FMT_MJPEG, 1280, 720, {30}},
                                 {V4L2_PIX_FMT_MJPEG, 640, 480, {30}}};
  std::vector<cv::Mat> frames;  // BGR; replayed in a loop, resized to the mode
  int open_errno = 0;           // e.g. ENOENT, EBUSY
  bool capture = true;
  int frames_per_poll = 1;  // > 1: frames pile up between reads (a slow consumer)
  int unplug_after = -1;    // frames delivered before the camera disappears
  int unplug_errno = ENODEV;
  bool replug = false;  // after an unplug, the next Open succeeds again
  bool stall = false;   // no frame ever arrives
};

class FakeV4l2Device final : public V4l2Device {
 public:
  explicit FakeV4l2Device(FakeCameraConfig config) : c_(std::move(config)) {}

  int Open(const std::string&) override {
    if (unplugged_ && !c_.replug) return Fail(ENOENT);
    if (c_.open_errno) return Fail(c_.open_errno);
    if (unplugged_) c_.unplug_after = -1;  // plugged back in: it stays now
    unplugged_ = false;
    open_ = true;
    return 0;
  }
  void Close() override {
    open_ = false;
    streaming_ = false;
    buffers_.clear();
    ready_.clear();
  }
  void* Mmap(size_t length, off_t offset) override {
    const size_t i = static_cast<size_t>(offset) / kStride;
    if (!open_ || i >= buffers_.size() || length > buffers_[i].data.size()) {
      errno = EINVAL;
      return MAP_FAILED;
    }
    return buffers_[i].data.data();
  }
  int Munmap(void*, size_t) override { return 0; }
  int Poll(int) override {
    if (!open_) return Fail(EBADF);
    if (unplugged_) return 1;  // POLLERR: DQBUF reports the error
    if (!streaming_ || c_.stall) return 0;
    for (int n = 0; n < c_.frames_per_poll; ++n) {
      if (c_.unplug_after >= 0 && delivered_ >= c_.unplug_after) {
        unplugged_ = true;
        return 1;
      }
      int free_index = -1;
      for (size_t i = 0; i < buffers_.size(); ++i)
        if (buffers_[i].queued) free_index = static_cast<int>(i), i = buffers_.size();
      if (free_index < 0) break;  // every buffer is filled or held by the reader
      Fill(free_index);
    }
    return ready_.empty() ? 0 : 1;
  }
  int Ioctl(unsigned long request, void* arg) override {
    if (!open_) return Fail(EBADF);
    switch (request) {
      case VIDIOC_QUERYCAP: {
        auto* cap = static_cast<v4l2_capability*>(arg);
        std::memset(cap, 0, sizeof *cap);
        std::strcpy(reinterpret_cast<char*>(cap->driver), "fake");
        std::strcpy(reinterpret_cast<char*>(cap->card), "Fake Camera");
        std::strcpy(reinterpret_cast<char*>(cap->bus_info), "test:0");
        cap->device_caps = (c_.capture ? V4L2_CAP_VIDEO_CAPTURE : 0) | V4L2_CAP_STREAMING;
        cap->capabilities = cap->device_caps | V4L2_CAP_DEVICE_CAPS;
        return 0;
      }
      case VIDIOC_ENUM_FMT: {
        auto* f = static_cast<v4l2_fmtdesc*>(arg);
        const auto formats = Formats();
        if (f->index >= formats.size()) return Fail(EINVAL);
        f->pixelformat = formats[f->index];
        return 0;
      }
      case VIDIOC_ENUM_FRAMESIZES: {
        auto* f = static_cast<v4l2_frmsizeenum*>(arg);
        uint32_t k = 0;
        for (const auto& m : c_.modes)
          if (m.fourcc == f->pixel_format && k++ == f->index) {
            f->type = V4L2_FRMSIZE_TYPE_DISCRETE;
            f->discrete = {static_cast<uint32_t>(m.width), static_cast<uint32_t>(m.height)};
            return 0;
          }
        return Fail(EINVAL);
      }
      case VIDIOC_ENUM_FRAMEINTERVALS: {
        auto* f = static_cast<v4l2_frmivalenum*>(arg);
        for (const auto& m : c_.modes)
          if (m.fourcc == f->pixel_format && m.width == static_cast<int>(f->width) &&
              m.height == static_cast<int>(f->height)) {
            if (f->index >= m.fps.size()) return Fail(EINVAL);
            f->type = V4L2_FRMIVAL_TYPE_DISCRETE;
            f->discrete = {1, static_cast<uint32_t>(m.fps[f->index])};
            return 0;
          }
        return Fail(EINVAL);
      }
      case VIDIOC_S_FMT: {
        if (streaming_) return Fail(EBUSY);
        auto* f = static_cast<v4l2_format*>(arg);
        // Like a driver: adjust to the nearest offered size of the asked format (any format
        // when that one is not offered).
        bool offered = false;
        for (const auto& m : c_.modes) offered |= m.fourcc == f->fmt.pix.pixelformat;
        const FakeMode* best = nullptr;
        long best_d = 0;
        for (const auto& m : c_.modes) {
          if (offered && m.fourcc != f->fmt.pix.pixelformat) continue;
          const long d = std::labs(static_cast<long>(m.width) * m.height -
                                   static_cast<long>(f->fmt.pix.width) * f->fmt.pix.height);
          if (!best || d < best_d) best = &m, best_d = d;
        }
        mode_ = *best;
        f->fmt.pix.pixelformat = mode_.fourcc;
        f->fmt.pix.width = mode_.width;
        f->fmt.pix.height = mode_.height;
        f->fmt.pix.bytesperline = mode_.fourcc == V4L2_PIX_FMT_YUYV ? 2 * mode_.width : 0;
        f->fmt.pix.sizeimage = 2 * mode_.width * mode_.height;
        return 0;
      }
      case VIDIOC_S_PARM: {
        auto* p = static_cast<v4l2_streamparm*>(arg);
        p->parm.capture.timeperframe = {1, static_cast<uint32_t>(mode_.fps.at(0))};
        return 0;
      }
      case VIDIOC_REQBUFS: {
        auto* r = static_cast<v4l2_requestbuffers*>(arg);
        if (r->memory != V4L2_MEMORY_MMAP || streaming_) return Fail(EINVAL);
        r->count = std::min<uint32_t>(r->count, 8);
        buffers_.assign(r->count, Buffer{});
        for (auto& b : buffers_) b.data.resize(2 * mode_.width * mode_.height);
        return 0;
      }
      case VIDIOC_QUERYBUF: {
        auto* b = static_cast<v4l2_buffer*>(arg);
        if (b->index >= buffers_.size()) return Fail(EINVAL);
        b->length = static_cast<uint32_t>(buffers_[b->index].data.size());
        b->m.offset = b->index * kStride;
        return 0;
      }
      case VIDIOC_QBUF: {
        auto* b = static_cast<v4l2_buffer*>(arg);
        if (unplugged_) return Fail(c_.unplug_errno);
        if (b->index >= buffers_.size() || buffers_[b->index].queued) return Fail(EINVAL);
        buffers_[b->index].queued = true;
        return 0;
      }
      case VIDIOC_DQBUF: {
        auto* b = static_cast<v4l2_buffer*>(arg);
        if (unplugged_) return Fail(c_.unplug_errno);
        if (!streaming_ || ready_.empty()) return Fail(EAGAIN);
        const int i = ready_.front();
        ready_.pop_front();
        b->index = i;
        b->bytesused = buffers_[i].bytesused;
        b->sequence = buffers_[i].sequence;
        b->timestamp.tv_sec = buffers_[i].sequence / 30;
        b->timestamp.tv_usec = (buffers_[i].sequence % 30) * 33333;
        return 0;
      }
      case VIDIOC_STREAMON:
        if (buffers_.empty()) return Fail(EINVAL);
        streaming_ = true;
        return 0;
      case VIDIOC_STREAMOFF:
        streaming_ = false;
        ready_.clear();
        for (auto& b : buffers_) b.queued = false;
        return 0;
      default:
        return Fail(ENOTTY);
    }
  }

  int delivered() const { return delivered_; }
  // The BGR frame the device sends as sequence number `n` (before YUYV/MJPEG coding).
  cv::Mat Source(int n) const {
    cv::Mat f;
    cv::resize(c_.frames[n % c_.frames.size()], f, {mode_.width, mode_.height});
    return f;
  }

 private:
  static constexpr off_t kStride = 1 << 24;
  struct Buffer {
    std::vector<uint8_t> data;
    bool queued = false;
    uint32_t bytesused = 0, sequence = 0;
  };
  static int Fail(int e) {
    errno = e;
    return -1;
  }
  std::vector<uint32_t> Formats() const {
    std::vector<uint32_t> out;
    for (const auto& m : c_.modes)
      if (std::find(out.begin(), out.end(), m.fourcc) == out.end()) out.push_back(m.fourcc);
    return out;
  }
  void Fill(int i) {
    Buffer& b = buffers_[i];
    const cv::Mat bgr = Source(delivered_);
    if (mode_.fourcc == V4L2_PIX_FMT_YUYV) {
      // BGR -> YUYV (4:2:2): OpenCV converts to YUV 4:4:4; average chroma over pixel pairs.
      cv::Mat yuv;
      cv::cvtColor(bgr, yuv, cv::COLOR_BGR2YUV);
      uint8_t* out = b.data.data();
      for (int y = 0; y < yuv.rows; ++y)
        for (int x = 0; x < yuv.cols; x += 2) {
          const cv::Vec3b p = yuv.at<cv::Vec3b>(y, x), q = yuv.at<cv::Vec3b>(y, x + 1);
          *out++ = p[0];
          *out++ = static_cast<uint8_t>((p[1] + q[1]) / 2);
          *out++ = q[0];
          *out++ = static_cast<uint8_t>((p[2] + q[2]) / 2);
        }
      b.bytesused = static_cast<uint32_t>(b.data.size());
    } else {
      std::vector<uchar> jpg;
      cv::imencode(".jpg", bgr, jpg, {cv::IMWRITE_JPEG_QUALITY, 90});
      std::memcpy(b.data.data(), jpg.data(), std::min(jpg.size(), b.data.size()));
      b.bytesused = static_cast<uint32_t>(jpg.size());
    }
    b.queued = false;
    b.sequence = static_cast<uint32_t>(delivered_++);
    ready_.push_back(i);
  }

  FakeCameraConfig c_;
  FakeMode mode_{V4L2_PIX_FMT_YUYV, 640, 480, {30}};
  std::vector<Buffer> buffers_;
  std::deque<int> ready_;
  bool open_ = false, streaming_ = false, unplugged_ = false;
  int delivered_ = 0;
};

}  // namespace gazebank::tracker::testing
