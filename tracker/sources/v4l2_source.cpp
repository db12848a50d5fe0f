// SPDX-License-Identifier: MIT
#include "tracker/sources/v4l2_source.h"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <thread>

#include <fmt/format.h>

namespace gazebank::tracker {

namespace {

class KernelDevice final : public V4l2Device {
 public:
  ~KernelDevice() override { Close(); }
  int Open(const std::string& path) override {
    fd_ = ::open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
    return fd_ < 0 ? -1 : 0;
  }
  int Ioctl(unsigned long request, void* arg) override {
    int r;
    do r = ::ioctl(fd_, request, arg);
    while (r < 0 && errno == EINTR);
    return r;
  }
  void* Mmap(size_t length, off_t offset) override {
    return ::mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, offset);
  }
  int Munmap(void* address, size_t length) override { return ::munmap(address, length); }
  int Poll(int timeout_ms) override {
    pollfd p{fd_, POLLIN, 0};
    int r;
    do r = ::poll(&p, 1, timeout_ms);
    while (r < 0 && errno == EINTR);
    return r;
  }
  void Close() override {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
};

std::string FourCc(uint32_t f) {
  std::string s(4, ' ');
  for (int i = 0; i < 4; ++i) s[i] = static_cast<char>((f >> (8 * i)) & 0xFF);
  return s;
}

std::string ErrnoText(int e) { return std::strerror(e); }

}  // namespace

std::unique_ptr<V4l2Device> MakeKernelV4l2Device() { return std::make_unique<KernelDevice>(); }

Status V4l2Options::Check() const {
  if (size.width <= 0 || size.height <= 0) return Status::Error("camera size must be positive");
  if (!(fps > 0)) return Status::Error("camera fps must be positive");
  if (format != "auto" && format != "yuyv" && format != "mjpeg")
    return Status::Error("camera format must be auto, yuyv or mjpeg");
  if (buffers < 2 || buffers > 32) return Status::Error("camera buffers must be in 2..32");
  if (timeout_ms < 1) return Status::Error("camera timeout must be positive");
  return Status::Ok();
}

namespace {

Status OpenError(const std::string& path, int e) {
  switch (e) {
    case ENOENT:
      return Status::Error(
          fmt::format("{}: no such camera (is it plugged in? `gazebank devices` "
                      "lists cameras)",
                      path));
    case EBUSY:
      return Status::Error(fmt::format("{}: the camera is busy (another program uses it)", path));
    case EACCES:
      return Status::Error(
          fmt::format("{}: permission denied (add yourself to the 'video' group)", path));
    default:
      return Status::Error(fmt::format("{}: cannot open: {}", path, ErrnoText(e)));
  }
}

StatusOr<V4l2Info> Query(V4l2Device& d, const std::string& path) {
  V4l2Info info;
  info.path = path;
  v4l2_capability cap{};
  if (d.Ioctl(VIDIOC_QUERYCAP, &cap) < 0)
    return Status::Error(fmt::format("{}: not a V4L2 device ({})", path, ErrnoText(errno)));
  info.card = reinterpret_cast<const char*>(cap.card);
  info.driver = reinterpret_cast<const char*>(cap.driver);
  info.bus = reinterpret_cast<const char*>(cap.bus_info);
  const uint32_t caps =
      (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
  info.capture = caps & V4L2_CAP_VIDEO_CAPTURE;
  info.streaming = caps & V4L2_CAP_STREAMING;
  for (uint32_t i = 0;; ++i) {
    v4l2_fmtdesc fd{};
    fd.index = i;
    fd.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (d.Ioctl(VIDIOC_ENUM_FMT, &fd) < 0) break;
    for (uint32_t j = 0;; ++j) {
      v4l2_frmsizeenum fs{};
      fs.index = j;
      fs.pixel_format = fd.pixelformat;
      if (d.Ioctl(VIDIOC_ENUM_FRAMESIZES, &fs) < 0 || fs.type != V4L2_FRMSIZE_TYPE_DISCRETE) break;
      V4l2Mode m;
      m.format = FourCc(fd.pixelformat);
      m.size = {static_cast<int>(fs.discrete.width), static_cast<int>(fs.discrete.height)};
      for (uint32_t k = 0;; ++k) {
        v4l2_frmivalenum fi{};
        fi.index = k;
        fi.pixel_format = fd.pixelformat;
        fi.width = fs.discrete.width;
        fi.height = fs.discrete.height;
        if (d.Ioctl(VIDIOC_ENUM_FRAMEINTERVALS, &fi) < 0 || fi.type != V4L2_FRMIVAL_TYPE_DISCRETE)
          break;
        if (fi.discrete.numerator > 0)
          m.fps.push_back(static_cast<double>(fi.discrete.denominator) / fi.discrete.numerator);
      }
      info.modes.push_back(m);
    }
  }
  return info;
}

class V4l2Source final : public FrameSource {
 public:
  V4l2Source(std::unique_ptr<V4l2Device> d, std::string path, V4l2Options o)
      : device_(std::move(d)), path_(std::move(path)), options_(std::move(o)) {}
  ~V4l2Source() override { Stop(); }

  Status Start() {
    if (device_->Open(path_) < 0) return OpenError(path_, errno);
    GB_ASSIGN_OR_RETURN(auto info, Query(*device_, path_));
    if (!info.capture || !info.streaming)
      return Status::Error(
          fmt::format("{} ({}) is not a streaming capture device", path_, info.card));
    // The nearest offered size among the formats we decode.
    const V4l2Mode* best = nullptr;
    double best_cost = 1e300;
    for (const V4l2Mode& m : info.modes) {
      const bool yuyv = m.format == "YUYV", mjpg = m.format == "MJPG";
      if (!yuyv && !mjpg) continue;
      if (options_.format == "yuyv" && !yuyv) continue;
      if (options_.format == "mjpeg" && !mjpg) continue;
      double cost = std::abs(std::log(static_cast<double>(m.size.area()) / options_.size.area()));
      if (options_.format == "auto" && mjpg) cost += 1e-3;  // YUYV when equal: no decoding
      if (cost < best_cost) best_cost = cost, best = &m;
    }
    if (!best)
      return Status::Error(
          fmt::format("{} ({}) offers no {} mode", path_, info.card,
                      options_.format == "auto" ? std::string("YUYV or MJPEG") : options_.format));
    mode_ = *best;
    description_ = fmt::format("camera {} ({}), {} {}x{}", path_, info.card, mode_.format,
                               mode_.size.width, mode_.size.height);
    v4l2_format fmt{};
    fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    fmt.fmt.pix.width = mode_.size.width;
    fmt.fmt.pix.height = mode_.size.height;
    fmt.fmt.pix.pixelformat = mode_.format == "YUYV" ? V4L2_PIX_FMT_YUYV : V4L2_PIX_FMT_MJPEG;
    fmt.fmt.pix.field = V4L2_FIELD_ANY;
    if (device_->Ioctl(VIDIOC_S_FMT, &fmt) < 0)
      return Status::Error(fmt::format("{}: cannot set {} {}x{}: {}", path_, mode_.format,
                                       mode_.size.width, mode_.size.height, ErrnoText(errno)));
    pixelformat_ = fmt.fmt.pix.pixelformat;
    size_ = {static_cast<int>(fmt.fmt.pix.width), static_cast<int>(fmt.fmt.pix.height)};
    bytesperline_ = fmt.fmt.pix.bytesperline ? fmt.fmt.pix.bytesperline : 2 * size_.width;
    v4l2_streamparm parm{};
    parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    parm.parm.capture.timeperframe = {1, static_cast<uint32_t>(std::lround(options_.fps))};
    if (device_->Ioctl(VIDIOC_S_PARM, &parm) == 0 && parm.parm.capture.timeperframe.numerator)
      fps_ = static_cast<double>(parm.parm.capture.timeperframe.denominator) /
             parm.parm.capture.timeperframe.numerator;
    v4l2_requestbuffers req{};
    req.count = options_.buffers;
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    if (device_->Ioctl(VIDIOC_REQBUFS, &req) < 0 || req.count < 2)
      return Status::Error(fmt::format("{}: cannot get streaming buffers: {}", path_,
                                       req.count < 2 ? "too few" : ErrnoText(errno)));
    for (uint32_t i = 0; i < req.count; ++i) {
      v4l2_buffer b{};
      b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      b.memory = V4L2_MEMORY_MMAP;
      b.index = i;
      if (device_->Ioctl(VIDIOC_QUERYBUF, &b) < 0)
        return Status::Error(fmt::format("{}: QUERYBUF: {}", path_, ErrnoText(errno)));
      void* p = device_->Mmap(b.length, b.m.offset);
      if (p == MAP_FAILED)
        return Status::Error(
            fmt::format("{}: cannot map buffer {}: {}", path_, i, ErrnoText(errno)));
      buffers_.push_back({p, b.length});
      if (device_->Ioctl(VIDIOC_QBUF, &b) < 0)
        return Status::Error(fmt::format("{}: QBUF: {}", path_, ErrnoText(errno)));
    }
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (device_->Ioctl(VIDIOC_STREAMON, &type) < 0)
      return Status::Error(fmt::format("{}: cannot start streaming: {}", path_, ErrnoText(errno)));
    streaming_ = true;
    return Status::Ok();
  }

  void Stop() {
    if (streaming_) {
      v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      device_->Ioctl(VIDIOC_STREAMOFF, &type);
      streaming_ = false;
    }
    for (const auto& b : buffers_) device_->Munmap(b.first, b.second);
    buffers_.clear();
    device_->Close();
  }

  StatusOr<bool> Next(Frame* frame) override {
    if (finished_) return false;
    for (;;) {
      auto got = Grab(frame);
      if (got.ok()) return got;
      if (!unplugged_ || reconnects_ >= options_.reconnect_attempts) {
        finished_ = true;
        return got.status();
      }
      // Unplugged: reopen after a pause.
      ++reconnects_;
      Stop();
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      unplugged_ = false;
      if (Status st = Start(); !st.ok() && reconnects_ >= options_.reconnect_attempts) {
        finished_ = true;
        return st;
      }
    }
  }

  std::string Describe() const override { return description_; }
  double nominal_fps() const override { return fps_; }

 private:
  // Dequeues the newest filled buffer (handing older ones back), converts it, requeues it.
  StatusOr<bool> Grab(Frame* frame) {
    const int ready = device_->Poll(options_.timeout_ms);
    if (ready == 0)
      return Status::Error(fmt::format("{}: no frame within {} ms", path_, options_.timeout_ms));
    if (ready < 0) return Unplugged(errno);
    v4l2_buffer latest{};
    bool have = false;
    for (;;) {
      v4l2_buffer b{};
      b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      b.memory = V4L2_MEMORY_MMAP;
      if (device_->Ioctl(VIDIOC_DQBUF, &b) < 0) {
        if (errno == EAGAIN) break;
        return Unplugged(errno);
      }
      if (have) {  // a newer frame is here: give the stale one back unread
        ++dropped_;
        if (device_->Ioctl(VIDIOC_QBUF, &latest) < 0) return Unplugged(errno);
      }
      latest = b;
      have = true;
    }
    if (!have) return Grab(frame);  // poll woke without a buffer: wait again
    const auto& mem = buffers_.at(latest.index);
    cv::Mat bgr;
    if (pixelformat_ == V4L2_PIX_FMT_YUYV) {
      const cv::Mat yuyv(size_, CV_8UC2, mem.first, bytesperline_);
      cv::cvtColor(yuyv, bgr, cv::COLOR_YUV2BGR_YUYV);
    } else {
      const cv::Mat jpeg(1, static_cast<int>(latest.bytesused), CV_8UC1, mem.first);
      bgr = cv::imdecode(jpeg, cv::IMREAD_COLOR);
    }
    if (device_->Ioctl(VIDIOC_QBUF, &latest) < 0) return Unplugged(errno);
    if (bgr.empty()) {
      ++corrupt_;
      return Grab(frame);  // a damaged MJPEG frame is skipped, not fatal
    }
    frame->bgr = bgr;
    frame->timestamp_s = latest.timestamp.tv_sec + latest.timestamp.tv_usec * 1e-6;
    frame->index = next_index_++;
    frame->intrinsics.reset();
    return true;
  }

  Status Unplugged(int e) {
    if (e == ENODEV || e == EIO || e == ENXIO) {
      unplugged_ = true;
      return Status::Error(fmt::format("{}: the camera was unplugged ({}) after {} frames", path_,
                                       ErrnoText(e), next_index_));
    }
    return Status::Error(fmt::format("{}: capture failed: {}", path_, ErrnoText(e)));
  }

 public:
  int64_t dropped() const { return dropped_; }

 private:
  std::unique_ptr<V4l2Device> device_;
  std::string path_;
  V4l2Options options_;
  V4l2Mode mode_;
  std::string description_;
  uint32_t pixelformat_ = 0;
  cv::Size size_;
  size_t bytesperline_ = 0;
  double fps_ = 0;
  std::vector<std::pair<void*, size_t>> buffers_;
  bool streaming_ = false, finished_ = false, unplugged_ = false;
  int reconnects_ = 0;
  int64_t next_index_ = 0, dropped_ = 0, corrupt_ = 0;
};

}  // namespace

StatusOr<V4l2Info> QueryV4l2Device(V4l2Device& device, const std::string& path) {
  if (device.Open(path) < 0) return OpenError(path, errno);
  auto info = Query(device, path);
  device.Close();
  return info;
}

StatusOr<std::unique_ptr<FrameSource>> OpenV4l2Camera(std::unique_ptr<V4l2Device> device,
                                                      const std::string& path,
                                                      const V4l2Options& options) {
  GB_RETURN_IF_ERROR(options.Check());
  auto source = std::make_unique<V4l2Source>(std::move(device), path, options);
  GB_RETURN_IF_ERROR(source->Start());
  return std::unique_ptr<FrameSource>(std::move(source));
}

StatusOr<std::unique_ptr<FrameSource>> OpenV4l2Camera(const std::string& path,
                                                      const V4l2Options& options) {
  return OpenV4l2Camera(MakeKernelV4l2Device(), path, options);
}

std::vector<std::string> ListVideoDevices(const std::filesystem::path& dir) {
  std::vector<std::pair<long, std::string>> found;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("video", 0) != 0) continue;
    const std::string digits = name.substr(5);
    if (digits.empty() || !std::all_of(digits.begin(), digits.end(), ::isdigit)) continue;
    found.emplace_back(std::stol(digits), e.path().string());
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> paths;
  for (auto& f : found) paths.push_back(std::move(f.second));
  return paths;
}

StatusOr<std::string> FindFirstCamera(const std::vector<std::string>& paths,
                                      const std::function<std::unique_ptr<V4l2Device>()>& make) {
  if (paths.empty())
    return Status::Error(
        "no camera: there is no /dev/video* device. Plug one in (`gazebank devices` lists them), "
        "or pass --input with a video file, a folder of images or a /dev/videoN path");
  std::string why;
  for (const std::string& p : paths) {
    auto device = make();
    auto info = QueryV4l2Device(*device, p);
    if (!info.ok()) {
      why += fmt::format("\n  {}: {}", p, info.message());
      continue;
    }
    const bool usable_mode = std::any_of(info->modes.begin(), info->modes.end(), [](const auto& m) {
      return m.format == "YUYV" || m.format == "MJPG";
    });
    if (info->capture && info->streaming && usable_mode) return p;
    why += fmt::format("\n  {}: {} ({})", p, info->card,
                       !info->capture     ? "not a capture device"
                       : !info->streaming ? "no streaming I/O"
                                          : "no YUYV or MJPEG mode");
  }
  return Status::Error(
      "no usable camera among the video devices:" + why +
      "\nPass --input with a video file, a folder of images or a /dev/videoN path");
}

}  // namespace gazebank::tracker
