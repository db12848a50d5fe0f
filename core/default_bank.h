// SPDX-License-Identifier: MIT
// The default bank: the one recipe that `gazebank live` and `track` use when no --bank is given,
// that `gazebank bank-default` and `gazebank-synth bank-default` print and render, that
// scripts/demo uses, and that the tests' shared bank follows (with fewer samples). One default
// bank per eye model pack, kept in the user's cache (core/paths.h):
//   $XDG_CACHE_HOME/gazebank/banks/webcam-paper-20k-<pack>.bank
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "core/status.h"

namespace gazebank {

struct BankRecipe {
  uint64_t count = 20000;        // samples (indices 1..count)
  uint64_t seed = 1;             // every draw is a function of (seed, index)
  std::string scene = "webcam";  // people at a laptop or desktop webcam, with its capture model
  std::string preset = "fast";   // render preset (fast is what a 2-core laptop renders in minutes)
  std::string crop = "paper";    // the paper's 60x36 crop geometry
  // Samples per resumable chunk: an interrupted render loses at most one chunk (about 4 s at the
  // 135 samples/s measured on 2 cores). Not part of the bank: any chunking renders the same bank.
  uint64_t chunk = 500;
  // The match descriptor is the bank command's default (synth/bank_job.h).
};

// The recipe; GAZEBANK_DEFAULT_BANK_COUNT=N makes it N samples (for tests and quick trials: the
// file name carries the size, so a smaller bank never stands in for the real default).
BankRecipe DefaultBankRecipe();

// "webcam-paper-20k-unityeyes.bank": the scene, crop, size and pack, so banks of other recipes
// or packs never collide.
std::string BankRecipeFileName(const BankRecipe& recipe, const std::string& pack);

// UserCacheDir()/banks/<BankRecipeFileName(DefaultBankRecipe(), pack)>.
StatusOr<std::filesystem::path> DefaultBankPath(const std::string& pack);

}  // namespace gazebank
