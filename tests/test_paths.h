// SPDX-License-Identifier: MIT
// Where tests find data that lives beside the project (never committed into it).
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

namespace gazebank::testing {

// The shared folder (../shared by default, GAZEBANK_SHARED overrides).
inline std::filesystem::path SharedDir() {
  if (const char* env = std::getenv("GAZEBANK_SHARED")) return env;
  return "../shared";
}

inline std::filesystem::path SourceDir() {
  if (const char* env = std::getenv("GAZEBANK_SOURCE_DIR")) return env;
  return ".";
}

}  // namespace gazebank::testing

// Skips (visibly: ctest reports it as skipped) when a shared file is missing.
#define GB_REQUIRE_SHARED_FILE(path)                                                \
  do {                                                                              \
    if (!std::filesystem::exists(path))                                             \
      GTEST_SKIP() << "needs " << (path).string()                                   \
                   << " (the shared data beside the project; set GAZEBANK_SHARED)"; \
  } while (false)
