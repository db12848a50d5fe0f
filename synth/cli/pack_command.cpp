// SPDX-License-Identifier: MIT
// `gazebank-synth pack`: which eye model pack a command would use, and why (synth/model_pack.h).
#include <cstdio>

#include "core/exit_code.h"
#include "synth/cli/commands.h"
#include "synth/model_pack.h"

namespace gazebank::synth::cli {
namespace {

struct PackFlags {
  std::string assets;
  bool name_only = false;
};

StatusOr<ExitCode> RunPack(const PackFlags& f) {
  GB_ASSIGN_OR_RETURN(const PackChoice choice, FindEyeModelPack(f.assets));
  GB_ASSIGN_OR_RETURN(const EyeModelPack pack, LoadEyeModelPack(choice.dir));
  if (f.name_only) {
    std::printf("%s\n", pack.name.c_str());
  } else {
    std::printf(
        "pack: %s\nfolder: %s\nwhy: %s\nshape: %zu vertices, %zu components\n"
        "textures: %zu skins, %zu irises\n",
        pack.name.c_str(), choice.dir.c_str(), choice.why.c_str(), pack.shape.mean.size(),
        pack.shape.num_components(), pack.skins.size(), pack.irises.size());
  }
  return kExitOk;
}

}  // namespace

Runner RegisterPack(CLI::App& app) {
  auto f = std::make_shared<PackFlags>();
  auto* cmd = app.add_subcommand(
      "pack", "which eye model pack a command would use, and why (--name-only for scripts)");
  cmd->add_option("--assets", f->assets, kAssetsHelp);
  cmd->add_flag("--name-only", f->name_only, "print only the pack's name");
  return [f] { return ExitCodeOf(RunPack(*f)); };
}

}  // namespace gazebank::synth::cli
