// SPDX-License-Identifier: MIT
#include "core/file_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace gazebank {
namespace fs = std::filesystem;

fs::path TempPathFor(const fs::path& path) {
  return path.parent_path() / ("." + path.filename().string() + ".tmp");
}

Status WriteFileAtomic(const fs::path& path, std::span<const std::byte> bytes) {
  const fs::path tmp = TempPathFor(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    return Status::Error(fmt::format("cannot write {}: {}", path.string(), std::strerror(errno)));
  }
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      return Status::Error(fmt::format("writing {}: {}", path.string(), std::strerror(err)));
    }
    written += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return Status::Error(fmt::format("flushing {}: {}", path.string(), std::strerror(err)));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return Status::Error(
        fmt::format("renaming {} into place: {}", path.string(), std::strerror(err)));
  }
  return Status::Ok();
}

Status WriteFileAtomic(const fs::path& path, std::string_view text) {
  return WriteFileAtomic(path, std::as_bytes(std::span(text.data(), text.size())));
}

StatusOr<std::string> ReadFile(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return Status::Error(fmt::format("{}: no such file", path.string()));
  if (fs::is_directory(path, ec))
    return Status::Error(fmt::format("{}: is a directory, expected a file", path.string()));
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return Status::Error(fmt::format("{}: cannot open: {}", path.string(), std::strerror(errno)));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return Status::Error(fmt::format("{}: read error", path.string()));
  return ss.str();
}

Status EnsureDirectory(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec))
      return Status::Error(fmt::format("{} exists and is not a directory", dir.string()));
    return Status::Ok();
  }
  fs::create_directories(dir, ec);
  if (ec)
    return Status::Error(fmt::format("cannot create directory {}: {}", dir.string(), ec.message()));
  return Status::Ok();
}

}  // namespace gazebank
