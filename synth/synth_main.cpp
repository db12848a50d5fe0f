// SPDX-License-Identifier: MIT
// gazebank-synth: renders UnityEyes-style eye-region images with metadata. argv is parsed here
// only; the work is in render_job.cpp and the library.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

#include "core/bank.h"
#include "core/log.h"
#include "synth/bank_job.h"
#include "synth/bench.h"
#include "synth/interactive.h"
#include "synth/render_job.h"

namespace {

using namespace gazebank;
using namespace gazebank::synth;

constexpr const char* kAssetsHelp =
    "eye model pack: auto (UnityEyes when found, else built-in), builtin, unityeyes, or a pack "
    "folder";

int Fail(const std::string& message) {
  GB_LOG_ERROR("{}", message);
  return 1;
}

// The flags `render` and `bank` share: which samples, and from which distribution.
struct DistributionFlags {
  uint64_t count = 1, start = 1, seed = 1;
  std::string shard = "0/1", gaze = "0,0,30,30", camera = "0,0,20,40";
  double pca_scale = 1.0;
  std::string hdr, assets, preset = "balanced";

  void Add(CLI::App* cmd) {
    cmd->add_option("--count", count, "number of samples")->capture_default_str();
    cmd->add_option("--start", start, "first sample index (file number)")->capture_default_str();
    cmd->add_option("--shard", shard, "only shard K of N (indices i with i mod N == K)")
        ->capture_default_str();
    cmd->add_option("--seed", seed, "random seed")->capture_default_str();
    cmd->add_option("--gaze", gaze, "eyeball pitch,yaw centre and spread, degrees")
        ->capture_default_str();
    cmd->add_option("--camera", camera, "camera pitch,yaw centre and spread, degrees")
        ->capture_default_str();
    cmd->add_option("--pca-scale", pca_scale, "shape coefficient scale")->capture_default_str();
    cmd->add_option("--hdr", hdr, "folder of .exr/.hdr panoramas (default: Debian blender-data)");
    cmd->add_option("--assets", assets, kAssetsHelp);
    cmd->add_option("--preset", preset, "fast, balanced or full")->capture_default_str();
  }
  Status Parse(SceneOptions* so, int* shard_index, int* shard_count, Preset* p) const {
    GB_RETURN_IF_ERROR(ParseShard(shard, shard_index, shard_count));
    GB_RETURN_IF_ERROR(ParseRange4(gaze, "--gaze", &so->gaze_pitch_deg, &so->gaze_yaw_deg,
                                   &so->gaze_dpitch_deg, &so->gaze_dyaw_deg));
    GB_RETURN_IF_ERROR(ParseRange4(camera, "--camera", &so->camera_pitch_deg, &so->camera_yaw_deg,
                                   &so->camera_dpitch_deg, &so->camera_dyaw_deg));
    so->pca_scale = pca_scale;
    auto parsed = ParsePreset(preset);
    if (!parsed.ok()) return parsed.status();
    *p = *parsed;
    return Status::Ok();
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gazebank-synth: render synthetic eye images (UnityEyes, Wood et al. ETRA 2016)"};
  app.require_subcommand(1);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "more log output");

  RenderJobOptions job;
  DistributionFlags render_flags;
  std::string out, size = "400x300", eye = "left";
  auto* render = app.add_subcommand("render", "render images + UnityEyes JSON into a folder");
  render->add_option("--out", out, "output folder (created if missing)")->required();
  render_flags.Add(render);
  render->add_option("--size", size, "image size WxH")->capture_default_str();
  render->add_option("--format", job.format, "jpg or png")->capture_default_str();
  render->add_option("--quality", job.jpeg_quality, "JPEG quality")->capture_default_str();
  render->add_option("--eye", eye, "left, right or both")->capture_default_str();
  std::string from_json, from_json_size = "800x600";
  render->add_option("--from-json", from_json,
                     "re-render the scenes of existing UnityEyes JSON (a file or folder)");
  render
      ->add_option("--from-json-size", from_json_size,
                   "image size the original files were rendered at")
      ->capture_default_str();

