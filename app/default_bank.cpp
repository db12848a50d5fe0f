// SPDX-License-Identifier: MIT
#include "app/default_bank.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <fmt/format.h>

#include "app/commands.h"
#include "core/exit_code.h"
#include "core/log.h"
#include "core/paths.h"

extern char** environ;

namespace gazebank::app {
namespace fs = std::filesystem;

StatusOr<int> RunSynth(const std::vector<std::string>& args, std::string* stdout_text) {
  GB_ASSIGN_OR_RETURN(const fs::path tool, SiblingTool("gazebank-synth", "synth"));
  std::vector<std::string> argv_strings = {tool.string()};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_strings) argv.push_back(a.data());
  argv.push_back(nullptr);

  int pipe_fds[2] = {-1, -1};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (stdout_text) {
    if (::pipe2(pipe_fds, O_CLOEXEC) != 0)
      return Status::Error(fmt::format("cannot make a pipe: {}", std::strerror(errno)));
    posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
  }
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, tool.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (stdout_text) ::close(pipe_fds[1]);
  if (rc != 0) {
    if (stdout_text) ::close(pipe_fds[0]);
    return Status::Error(fmt::format("cannot run {}: {}", tool.string(), std::strerror(rc)));
  }
  if (stdout_text) {
    stdout_text->clear();
    char buf[4096];
    for (ssize_t n; (n = ::read(pipe_fds[0], buf, sizeof buf)) != 0;) {
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) break;
      stdout_text->append(buf, static_cast<size_t>(n));
    }
    ::close(pipe_fds[0]);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return Status::Error(fmt::format("waiting for {} failed", tool.string()));
  if (WIFSIGNALED(status))
    return Status::Error(
        fmt::format("{} was stopped by signal {}", tool.filename().string(), WTERMSIG(status)));
  return WEXITSTATUS(status);
}

namespace {

// `gazebank-synth bank-default FLAGS... [--assets ASSETS]`'s arguments.
std::vector<std::string> BankDefaultArgs(std::vector<std::string> flags,
                                         const std::string& assets) {
  flags.insert(flags.begin(), "bank-default");
  if (!assets.empty()) flags.insert(flags.end(), {"--assets", assets});
  return flags;
}

}  // namespace

StatusOr<fs::path> DefaultBankFor(const std::string& assets) {
  std::string out;
  GB_ASSIGN_OR_RETURN(const int code, RunSynth(BankDefaultArgs({"--path"}, assets), &out));
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  if (code != 0 || out.empty())
    return Status::Error(
        "cannot tell where the default bank is (gazebank-synth bank-default "
        "--path failed; its message is above)");
  return fs::path(out);
}

StatusOr<fs::path> EnsureDefaultBank(const std::string& assets) {
  GB_ASSIGN_OR_RETURN(const fs::path path, DefaultBankFor(assets));
  std::error_code ec;
  // The bank job writes the bank only when it is complete (chunks live in BANK.parts meanwhile).
  if (fs::is_regular_file(path, ec)) {
    GB_LOG_INFO("no --bank given: using the default bank {}", path.string());
    return path;
  }
  const bool resuming = fs::is_directory(path.string() + ".parts", ec);
  GB_LOG_INFO(
      "no --bank given and the default bank is not rendered yet: {} it into {} (once; "
      "Ctrl-C stops it, and the next run continues where it stopped)",
      resuming ? "continuing to render" : "rendering", path.string());
  GB_ASSIGN_OR_RETURN(const int code, RunSynth(BankDefaultArgs({}, assets)));
  if (code != kExitOk || !fs::is_regular_file(path, ec))
    return Status::Error(fmt::format(
        "rendering the default bank did not finish (gazebank-synth exit {}); run the same command "
        "again to continue, or pass --bank FILE",
        code));
  return path;
}

StatusOr<std::string> BankOrDefault(const std::string& bank, const std::string& assets) {
  if (!bank.empty()) {
    if (!assets.empty())
      return Status::Error(
          "--assets chooses the default bank's pack; with --bank it has no use "
          "(the bank's pack is fixed when it is rendered)");
    return bank;
  }
  GB_ASSIGN_OR_RETURN(const fs::path path, EnsureDefaultBank(assets));
  return path.string();
}

void AddDefaultBankAssetsFlag(CLI::App* cmd, std::string* assets) {
  cmd->add_option("--assets", *assets,
                  "without --bank: whose default bank to use (auto, builtin, unityeyes or a pack "
                  "folder; `gazebank bank-default --path` says where it is)");
}

namespace {

struct BankDefaultFlags {
  std::string assets;
  bool path_only = false, refresh = false;
};

StatusOr<ExitCode> RunBankDefault(const BankDefaultFlags& f) {
  std::vector<std::string> flags;
  if (f.path_only) flags.push_back("--path");
  if (f.refresh) flags.push_back("--refresh");
  GB_ASSIGN_OR_RETURN(const int code, RunSynth(BankDefaultArgs(flags, f.assets)));
  return static_cast<ExitCode>(code);
}

}  // namespace

Runner RegisterBankDefault(CLI::App& app) {
  auto f = std::make_shared<BankDefaultFlags>();
  auto* cmd = app.add_subcommand(
      "bank-default",
      "the default bank that track and live use without --bank: render it (once, resumable), "
      "--path to print where it is, --refresh to render it again");
  cmd->add_option("--assets", f->assets,
                  "eye model pack: auto (UnityEyes when found, else built-in), builtin, unityeyes "
                  "or a pack folder");
  cmd->add_flag("--path", f->path_only, "only print the bank's path");
  cmd->add_flag("--refresh", f->refresh, "render it again from scratch");
  return [f] { return ExitCodeOf(RunBankDefault(*f)); };
}

}  // namespace gazebank::app
