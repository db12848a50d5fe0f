// SPDX-License-Identifier: MIT
// The exit codes of `gazebank` and `gazebank-synth`, and the one place a command's failure is
// reported. A command's body returns StatusOr<ExitCode>: an error Status is a failure the user can
// act on (its message names the file, key or flag) and is logged once, here, at the edge.
#pragma once

#include <string>

#include "core/status.h"

namespace gazebank {

enum ExitCode : int {
  kExitOk = 0,
  // Bad input or a runtime failure: a missing or corrupt file, no camera, no EGL, nothing usable
  // in the input. Nothing half-written is left behind.
  kExitFailure = 1,
  // Bad flags or flag values (CLI11's own parse errors exit with its codes, 100 and up).
  kExitUsage = 2,
  // The job stopped before the end and can be resumed or rerun: a bank job stopped by
  // --max-chunks, or an input that failed part-way (the outputs up to there are valid).
  kExitIncomplete = 3,
};

// Logs `status` as an error and returns kExitUsage: for a flag whose value is wrong.
ExitCode UsageError(const Status& status);
// Logs the failure of a command (if any) and gives the process's exit code.
int ExitCodeOf(const StatusOr<ExitCode>& result);
// Logs `status` (an error) and returns kExitFailure.
int Fail(const Status& status);

}  // namespace gazebank