  BankJobOptions bank;
  DistributionFlags bank_flags;
  std::string bank_out, bank_crop = "paper";
  auto* bank_cmd = app.add_subcommand(
      "bank", "render aligned eye crops straight into a bank file (no full images)");
  bank_cmd->add_option("--out", bank_out, "bank file to write")->required();
  bank_flags.preset = "fast";
  bank_flags.Add(bank_cmd);
  bank_cmd->add_option("--crop", bank_crop, "crop geometry: paper, mpiigaze or WxH:mx,my,lx,ly")
      ->capture_default_str();
  bank_cmd->add_option("--supersample", bank.supersample, "canvas = crop size x this")
      ->capture_default_str();
  bank_cmd->add_option("--chunk", bank.chunk, "samples per resumable chunk")->capture_default_str();
  bank_cmd
      ->add_option("--max-chunks", bank.max_chunks,
                   "stop after rendering this many chunks; rerun to continue (0 = no limit)")
      ->capture_default_str();

  std::vector<std::string> merge_inputs;
  std::string merge_out;
  auto* merge_cmd = app.add_subcommand(
      "bank-merge", "join shard banks into one, checking that together they cover every index");
  merge_cmd->add_option("inputs", merge_inputs, "shard bank files")->required();
  merge_cmd->add_option("--out", merge_out, "merged bank file")->required();

#ifdef GAZEBANK_HAVE_INTERACTIVE
  InteractiveOptions inter;
  std::string inter_size = "800x600", inter_preset = "balanced", inter_out = "out/interactive",
              inter_shot;
  auto* inter_cmd = app.add_subcommand(
      "interactive",
      "a window: left drag = camera, middle drag = gaze, wheel = zoom, R new, S save");
  inter_cmd->add_option("--assets", inter.assets_dir, kAssetsHelp);
  inter_cmd->add_option("--size", inter_size, "window size WxH")->capture_default_str();
  inter_cmd->add_option("--preset", inter_preset, "fast, balanced or full")->capture_default_str();
  inter_cmd->add_option("--seed", inter.seed, "random seed")->capture_default_str();
  inter_cmd->add_option("--out", inter_out, "where S saves images + JSON")->capture_default_str();
  inter_cmd->add_option("--keys", inter.keys, "keys pressed at start, e.g. RRS (for scripts)");
  inter_cmd->add_option("--screenshot", inter_shot, "save the window as PNG after --frames, exit");
  inter_cmd->add_option("--frames", inter.frames, "frames before --screenshot")
      ->capture_default_str();
#endif

  BenchOptions bench;
  std::string bench_assets;
  auto* bench_cmd =
      app.add_subcommand("bench", "median ms/image per preset at 400x300 and crop size");
  bench_cmd->add_option("--samples", bench.samples, "timed images per setting")
      ->capture_default_str();
  bench_cmd->add_option("--assets", bench.assets_dir, kAssetsHelp);

  std::string pack_assets;
  bool pack_name_only = false;
  auto* pack_cmd = app.add_subcommand(
      "pack", "which eye model pack a command would use, and why (--name-only for scripts)");
  pack_cmd->add_option("--assets", pack_assets, kAssetsHelp);
  pack_cmd->add_flag("--name-only", pack_name_only, "print only the pack's name");

  CLI11_PARSE(app, argc, argv);
  InitLogging(verbose ? LogLevel::kVerbose : LogLevel::kNormal);

  if (pack_cmd->parsed()) {
    auto choice = FindEyeModelPack(pack_assets);
    if (!choice.ok()) return Fail(choice.message());
    auto pack = LoadEyeModelPack(choice->dir);
    if (!pack.ok()) return Fail(pack.message());
    if (pack_name_only) {
      std::printf("%s\n", pack->name.c_str());
    } else {
      std::printf(
          "pack: %s\nfolder: %s\nwhy: %s\nshape: %zu vertices, %zu components\n"
          "textures: %zu skins, %zu irises\n",
          pack->name.c_str(), choice->dir.c_str(), choice->why.c_str(), pack->shape.mean.size(),
          pack->shape.num_components(), pack->skins.size(), pack->irises.size());
    }
    return 0;
  }

