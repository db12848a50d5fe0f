// SPDX-License-Identifier: MIT
#include "tracker/outputs/track_outputs.h"

#include <opencv2/videoio.hpp>

#include <cstdio>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/file_io.h"
#include "core/version.h"

namespace gazebank::tracker {
namespace fs = std::filesystem;

nlohmann::json TrackHeader(const std::string& input, const Bank& bank, const std::string& search) {
  const nlohmann::json& m = bank.info().metadata;
  nlohmann::json b = {{"path", bank.path().string()},
                      {"rows", bank.size()},
                      {"payload_hash", fmt::format("{:016x}", bank.info().payload_hash)},
                      {"crop", bank.crop().ToString()}};
  for (const char* key : {"model_pack", "descriptor", "seed", "preset", "capture", "generator"})
    if (m.contains(key)) b[key] = m[key];
  return {{"input", input}, {"bank", b}, {"search", search}};
}

namespace {

constexpr char kNoPointOfGaze[] = ",nan,nan,nan,nan,0";

std::string PointOfGazeCells(const std::optional<ScreenPoint>& p) {
  if (!p) return kNoPointOfGaze;
  return fmt::format(",{:.1f},{:.1f},{:.1f},{:.1f},{}", p->px.x, p->px.y, p->mm.x, p->mm.y,
                     p->on_screen ? 1 : 0);
}

nlohmann::json PointOfGazeJson(const std::optional<ScreenPoint>& p) {
  if (!p) return nullptr;
  return {{"px", {p->px.x, p->px.y}},
          {"mm", {p->mm.x, p->mm.y}},
          {"on_screen", p->on_screen},
          {"distance_mm", p->distance_mm}};
}

}  // namespace

std::string CsvHeader(bool point_of_gaze) {
  std::string h =
      "frame,face_id,timestamp,confidence,success,gaze_0_x,gaze_0_y,gaze_0_z,gaze_1_x,gaze_1_y,"
      "gaze_1_z,gaze_angle_x,gaze_angle_y";
  for (int e = 0; e < 2; ++e)
    h += fmt::format(
        ",eye_{0}_medial_x,eye_{0}_medial_y,eye_{0}_lateral_x,eye_{0}_lateral_y,eye_{0}_"
        "confidence,eye_{0}_pixel_error,eye_{0}_expected_error_deg,eye_{0}_measured",
        e);
  // OpenFace's head pose columns (mm, radians; zeros when there is none).
  h += ",pose_Tx,pose_Ty,pose_Tz,pose_Rx,pose_Ry,pose_Rz";
  if (point_of_gaze) h += ",screen_x_px,screen_y_px,screen_x_mm,screen_y_mm,on_screen";
  return h + "\n";
}

std::string CsvRows(const GazeResult& r, bool point_of_gaze) {
  // OpenFace numbers frames from 1.
  if (r.faces.empty())
    return fmt::format(
        "{},0,{:.3f},0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,nan,0,0,0,0,0,0,0,nan,0,0,0,0,0,0,0{}\n",
        r.frame + 1, r.timestamp_s, point_of_gaze ? kNoPointOfGaze : "");
  std::string out;
  for (const FaceResult& f : r.faces) {
    out += fmt::format("{},{},{:.3f},{:.3f},{}", r.frame + 1, f.id, r.timestamp_s, f.confidence,
                       f.has_gaze ? 1 : 0);
    for (int e = 0; e < 2; ++e) {
      const EyeResult& er = f.eyes[e];
      const glm::dvec3 g = er.has_gaze ? er.gaze : glm::dvec3(0.0);
      out += fmt::format(",{:.5f},{:.5f},{:.5f}", g.x, g.y, g.z);
    }
    out += fmt::format(",{:.5f},{:.5f}", f.gaze_angle_x_rad, f.gaze_angle_y_rad);
    for (int e = 0; e < 2; ++e) {
      const EyeResult& er = f.eyes[e];
      out += fmt::format(",{:.2f},{:.2f},{:.2f},{:.2f},{:.3f},{:.4f},{:.2f},{}", er.medial.x,
                         er.medial.y, er.lateral.x, er.lateral.y, er.confidence, er.pixel_error,
                         er.expected_error_deg, er.measured ? 1 : 0);
    }
    const HeadPose hp = f.has_head_pose ? f.head_pose : HeadPose{glm::dmat3(0.0)};
    out += fmt::format(",{:.1f},{:.1f},{:.1f},{:.4f},{:.4f},{:.4f}", hp.translation_mm.x,
                       hp.translation_mm.y, hp.translation_mm.z, hp.rx_rad, hp.ry_rad, hp.rz_rad);
    if (point_of_gaze) out += PointOfGazeCells(f.point_of_gaze.combined);
    out += "\n";
  }
  return out;
}

std::string JsonLine(const GazeResult& r) { return JsonFrame(r).dump() + "\n"; }

nlohmann::json JsonFrame(const GazeResult& r) {
  nlohmann::json j;
  j["frame"] = r.frame;
  j["timestamp_s"] = r.timestamp_s;
  j["timings_ms"] = {{"detect", r.timings.landmarks_detect_ms},
                     {"shape", r.timings.landmarks_shape_ms},
                     {"align", r.timings.align_ms},
                     {"knn", r.timings.knn_ms},
                     {"total", r.timings.total_ms}};
  j["faces"] = nlohmann::json::array();
  for (const FaceResult& f : r.faces) {
    nlohmann::json jf;
    jf["id"] = f.id;
    jf["box"] = {f.box.x, f.box.y, f.box.width, f.box.height};
    jf["detected"] = f.detected;
    jf["has_gaze"] = f.has_gaze;
    jf["confidence"] = f.confidence;
    jf["expected_error_deg"] = f.expected_error_deg;
    jf["gaze"] = {f.gaze.x, f.gaze.y, f.gaze.z};
    jf["gaze_angle_rad"] = {f.gaze_angle_x_rad, f.gaze_angle_y_rad};
    if (f.has_head_pose)
      jf["head_pose"] = {
          {"translation_mm",
           {f.head_pose.translation_mm.x, f.head_pose.translation_mm.y,
            f.head_pose.translation_mm.z}},
          {"rotation_rad", {f.head_pose.rx_rad, f.head_pose.ry_rad, f.head_pose.rz_rad}},
          {"reprojection_px", f.head_pose.reprojection_px}};
    else
      jf["head_pose"] = {{"refused", f.head_pose_reason}};
    if (f.has_head_pose &&
        (f.point_of_gaze.eyes[0] || f.point_of_gaze.eyes[1] || f.point_of_gaze.combined)) {
      nlohmann::json centres = nlohmann::json::array();
      for (const glm::dvec3& c : f.eye_centres_mm) centres.push_back({c.x, c.y, c.z});
      jf["eye_centres_mm"] = centres;
    }
    jf["point_of_gaze"] = PointOfGazeJson(f.point_of_gaze.combined);
    nlohmann::json lm = nlohmann::json::array();
    for (const auto& p : f.landmarks) lm.push_back({p.x, p.y});
    jf["landmarks"] = lm;
    for (int e = 0; e < 2; ++e) {
      const EyeResult& er = f.eyes[e];
      jf["eyes"].push_back({{"has_gaze", er.has_gaze},
                            {"measured", er.measured},
                            {"status", EyeStatusText(er)},
                            {"medial", {er.medial.x, er.medial.y}},
                            {"lateral", {er.lateral.x, er.lateral.y}},
                            {"eye_aspect_ratio", er.eye_aspect_ratio},
                            {"gaze", {er.gaze.x, er.gaze.y, er.gaze.z}},
                            {"raw_gaze", {er.raw_gaze.x, er.raw_gaze.y, er.raw_gaze.z}},
                            {"pitch_rad", er.pitch_rad},
                            {"yaw_rad", er.yaw_rad},
                            {"pixel_error", er.pixel_error},
                            {"neighbor_spread_deg", er.neighbor_spread_deg},
                            {"expected_error_deg", er.expected_error_deg},
                            {"confidence", er.confidence},
                            {"neighbor_row", er.neighbor_row},
                            {"point_of_gaze", PointOfGazeJson(f.point_of_gaze.eyes[e])}});
    }
    j["faces"].push_back(jf);
  }
  return j;
}

struct TrackOutputs::Impl {
  TrackOutputPaths paths;
  fs::path csv_tmp, jsonl_tmp, video_tmp;
  std::ofstream csv, jsonl;
  cv::VideoWriter video;
  bool finished = false;
  bool point_of_gaze = false;
  ~Impl() {
    if (finished) return;
    std::error_code ec;
    for (const fs::path& p : {csv_tmp, jsonl_tmp, video_tmp})
      if (!p.empty()) fs::remove(p, ec);
  }
};

TrackOutputs::TrackOutputs(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TrackOutputs::~TrackOutputs() = default;

bool TrackOutputs::wants_video() const { return !impl_->paths.video.empty(); }

StatusOr<std::unique_ptr<TrackOutputs>> TrackOutputs::Open(const TrackOutputPaths& paths,
                                                           double fps, cv::Size size,
                                                           const nlohmann::json& header,
                                                           bool point_of_gaze) {
  auto impl = std::make_unique<Impl>();
  impl->paths = paths;
  impl->point_of_gaze = point_of_gaze;
  for (const fs::path& p : {paths.csv, paths.jsonl, paths.video}) {
    if (p.empty()) continue;
    std::error_code ec;
    if (fs::is_directory(p, ec))
      return Status::Error(fmt::format("{} is a folder; give a file name", p.string()));
    if (!p.parent_path().empty()) GB_RETURN_IF_ERROR(EnsureDirectory(p.parent_path()));
  }
  if (!paths.csv.empty()) {
    impl->csv_tmp = TempPathFor(paths.csv);
    impl->csv.open(impl->csv_tmp);
    if (!impl->csv) return Status::Error("cannot write " + impl->csv_tmp.string());
    impl->csv << CsvHeader(point_of_gaze);
  }
  if (!paths.jsonl.empty()) {
    impl->jsonl_tmp = TempPathFor(paths.jsonl);
    impl->jsonl.open(impl->jsonl_tmp);
    if (!impl->jsonl) return Status::Error("cannot write " + impl->jsonl_tmp.string());
    nlohmann::json h = {{"format", "gazebank-track-jsonl"}, {"gazebank", GazebankVersion()}};
    if (header.is_object()) h.update(header);
    impl->jsonl << nlohmann::json{{"header", h}}.dump() << "\n";
  }
  if (!paths.video.empty()) {
    // The temporary keeps the extension: OpenCV picks the container from it.
    impl->video_tmp = paths.video.parent_path() / ("." + paths.video.stem().string() + ".tmp" +
                                                   paths.video.extension().string());
    const std::string ext = paths.video.extension().string();
    const int fourcc = ext == ".avi" ? cv::VideoWriter::fourcc('M', 'J', 'P', 'G')
                                     : cv::VideoWriter::fourcc('m', 'p', '4', 'v');
    if (!impl->video.open(impl->video_tmp.string(), cv::CAP_FFMPEG, fourcc, fps > 0 ? fps : 25,
                          size))
      return Status::Error(
          fmt::format("cannot write video {} (use .mp4 or .avi)", paths.video.string()));
  }
  return std::unique_ptr<TrackOutputs>(new TrackOutputs(std::move(impl)));
}

Status TrackOutputs::Write(const GazeResult& r, const cv::Mat* overlay) {
  Impl& m = *impl_;
  if (m.csv.is_open()) m.csv << CsvRows(r, m.point_of_gaze);
  if (m.jsonl.is_open()) m.jsonl << JsonLine(r);
  if (m.video.isOpened() && overlay) m.video.write(*overlay);
  if ((m.csv.is_open() && !m.csv) || (m.jsonl.is_open() && !m.jsonl))
    return Status::Error("writing the results failed (disk full?)");
  return Status::Ok();
}

Status TrackOutputs::Finish() {
  Impl& m = *impl_;
  auto place = [](const fs::path& tmp, const fs::path& target) -> Status {
    if (std::rename(tmp.c_str(), target.c_str()) != 0)
      return Status::Error(fmt::format("cannot move {} into place", target.string()));
    return Status::Ok();
  };
  if (m.csv.is_open()) {
    m.csv.close();
    if (!m.csv) return Status::Error("writing " + m.paths.csv.string() + " failed");
    GB_RETURN_IF_ERROR(place(m.csv_tmp, m.paths.csv));
  }
  if (m.jsonl.is_open()) {
    m.jsonl.close();
    if (!m.jsonl) return Status::Error("writing " + m.paths.jsonl.string() + " failed");
    GB_RETURN_IF_ERROR(place(m.jsonl_tmp, m.paths.jsonl));
  }
  if (m.video.isOpened()) {
    m.video.release();
    GB_RETURN_IF_ERROR(place(m.video_tmp, m.paths.video));
  }
  m.finished = true;
  return Status::Ok();
}

}  // namespace gazebank::tracker
