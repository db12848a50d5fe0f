// SPDX-License-Identifier: MIT
#include "synth/bank_workers.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/check.h"
#include "core/eye_crop.h"
#include "core/log.h"
#include "synth/bank_job.h"
#include "synth/gl_context.h"
#include "synth/model_pack.h"
#include "synth/render_job.h"

namespace gazebank::synth {
namespace {

using nlohmann::json;

// ---- rendered here ----

class LocalSource : public SampleSource {
 public:
  static StatusOr<std::unique_ptr<LocalSource>> Open(const BankJobOptions& o) {
    std::unique_ptr<LocalSource> s(new LocalSource(o));
    GB_ASSIGN_OR_RETURN(s->setup_, OpenRenderSetup(o.assets_dir, o.hdr_dir, o.preset));
    SampleSourceInfo& i = s->info_;
    i.pack_name = s->setup_.pack->name;
    i.pack_dir = s->setup_.pack_dir.string();
    i.pack_why = s->setup_.pack_why;
    i.environment_names = s->setup_.renderer->environment_names();
    i.gl_description = s->setup_.renderer->gl_description();
    return s;
  }
  const SampleSourceInfo& info() const override { return info_; }
  Status Render(const IndexSet& set, const Sink& sink) override {
    for (uint64_t i = set.start; i < set.end(); ++i) {
      if (!set.Contains(i)) continue;
      GB_ASSIGN_OR_RETURN(SourceSample s, RenderOne(i));
      GB_RETURN_IF_ERROR(sink(i, s));
    }
    return Status::Ok();
  }
  StatusOr<SourceSample> RenderOne(uint64_t index) {
    GB_ASSIGN_OR_RETURN(BankSample b, RenderBankSample(*setup_.renderer, *setup_.pack, o_, index,
                                                       info_.environment_names));
    auto norm = NormaliseCrop(b.crop);
    if (!norm.ok()) return norm.status().WithContext(fmt::format("sample {}", index));
    return SourceSample{b.record, std::move(*norm)};
  }

 private:
  explicit LocalSource(const BankJobOptions& o) : o_(o) {}
  BankJobOptions o_;
  RenderSetup setup_;
  SampleSourceInfo info_;
};

// ---- rendered by processes ----

// Parent -> worker: render the positions of this set's indices that are yours.
struct Command {
  uint64_t start, count;
  uint32_t shard_index, shard_count;
};
// Worker -> parent: a frame header, then `bytes` of payload.
enum FrameKind : uint32_t { kHello = 1, kSample = 2, kError = 3 };
struct FrameHeader {
  uint32_t kind, reserved;
  uint64_t index, bytes;
};

bool SendAll(int fd, const void* data, size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t k = send(fd, p, n, MSG_NOSIGNAL);  // EPIPE, not SIGPIPE, when the peer is gone
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k, n -= static_cast<size_t>(k);
  }
  return true;
}

bool ReadAll(int fd, void* data, size_t n) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    const ssize_t k = read(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;  // end of stream or error
    p += k, n -= static_cast<size_t>(k);
  }
  return true;
}

bool SendFrame(int fd, FrameKind kind, uint64_t index, const void* a, size_t a_bytes,
               const void* b = nullptr, size_t b_bytes = 0) {
  const FrameHeader h{kind, 0, index, a_bytes + b_bytes};
  return SendAll(fd, &h, sizeof h) && SendAll(fd, a, a_bytes) &&
         (b_bytes == 0 || SendAll(fd, b, b_bytes));
}

// A render process: opens its own renderer, then renders positions k, k + n, ... of each
// commanded set until its socket closes. It never returns.
[[noreturn]] void WorkerMain(int fd, int k, int n, const BankJobOptions& o) {
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  OneRasterThreadPerContext();
  auto fail = [fd](const std::string& message) {
    SendFrame(fd, kError, 0, message.data(), message.size());
    _exit(1);
  };
  auto local = LocalSource::Open(o);
  if (!local.ok()) fail(local.status().message());
  LocalSource& source = **local;
  const SampleSourceInfo& info = source.info();
  const std::string hello = json{
      {"pack_name", info.pack_name},
      {"pack_dir", info.pack_dir},
      {"pack_why", info.pack_why},
      {"environments", info.environment_names},
      {"gl",
       info.gl_description}}.dump();
  if (!SendFrame(fd, kHello, 0, hello.data(), hello.size())) _exit(1);
  for (Command c; ReadAll(fd, &c, sizeof c);) {
    const IndexSet set{c.start, c.count, static_cast<int>(c.shard_index),
                       static_cast<int>(c.shard_count)};
    uint64_t position = 0;
    for (uint64_t i = set.start; i < set.end(); ++i) {
      if (!set.Contains(i) || position++ % n != static_cast<uint64_t>(k)) continue;
      auto s = source.RenderOne(i);
      if (!s.ok()) fail(s.status().message());
      const cv::Mat1f& m = s->normalised;
      GB_CHECK(m.isContinuous());
      if (!SendFrame(fd, kSample, i, &s->record, sizeof s->record, m.data,
                     m.total() * sizeof(float)))
        _exit(1);  // the parent has gone or given up
    }
  }
  _exit(0);
}

