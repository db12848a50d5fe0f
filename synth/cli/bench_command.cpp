// SPDX-License-Identifier: MIT
// `gazebank-synth bench`: median ms/image per preset and size (synth/bench.h), as a table.
#include <fmt/format.h>

#include "core/exit_code.h"
#include "synth/bench.h"
#include "synth/cli/commands.h"

namespace gazebank::synth::cli {
namespace {

StatusOr<ExitCode> RunBenchCommand(const BenchOptions& o) {
  GB_ASSIGN_OR_RETURN(const BenchResult result, RunBench(o));
  fmt::print("renderer: {}\n", result.gl_description);
  fmt::print("| preset | size | render ms (median) | render + save ms (median) | n |\n");
  fmt::print("| --- | --- | --- | --- | --- |\n");
  for (const BenchRow& row : result.rows)
    fmt::print("| {} | {}x{} | {:.1f} | {} | {} |\n", row.preset, row.size.width, row.size.height,
               row.render_ms_median,
               row.render_save_ms_median > 0 ? fmt::format("{:.1f}", row.render_save_ms_median)
                                             : std::string("-"),
               row.samples);
  return kExitOk;
}

}  // namespace

Runner RegisterBench(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  auto* cmd = app.add_subcommand("bench", "median ms/image per preset at 400x300 and crop size");
  cmd->add_option("--samples", o->samples, "timed images per setting")->capture_default_str();
  cmd->add_option("--assets", o->assets_dir, kAssetsHelp);
  return [o] { return ExitCodeOf(RunBenchCommand(*o)); };
}

}  // namespace gazebank::synth::cli
