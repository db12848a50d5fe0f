// SPDX-License-Identifier: MIT
#include "synth/bank_job.h"

#include <sched.h>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <thread>

#include <fmt/format.h>

#include "core/angles.h"
#include "core/file_io.h"
#include "core/log.h"
#include "core/paths.h"
#include "core/progress.h"
#include "core/version.h"
#include "synth/bank_workers.h"
#include "synth/model_pack.h"
#include "synth/render_job.h"

namespace gazebank::synth {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
constexpr int kMaxRenderProcesses = 256;

// 0: one per CPU this process may run on (its affinity: taskset, a scheduler's binding).
int RenderProcesses(int requested) {
  if (requested > 0) return requested;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}
}  // namespace

Status BankJobOptions::Check() const {
  if (out.empty()) return Status::Error("no bank file given");
  if (indices.count == 0) return Status::Error("the sample count must be at least 1");
  GB_RETURN_IF_ERROR(indices.Check());
  GB_RETURN_IF_ERROR(crop.Check().WithContext("crop geometry"));
  if (supersample < 1 || supersample > 8)
    return Status::Error(fmt::format("supersampling {} must be in 1..8", supersample));
  if (chunk < 1) return Status::Error("the chunk size must be at least 1");
  if (max_chunks < 0) return Status::Error(fmt::format("max chunks {} must be >= 0", max_chunks));
  if (processes < 0 || processes > kMaxRenderProcesses)
    return Status::Error(
        fmt::format("render processes {} must be in 0..{}", processes, kMaxRenderProcesses));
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
  m["camera_deg"] = o.scene.CameraJson();
  m["pca_scale"] = o.scene.pca_scale;
  // Only when on, so that banks made before the capture model keep their metadata (and resume).
  if (o.scene.capture.enabled()) m["capture"] = o.scene.capture.ToString();
  m["descriptor"] = o.descriptor.ToString();
  m["preset"] = PresetName(o.preset);
  m["crop"] = o.crop.ToString();
  m["supersample"] = o.supersample;
  // Crops are aligned by corners on the rendered (subdivided) surface: "rendered-surface" is the
  // lid margin's medial end (banks made before this key existed used the control mesh's and must
  // not be merged with these), "canthi" the medial canthus (core/eye_crop.h).
  m["corners"] = o.corners == CornerConvention::kCanthi ? "canthi" : "rendered-surface";
  m["environments"] = environment_names;
  if (!o.scene_description.is_null()) m["scene"] = o.scene_description;
  m["indices"] = o.indices.ToJson();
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
  GB_ASSIGN_OR_RETURN(auto corners, AlignmentCorners(out.sample, o.corners));
  auto t = CropTransformFromCorners(corners.medial, corners.lateral, Eye::kLeft, o.crop);
  if (!t.ok()) return t.status().WithContext(fmt::format("sample {}", index));
  out.transform = *t;
  cam.window_from_image = t->Supersampled(o.supersample).crop_from_image();
  cam.window_size = {o.crop.size.width * o.supersample, o.crop.size.height * o.supersample};
  auto canvas = renderer.Render(scene, geo, cam);
  if (!canvas.ok()) return canvas.status().WithContext(fmt::format("sample {}", index));
  cv::Mat grey;
  cv::cvtColor(*canvas, grey, cv::COLOR_BGR2GRAY);
  uint8_t sensor_eye_px = 0;  // none: the eye at the render's resolution
  if (o.scene.capture.enabled()) {
    // The eye on the canvas: the crop's corners, scaled with the pixel centres aligned.
    const double f = o.supersample;
    const cv::Point2d m = (o.crop.medial + cv::Point2d(0.5, 0.5)) * f - cv::Point2d(0.5, 0.5);
    const cv::Point2d l = (o.crop.lateral + cv::Point2d(0.5, 0.5)) * f - cv::Point2d(0.5, 0.5);
    out.capture = SampleCapture(o.scene.capture, o.seed, index);
    const double canvas_eye = cv::norm(l - m);
    grey = ApplyCapture(grey, canvas_eye, 0.5 * (m + l), out.capture);
    // The eye's width at the sensor, as ApplyCapture made it (it only shrinks an eye).
    if (out.capture.eye_px > 0)
      sensor_eye_px = static_cast<uint8_t>(
          std::clamp(std::lround(std::min(out.capture.eye_px, canvas_eye)), 1L, 255L));
  }
  if (o.supersample > 1)
    cv::resize(grey, out.crop, o.crop.size, 0, 0, cv::INTER_AREA);
  else
    out.crop = grey;
  out.record = MakeBankRecord(out.sample, *t, o.seed, index);
  out.record.sensor_eye_px = sensor_eye_px;
  return out;
}

namespace {

// The first time estimate is the rate between these two samples of a run: by the first, every
// skin texture has almost surely been decoded once (20 skins drawn at random: a one-off cost that
// made an estimate over the first 100 samples 2.7 times too long), so the rate is the steady one.
constexpr uint64_t kEstimateFrom = 150, kEstimateTo = 300;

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
  GB_RETURN_IF_ERROR(o.Check());
  std::error_code ec;
  if (fs::is_directory(o.out, ec))
    return Status::Error(
        fmt::format("the bank path {} is a folder; give a bank file name", o.out.string()));
  const fs::path parent = o.out.parent_path().empty() ? fs::path(".") : o.out.parent_path();
  GB_RETURN_IF_ERROR(EnsureDirectory(parent));
  GB_ASSIGN_OR_RETURN(auto source, OpenSampleSource(o, RenderProcesses(o.processes)));
  const SampleSourceInfo& info = source->info();
  const std::vector<std::string>& env_names = info.environment_names;
  GB_LOG_INFO("eye model pack: {} ({}): {}", info.pack_name, info.pack_dir, info.pack_why);
  GB_LOG_INFO("renderer: {}; preset {}; crop {} x{} supersampled; {}", info.gl_description,
              PresetName(o.preset), o.crop.ToString(), o.supersample,
              info.processes > 1 ? fmt::format("{} render processes", info.processes)
                                 : std::string("rendered on this thread"));

