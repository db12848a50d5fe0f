// SPDX-License-Identifier: MIT
#include "synth/bank_job.h"

#include <opencv2/imgproc.hpp>

#include <chrono>

#include <fmt/format.h>

#include "core/angles.h"
#include "core/file_io.h"
#include "core/log.h"
#include "core/progress.h"
#include "synth/render_job.h"

namespace gazebank::synth {
namespace fs = std::filesystem;
using nlohmann::json;

std::string BankJobOptions::Check() const {
  if (out.empty()) return "--out is required";
  if (count == 0) return "--count must be at least 1";
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count)
    return fmt::format("--shard {}/{}: expected K/N with 0 <= K < N", shard_index, shard_count);
  if (std::string e = crop.Check(); !e.empty()) return "--crop: " + e;
  if (supersample < 1 || supersample > 8) return "--supersample must be in 1..8";
  if (chunk < 1) return "--chunk must be at least 1";
  if (max_chunks < 0) return "--max-chunks must be >= 0";
  return scene.Check();
}

json BankJobMetadata(const BankJobOptions& o, const std::string& pack_name,
                     const std::vector<std::string>& environment_names) {
  json m;
  m["generator"] = "gazebank-synth bank";
  m["model_pack"] = pack_name;
  m["seed"] = o.seed;
  m["gaze_deg"] = {o.scene.gaze_pitch_deg, o.scene.gaze_yaw_deg, o.scene.gaze_dpitch_deg,
                   o.scene.gaze_dyaw_deg};
  m["camera_deg"] = {o.scene.camera_pitch_deg, o.scene.camera_yaw_deg, o.scene.camera_dpitch_deg,
                     o.scene.camera_dyaw_deg};
  m["pca_scale"] = o.scene.pca_scale;
  m["preset"] = PresetName(o.preset);
  m["crop"] = o.crop.ToString();
  m["supersample"] = o.supersample;
  // Crops are aligned by the corners on the rendered (subdivided) surface; banks made before
  // this key existed used the control-mesh corners and must not be merged with these.
  m["corners"] = "rendered-surface";
  m["environments"] = environment_names;
  m["indices"] = IndexSet{o.start, o.count, o.shard_index, o.shard_count}.ToJson();
  return m;
}

StatusOr<BankSample> RenderBankSample(Renderer& renderer, const EyeModelPack& pack,
                                      const BankJobOptions& o, uint64_t index,
                                      const std::vector<std::string>& environment_names) {
  SceneOptions so = o.scene;
  so.eye = EyeSide::kLeft;
  const SceneParams scene = SampleScene(so, pack, o.seed, index, environment_names);
  const EyeGeometry geo = BuildSceneGeometry(pack, scene, renderer.options().lashes);
  EyeCamera cam = MakeCamera(scene.camera_pitch_deg, scene.camera_yaw_deg, o.reference_size);
  BankSample out;
  out.sample = DescribeScene(pack, scene, geo, cam);
  auto corners = AlignmentCorners(out.sample);
  if (!corners.ok()) return corners.status();
  auto t = CropTransformFromCorners(corners->medial, corners->lateral, Eye::kLeft, o.crop);
  if (!t.ok()) return t.status().WithContext(fmt::format("sample {}", index));
  out.transform = *t;
  cam.window_from_image = t->Supersampled(o.supersample).crop_from_image();
  cam.window_size = {o.crop.size.width * o.supersample, o.crop.size.height * o.supersample};
  auto canvas = renderer.Render(scene, geo, cam);
  if (!canvas.ok()) return canvas.status().WithContext(fmt::format("sample {}", index));
  cv::Mat grey;
  cv::cvtColor(*canvas, grey, cv::COLOR_BGR2GRAY);
  if (o.supersample > 1)
    cv::resize(grey, out.crop, o.crop.size, 0, 0, cv::INTER_AREA);
  else
    out.crop = grey;
  out.record = MakeBankRecord(out.sample, *t, o.seed, index);
  return out;
}

