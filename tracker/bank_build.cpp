// SPDX-License-Identifier: MIT
#include "tracker/bank_build.h"

#include <opencv2/imgcodecs.hpp>

#include <charconv>

#include <fmt/format.h>

#include "core/angles.h"
#include "core/eye_sample.h"
#include "core/log.h"
#include "core/progress.h"
#include "tracker/dataset.h"
#include "tracker/gaze.h"

namespace gazebank::tracker {
namespace fs = std::filesystem;

StatusOr<BankBuildResult> BuildBankFromImages(const BankBuildOptions& o) {
  if (std::string e = o.crop.Check(); !e.empty()) return Status::Error("--crop: " + e);
  auto files = ListSamples(o.images_dir);
  if (!files.ok()) return files.status();
  if (files->empty())
    return Status::Error(
        fmt::format("{}: no UnityEyes .json samples in it", o.images_dir.string()));
  auto writer = BankWriter::Create(o.out, o.crop);
  if (!writer.ok()) return writer.status();
  BankBuildResult result;
  ProgressReporter progress(files->size(), {.label = "bank-build", .enabled = o.progress});
  uint64_t first = 0, last = 0, position = 0;
  bool contiguous = true;
  for (const SampleFiles& f : *files) {
    progress.Add();
    ++position;
    auto skip = [&](const std::string& why) { result.skipped.push_back({f.json, why}); };
    if (f.image.empty()) {
      skip("no image beside the JSON");
      continue;
    }
    auto sample = ReadEyeSampleFile(f.json, o.image_size);
    if (!sample.ok()) {
      skip(sample.message());
      continue;
    }
    cv::Mat img = cv::imread(f.image.string(), cv::IMREAD_COLOR);
    if (img.empty()) {
      skip("cannot read " + f.image.string());
      continue;
    }
    auto corners = AlignmentCorners(*sample);
    if (!corners.ok()) {
      skip(corners.message());
      continue;
    }
    auto eye = PrepareEye(img, corners->medial, corners->lateral, corners->eye, o.crop);
    if (!eye.ok()) {
      skip(eye.message());
      continue;
    }
    // The sample's index: from our extras, else the file's number, else its position.
    uint64_t index = position;
    const std::string stem = f.json.stem().string();
    if (sample->extras) {
      index = sample->extras->index;
    } else {
      uint64_t n = 0;
      if (std::from_chars(stem.data(), stem.data() + stem.size(), n).ptr ==
          stem.data() + stem.size())
        index = n;
    }
    if (result.added == 0)
      first = index;
    else if (index != last + 1)
      contiguous = false;
    last = index;
    BankRecord r{};
    const glm::dvec3 g = sample->gaze_in_camera, gc = eye->transform.GazeToCrop(g);
    for (int k = 0; k < 3; ++k) {
      r.gaze_in_camera[k] = static_cast<float>(g[k]);
      r.gaze_in_crop[k] = static_cast<float>(gc[k]);
    }
    const PitchYaw py = PitchYawFromVector(g);
    r.gaze_pitch_rad = static_cast<float>(py.pitch_rad);
    r.gaze_yaw_rad = static_cast<float>(py.yaw_rad);
    r.head_pitch_rad = static_cast<float>(sample->camera_pitch_rad);
    r.head_yaw_rad = static_cast<float>(sample->camera_yaw_rad);
    r.roll_rad = static_cast<float>(eye->transform.roll_rad());
    r.eye = static_cast<uint8_t>(corners->eye);
    r.seed = sample->extras ? sample->extras->seed : 0;
    r.index = index;
    GB_RETURN_IF_ERROR((*writer)->Add(eye->descriptor, r));
    ++result.added;
  }
  progress.Done();
  if (result.added == 0)
    return Status::Error(fmt::format("{}: no sample gave a usable crop (first reason: {})",
                                     o.images_dir.string(), result.skipped.front().second));
  nlohmann::json meta = {{"generator", "gazebank bank-build"},
                         {"source", fs::absolute(o.images_dir).string()},
                         {"crop", o.crop.ToString()}};
  if (contiguous) meta["indices"] = IndexSet{first, result.added, 0, 1}.ToJson();
  GB_RETURN_IF_ERROR((*writer)->Finish(meta));
  return result;
}

}  // namespace gazebank::tracker
