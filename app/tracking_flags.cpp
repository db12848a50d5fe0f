// SPDX-License-Identifier: MIT
#include "app/tracking_flags.h"

#include "app/commands.h"
#include "app/default_bank.h"

namespace gazebank::app {

void TrackingBankFlags::Add(CLI::App* cmd) {
  InGroup(cmd, kBankGroup, [&] {
    cmd->add_option("--bank", bank,
                    "bank file (default: the default bank, rendered once; gazebank bank-default)");
    AddDefaultBankAssetsFlag(cmd, &assets);
    cmd->add_option("--k", k, "neighbours blended per eye")->capture_default_str();
    index.Add(cmd, IndexFlags::Scope::kTracking);
    pose_match.Add(cmd);
  });
}

}  // namespace gazebank::app
