// SPDX-License-Identifier: MIT
// Scratch files of the fuzz targets: one per process and name under the temp folder, removed
// when the process exits normally (a libFuzzer run ends with exit(), also at -max_total_time);
// a crash leaves them beside the crash input, which helps to reproduce it.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <vector>

namespace gazebank::fuzz {

inline std::vector<std::filesystem::path>& ScratchPaths() {
  static auto* paths = new std::vector<std::filesystem::path>;  // outlives every static object
  return *paths;
}

// temp/gazebank_fuzz_<name>_<pid><ext>, removed (recursively) at exit.
inline std::filesystem::path ScratchPath(const std::string& name, const std::string& ext = "") {
  static std::once_flag registered;
  std::call_once(registered, [] {
    std::atexit([] {
      std::error_code ec;
      for (const auto& p : ScratchPaths()) std::filesystem::remove_all(p, ec);
    });
  });
  auto path = std::filesystem::temp_directory_path() /
              ("gazebank_fuzz_" + name + "_" + std::to_string(::getpid()) + ext);
  ScratchPaths().push_back(path);
  return path;
}

// Replaces `path`'s contents with the fuzzer's input; false when it cannot be written.
inline bool WriteInput(const std::filesystem::path& path, const uint8_t* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return static_cast<bool>(out);
}

}  // namespace gazebank::fuzz
