// SPDX-License-Identifier: MIT
// What `gazebank track` writes per frame: a CSV with OpenFace's gaze columns (frame, face_id,
// timestamp, confidence, success, gaze_0_x .. gaze_1_z, gaze_angle_x, gaze_angle_y; eye 0 is the
// left-most eye in the image) plus eye-corner and per-eye columns, a JSONL file with everything,
// and an overlay video. The JSONL file opens with one header line, {"header": {...}}: the
// gazebank version that wrote it, the input, the bank (path, rows, payload hash, model pack,
// descriptor) and the search, so a result can be traced to the build and bank that made it (the
// CSV keeps OpenFace's plain layout, which its readers expect; the header is in the JSONL only).
// Each goes to a temporary file beside its target and is renamed into place
// by Finish(), so a target is either complete or untouched; a run stopped by damage in its input
// still finishes what it wrote.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "core/bank.h"
#include "core/status.h"
#include "tracker/gaze/pipeline.h"

namespace gazebank::tracker {

struct TrackOutputPaths {
  std::filesystem::path csv, jsonl, video;  // empty = not written
};

class TrackOutputs {
 public:
  ~TrackOutputs();
  // `header`: what the JSONL header line holds besides the version (TrackHeader).
  static StatusOr<std::unique_ptr<TrackOutputs>> Open(const TrackOutputPaths& paths, double fps,
                                                      cv::Size frame_size,
                                                      const nlohmann::json& header = {},
                                                      bool point_of_gaze = false);
  bool wants_video() const;
  Status Write(const GazeResult& result, const cv::Mat* overlay_frame);
  Status Finish();

 private:
  struct Impl;
  explicit TrackOutputs(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The JSONL header's content for a run: {"format", "gazebank" (version), "input", "bank": {path,
// rows, payload_hash (hex), model_pack, descriptor, scene...}, "search"}.
nlohmann::json TrackHeader(const std::string& input, const Bank& bank, const std::string& search);

// The CSV header and one frame's rows (one per face; a single success=0 row when none).
// With `point_of_gaze`, columns of the combined point of gaze follow (screen_x_px, screen_y_px,
// screen_x_mm, screen_y_mm, on_screen; NaN and 0 where there is none).
std::string CsvHeader(bool point_of_gaze = false);
std::string CsvRows(const GazeResult& result, bool point_of_gaze = false);
std::string JsonLine(const GazeResult& result);      // JsonFrame, one line
nlohmann::json JsonFrame(const GazeResult& result);  // one frame (the JSONL's and --publish's body)

}  // namespace gazebank::tracker
