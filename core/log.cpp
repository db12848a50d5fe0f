// SPDX-License-Identifier: MIT
#include "core/log.h"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <cstdio>
#include <iostream>

#include "core/check.h"

namespace gazebank {

void InitLogging(LogLevel level) {
  static auto logger = [] {
    auto l = spdlog::stderr_color_mt("gazebank");
    spdlog::set_default_logger(l);
    return l;
  }();
  logger->set_pattern("%^[%L]%$ %v");
  switch (level) {
    case LogLevel::kQuiet:
      logger->set_level(spdlog::level::warn);
      break;
    case LogLevel::kNormal:
      logger->set_level(spdlog::level::info);
      break;
    case LogLevel::kVerbose:
      logger->set_level(spdlog::level::debug);
      break;
  }
}

namespace internal {

void CheckFailed(const char* file, int line, const std::string& message) {
  std::fflush(stdout);
  std::fprintf(stderr, "gazebank: internal check failed at %s:%d: %s\n", file, line,
               message.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace internal
}  // namespace gazebank
