// SPDX-License-Identifier: MIT
// The default bank, as `gazebank` uses it (core/default_bank.h holds the recipe): `track` and
// `live` with no --bank, and `gazebank bank-default`. Rendering is the synthesizer's job and the
// app never links it (DESIGN.md layers), so these run the sibling tool `gazebank-synth
// bank-default`, found beside this program (installed) or in the build tree, with the user's
// terminal: its progress bar, estimate and log show as they would from the tool itself.
#pragma once

#include <CLI/CLI.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "core/status.h"

namespace gazebank::app {

// Runs `gazebank-synth ARGS...` and waits. With `stdout_text`, its standard output is captured
// there instead of shown. Returns its exit code; an error when it cannot be started or was
// killed by a signal.
StatusOr<int> RunSynth(const std::vector<std::string>& args, std::string* stdout_text = nullptr);

// Where the default bank for `assets` (auto, builtin, unityeyes or a pack folder) lives.
StatusOr<std::filesystem::path> DefaultBankFor(const std::string& assets);

// The default bank for `assets`, rendered first when it is not complete yet (once, resumably:
// an interrupted render continues where it stopped on the next call). Says what it does.
StatusOr<std::filesystem::path> EnsureDefaultBank(const std::string& assets);

// `bank` when given, else EnsureDefaultBank(assets); --assets with --bank is refused (the bank
// already fixes the pack).
StatusOr<std::string> BankOrDefault(const std::string& bank, const std::string& assets);

// Adds --assets to `track` and `live` (which pack's default bank to use when --bank is absent).
void AddDefaultBankAssetsFlag(CLI::App* cmd, std::string* assets);

}  // namespace gazebank::app
