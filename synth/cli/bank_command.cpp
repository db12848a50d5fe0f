// SPDX-License-Identifier: MIT
// `gazebank-synth bank` (render crops straight into a bank, synth/bank_job.h) and `bank-merge`
// (join shard banks, core/bank.h).
#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/bank.h"
#include "core/exit_code.h"
#include "core/log.h"
#include "synth/bank_job.h"
#include "synth/cli/commands.h"

namespace gazebank::synth::cli {
namespace {

struct BankFlags {
  std::string out, crop = "paper", descriptor = kDefaultBankDescriptor;
  DistributionFlags distribution;
  BankJobOptions job;
};

// The flags' values as the job takes them; errors name the flag.
Status ParseFlags(const BankFlags& f, BankJobOptions* job) {
  *job = f.job;
  job->out = f.out;
  job->hdr_dir = f.distribution.hdr;
  job->assets_dir = f.distribution.assets;
  GB_RETURN_IF_ERROR(f.distribution.Parse(&job->indices, &job->scene, &job->preset));
  job->seed = f.distribution.seed;
  GB_ASSIGN_OR_RETURN(job->crop, CropGeometry::Parse(f.crop).WithContext("--crop"));
  GB_ASSIGN_OR_RETURN(job->descriptor,
                      DescriptorSpec::Parse(f.descriptor).WithContext("--descriptor"));
  return Status::Ok();
}

StatusOr<ExitCode> RunBank(const BankFlags& f) {
  BankJobOptions job;
  if (Status st = ParseFlags(f, &job); !st.ok()) return UsageError(st);
  GB_ASSIGN_OR_RETURN(const BankJobResult result, RunBankJob(job));
  GB_LOG_INFO("{}: rendered {}, kept {} from an earlier run, in {:.1f} s ({:.2f} ms/sample){}",
              job.out.string(), result.rendered, result.reused, result.seconds,
              result.rendered ? 1000.0 * result.seconds / result.rendered : 0.0,
              result.complete ? "" : "; not complete yet");
  return result.complete ? kExitOk : kExitIncomplete;
}

struct MergeFlags {
  std::vector<std::string> inputs;
  std::string out;
};

StatusOr<ExitCode> RunBankMerge(const MergeFlags& f) {
  // The merged bank covers the union of the ranges the inputs declare (shards of one range, or
  // consecutive ranges), as one shard 0/1.
  uint64_t lo = UINT64_MAX, hi = 0;
  for (const std::string& in : f.inputs) {
    GB_ASSIGN_OR_RETURN(auto bank, Bank::Open(in, /*verify_payload=*/false));
    GB_ASSIGN_OR_RETURN(const IndexSet set,
                        IndexSet::FromJson(bank->info().metadata.value("indices", nlohmann::json()))
                            .WithContext(in));
    lo = std::min(lo, set.start);
    hi = std::max(hi, set.end());
  }
  const IndexSet expected{lo, hi - lo, 0, 1};
  GB_ASSIGN_OR_RETURN(const MergeResult merged,
                      MergeBanks({f.inputs.begin(), f.inputs.end()}, f.out, expected));
  GB_LOG_INFO("{}: {} samples (indices {}..{}) from {} shards", f.out, merged.count, expected.start,
              expected.end() - 1, f.inputs.size());
  return kExitOk;
}

}  // namespace

Runner RegisterBank(CLI::App& app) {
  auto f = std::make_shared<BankFlags>();
  auto* cmd = app.add_subcommand(
      "bank", "render aligned eye crops straight into a bank file (no full images)");
  cmd->add_option("--out", f->out, "bank file to write")->required();
  f->distribution.preset = "fast";
  f->distribution.Add(cmd);
  cmd->add_option("--crop", f->crop, "crop geometry: paper, mpiigaze or WxH:mx,my,lx,ly")
      ->capture_default_str();
  cmd->add_option("--descriptor", f->descriptor,
                  "what the tracker matches this bank with, recorded in its metadata: raw (the "
                  "paper's pixels), bandpass:H or bandpass:L,H")
      ->capture_default_str();
  cmd->add_option("--supersample", f->job.supersample, "canvas = crop size x this")
      ->capture_default_str();
  cmd->add_option("--chunk", f->job.chunk, "samples per resumable chunk")->capture_default_str();
  cmd->add_option("--max-chunks", f->job.max_chunks,
                  "stop after rendering this many chunks; rerun to continue (0 = no limit)")
      ->capture_default_str();
  return [f] { return ExitCodeOf(RunBank(*f)); };
}

Runner RegisterBankMerge(CLI::App& app) {
  auto f = std::make_shared<MergeFlags>();
  auto* cmd = app.add_subcommand(
      "bank-merge", "join shard banks into one, checking that together they cover every index");
  cmd->add_option("inputs", f->inputs, "shard bank files")->required();
  cmd->add_option("--out", f->out, "merged bank file")->required();
  return [f] { return ExitCodeOf(RunBankMerge(*f)); };
}

}  // namespace gazebank::synth::cli
