// SPDX-License-Identifier: MIT
#include "tracker/sources/frame_source.h"

#include "core/image_io.h"
#include "core/log.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "tracker/sources/dataset.h"
#include "tracker/sources/v4l2_source.h"

namespace gazebank::tracker {
namespace fs = std::filesystem;

namespace {

class VideoFileSource final : public FrameSource {
 public:
  VideoFileSource(fs::path path, cv::VideoCapture cap)
      : path_(std::move(path)), cap_(std::move(cap)) {
    fps_ = cap_.get(cv::CAP_PROP_FPS);
    const double n = cap_.get(cv::CAP_PROP_FRAME_COUNT);
    if (n > 0 && std::isfinite(n)) count_ = static_cast<int64_t>(n);
  }
  StatusOr<bool> Next(Frame* frame) override {
    if (done_) return false;
    cv::Mat img;
    if (!cap_.read(img) || img.empty()) {
      done_ = true;
      if (count_ && next_ < *count_ - 1)  // FFmpeg's count can be one high; allow that
        damage_ = fmt::format(
            "{}: the stream ended at frame {} of the {} its header promises "
            "(truncated or damaged)",
            path_.string(), next_, *count_);
      return false;
    }
    frame->bgr = img.channels() == 3 ? img : cv::Mat();
    if (frame->bgr.empty()) return Status::Error(path_.string() + ": frame is not 8-bit colour");
    const double ms = cap_.get(cv::CAP_PROP_POS_MSEC);
    // Presentation time when the backend gives one; else the frame number over the rate.
    frame->timestamp_s = (ms > 0 || next_ == 0) ? ms / 1000.0 : next_ / (fps_ > 0 ? fps_ : 30.0);
    frame->index = next_++;
    frame->intrinsics.reset();
    return true;
  }
  std::string Describe() const override {
    return fmt::format("video {} ({} frames, {:.2f} fps)", path_.string(),
                       count_ ? std::to_string(*count_) : std::string("?"), fps_);
  }
  std::optional<int64_t> frame_count() const override { return count_; }
  double nominal_fps() const override { return fps_; }
  std::optional<std::string> damage() const override { return damage_; }

 private:
  fs::path path_;
  cv::VideoCapture cap_;
  double fps_ = 0;
  std::optional<int64_t> count_;
  int64_t next_ = 0;
  bool done_ = false;
  std::optional<std::string> damage_;
};

// Wraps a source: a thread reads it continuously (paced by timestamps unless the source paces
// itself) and Next() returns the newest frame not yet delivered.
class LiveSource final : public FrameSource {
 public:
  LiveSource(std::unique_ptr<FrameSource> inner, bool pace) : inner_(std::move(inner)) {
    reader_ = std::thread([this, pace] { Read(pace); });
  }
  ~LiveSource() override {
    {
      std::lock_guard<std::mutex> l(m_);
      stop_ = true;
    }
    cv_.notify_all();
    reader_.join();
  }
  StatusOr<bool> Next(Frame* frame) override {
    std::unique_lock<std::mutex> l(m_);
    cv_.wait(l, [&] { return fresh_ || ended_; });
    if (fresh_) {
      *frame = latest_;
      fresh_ = false;
      return true;
    }
    if (!error_.ok()) {
      Status e = error_;
      error_ = Status::Ok();
      return e;
    }
    return false;
  }
  std::string Describe() const override { return "live " + inner_->Describe(); }
  double nominal_fps() const override { return inner_->nominal_fps(); }
  std::optional<std::string> damage() const override { return inner_->damage(); }
  int64_t dropped() const override {
    std::lock_guard<std::mutex> l(m_);
    return dropped_;
  }

 private:
  void Read(bool pace) {
    const auto start = std::chrono::steady_clock::now();
    std::optional<double> first_ts;
    for (;;) {
      Frame f;
      auto more = inner_->Next(&f);
      if (pace && more.ok() && *more) {
        if (!first_ts) first_ts = f.timestamp_s;
        std::this_thread::sleep_until(
            start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                        std::chrono::duration<double>(f.timestamp_s - *first_ts)));
      }
      std::lock_guard<std::mutex> l(m_);
      if (stop_) return;
      if (!more.ok() || !*more) {
        if (!more.ok()) error_ = more.status();
        ended_ = true;
        cv_.notify_all();
        return;
      }
      if (fresh_) ++dropped_;  // the consumer never saw the previous one
      latest_ = std::move(f);
      fresh_ = true;
      cv_.notify_all();
    }
  }

