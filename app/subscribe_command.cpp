// SPDX-License-Identifier: MIT
// `gazebank subscribe --from ENDPOINT [--count N] [--timeout-s T]`: prints the gaze messages that
// `track --publish` / `live --publish` send (tracker/outputs/publisher.h), one JSON object a line,
// to check a stream or to pipe it into another program.
#include <cstdio>
#include <string>

#include <fmt/format.h>

#include "app/commands.h"
#include "core/exit_code.h"
#include "core/log.h"
#include "tracker/outputs/publisher.h"

namespace gazebank::app {
namespace {

struct SubscribeFlags {
  std::string from;
  int64_t count = 0;      // 0: until the timeout
  double timeout_s = 10;  // with no message for this long, stop
  bool newest = false;
};

StatusOr<ExitCode> RunSubscribe(const SubscribeFlags& f) {
  GB_ASSIGN_OR_RETURN(auto sub, tracker::GazeSubscriber::Connect(f.from, f.newest));
  int64_t got = 0;
  while (f.count == 0 || got < f.count) {
    GB_ASSIGN_OR_RETURN(auto message, sub->Receive(static_cast<int>(f.timeout_s * 1000)));
    if (!message) break;
    fmt::print("{}\n", message->dump());
    std::fflush(stdout);
    ++got;
  }
  GB_LOG_INFO("received {} messages from {}", got, f.from);
  if (got == 0)
    return Status::Error(fmt::format("no message from {} within {} s", f.from, f.timeout_s));
  return kExitOk;
}

}  // namespace

Runner RegisterSubscribe(CLI::App& app) {
  auto f = std::make_shared<SubscribeFlags>();
  auto* cmd = app.add_subcommand("subscribe", "print the gaze stream of track/live --publish");
  cmd->add_option("--from", f->from, "the publisher's endpoint, e.g. tcp://127.0.0.1:5556")
      ->required();
  cmd->add_option("--count", f->count, "stop after this many messages (0: at the timeout)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--timeout-s", f->timeout_s, "stop when no message comes for this long")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--newest", f->newest,
                "keep only the newest unread message (a slow reader sees the current gaze, not a "
                "backlog)");
  return [f] { return ExitCodeOf(RunSubscribe(*f)); };
}

}  // namespace gazebank::app