class ProcessSource : public SampleSource {
 public:
  static StatusOr<std::unique_ptr<SampleSource>> Open(const BankJobOptions& o, int n) {
    std::unique_ptr<ProcessSource> s(new ProcessSource(o.crop.size));
    std::fflush(nullptr);  // nothing buffered is written twice
    for (int k = 0; k < n; ++k) {
      int sv[2];
      if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
        return Status::Error(fmt::format("socketpair: {}", std::strerror(errno)));
      const pid_t pid = fork();
      if (pid < 0) {
        close(sv[0]), close(sv[1]);
        return Status::Error(fmt::format("fork: {}", std::strerror(errno)));
      }
      if (pid == 0) {
        close(sv[0]);
        for (int fd : s->fds_) close(fd);
        WorkerMain(sv[1], k, n, o);
      }
      close(sv[1]);
      s->pids_.push_back(pid);
      s->fds_.push_back(sv[0]);
    }
    for (int k = 0; k < n; ++k) {
      GB_ASSIGN_OR_RETURN(std::string hello, s->ReadFrame(k, kHello, 0));
      const json h = json::parse(hello, nullptr, /*allow_exceptions=*/false);
      if (!h.is_object()) return Status::Error(fmt::format("render process {}: bad hello", k));
      SampleSourceInfo i;
      i.pack_name = h.value("pack_name", "");
      i.pack_dir = h.value("pack_dir", "");
      i.pack_why = h.value("pack_why", "");
      i.environment_names = h.value("environments", std::vector<std::string>{});
      i.gl_description = h.value("gl", "");
      i.processes = n;
      if (k == 0) {
        s->info_ = i;
      } else if (i.pack_name != s->info_.pack_name ||
                 i.environment_names != s->info_.environment_names) {
        return Status::Error("the render processes opened different packs or panoramas");
      }
    }
    return std::unique_ptr<SampleSource>(std::move(s));
  }

  ~ProcessSource() override {
    for (int fd : fds_) close(fd);  // a worker reading its next command ends
    for (pid_t pid : pids_) {
      if (pid <= 0) continue;  // already waited for
      kill(pid, SIGTERM);      // one still rendering, or stuck
      int status = 0;
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
    }
  }

  const SampleSourceInfo& info() const override { return info_; }

  Status Render(const IndexSet& set, const Sink& sink) override {
    const Command c{set.start, set.count, static_cast<uint32_t>(set.shard_index),
                    static_cast<uint32_t>(set.shard_count)};
    for (size_t k = 0; k < fds_.size(); ++k)
      if (!SendAll(fds_[k], &c, sizeof c)) return Ended(static_cast<int>(k));
    const size_t n = fds_.size();
    const size_t floats = static_cast<size_t>(crop_.area());
    uint64_t position = 0;
    for (uint64_t i = set.start; i < set.end(); ++i) {
      if (!set.Contains(i)) continue;
      const int k = static_cast<int>(position++ % n);
      GB_ASSIGN_OR_RETURN(std::string payload, ReadFrame(k, kSample, i));
      if (payload.size() != sizeof(BankRecord) + floats * sizeof(float))
        return Status::Error(
            fmt::format("render process {}: sample {} has {} bytes", k, i, payload.size()));
      SourceSample s;
      std::memcpy(&s.record, payload.data(), sizeof s.record);
      s.normalised.create(crop_);
      std::memcpy(s.normalised.data, payload.data() + sizeof s.record, floats * sizeof(float));
      GB_RETURN_IF_ERROR(sink(i, s));
    }
    return Status::Ok();
  }

 private:
  explicit ProcessSource(cv::Size crop) : crop_(crop) {}

  // The next frame of worker k, which must be of `kind` (and for samples, of `index`).
  StatusOr<std::string> ReadFrame(int k, FrameKind kind, uint64_t index) {
    FrameHeader h{};
    if (!ReadAll(fds_[k], &h, sizeof h)) return Ended(k);
    constexpr uint64_t kMaxFrameBytes = 1 << 26;
    if (h.bytes > kMaxFrameBytes)
      return Status::Error(fmt::format("render process {}: a frame of {} bytes", k, h.bytes));
    std::string payload(h.bytes, '\0');
    if (!ReadAll(fds_[k], payload.data(), payload.size())) return Ended(k);
    if (h.kind == kError) return Status::Error(payload);
    if (h.kind != kind || (kind == kSample && h.index != index))
      return Status::Error(fmt::format("render process {}: expected sample {}, got frame {} of {}",
                                       k, index, h.kind, h.index));
    return payload;
  }

  // Worker k's stream ended early: how it ended.
  Status Ended(int k) {
    int status = 0;
    const pid_t pid = pids_[k];
    std::string how = "ended its stream";
    if (waitpid(pid, &status, 0) == pid) {
      pids_[k] = -1;
      if (WIFSIGNALED(status))
        how = fmt::format("was killed by signal {} ({})", WTERMSIG(status),
                          strsignal(WTERMSIG(status)));
      else if (WIFEXITED(status))
        how = fmt::format("exited with status {}", WEXITSTATUS(status));
    }
    return Status::Error(fmt::format("render process {} {} before its samples were in", k, how));
  }

  cv::Size crop_;
  std::vector<pid_t> pids_;
  std::vector<int> fds_;
  SampleSourceInfo info_;
};

}  // namespace

StatusOr<std::unique_ptr<SampleSource>> OpenSampleSource(const BankJobOptions& o, int processes) {
  if (processes > 1 && GlContext::UsedInProcess()) {
    GB_LOG_INFO(
        "rendering on this thread: this process has used EGL, so it cannot fork {} "
        "render processes",
        processes);
    processes = 1;
  }
  if (processes > 1) return ProcessSource::Open(o, processes);
  GB_ASSIGN_OR_RETURN(std::unique_ptr<LocalSource> local, LocalSource::Open(o));
  return std::unique_ptr<SampleSource>(std::move(local));
}

}  // namespace gazebank::synth