  std::unique_ptr<FrameSource> inner_;
  std::thread reader_;
  mutable std::mutex m_;
  std::condition_variable cv_;
  Frame latest_;
  bool fresh_ = false, ended_ = false, stop_ = false;
  int64_t dropped_ = 0;
  Status error_;
};

class ImageFolderSource final : public FrameSource {
 public:
  ImageFolderSource(fs::path dir, std::vector<fs::path> files)
      : dir_(std::move(dir)), files_(std::move(files)) {}
  StatusOr<bool> Next(Frame* frame) override {
    // An unreadable or truncated image is reported and skipped (the rest of the folder is still
    // processed); damage() then says how many were, so the run ends "incomplete" (exit 3).
    cv::Mat img;
    while (img.empty()) {
      if (next_ >= files_.size()) return false;
      auto read = ReadImageFile(files_[next_], cv::IMREAD_COLOR);
      if (read.ok()) {
        img = std::move(read).value();
        break;
      }
      GB_LOG_WARN("skipping {}", read.message());
      if (skipped_.empty()) first_skipped_ = read.message();
      skipped_.push_back(files_[next_]);
      ++next_;
    }
    frame->bgr = img;
    frame->index = static_cast<int64_t>(next_);
    frame->timestamp_s = next_ / 30.0;
    frame->intrinsics.reset();
    ++next_;
    return true;
  }
  std::string Describe() const override {
    return fmt::format("image folder {} ({} images)", dir_.string(), files_.size());
  }
  std::optional<int64_t> frame_count() const override {
    return static_cast<int64_t>(files_.size());
  }
  double nominal_fps() const override { return 30; }
  std::optional<std::string> damage() const override {
    if (skipped_.empty()) return std::nullopt;
    return fmt::format("{} of the {} images could not be read and were skipped (the first: {})",
                       skipped_.size(), files_.size(), first_skipped_);
  }

 private:
  fs::path dir_;
  std::vector<fs::path> files_;
  size_t next_ = 0;
  std::vector<fs::path> skipped_;
  std::string first_skipped_;
};

}  // namespace

StatusOr<std::unique_ptr<FrameSource>> OpenVideoFile(const fs::path& path,
                                                     const SourceOptions& options) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return Status::Error(fmt::format("{}: no such file", path.string()));
  const bool fifo = fs::is_fifo(path, ec);
  cv::VideoCapture cap;
  if (fifo) {
    // A live stream: probe as little as possible, or the first frame waits for seconds of input.
    // OpenCV reads these FFmpeg options from the environment when it opens a capture; they are
    // set for this open only, so later opens of ordinary files probe as usual.
    constexpr const char* kVar = "OPENCV_FFMPEG_CAPTURE_OPTIONS";
    const char* before = std::getenv(kVar);
    const std::optional<std::string> saved =
        before ? std::optional<std::string>(before) : std::nullopt;
    ::setenv(kVar, "probesize;32|analyzeduration;0|fflags;nobuffer", 1);
    cap.open(path.string(), cv::CAP_FFMPEG);
    if (saved)
      ::setenv(kVar, saved->c_str(), 1);
    else
      ::unsetenv(kVar);
  } else {
    cap.open(path.string(), cv::CAP_FFMPEG);
  }
  if (!cap.isOpened())
    return Status::Error(
        fmt::format("{}: cannot open as a video (not a video, corrupt, or a codec FFmpeg lacks)",
                    path.string()));
  std::unique_ptr<FrameSource> source(new VideoFileSource(path, std::move(cap)));
  if (!options.live) return source;
  // A FIFO's writer sets the pace; a file is paced by its timestamps.
  return std::unique_ptr<FrameSource>(new LiveSource(std::move(source), /*pace=*/!fifo));
}

StatusOr<std::unique_ptr<FrameSource>> OpenImageFolder(const fs::path& dir) {
  GB_ASSIGN_OR_RETURN(auto files, ListImages(dir));
  if (files.empty())
    return Status::Error(fmt::format("{}: no .jpg or .png images in it", dir.string()));
  return std::unique_ptr<FrameSource>(new ImageFolderSource(dir, std::move(files)));
}

StatusOr<std::unique_ptr<FrameSource>> OpenSource(const std::string& spec,
                                                  const SourceOptions& options) {
  if (spec.rfind("/dev/video", 0) == 0) {
    V4l2Options v;
    v.size = options.camera_size;
    v.fps = options.camera_fps;
    v.reconnect_attempts = options.reconnect_attempts;
    return OpenV4l2Camera(spec, v);
  }
  std::error_code ec;
  if (fs::is_directory(spec, ec)) return OpenImageFolder(spec);
  return OpenVideoFile(spec, options);
}

}  // namespace gazebank::tracker