  BankJobResult result;
  result.gl_description = info.gl_description;
  result.processes = info.processes;
  const json meta = BankJobMetadata(o, info.pack_name, env_names);
  const json provenance = {{"renderer", info.gl_description}, {"gazebank", GazebankVersion()}};
  if (IsFinished(o.out, meta)) {
    result.reused = o.indices.size();
    GB_LOG_INFO("{} is already complete", o.out.string());
    result.complete = true;
    return result;
  }
  const fs::path parts = o.out.string() + ".parts";
  GB_RETURN_IF_ERROR(EnsureDirectory(parts));

  // Chunks cover spans of chunk * shard_count consecutive indices, so each is an IndexSet.
  const IndexSet& whole = o.indices;
  const uint64_t span = o.chunk * static_cast<uint64_t>(whole.shard_count);
  ProgressReporter progress(whole.size(), {.label = "bank", .enabled = o.progress});
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<fs::path> chunk_files;
  int chunks_rendered = 0;
  auto estimate_t0 = t0;
  for (uint64_t a = whole.start; a < whole.end(); a += span) {
    const IndexSet set{a, std::min(span, whole.end() - a), whole.shard_index, whole.shard_count};
    const fs::path file = parts / fmt::format("chunk-{}.bank", a);
    chunk_files.push_back(file);
    json chunk_meta = meta;
    chunk_meta["indices"] = set.ToJson();
    if (IsFinished(file, chunk_meta)) {
      result.reused += set.size();
      progress.AddSkipped(set.size());
      continue;
    }
    if (o.max_chunks > 0 && chunks_rendered == o.max_chunks) {
      progress.Done();
      GB_LOG_INFO("stopped after {} chunks (--max-chunks); run again to continue", chunks_rendered);
      result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return result;
    }
    ++chunks_rendered;
    GB_ASSIGN_OR_RETURN(auto writer, BankWriter::Create(file, o.crop));
    auto add = [&](uint64_t, SourceSample& s) -> Status {
      GB_RETURN_IF_ERROR(writer->Add(s.normalised, s.record));
      ++result.rendered;
      progress.Add();
      // An early estimate of the whole run, from the rate between two early samples of this
      // run (after the first skins' textures are decoded, a one-off cost per process).
      if (result.rendered == kEstimateFrom) estimate_t0 = std::chrono::steady_clock::now();
      if (result.rendered == kEstimateTo && whole.size() > result.reused + 2 * kEstimateTo) {
        const double s_per =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - estimate_t0).count() /
            static_cast<double>(kEstimateTo - kEstimateFrom);
        const uint64_t left = whole.size() - result.reused - kEstimateTo;
        GB_LOG_INFO("estimate: about {} for the {} samples left ({:.1f} ms/sample on this machine)",
                    FormatDuration(s_per * static_cast<double>(left)), left, 1000.0 * s_per);
      }
      return Status::Ok();
    };
    GB_RETURN_IF_ERROR(source->Render(set, add));
    chunk_meta["provenance"] = provenance;
    GB_RETURN_IF_ERROR(writer->Finish(chunk_meta));
  }
  progress.Done();
  auto merged = MergeBanks(chunk_files, o.out, whole);
  if (!merged.ok()) return merged.status().WithContext("joining the chunks");
  fs::remove_all(parts, ec);
  result.complete = true;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

StatusOr<BankJobOptions> RecipeJob(const BankRecipe& r, const std::string& assets,
                                   const fs::path& out) {
  BankJobOptions job;
  job.out = out;
  job.indices = IndexSet{.start = 1, .count = r.count};
  job.seed = r.seed;
  if (r.scene != "webcam" && r.scene != "unityeyes")
    return Status::Error("unknown scene " + r.scene);
  job.scene = r.scene == "webcam" ? SceneOptions::Webcam() : SceneOptions();
  GB_ASSIGN_OR_RETURN(job.preset, ParsePreset(r.preset));
  GB_ASSIGN_OR_RETURN(job.crop, CropGeometry::Parse(r.crop));
  GB_ASSIGN_OR_RETURN(job.descriptor, DescriptorSpec::Parse(kDefaultBankDescriptor));
  job.assets_dir = assets;
  job.chunk = r.chunk;
  return job;
}

StatusOr<fs::path> RecipeBankPath(const BankRecipe& recipe, const std::string& assets) {
  GB_ASSIGN_OR_RETURN(const PackChoice choice, FindEyeModelPack(assets));
  GB_ASSIGN_OR_RETURN(const std::string pack, ReadEyeModelPackName(choice.dir));
  GB_ASSIGN_OR_RETURN(const fs::path cache, UserCacheDir());
  return cache / "banks" / BankRecipeFileName(recipe, pack);
}

}  // namespace gazebank::synth
