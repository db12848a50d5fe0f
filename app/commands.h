// SPDX-License-Identifier: MIT
// The `gazebank` CLI's subcommands. Each Register* adds one subcommand to the CLI11 app and returns
// the function that runs it; argv is parsed only in this layer.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace gazebank::app {

using Runner = std::function<int()>;

Runner RegisterInspect(CLI::App& app);
Runner RegisterBankBuild(CLI::App& app);
Runner RegisterBankInfo(CLI::App& app);
Runner RegisterBankDefault(CLI::App& app);  // app/default_bank.cpp
Runner RegisterIndexBuild(CLI::App& app);
Runner RegisterEval(CLI::App& app);
Runner RegisterBench(CLI::App& app);
Runner RegisterTrack(CLI::App& app);
Runner RegisterDevices(CLI::App& app);
Runner RegisterSubscribe(CLI::App& app);
Runner RegisterHeatmap(CLI::App& app);
Runner RegisterLive(CLI::App& app);       // only with GAZEBANK_HAVE_WINDOW
Runner RegisterCalibrate(CLI::App& app);  // only with GAZEBANK_HAVE_WINDOW

}  // namespace gazebank::app