  if (render->parsed()) {
    job.out_dir = out;
    job.hdr_dir = render_flags.hdr;
    job.assets_dir = render_flags.assets;
    job.count = render_flags.count;
    job.start = render_flags.start;
    job.seed = render_flags.seed;
    auto s = ParseImageSize(size, "--size");
    if (!s.ok()) return Fail(s.message());
    job.size = *s;
    SceneOptions& so = job.scene;
    if (Status st = render_flags.Parse(&so, &job.shard_index, &job.shard_count, &job.preset);
        !st.ok())
      return Fail(st.message());
    if (eye == "left")
      so.eye = EyeSide::kLeft;
    else if (eye == "right")
      so.eye = EyeSide::kRight;
    else if (eye == "both")
      so.eye = EyeSide::kBoth;
    else
      return Fail("--eye '" + eye + "': expected left, right or both");
    if (!from_json.empty()) {
      job.from_json = from_json;
      auto fs = ParseImageSize(from_json_size, "--from-json-size");
      if (!fs.ok()) return Fail(fs.message());
      job.from_json_size = *fs;
    }
    auto result = RunRenderJob(job);
    if (!result.ok()) return Fail(result.message());
    GB_LOG_INFO("rendered {}, skipped {} already finished, in {:.1f} s ({:.1f} ms/image)",
                result->rendered, result->skipped, result->seconds,
                result->rendered ? 1000.0 * result->seconds / result->rendered : 0.0);
    return 0;
  }
  if (bank_cmd->parsed()) {
    bank.out = bank_out;
    bank.hdr_dir = bank_flags.hdr;
    bank.assets_dir = bank_flags.assets;
    bank.count = bank_flags.count;
    bank.start = bank_flags.start;
    bank.seed = bank_flags.seed;
    if (Status st =
            bank_flags.Parse(&bank.scene, &bank.shard_index, &bank.shard_count, &bank.preset);
        !st.ok())
      return Fail(st.message());
    auto crop = CropGeometry::Parse(bank_crop);
    if (!crop.ok()) return Fail("--crop: " + crop.message());
    bank.crop = *crop;
    auto result = RunBankJob(bank);
    if (!result.ok()) return Fail(result.message());
    GB_LOG_INFO("{}: rendered {}, kept {} from an earlier run, in {:.1f} s ({:.2f} ms/sample){}",
                bank.out.string(), result->rendered, result->reused, result->seconds,
                result->rendered ? 1000.0 * result->seconds / result->rendered : 0.0,
                result->complete ? "" : "; not complete yet");
    return result->complete ? 0 : 3;
  }
  if (merge_cmd->parsed()) {
    // The merged bank covers the union of the ranges the inputs declare (shards of one range,
    // or consecutive ranges), as one shard 0/1.
    uint64_t lo = UINT64_MAX, hi = 0;
    for (const std::string& in : merge_inputs) {
      auto in_bank = Bank::Open(in, /*verify_payload=*/false);
      if (!in_bank.ok()) return Fail(in_bank.message());
      auto set = IndexSet::FromJson((*in_bank)->info().metadata.value("indices", nlohmann::json()));
      if (!set.ok()) return Fail(in + ": " + set.message());
      lo = std::min(lo, set->start);
      hi = std::max(hi, set->start + set->count);
    }
    const IndexSet expected{lo, hi - lo, 0, 1};
    auto merged = MergeBanks({merge_inputs.begin(), merge_inputs.end()}, merge_out, expected);
    if (!merged.ok()) return Fail(merged.message());
    GB_LOG_INFO("{}: {} samples (indices {}..{}) from {} shards", merge_out, merged->count,
                expected.start, expected.start + expected.count - 1, merge_inputs.size());
    return 0;
  }
#ifdef GAZEBANK_HAVE_INTERACTIVE
  if (inter_cmd->parsed()) {
    auto sz = ParseImageSize(inter_size, "--size");
    if (!sz.ok()) return Fail(sz.message());
    inter.size = *sz;
    auto p = ParsePreset(inter_preset);
    if (!p.ok()) return Fail(p.message());
    inter.preset = *p;
    inter.out_dir = inter_out;
    inter.screenshot = inter_shot;
    if (Status st = RunInteractive(inter); !st.ok()) return Fail(st.message());
    return 0;
  }
#endif
  if (bench_cmd->parsed()) {
    auto result = RunBench(bench);
    if (!result.ok()) return Fail(result.message());
    fmt::print("renderer: {}\n", result->gl_description);
    fmt::print("| preset | size | render ms (median) | render + save ms (median) | n |\n");
    fmt::print("| --- | --- | --- | --- | --- |\n");
    for (const BenchRow& row : result->rows)
      fmt::print("| {} | {}x{} | {:.1f} | {} | {} |\n", row.preset, row.size.width, row.size.height,
                 row.render_ms_median,
                 row.render_save_ms_median > 0 ? fmt::format("{:.1f}", row.render_save_ms_median)
                                               : std::string("-"),
                 row.samples);
    return 0;
  }
  return 2;
}
