// SPDX-License-Identifier: MIT
#include "tracker/landmarks.h"

#include <dlib/image_processing.h>
#include <dlib/image_processing/frontal_face_detector.h>
#include <dlib/opencv/cv_image.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include <fmt/format.h>

namespace gazebank::tracker {

Status LandmarkOptions::Check() const {
  if (detect_short_side < 80) return Status::Error("detect_short_side must be >= 80");
  if (redetect_every < 1) return Status::Error("redetect_every must be >= 1");
  if (max_faces < 1) return Status::Error("max_faces must be >= 1");
  return Status::Ok();
}

double EyeAspectRatio(const std::array<cv::Point2f, 68>& p, int f) {
  const auto d = [](cv::Point2f a, cv::Point2f b) { return std::hypot(a.x - b.x, a.y - b.y); };
  const double w = d(p[f], p[f + 3]);
  if (!(w > 1e-6)) return 0;
  return (d(p[f + 1], p[f + 5]) + d(p[f + 2], p[f + 4])) / (2.0 * w);
}

namespace {
using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}
cv::Rect2f Bounds(const std::array<cv::Point2f, 68>& p) {
  float x0 = p[0].x, y0 = p[0].y, x1 = x0, y1 = y0;
  for (const auto& q : p)
    x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x), y1 = std::max(y1, q.y);
  return {x0, y0, x1 - x0, y1 - y0};
}
float Iou(const cv::Rect2f& a, const cv::Rect2f& b) {
  const float i = (a & b).area();
  const float u = a.area() + b.area() - i;
  return u > 0 ? i / u : 0;
}
}  // namespace

struct LandmarkTracker::Impl {
  LandmarkOptions options;
  dlib::frontal_face_detector detector = dlib::get_frontal_face_detector();
  dlib::shape_predictor predictor;
  struct Track {
    FaceLandmarks face;
    // The detector box relative to the landmarks' bounds (x, y, w, h in units of the bounds),
    // kept from the last detection so tracked boxes resemble what the predictor was trained on.
    cv::Vec4f box_in_bounds{0, 0, 1, 1};
  };
  std::vector<Track> tracks;
  int64_t frames = 0;
  int next_id = 1;

  std::array<cv::Point2f, 68> Fit(const dlib::cv_image<unsigned char>& img, const cv::Rect2f& b) {
    const dlib::rectangle r(std::lround(b.x), std::lround(b.y), std::lround(b.x + b.width),
                            std::lround(b.y + b.height));
    const dlib::full_object_detection s = predictor(img, r);
    std::array<cv::Point2f, 68> p{};
    for (unsigned i = 0; i < 68 && i < s.num_parts(); ++i)
      p[i] = {static_cast<float>(s.part(i).x()), static_cast<float>(s.part(i).y())};
    return p;
  }
};

