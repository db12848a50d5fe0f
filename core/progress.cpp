// SPDX-License-Identifier: MIT
#include "core/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace gazebank {

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--";
  const auto s = static_cast<long long>(std::llround(seconds));
  if (s >= 3600) return fmt::format("{}h{:02}m", s / 3600, (s % 3600) / 60);
  if (s >= 60) return fmt::format("{}m{:02}s", s / 60, s % 60);
  return fmt::format("{}s", s);
}

ProgressReporter::ProgressReporter(uint64_t total, ProgressOptions options, FILE* out)
    : total_(total),
      options_(std::move(options)),
      out_(out),
      tty_(options_.tty < 0 ? (out == stderr && isatty(STDERR_FILENO) == 1) : options_.tty == 1),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

ProgressReporter::~ProgressReporter() { Done(); }

double ProgressReporter::ElapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::string ProgressReporter::FormatLine(const std::string& label, uint64_t count, uint64_t total,
                                         double elapsed_s, bool with_bar, int bar_width,
                                         uint64_t skipped) {
  const uint64_t fresh = count - std::min(skipped, count);
  const double rate = elapsed_s > 0 ? fresh / elapsed_s : 0.0;
  std::string line = label;
  if (total > 0) {
    const double frac = std::min(1.0, static_cast<double>(count) / total);
    if (with_bar) {
      const int filled = static_cast<int>(frac * bar_width);
      line += " [" + std::string(filled, '#') + std::string(bar_width - filled, '.') + "]";
    }
    const double eta = rate > 0 ? (total - std::min(count, total)) / rate : NAN;
    line += fmt::format(" {}/{} {:5.1f}% {:.1f}/s ETA {}", count, total, 100.0 * frac, rate,
                        FormatDuration(eta));
  } else {
    line += fmt::format(" {} {:.1f}/s elapsed {}", count, rate, FormatDuration(elapsed_s));
  }
  return line;
}

void ProgressReporter::Add(uint64_t n) {
  count_.fetch_add(n);
  if (options_.enabled) MaybePrint(false);
}

void ProgressReporter::AddSkipped(uint64_t n) {
  skipped_.fetch_add(n);
  Add(n);
}

void ProgressReporter::MaybePrint(bool force) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (done_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  const double interval = tty_ ? options_.bar_interval_s : options_.plain_interval_s;
  if (!force && since < interval) return;
  last_print_ = now;
  const std::string line = FormatLine(options_.label, count_.load(), total_, ElapsedSeconds(), tty_,
                                      30, skipped_.load());
  if (tty_) {
    std::fprintf(out_, "\r%s\033[K", line.c_str());
  } else {
    std::fprintf(out_, "%s\n", line.c_str());
  }
  std::fflush(out_);
}

void ProgressReporter::Done() {
  if (!options_.enabled) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (done_) return;
  done_ = true;
  const double elapsed = ElapsedSeconds();
  const uint64_t n = count_.load(), kept = std::min(skipped_.load(), n);
  const double rate = elapsed > 0 ? (n - kept) / elapsed : 0.0;
  std::fprintf(out_, "%s%s: %llu done in %s (%.1f/s)\n", tty_ ? "\r\033[K" : "",
               options_.label.c_str(), static_cast<unsigned long long>(n),
               FormatDuration(elapsed).c_str(), rate);
  std::fflush(out_);
}

}  // namespace gazebank
