// SPDX-License-Identifier: MIT
// The prior check (issue 30): the gaze of each real eye's nearest bank crop (`gazebank eval
// realism`), summarised per group of images, so that anyone can check an eye-model pack against a
// population's known gaze. MPIIGaze's participants look at a laptop screen below the camera, down
// by about 7-10 deg on average: a pack whose crops that look most like their eyes were rendered
// looking straight ahead models the look of a pitched eye wrongly.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/angles.h"
#include "core/bank.h"
#include "core/status.h"
#include "tracker/studies/eval.h"

namespace gazebank::tracker {

// Which images form which group, by file-name stem.
struct ImageGroups {
  struct Range {
    std::string name;         // "LO-HI"
    uint64_t lo = 0, hi = 0;  // numeric stems, inclusive
  };
  std::vector<Range> ranges;                  // from "LO-HI,LO-HI,..."
  std::map<std::string, std::string> listed;  // stem -> group, from a list file
  // The groups an image belongs to (none when it is in no range and not listed).
  std::vector<std::string> Of(const std::filesystem::path& image) const;
  std::vector<std::string> Names() const;  // in the order given (ranges) or sorted (a list)
};

// "0-1499,1500-2999": one group per range of numeric file-name stems ("0042.jpg" is 42);
// "@FILE": a text file of "STEM GROUP" lines (blank lines and lines starting with # skipped).
// An error names what is wrong (an empty range, lo > hi, a line without a group, a missing file).
StatusOr<ImageGroups> ParseImageGroups(const std::string& spec);

// A bank row's gaze in the crop frame (a left eye's), as `eval realism --csv` lists the nearest
// crop's.
PitchYaw CropGaze(const BankRecord& record);

struct NearestGazeSummary {
  std::string group;
  uint64_t n = 0;  // 0: every figure below is NaN
  double mean_pixel_error = NAN;
  // The nearest crops' gaze (CropGaze), deg: positive pitch = up.
  double mean_pitch_deg = NAN, median_pitch_deg = NAN, mean_yaw_deg = NAN, median_yaw_deg = NAN;
};

// "all" first, then each group in `groups`' order (a group no matched image falls in has n = 0).
std::vector<NearestGazeSummary> SummariseNearestGaze(const Bank& bank, const RealismResult& result,
                                                     const ImageGroups& groups);
nlohmann::json NearestGazeJson(const NearestGazeSummary& summary);

}  // namespace gazebank::tracker