namespace {

// A finished bank at `path` whose metadata (provenance aside) equals `expected`.
bool IsFinished(const fs::path& path, const json& expected) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return false;
  auto bank = Bank::Open(path);
  if (!bank.ok()) {
    GB_LOG_WARN("{}; rendering it again", bank.message());
    return false;
  }
  json m = (*bank)->info().metadata;
  m.erase("provenance");
  return m == expected;
}

}  // namespace

StatusOr<BankJobResult> RunBankJob(const BankJobOptions& o) {
  if (const std::string e = o.Check(); !e.empty()) return Status::Error(e);
  std::error_code ec;
  if (fs::is_directory(o.out, ec))
    return Status::Error(
        fmt::format("--out {} is a folder; give a bank file name", o.out.string()));
  const fs::path parent = o.out.parent_path().empty() ? fs::path(".") : o.out.parent_path();
  GB_RETURN_IF_ERROR(EnsureDirectory(parent));
  auto setup = OpenRenderSetup(o.assets_dir, o.hdr_dir, o.preset);
  if (!setup.ok()) return setup.status();
  const EyeModelPack* pack = setup->pack.get();
  Renderer& r = *setup->renderer;
  const std::vector<std::string> env_names = r.environment_names();
  GB_LOG_INFO("eye model pack: {} ({}): {}", pack->name, setup->pack_dir.string(), setup->pack_why);
  GB_LOG_INFO("renderer: {}; preset {}; crop {} x{} supersampled", r.gl_description(),
              PresetName(o.preset), o.crop.ToString(), o.supersample);

  BankJobResult result;
  result.gl_description = r.gl_description();
  const json meta = BankJobMetadata(o, pack->name, env_names);
  const json provenance = {{"renderer", r.gl_description()}};
  if (IsFinished(o.out, meta)) {
    result.reused = IndexSet{o.start, o.count, o.shard_index, o.shard_count}.size();
    GB_LOG_INFO("{} is already complete", o.out.string());
    result.complete = true;
    return result;
  }
  const fs::path parts = o.out.string() + ".parts";
  GB_RETURN_IF_ERROR(EnsureDirectory(parts));

  // Chunks cover spans of chunk * shard_count consecutive indices, so each is an IndexSet.
  const uint64_t span = o.chunk * static_cast<uint64_t>(o.shard_count);
  const IndexSet whole{o.start, o.count, o.shard_index, o.shard_count};
  ProgressReporter progress(whole.size(), {.label = "bank", .enabled = o.progress});
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<fs::path> chunk_files;
  int chunks_rendered = 0;
  for (uint64_t a = o.start; a < o.start + o.count; a += span) {
    const IndexSet set{a, std::min(span, o.start + o.count - a), o.shard_index, o.shard_count};
    const fs::path file = parts / fmt::format("chunk-{}.bank", a);
    chunk_files.push_back(file);
    json chunk_meta = meta;
    chunk_meta["indices"] = set.ToJson();
    if (IsFinished(file, chunk_meta)) {
      result.reused += set.size();
      progress.Add(set.size());
      continue;
    }
    if (o.max_chunks > 0 && chunks_rendered == o.max_chunks) {
      progress.Done();
      GB_LOG_INFO("stopped after {} chunks (--max-chunks); run again to continue", chunks_rendered);
      result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return result;
    }
    ++chunks_rendered;
    auto writer = BankWriter::Create(file, o.crop);
    if (!writer.ok()) return writer.status();
    for (uint64_t i = set.start; i < set.start + set.count; ++i) {
      if (static_cast<int>(i % o.shard_count) != o.shard_index) continue;
      auto s = RenderBankSample(r, *pack, o, i, env_names);
      if (!s.ok()) return s.status();
      auto norm = NormaliseCrop(s->crop);
      if (!norm.ok()) return norm.status().WithContext(fmt::format("sample {}", i));
      GB_RETURN_IF_ERROR((*writer)->Add(*norm, s->record));
      ++result.rendered;
      progress.Add();
    }
    chunk_meta["provenance"] = provenance;
    GB_RETURN_IF_ERROR((*writer)->Finish(chunk_meta));
  }
  progress.Done();
  auto merged = MergeBanks(chunk_files, o.out, whole);
  if (!merged.ok()) return merged.status().WithContext("joining the chunks");
  fs::remove_all(parts, ec);
  result.complete = true;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace gazebank::synth
