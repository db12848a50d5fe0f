// SPDX-License-Identifier: MIT
// Logging: spdlog, one process-wide logger writing to stderr. Messages for people go through
// GB_LOG_*; machine-readable results go to stdout from the app layer only.
#pragma once

#include <spdlog/spdlog.h>

#include <string_view>

namespace gazebank {

enum class LogLevel { kQuiet, kNormal, kVerbose };

// Sets the stderr logger's pattern and level. Safe to call more than once.
void InitLogging(LogLevel level = LogLevel::kNormal);

}  // namespace gazebank

#define GB_LOG_DEBUG(...) SPDLOG_DEBUG(__VA_ARGS__)
#define GB_LOG_INFO(...) ::spdlog::info(__VA_ARGS__)
#define GB_LOG_WARN(...) ::spdlog::warn(__VA_ARGS__)
#define GB_LOG_ERROR(...) ::spdlog::error(__VA_ARGS__)
