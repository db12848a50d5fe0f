// SPDX-License-Identifier: MIT
// `gazebank eval realism --bank FILE --images DIR`: the paper's pixel error of real eyes.
// `gazebank eval gaze --bank FILE --dataset DIR`: gaze error on a labelled rendered set.
// Each ends with one machine-readable line (key=value, or a JSON object with --json).
#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include <chrono>
#include <fstream>
#include <string>

#include "app/commands.h"
#include "app/index_flags.h"
#include "core/exit_code.h"
#include "core/log.h"
#include "tracker/dataset.h"
#include "tracker/eval.h"

namespace gazebank::app {
namespace {

struct RealismFlags {
  std::string bank, images, sheet;
  uint64_t limit = 0;
  bool json = false, no_mirror = false;
  IndexFlags index;
};

void PrintHistogram(const tracker::RealismResult& r) {
  // Bins of 0.05 from 0.2 to 0.9, as the paper's figure 12 spans.
  constexpr double lo = 0.2, width = 0.05;
  constexpr int bins = 14;
  std::vector<int> h(bins + 2, 0);
  for (const auto& p : r.pairs) {
    const int b =
        p.pixel_error < lo ? 0 : std::min(bins + 1, 1 + int((p.pixel_error - lo) / width));
    ++h[b];
  }
  const int peak = std::max(1, *std::max_element(h.begin(), h.end()));
  for (int b = 0; b < bins + 2; ++b) {
    const std::string range =
        b == 0          ? fmt::format("   < {:.2f}", lo)
        : b == bins + 1 ? fmt::format("  >= {:.2f}", lo + bins * width)
                        : fmt::format("{:.2f}-{:.2f}", lo + (b - 1) * width, lo + b * width);
    fmt::print("  {} {:5d} {}\n", range, h[b], std::string(50 * h[b] / peak, '#'));
  }
}

// The bank, or its first `limit` samples (0 = all).
StatusOr<std::unique_ptr<Bank>> OpenLimited(const std::string& path, uint64_t limit) {
  auto bank = OpenBank(path);
  if (!bank.ok() || limit == 0 || limit >= (*bank)->size()) return bank;
  return (*bank)->Prefix(limit);
}

StatusOr<ExitCode> RunRealism(const RealismFlags& f) {
  GB_ASSIGN_OR_RETURN(auto bank, OpenLimited(f.bank, f.limit));
  GB_ASSIGN_OR_RETURN(auto images, tracker::ListImages(f.images));
  if (images.empty())
    return Status::Error(fmt::format("{}: no .jpg or .png images in it", f.images));
  GB_ASSIGN_OR_RETURN(auto index, f.index.Build(*bank));
  tracker::RealismOptions o;
  o.match_mirrored = !f.no_mirror;
  o.progress = !f.json;
  const auto t0 = std::chrono::steady_clock::now();
  GB_ASSIGN_OR_RETURN(auto r, tracker::EvaluateRealism(*bank, *index, images, o));
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& [file, why] : r.invalid) GB_LOG_WARN("{}: {}", file.string(), why);
  if (!f.sheet.empty()) {
    if (!cv::imwrite(f.sheet, tracker::RealismSheet(*bank, r)))
      return Status::Error(fmt::format("cannot write {}", f.sheet));
    GB_LOG_INFO("wrote {}", f.sheet);
  }
  const auto& s = r.summary;
  if (s.n == 0)
    return Status::Error(fmt::format("no image could be matched (first reason: {})",
                                     r.invalid.empty() ? "none" : r.invalid.front().second));
  if (f.json) {
    nlohmann::json j = {{"mean_pixel_error", s.mean},
                        {"median_pixel_error", s.median},
                        {"p90_pixel_error", s.p90},
                        {"n", s.n},
                        {"invalid", r.invalid.size()},
                        {"bank", f.bank},
                        {"bank_size", bank->size()},
                        {"index", index->Describe()},
                        {"mirrored_matches", o.match_mirrored},
                        {"seconds", secs}};
    fmt::print("{}\n", j.dump());
    return kExitOk;
  }
  fmt::print("pixel error of {} real eyes against {} bank crops ({}; {:.1f} s):\n", s.n,
             bank->size(), index->Describe(), secs);
  PrintHistogram(r);
  fmt::print("mean_pixel_error={:.4f} median_pixel_error={:.4f} n={}\n", s.mean, s.median, s.n);
  return kExitOk;
}

struct GazeFlags {
  std::string bank, dataset, size, csv;
  uint64_t limit = 0;
  int k = 1;
  bool json = false;
  IndexFlags index;
};

StatusOr<ExitCode> RunGaze(const GazeFlags& f) {
  tracker::GazeEvalOptions o;
  o.k = f.k;
  o.progress = !f.json;
  if (f.k < 1) return UsageError(Status::Error("--k must be at least 1"));
  auto size = ParseSizeFlag(f.size, "--size");
  if (!size.ok()) return UsageError(size.status());
  o.image_size = *size;
  GB_ASSIGN_OR_RETURN(auto bank, OpenLimited(f.bank, f.limit));
  GB_ASSIGN_OR_RETURN(auto index, f.index.Build(*bank));
  const auto t0 = std::chrono::steady_clock::now();
  GB_ASSIGN_OR_RETURN(auto r, tracker::EvaluateGaze(*bank, *index, f.dataset, o));
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& [file, why] : r.invalid) GB_LOG_WARN("{}: {}", file.string(), why);
  if (!f.csv.empty()) {
    std::ofstream out(f.csv);
    out << "json,error_deg,pixel_error,true_pitch_deg,true_yaw_deg,est_pitch_deg,est_yaw_deg\n";
    for (const auto& s : r.samples)
      out << fmt::format("{},{:.4f},{:.4f},{:.3f},{:.3f},{:.3f},{:.3f}\n", s.json.string(),
                         s.error_deg, s.pixel_error, s.true_pitch_deg, s.true_yaw_deg,
                         s.est_pitch_deg, s.est_yaw_deg);
    if (!out) return Status::Error(fmt::format("cannot write {}", f.csv));
  }
  const auto& s = r.summary;
  if (s.n == 0) return Status::Error(fmt::format("{}: no sample could be evaluated", f.dataset));
  if (f.json) {
    nlohmann::json j = {{"median_gaze_error_deg", s.median},
                        {"mean_gaze_error_deg", s.mean},
                        {"p90_gaze_error_deg", s.p90},
                        {"n", s.n},
                        {"invalid", r.invalid.size()},
                        {"k", f.k},
                        {"bank", f.bank},
                        {"bank_size", bank->size()},
                        {"index", index->Describe()},
                        {"seconds", secs}};
    fmt::print("{}\n", j.dump());
    return kExitOk;
  }
  fmt::print("gaze error of {} samples against {} bank crops ({}, k={}; {:.1f} s)\n", s.n,
             bank->size(), index->Describe(), f.k, secs);
  fmt::print("median_gaze_error_deg={:.3f} mean_gaze_error_deg={:.3f} n={}\n", s.median, s.mean,
             s.n);
  return kExitOk;
}

}  // namespace

