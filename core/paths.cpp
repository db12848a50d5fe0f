// SPDX-License-Identifier: MIT
#include "core/paths.h"

#include <unistd.h>

#include <cstdlib>

#include <fmt/format.h>

namespace gazebank {
namespace fs = std::filesystem;

namespace {
// Set once, when a host program loads the library (before any thread looks it up).
fs::path& ExecutableDirOverride() {
  static fs::path dir;
  return dir;
}
}  // namespace

void SetExecutableDir(const fs::path& dir) { ExecutableDirOverride() = dir; }

fs::path ExecutableDir() {
  if (!ExecutableDirOverride().empty()) return ExecutableDirOverride();
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  return exe.parent_path();
}

std::optional<fs::path> InstalledDataDir(const std::string& relative, const std::string& marker) {
  const fs::path exe_dir = ExecutableDir();
  if (exe_dir.empty()) return std::nullopt;
  const fs::path dir = (exe_dir / relative).lexically_normal();
  std::error_code ec;
  if (!fs::exists(dir / marker, ec)) return std::nullopt;
  return dir;
}

StatusOr<fs::path> SiblingTool(const std::string& name, const std::string& subdir) {
  const fs::path exe_dir = ExecutableDir();
  if (exe_dir.empty()) return Status::Error("cannot find this program's folder (/proc/self/exe)");
  const fs::path installed = exe_dir / name;
  const fs::path built = (exe_dir / ".." / subdir / name).lexically_normal();
  for (const fs::path& p : {installed, built})
    if (::access(p.c_str(), X_OK) == 0) return p;
  return Status::Error(fmt::format("{} was not found beside this program (tried {} and {})", name,
                                   installed.string(), built.string()));
}

StatusOr<fs::path> UserCacheDir() {
  // The XDG specification: a relative XDG_CACHE_HOME is invalid and is ignored.
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg && fs::path(xdg).is_absolute())
    return fs::path(xdg) / "gazebank";
  if (const char* home = std::getenv("HOME"); home && *home)
    return fs::path(home) / ".cache" / "gazebank";
  return Status::Error(
      "no cache folder: neither XDG_CACHE_HOME (absolute) nor HOME is set; set one, or pass "
      "--bank FILE");
}

}  // namespace gazebank
