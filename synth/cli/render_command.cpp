// SPDX-License-Identifier: MIT
// `gazebank-synth render`: images + UnityEyes JSON into a folder (synth/render_job.h).
#include "core/exit_code.h"
#include "core/log.h"
#include "synth/cli/commands.h"
#include "synth/render_job.h"

namespace gazebank::synth::cli {
namespace {

struct RenderFlags {
  std::string out, size = "400x300", eye = "left";
  std::string from_json, from_json_size = "800x600";
  DistributionFlags distribution;
  RenderJobOptions job;
};

StatusOr<EyeSide> ParseEyeSide(const std::string& eye) {
  if (eye == "left") return EyeSide::kLeft;
  if (eye == "right") return EyeSide::kRight;
  if (eye == "both") return EyeSide::kBoth;
  return Status::Error("--eye '" + eye + "': expected left, right or both");
}

// The flags' values as the job takes them; errors name the flag.
Status ParseFlags(const RenderFlags& f, RenderJobOptions* job) {
  *job = f.job;
  job->out_dir = f.out;
  job->hdr_dir = f.distribution.hdr;
  job->assets_dir = f.distribution.assets;
  GB_ASSIGN_OR_RETURN(job->size, ParseSizeFlag(f.size, "--size"));
  GB_RETURN_IF_ERROR(f.distribution.Parse(&job->indices, &job->scene, &job->preset));
  job->seed = f.distribution.seed;
  GB_ASSIGN_OR_RETURN(job->scene.eye, ParseEyeSide(f.eye));
  if (!f.from_json.empty()) {
    job->from_json = f.from_json;
    GB_ASSIGN_OR_RETURN(job->from_json_size, ParseSizeFlag(f.from_json_size, "--from-json-size"));
  }
  return Status::Ok();
}

StatusOr<ExitCode> RunRender(const RenderFlags& f) {
  RenderJobOptions job;
  if (Status st = ParseFlags(f, &job); !st.ok()) return UsageError(st);
  GB_ASSIGN_OR_RETURN(const RenderJobResult result, RunRenderJob(job));
  GB_LOG_INFO("rendered {}, skipped {} already finished, in {:.1f} s ({:.1f} ms/image)",
              result.rendered, result.skipped, result.seconds,
              result.rendered ? 1000.0 * result.seconds / result.rendered : 0.0);
  return kExitOk;
}

}  // namespace

Runner RegisterRender(CLI::App& app) {
  auto f = std::make_shared<RenderFlags>();
  auto* cmd = app.add_subcommand("render", "render images + UnityEyes JSON into a folder");
  cmd->add_option("--out", f->out, "output folder (created if missing)")->required();
  f->distribution.Add(cmd);
  cmd->add_option("--size", f->size, "image size WxH")->capture_default_str();
  cmd->add_option("--format", f->job.format, "jpg or png")->capture_default_str();
  cmd->add_option("--quality", f->job.jpeg_quality, "JPEG quality")->capture_default_str();
  cmd->add_option("--eye", f->eye, "left, right or both")->capture_default_str();
  cmd->add_option("--from-json", f->from_json,
                  "re-render the scenes of existing UnityEyes JSON (a file or folder)");
  cmd->add_option("--from-json-size", f->from_json_size,
                  "image size the original files were rendered at")
      ->capture_default_str();
  return [f] { return ExitCodeOf(RunRender(*f)); };
}

}  // namespace gazebank::synth::cli
