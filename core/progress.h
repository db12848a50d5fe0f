// SPDX-License-Identifier: MIT
// One progress reporter for every long job (rendering, bank building, video processing).
// On a TTY it redraws a live bar on stderr; otherwise (CI logs, pipes) it prints a plain line
// at most every `plain_interval_s` seconds. Both show count, rate and ETA. Thread safe: Add()
// may be called from worker threads.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>

namespace gazebank {

struct ProgressOptions {
  std::string label = "progress";
  bool enabled = true;             // false: silent
  int tty = -1;                    // -1: detect from stderr; 0/1 force plain/bar
  double plain_interval_s = 10.0;  // seconds between plain lines
  double bar_interval_s = 0.1;     // seconds between bar redraws
};

class ProgressReporter {
 public:
  // total == 0 means unknown (no ETA, no percentage).
  ProgressReporter(uint64_t total, ProgressOptions options = {}, FILE* out = stderr);
  ~ProgressReporter();  // calls Done() if not yet done
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  void Add(uint64_t n = 1);
  // Counts `n` items done earlier (a resumed job's kept work): they advance the count and the bar
  // but not the rate, so the ETA stays the time the remaining work takes.
  void AddSkipped(uint64_t n);
  // Prints the final line (count, elapsed, mean rate). Idempotent.
  void Done();

  uint64_t count() const { return count_.load(); }
  double ElapsedSeconds() const;

  // The text of one status line (exposed for tests), e.g.
  // "render  420/1000  42.0%  35.1/s  ETA 16s".
  // `skipped` of `count` were done earlier and are left out of the rate.
  static std::string FormatLine(const std::string& label, uint64_t count, uint64_t total,
                                double elapsed_s, bool with_bar, int bar_width = 30,
                                uint64_t skipped = 0);

 private:
  void MaybePrint(bool force);
  uint64_t total_;
  ProgressOptions options_;
  FILE* out_;
  bool tty_;
  std::atomic<uint64_t> count_{0}, skipped_{0};
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  std::mutex mutex_;
  bool done_ = false;
};

// "1h02m", "3m05s", "12s", "--" for unknown/infinite.
std::string FormatDuration(double seconds);

}  // namespace gazebank