Runner RegisterEval(CLI::App& app) {
  auto* eval = app.add_subcommand("eval", "measure realism or gaze accuracy of a bank");
  eval->require_subcommand(1);
  auto rf = std::make_shared<RealismFlags>();
  auto* realism = eval->add_subcommand(
      "realism", "pixel error of real aligned eye images (e.g. MPIIGaze) to their nearest crop");
  realism->add_option("--bank", rf->bank, "bank file")->required();
  realism->add_option("--images", rf->images, "folder of aligned eye images")->required();
  realism->add_option("--sheet", rf->sheet, "write query/neighbour pairs as a PNG");
  realism->add_flag("--json", rf->json, "print one JSON object instead of text");
  realism->add_flag("--no-mirror", rf->no_mirror,
                    "do not also match each image mirrored (only for known left eyes)");
  realism->add_option("--limit", rf->limit, "use only the bank's first N samples")
      ->capture_default_str();
  rf->index.Add(realism);
  auto gf = std::make_shared<GazeFlags>();
  auto* gaze = eval->add_subcommand("gaze", "gaze error on a labelled UnityEyes-format folder");
  gaze->add_option("--bank", gf->bank, "bank file")->required();
  gaze->add_option("--dataset", gf->dataset, "folder of <n>.jpg|png + <n>.json")->required();
  gaze->add_option("--k", gf->k, "neighbours blended (1 = the paper)")->capture_default_str();
  gaze->add_option("--size", gf->size, "image size WxH of original UnityEyes files");
  gaze->add_option("--csv", gf->csv, "write per-sample errors");
  gaze->add_flag("--json", gf->json, "print one JSON object instead of text");
  gaze->add_option("--limit", gf->limit, "use only the bank's first N samples")
      ->capture_default_str();
  gf->index.Add(gaze);
  return [=] { return ExitCodeOf(realism->parsed() ? RunRealism(*rf) : RunGaze(*gf)); };
}

}  // namespace gazebank::app