LandmarkTracker::LandmarkTracker(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LandmarkTracker::~LandmarkTracker() = default;

StatusOr<std::unique_ptr<LandmarkTracker>> LandmarkTracker::Create(const LandmarkOptions& o) {
  GB_RETURN_IF_ERROR(o.Check().WithContext("landmarks"));
  std::error_code ec;
  if (!std::filesystem::exists(o.model_path, ec))
    return Status::Error(fmt::format(
        "landmark model {} not found: install Debian's libdlib-data (scripts/setup does) or pass "
        "--landmarks FILE",
        o.model_path));
  auto impl = std::make_unique<Impl>();
  impl->options = o;
  try {
    dlib::deserialize(o.model_path) >> impl->predictor;
  } catch (const std::exception& e) {
    return Status::Error(
        fmt::format("landmark model {} is not a dlib shape predictor: {}", o.model_path, e.what()));
  }
  if (impl->predictor.num_parts() != 68)
    return Status::Error(fmt::format("landmark model {} has {} points; 68 are needed", o.model_path,
                                     impl->predictor.num_parts()));
  return std::unique_ptr<LandmarkTracker>(new LandmarkTracker(std::move(impl)));
}

void LandmarkTracker::Reset() {
  impl_->tracks.clear();
  impl_->frames = 0;
}

std::vector<FaceLandmarks> LandmarkTracker::Process(const cv::Mat& frame, LandmarkTimings* t) {
  Impl& m = *impl_;
  LandmarkTimings local;
  LandmarkTimings& tm = t ? *t : local;
  tm = {};
  cv::Mat grey;
  if (frame.channels() == 3)
    cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  else
    grey = frame;
  const dlib::cv_image<unsigned char> img(grey);
  const bool detect = m.tracks.empty() || m.frames % m.options.redetect_every == 0;
  ++m.frames;

  if (detect) {
    const auto t0 = Clock::now();
    const double scale = std::min(
        1.0, static_cast<double>(m.options.detect_short_side) / std::min(grey.cols, grey.rows));
    cv::Mat small;
    if (scale < 1.0)
      cv::resize(grey, small, {}, scale, scale, cv::INTER_AREA);
    else
      small = grey;
    std::vector<dlib::rect_detection> dets;
    m.detector(dlib::cv_image<unsigned char>(small), dets, 0.0);
    std::sort(dets.begin(), dets.end(), [](const auto& a, const auto& b) {
      return a.detection_confidence > b.detection_confidence;
    });
    tm.detect_ms = Ms(t0, Clock::now());
    const auto t1 = Clock::now();
    std::vector<Impl::Track> next;
    for (const auto& d : dets) {
      if (static_cast<int>(next.size()) >= m.options.max_faces) break;
      const cv::Rect2f box(d.rect.left() / scale, d.rect.top() / scale, d.rect.width() / scale,
                           d.rect.height() / scale);
      if (box.width < m.options.min_face_px) continue;
      Impl::Track tr;
      tr.face.box = box;
      tr.face.points = m.Fit(img, box);
      tr.face.detected = true;
      tr.face.detection_score = d.detection_confidence;
      const cv::Rect2f b = Bounds(tr.face.points);
      if (b.width > 1 && b.height > 1)
        tr.box_in_bounds = {(box.x - b.x) / b.width, (box.y - b.y) / b.height, box.width / b.width,
                            box.height / b.height};
      // Keep the id of the tracked face this detection overlaps most.
      float best = 0.3f;
      for (const auto& old : m.tracks)
        if (float iou = Iou(old.face.box, box); iou > best) best = iou, tr.face.id = old.face.id;
      for (const auto& other : next)
        if (other.face.id == tr.face.id) tr.face.id = 0;  // two detections, one old face
      if (tr.face.id == 0) tr.face.id = m.next_id++;
      next.push_back(tr);
    }
    m.tracks = std::move(next);
    tm.shape_ms = Ms(t1, Clock::now());
  } else {
    const auto t1 = Clock::now();
    std::vector<Impl::Track> kept;
    for (auto& tr : m.tracks) {
      const cv::Rect2f b = Bounds(tr.face.points);
      const cv::Vec4f& r = tr.box_in_bounds;
      const cv::Rect2f box(b.x + r[0] * b.width, b.y + r[1] * b.height, r[2] * b.width,
                           r[3] * b.height);
      // A face that left the frame or collapsed is dropped until the next detection.
      const cv::Rect2f inside = box & cv::Rect2f(0, 0, grey.cols, grey.rows);
      if (box.width < m.options.min_face_px || inside.area() < 0.5f * box.area()) continue;
      tr.face.box = box;
      tr.face.points = m.Fit(img, box);
      tr.face.detected = false;
      kept.push_back(tr);
    }
    m.tracks = std::move(kept);
    tm.shape_ms = Ms(t1, Clock::now());
  }
  std::vector<FaceLandmarks> out;
  for (const auto& tr : m.tracks) out.push_back(tr.face);
  return out;
}

}  // namespace gazebank::tracker
