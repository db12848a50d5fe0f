// SPDX-License-Identifier: MIT
// gazebank-synth: renders UnityEyes-style eye-region images with metadata, and banks of eye
// crops. Subcommands live in synth/cli/*_command.cpp; the work is in the synth library.
#include <CLI/CLI.hpp>

#include <map>

#include "core/exit_code.h"
#include "core/log.h"
#include "core/version.h"
#include "synth/cli/commands.h"

int main(int argc, char** argv) {
  namespace cli = gazebank::synth::cli;
  CLI::App app{"gazebank-synth: render synthetic eye images (UnityEyes, Wood et al. ETRA 2016)"};
  app.set_version_flag("--version", "gazebank-synth " + gazebank::GazebankVersion());
  app.require_subcommand(1);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "more log output");
  std::map<CLI::App*, cli::Runner> runners;
  auto add = [&](cli::Runner r) { runners[app.get_subcommands({}).back()] = std::move(r); };
  add(cli::RegisterRender(app));
  add(cli::RegisterBank(app));
  add(cli::RegisterBankMerge(app));
  add(cli::RegisterBankDefault(app));
#ifdef GAZEBANK_HAVE_INTERACTIVE
  add(cli::RegisterInteractive(app));
#endif
  add(cli::RegisterBench(app));
  add(cli::RegisterPack(app));
  CLI11_PARSE(app, argc, argv);
  gazebank::InitLogging(verbose ? gazebank::LogLevel::kVerbose : gazebank::LogLevel::kNormal);
  for (auto* sub : app.get_subcommands()) return runners.at(sub)();
  return gazebank::kExitUsage;
}
