// SPDX-License-Identifier: MIT
// `gazebank bank-build --images DIR --out FILE`: a bank from rendered images + JSON.
// `gazebank bank-info FILE [--sheet PNG]`: what a bank holds, optionally as a contact sheet.
#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/index_flags.h"
#include "core/angles.h"
#include "core/exit_code.h"
#include "core/log.h"
#include "tracker/gaze/bank_build.h"
#include "tracker/gaze/gaze.h"

namespace gazebank::app {
namespace {

struct BuildFlags {
  std::string images, out, crop = "paper", size;
};

StatusOr<ExitCode> RunBuild(const BuildFlags& f) {
  tracker::BankBuildOptions o;
  o.images_dir = f.images;
  o.out = f.out;
  auto crop = CropGeometry::Parse(f.crop);
  if (!crop.ok()) return UsageError(Status::Error(fmt::format("--crop: {}", crop.message())));
  o.crop = *crop;
  auto size = ParseSizeFlag(f.size, "--size");
  if (!size.ok()) return UsageError(size.status());
  o.image_size = *size;
  GB_ASSIGN_OR_RETURN(auto r, tracker::BuildBankFromImages(o));
  for (const auto& [file, why] : r.skipped) GB_LOG_WARN("skipped {}: {}", file.string(), why);
  GB_LOG_INFO("{}: {} samples, {} skipped", f.out, r.added, r.skipped.size());
  return kExitOk;
}

struct InfoFlags {
  std::string bank, sheet;
  int count = 48;
};

StatusOr<ExitCode> RunInfo(const InfoFlags& f) {
  GB_ASSIGN_OR_RETURN(auto bank, OpenBank(f.bank));
  const Bank& b = *bank;
  double pmin = 1e9, pmax = -1e9, ymin = 1e9, ymax = -1e9;
  for (uint64_t i = 0; i < b.size(); ++i) {
    pmin = std::min<double>(pmin, b.record(i).gaze_pitch_rad);
    pmax = std::max<double>(pmax, b.record(i).gaze_pitch_rad);
    ymin = std::min<double>(ymin, b.record(i).gaze_yaw_rad);
    ymax = std::max<double>(ymax, b.record(i).gaze_yaw_rad);
  }
  fmt::print("{}: {} samples, crop {}, {:.1f} MB\n", f.bank, b.size(), b.crop().ToString(),
             b.file_bytes() / 1e6);
  if (b.size() > 0)
    fmt::print("gaze pitch {:.1f}..{:.1f} deg, yaw {:.1f}..{:.1f} deg\n", RadToDeg(pmin),
               RadToDeg(pmax), RadToDeg(ymin), RadToDeg(ymax));
  // The sensor eye widths the rows record (what --eye-size-match compares).
  std::vector<uint8_t> sizes;
  for (uint64_t i = 0; i < b.size(); ++i)
    if (b.record(i).sensor_eye_px > 0) sizes.push_back(b.record(i).sensor_eye_px);
  if (sizes.empty()) {
    fmt::print("sensor eye width: not recorded (--eye-size-match cannot use this bank)\n");
  } else {
    std::sort(sizes.begin(), sizes.end());
    fmt::print("sensor eye width: {}..{} px, median {} ({} of {} rows)\n", sizes.front(),
               sizes.back(), sizes[sizes.size() / 2], sizes.size(), b.size());
  }
  fmt::print("metadata: {}\n", b.info().metadata.dump());
  if (!f.sheet.empty() && b.size() > 0) {
    const int n = static_cast<int>(std::min<uint64_t>(f.count, b.size())), cols = 8;
    const cv::Size c = b.crop().size;
    cv::Mat sheet((n + cols - 1) / cols * (2 * c.height + 4) + 4, cols * (2 * c.width + 4) + 4,
                  CV_8UC1, cv::Scalar(255));
    for (int i = 0; i < n; ++i) {
      cv::Mat big;
      cv::resize(tracker::BankCropImage(b, static_cast<uint64_t>(i) * b.size() / n), big,
                 {2 * c.width, 2 * c.height}, 0, 0, cv::INTER_NEAREST);
      big.copyTo(sheet(cv::Rect(4 + (i % cols) * (2 * c.width + 4),
                                4 + (i / cols) * (2 * c.height + 4), 2 * c.width, 2 * c.height)));
    }
    if (!cv::imwrite(f.sheet, sheet)) return Status::Error(fmt::format("cannot write {}", f.sheet));
    GB_LOG_INFO("wrote {}", f.sheet);
  }
  return kExitOk;
}

}  // namespace

Runner RegisterBankBuild(CLI::App& app) {
  auto f = std::make_shared<BuildFlags>();
  auto* cmd = app.add_subcommand("bank-build",
                                 "build a bank from a folder of rendered images + UnityEyes JSON");
  cmd->add_option("--images", f->images, "folder of <n>.jpg|png + <n>.json")->required();
  cmd->add_option("--out", f->out, "bank file to write")->required();
  cmd->add_option("--crop", f->crop, "crop geometry: paper, mpiigaze or WxH:mx,my,lx,ly")
      ->capture_default_str();
  cmd->add_option("--size", f->size, "image size WxH of original UnityEyes files");
  return [f] { return ExitCodeOf(RunBuild(*f)); };
}

Runner RegisterBankInfo(CLI::App& app) {
  auto f = std::make_shared<InfoFlags>();
  auto* cmd = app.add_subcommand("bank-info", "print what a bank holds; --sheet draws its crops");
  cmd->add_option("bank", f->bank, "bank file")->required();
  cmd->add_option("--sheet", f->sheet, "write a contact sheet of evenly spaced crops (PNG)");
  cmd->add_option("--count", f->count, "crops on the sheet")->capture_default_str();
  return [f] { return ExitCodeOf(RunInfo(*f)); };
}

}  // namespace gazebank::app
