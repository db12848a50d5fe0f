// SPDX-License-Identifier: MIT
// File helpers with the project's promise: nothing already written is lost or left half-written.
// Writes go to a temporary file in the same directory, are flushed to disk, then renamed over the
// target (rename is atomic on POSIX file systems).
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "core/status.h"

namespace gazebank {

// Writes `bytes` to `path` atomically. The parent directory must exist.
Status WriteFileAtomic(const std::filesystem::path& path, std::span<const std::byte> bytes);
Status WriteFileAtomic(const std::filesystem::path& path, std::string_view text);

// Reads a whole file; a clear error names the path when it is missing or unreadable.
StatusOr<std::string> ReadFile(const std::filesystem::path& path);

// Ensures `dir` is a directory, creating it (and parents) if missing. Fails clearly when the path
// exists and is not a directory.
Status EnsureDirectory(const std::filesystem::path& dir);

// The temporary name WriteFileAtomic uses for `path` (so a resumed job can clean leftovers).
std::filesystem::path TempPathFor(const std::filesystem::path& path);

}  // namespace gazebank
