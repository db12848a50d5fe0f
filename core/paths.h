// SPDX-License-Identifier: MIT
// Where an installed or built tool finds its own files and the user's cache.
//   - The running executable's folder (/proc/self/exe), so that tools find the built-in eye model
//     pack and their sibling tools relative to themselves, wherever the tree was installed.
//   - The installed data folder: <prefix>/share/gazebank, found from <prefix>/bin; absent when the
//     tool runs from a build tree.
//   - The user's cache ($XDG_CACHE_HOME/gazebank, else ~/.cache/gazebank), where default banks are
//     rendered once and kept (XDG Base Directory specification).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "core/status.h"

namespace gazebank {

// The folder of the running executable; empty when /proc/self/exe cannot be read. In a library
// loaded into another program (the Python module, whose executable is python3), the folder set by
// SetExecutableDir instead.
std::filesystem::path ExecutableDir();

// Makes ExecutableDir() return `dir` from now on: the folder the tools would be in (an install's
// bin folder, or a folder one below the build root), so that the data and the tools are found
// from there. Call it before anything looks for them (the Python module does, when imported).
void SetExecutableDir(const std::filesystem::path& dir);

// `<exe>/<relative>/` when it holds `marker` (a file that proves it is the data folder); nullopt
// otherwise. `relative` is the path from the installed bin folder to the data folder
// (e.g. "../share/gazebank").
std::optional<std::filesystem::path> InstalledDataDir(const std::string& relative,
                                                      const std::string& marker);

// A sibling tool: `<exe dir>/<name>` (installed beside this one), else
// `<exe dir>/../<subdir>/<name>` (the build tree's layout); an error names both places.
StatusOr<std::filesystem::path> SiblingTool(const std::string& name, const std::string& subdir);

// $XDG_CACHE_HOME/gazebank when XDG_CACHE_HOME is an absolute path, else $HOME/.cache/gazebank;
// an error when neither HOME nor XDG_CACHE_HOME is usable. Not created here.
StatusOr<std::filesystem::path> UserCacheDir();

}  // namespace gazebank
