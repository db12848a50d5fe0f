// SPDX-License-Identifier: MIT
#include "tracker/gaze/bank_build.h"

#include <opencv2/imgcodecs.hpp>

#include <charconv>

#include <fmt/format.h>

#include "core/angles.h"
#include "core/eye_sample.h"
#include "core/log.h"
#include "core/progress.h"
#include "core/version.h"
#include "tracker/gaze/gaze.h"
#include "tracker/sources/dataset.h"

namespace gazebank::tracker {
namespace fs = std::filesystem;

StatusOr<BankBuildResult> BuildBankFromImages(const BankBuildOptions& o) {
  GB_RETURN_IF_ERROR(o.crop.Check().WithContext("crop geometry"));
  GB_ASSIGN_OR_RETURN(auto files, ListSamples(o.images_dir));
  if (files.empty())
    return Status::Error(
        fmt::format("{}: no UnityEyes .json samples in it", o.images_dir.string()));
  GB_ASSIGN_OR_RETURN(auto writer, BankWriter::Create(o.out, o.crop));
  BankBuildResult result;
  ProgressReporter progress(files.size(), {.label = "bank-build", .enabled = o.progress});
  uint64_t first = 0, last = 0, position = 0;
  bool contiguous = true;
  for (const SampleFiles& f : files) {
    progress.Add();
    ++position;
    auto eye = LoadLabelledEye(f.json, f.image, o.crop, o.image_size);
    if (!eye.ok()) {
      result.skipped.push_back({f.json, eye.message()});
      continue;
    }
    const EyeSample* sample = &eye->sample;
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
    const BankRecord r = MakeBankRecord(*sample, eye->prepared.transform,
                                        sample->extras ? sample->extras->seed : 0, index);
    GB_RETURN_IF_ERROR(writer->Add(eye->prepared.descriptor, r));
    ++result.added;
  }
  progress.Done();
  if (result.added == 0)
    return Status::Error(fmt::format("{}: no sample gave a usable crop (first reason: {})",
                                     o.images_dir.string(), result.skipped.front().second));
  nlohmann::json meta = {{"generator", "gazebank bank-build"},
                         {"source", fs::absolute(o.images_dir).string()},
                         {"crop", o.crop.ToString()},
                         {"provenance", {{"gazebank", GazebankVersion()}}}};
  if (contiguous) meta["indices"] = IndexSet{first, result.added, 0, 1}.ToJson();
  GB_RETURN_IF_ERROR(writer->Finish(meta));
  return result;
}

}  // namespace gazebank::tracker
