// SPDX-License-Identifier: MIT
// `gazebank-synth bank` (render crops straight into a bank, synth/bank_job.h), `bank-default`
// (the default bank's recipe, core/default_bank.h) and `bank-merge` (join shard banks,
// core/bank.h).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "core/bank.h"
#include "core/default_bank.h"
#include "core/exit_code.h"
#include "core/file_io.h"
#include "core/json_limits.h"
#include "core/log.h"
#include "core/paths.h"
#include "synth/bank_job.h"
#include "synth/cli/commands.h"
#include "synth/model_pack.h"

namespace gazebank::synth::cli {
namespace {

struct BankFlags {
  std::string out, crop = "paper", descriptor = kDefaultBankDescriptor, corners = "lid-margin";
  std::string scene_description;  // a JSON file to record in the metadata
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
  job->corners = f.corners == "canthi" ? CornerConvention::kCanthi : CornerConvention::kLidMargin;
  if (!f.scene_description.empty()) {
    GB_ASSIGN_OR_RETURN(const std::string text,
                        ReadFile(f.scene_description).WithContext("--scene-description"));
    GB_ASSIGN_OR_RETURN(
        job->scene_description,
        ParseJsonLimited(text, f.scene_description).WithContext("--scene-description"));
    if (!job->scene_description.is_object())
      return Status::Error(
          fmt::format("--scene-description: {} is not a JSON object", f.scene_description));
  }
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

constexpr const char* kRenderProcessesHelp =
    "render processes, one GL context each (0 = one per CPU core, 1 = render in this process); "
    "the bank's bytes do not depend on it";

struct BankDefaultFlags {
  std::string assets, out;
  uint64_t count = 0;  // 0: the recipe's
  int max_chunks = 0, processes = 0;
  bool path_only = false, refresh = false;
};

StatusOr<ExitCode> RunBankDefault(const BankDefaultFlags& f) {
  GB_ASSIGN_OR_RETURN(const PackChoice choice, FindEyeModelPack(f.assets));
  GB_ASSIGN_OR_RETURN(const std::string pack, ReadEyeModelPackName(choice.dir));
  BankRecipe recipe = DefaultBankRecipe();
  if (f.count > 0) recipe.count = f.count;
  std::filesystem::path out = f.out;
  if (out.empty()) {
    GB_ASSIGN_OR_RETURN(out, RecipeBankPath(recipe, f.assets));
  }
  if (f.path_only) {
    std::printf("%s\n", out.c_str());
    return kExitOk;
  }
  if (f.refresh) {
    std::error_code ec;
    std::filesystem::remove_all(out.string() + ".parts", ec);
    if (std::filesystem::remove(out, ec))
      GB_LOG_INFO("removed {}; rendering it again", out.string());
  }
  GB_LOG_INFO(
      "default bank for the {} pack: {} ({} samples, seed {}, scene {}, preset {}, crop {})", pack,
      out.string(), recipe.count, recipe.seed, recipe.scene, recipe.preset, recipe.crop);
  GB_ASSIGN_OR_RETURN(BankJobOptions job, RecipeJob(recipe, f.assets, out));
  job.max_chunks = f.max_chunks;
  job.processes = f.processes;
  GB_ASSIGN_OR_RETURN(const BankJobResult result, RunBankJob(job));
  if (result.rendered > 0)
    GB_LOG_INFO("{}: rendered {}, kept {} from an earlier run, in {:.1f} s", out.string(),
                result.rendered, result.reused, result.seconds);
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
  cmd->add_option("--corners", f->corners,
                  "which points of the eye the crop's corners are: lid-margin (the lid margin's "
                  "medial end) or canthi (the medial canthus, medial of the caruncle; "
                  "docs/results/vergence.md)")
      ->check(CLI::IsMember({"lid-margin", "canthi"}))
      ->capture_default_str();
  cmd->add_option("--supersample", f->job.supersample, "canvas = crop size x this")
      ->capture_default_str();
  cmd->add_option("--scene-description", f->scene_description,
                  "a JSON object (the scene a bank is adapted to, `gazebank bank-adapt`) to "
                  "record in the bank's metadata as \"scene\"");
  cmd->add_option("--chunk", f->job.chunk, "samples per resumable chunk")
      ->check(UnsignedAtMost(kMaxJobSamples))
      ->capture_default_str();
  cmd->add_option("--max-chunks", f->job.max_chunks,
                  "stop after rendering this many chunks; rerun to continue (0 = no limit)")
      ->capture_default_str();
  f->job.processes = 0;  // one per core
  cmd->add_option("--processes", f->job.processes, kRenderProcessesHelp)->capture_default_str();
  return [f] { return ExitCodeOf(RunBank(*f)); };
}

Runner RegisterBankDefault(CLI::App& app) {
  auto f = std::make_shared<BankDefaultFlags>();
  const BankRecipe r = DefaultBankRecipe();
  auto* cmd = app.add_subcommand(
      "bank-default",
      fmt::format("render the default bank ({} samples, --scene {}, --preset {}, --crop {}, seed "
                  "{}) into the user's cache, resuming an interrupted run; --path prints where",
                  r.count, r.scene, r.preset, r.crop, r.seed));
  cmd->add_option("--assets", f->assets, kAssetsHelp);
  cmd->add_flag("--path", f->path_only, "only print the bank's path");
  cmd->add_flag("--refresh", f->refresh, "render it again from scratch");
  cmd->add_option("--count", f->count, "samples, instead of the recipe's (a smaller test bank)")
      ->check(UnsignedAtMost(kMaxJobSamples));
  cmd->add_option("--out", f->out, "bank file, instead of the one in the cache");
  cmd->add_option("--max-chunks", f->max_chunks,
                  fmt::format("stop after rendering this many chunks of {} samples; rerun to "
                              "continue (0 = no limit)",
                              r.chunk))
      ->capture_default_str();
  cmd->add_option("--processes", f->processes, kRenderProcessesHelp)->capture_default_str();
  return [f] { return ExitCodeOf(RunBankDefault(*f)); };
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
