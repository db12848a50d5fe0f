// SPDX-License-Identifier: MIT
// `gazebank-synth interactive`: the paper's interactive mode in a window (synth/interactive.h).
#include "core/exit_code.h"
#include "synth/cli/commands.h"
#include "synth/interactive.h"

namespace gazebank::synth::cli {
namespace {

struct InteractiveFlags {
  InteractiveOptions options;
  std::string size = "800x600", preset = "balanced", out = "out/interactive", screenshot;
};

StatusOr<ExitCode> RunInteractiveCommand(const InteractiveFlags& f) {
  InteractiveOptions o = f.options;
  auto size = ParseSizeFlag(f.size, "--size");
  if (!size.ok()) return UsageError(size.status());
  o.size = *size;
  auto preset = ParsePreset(f.preset);
  if (!preset.ok()) return UsageError(preset.status().WithContext("--preset"));
  o.preset = *preset;
  o.out_dir = f.out;
  o.screenshot = f.screenshot;
  GB_RETURN_IF_ERROR(RunInteractive(o));
  return kExitOk;
}

}  // namespace

Runner RegisterInteractive(CLI::App& app) {
  auto f = std::make_shared<InteractiveFlags>();
  auto* cmd = app.add_subcommand(
      "interactive",
      "a window: left drag = camera, middle drag = gaze, wheel = zoom, R new, S save");
  cmd->add_option("--assets", f->options.assets_dir, kAssetsHelp);
  cmd->add_option("--size", f->size, "window size WxH")->capture_default_str();
  cmd->add_option("--preset", f->preset, "fast, balanced or full")->capture_default_str();
  cmd->add_option("--seed", f->options.seed, "random seed")->capture_default_str();
  cmd->add_option("--out", f->out, "where S saves images + JSON")->capture_default_str();
  cmd->add_option("--keys", f->options.keys, "keys pressed at start, e.g. RRS (for scripts)");
  cmd->add_option("--screenshot", f->screenshot, "save the window as PNG after --frames, exit");
  cmd->add_option("--frames", f->options.frames, "frames before --screenshot")
      ->capture_default_str();
  return [f] { return ExitCodeOf(RunInteractiveCommand(*f)); };
}

}  // namespace gazebank::synth::cli
