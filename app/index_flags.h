// SPDX-License-Identifier: MIT
// The kNN settings every command that searches a bank takes: --index exact|flann and FLANN's
// knobs. Parsed here, built in tracker/.
#pragma once

#include <CLI/CLI.hpp>

#include <memory>
#include <optional>
#include <string>

#include "core/bank.h"
#include "core/status.h"
#include "tracker/knn.h"

namespace gazebank::app {

struct IndexFlags {
  std::string kind = "exact";
  // The match descriptor (core/descriptor.h); empty: the bank's own (its metadata's
  // "descriptor", raw for banks without one).
  std::string descriptor;
  int threads = 0;
  tracker::FlannOptions flann;

  // The tracking commands' default (`track`, `live`, `bench track`; README, "gazebank bench knn"):
  // FLANN with more checks than the library's default of 128.
  static constexpr int kTrackingFlannChecks = 256;
  static IndexFlags ForTracking() {
    IndexFlags f;
    f.kind = "flann";
    f.flann.checks = kTrackingFlannChecks;
    return f;
  }

  void Add(CLI::App* cmd);
  // Opens the bank (OpenBank) as it is matched: with --descriptor, or the bank's own, its rows
  // derived for that descriptor (Bank::WithDescriptor). Logs which descriptor is used.
  StatusOr<std::unique_ptr<Bank>> OpenForMatching(const std::string& path) const;
  StatusOr<std::unique_ptr<Bank>> ForMatching(const Bank& bank) const;  // the same, opened
  StatusOr<std::unique_ptr<tracker::KnnIndex>> Build(const Bank& bank) const;
};

// "WxH" of a --size flag; empty text gives no size.
StatusOr<std::optional<cv::Size>> ParseSizeFlag(const std::string& text, const char* flag);

// Opens a bank, with a message that says what to do when it is missing.
StatusOr<std::unique_ptr<Bank>> OpenBank(const std::string& path);

}  // namespace gazebank::app
