// SPDX-License-Identifier: MIT
// gazebank: the gaze tracker's command line. Subcommands live in app/*_command.cpp.
#include <CLI/CLI.hpp>

#include <map>
#include <string>

#include "app/commands.h"
#include "core/log.h"
#include "core/version.h"

int main(int argc, char** argv) {
  CLI::App app{"gazebank: appearance-based gaze estimation against a bank of rendered eyes"};
  app.set_version_flag("--version", "gazebank " + gazebank::GazebankVersion());
  app.require_subcommand(1);
  bool verbose = false, quiet = false;
  app.add_flag("-v,--verbose", verbose, "more log output");
  app.add_flag("-q,--quiet", quiet, "warnings and errors only");
  std::map<CLI::App*, gazebank::app::Runner> runners;
  auto add = [&](gazebank::app::Runner r) {
    runners[app.get_subcommands({}).back()] = std::move(r);
  };
  add(gazebank::app::RegisterInspect(app));
  add(gazebank::app::RegisterBankBuild(app));
  add(gazebank::app::RegisterBankInfo(app));
  add(gazebank::app::RegisterBankDefault(app));
  add(gazebank::app::RegisterBankAdapt(app));
  add(gazebank::app::RegisterIndexBuild(app));
  add(gazebank::app::RegisterEval(app));
  add(gazebank::app::RegisterBench(app));
  add(gazebank::app::RegisterTrack(app));
  add(gazebank::app::RegisterDevices(app));
  add(gazebank::app::RegisterSubscribe(app));
  add(gazebank::app::RegisterHeatmap(app));
#ifdef GAZEBANK_HAVE_WINDOW
  add(gazebank::app::RegisterLive(app));
  add(gazebank::app::RegisterCalibrate(app));
#endif
  CLI11_PARSE(app, argc, argv);
  gazebank::InitLogging(quiet     ? gazebank::LogLevel::kQuiet
                        : verbose ? gazebank::LogLevel::kVerbose
                                  : gazebank::LogLevel::kNormal);
  for (auto* sub : app.get_subcommands()) return runners.at(sub)();
  return 2;
}
