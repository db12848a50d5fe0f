// SPDX-License-Identifier: MIT
#include "core/default_bank.h"

#include <cstdlib>

#include <fmt/format.h>

#include "core/index_set.h"
#include "core/log.h"

#include "core/paths.h"

namespace gazebank {

BankRecipe DefaultBankRecipe() {
  BankRecipe r;
  if (const char* env = std::getenv("GAZEBANK_DEFAULT_BANK_COUNT"); env && *env) {
    auto n = ParseUnsigned(env, kMaxJobSamples);
    if (n.ok() && *n > 0)
      r.count = *n;
    else
      GB_LOG_WARN("GAZEBANK_DEFAULT_BANK_COUNT={} is not a positive count; using {}", env, r.count);
  }
  return r;
}

std::string BankRecipeFileName(const BankRecipe& r, const std::string& pack) {
  const std::string size =
      r.count % 1000 == 0 ? fmt::format("{}k", r.count / 1000) : fmt::format("{}", r.count);
  return fmt::format("{}-{}-{}-{}.bank", r.scene, r.crop, size, pack);
}

StatusOr<std::filesystem::path> DefaultBankPath(const std::string& pack) {
  GB_ASSIGN_OR_RETURN(const std::filesystem::path cache, UserCacheDir());
  return cache / "banks" / BankRecipeFileName(DefaultBankRecipe(), pack);
}

}  // namespace gazebank
