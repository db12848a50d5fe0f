// SPDX-License-Identifier: MIT
#include "core/exit_code.h"

#include "core/log.h"

namespace gazebank {

ExitCode UsageError(const Status& status) {
  GB_LOG_ERROR("{}", status.message());
  return kExitUsage;
}

int ExitCodeOf(const StatusOr<ExitCode>& result) {
  if (result.ok()) return *result;
  return Fail(result.status());
}

int Fail(const Status& status) {
  GB_LOG_ERROR("{}", status.message());
  return kExitFailure;
}

}  // namespace gazebank
