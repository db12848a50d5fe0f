// SPDX-License-Identifier: MIT
// `gazebank bank-adapt --input VIDEO|DEVICE|DIR --out BANK`: a bank rendered for the scene in
// front of the camera (issue 31). It measures the scene (tracker/scene/scene.h) over the first
// --seconds of a video, camera or image folder, tracked as `track` tracks it, or from a folder of
// rendered samples (their head pose plus --pose-noise; their gaze is never read), writes the
// description beside the bank, and renders the default bank's recipe with the camera and eye
// size of the scene through the sibling `gazebank-synth bank` (resumable, with its progress bar).
#include <fmt/format.h>

#include <filesystem>
#include <string>

#include "app/camera_flags.h"
#include "app/commands.h"
#include "app/default_bank.h"
#include "app/index_flags.h"
#include "app/input_mode.h"
#include "core/exit_code.h"
#include "core/file_io.h"
#include "core/log.h"
#include "tracker/gaze/pipeline.h"
#include "tracker/scene/scene.h"
#include "tracker/sources/dataset.h"
#include "tracker/sources/frame_source.h"

namespace gazebank::app {
namespace {
namespace fs = std::filesystem;

struct AdaptFlags {
  std::string input, out, scene_out, bank, assets, landmarks = tracker::kDefaultShapePredictor;
  std::string adapt_what = "pitch,yaw,eye";
  double seconds = 5, pose_noise_deg = 0;
  uint64_t pose_noise_seed = 1;
  bool measure_only = false;
  tracker::AdaptOptions adapt;
  CameraFlags camera;
};

// The number of rendered samples (UnityEyes layout) in `input`; 0 when it is not such a folder.
size_t RenderedSamples(const std::string& input) {
  std::error_code ec;
  if (!fs::is_directory(input, ec)) return 0;
  auto samples = tracker::ListSamples(input);
  return samples.ok() ? samples->size() : 0;
}

// The scene over the first `f.seconds` of a video, camera or image folder, each frame through
// the tracking pipeline.
StatusOr<tracker::SceneDescription> MeasureFrames(const AdaptFlags& f,
                                                  const tracker::CameraOptions& camera) {
  GB_ASSIGN_OR_RETURN(const std::string input, InputOrFirstCamera(f.input));
  fs::path bank_path = f.bank;
  if (bank_path.empty()) {
    GB_ASSIGN_OR_RETURN(bank_path, EnsureDefaultBank(f.assets));
  }
  IndexFlags index_flags = IndexFlags::ForTracking();
  index_flags.save_built = f.bank.empty();
  GB_ASSIGN_OR_RETURN(auto bank, index_flags.OpenForMatching(bank_path.string()));
  GB_ASSIGN_OR_RETURN(auto source, tracker::OpenSource(input, tracker::SourceOptions{}));
  GB_ASSIGN_OR_RETURN(auto index, index_flags.Build(*bank));
  tracker::PipelineOptions po;
  po.camera = camera;
  po.landmarks.model_path = f.landmarks;
  GB_ASSIGN_OR_RETURN(auto pipeline, tracker::Pipeline::Create(*bank, std::move(index), po));
  std::error_code ec;
  const std::string kind = input.starts_with("/dev/")    ? "camera"
                           : fs::is_directory(input, ec) ? "images"
                                                         : "video";
  GB_LOG_INFO("measuring the scene over the first {} s of {} ({})", f.seconds, source->Describe(),
              kind);
  tracker::SceneMeter meter(input, kind);
  meter.set_intrinsics_source(camera.matrix ? "--camera-matrix"
                                            : fmt::format("--fov {}", camera.horizontal_fov_deg));
  tracker::Frame frame;
  double first_s = -1;
  while (true) {
    GB_ASSIGN_OR_RETURN(const bool more, source->Next(&frame));
    if (!more) break;
    if (first_s < 0) first_s = frame.timestamp_s;
    if (frame.timestamp_s - first_s > f.seconds) break;
    const tracker::GazeResult result = pipeline->Process(frame);
    const CameraIntrinsics intrinsics =
        frame.intrinsics ? *frame.intrinsics : camera.ForFrame(frame.bgr.size());
    meter.AddFrame(frame.bgr, result, intrinsics);
  }
  if (meter.frames_with_face() == 0)
    return Status::Error(fmt::format(
        "no face in the first {} s of {} ({} frames): nothing to adapt to; the default bank "
        "stays what track and live use",
        f.seconds, input, meter.frames()));
  return meter.Finish();
}

StatusOr<ExitCode> RunBankAdapt(const AdaptFlags& f) {
  if (!(f.seconds > 0)) return UsageError(Status::Error("--seconds must be > 0"));
  if (!(f.pose_noise_deg >= 0)) return UsageError(Status::Error("--pose-noise must be >= 0"));
  tracker::AdaptOptions adapt = f.adapt;
  if (Status st = adapt.ParseAdapted(f.adapt_what).WithContext("--adapt"); !st.ok())
    return UsageError(st);
  if (Status st = adapt.Check(); !st.ok()) return UsageError(st);
  auto camera = f.camera.Options();
  if (!camera.ok()) return UsageError(camera.status());
  const size_t renders = RenderedSamples(f.input);
  if (renders == 0 && f.pose_noise_deg > 0)
    return UsageError(Status::Error(
        "--pose-noise stands in for a pose estimate on rendered samples; a video's head pose is "
        "already an estimate"));
  const fs::path scene_path =
      f.scene_out.empty() ? fs::path(f.out + ".scene.json") : fs::path(f.scene_out);

  tracker::SceneDescription scene;
  if (renders > 0) {
    GB_LOG_INFO("measuring the scene of {} rendered samples in {} (head pose + {} deg of noise)",
                renders, f.input, f.pose_noise_deg);
    GB_ASSIGN_OR_RETURN(
        scene, tracker::MeasureRenderedScene(f.input, f.pose_noise_deg, f.pose_noise_seed));
  } else {
    GB_ASSIGN_OR_RETURN(scene, MeasureFrames(f, *camera));
  }
  GB_LOG_INFO("scene: {}", scene.Summary());
  GB_ASSIGN_OR_RETURN(const tracker::AdaptedBankPlan plan, tracker::PlanAdaptedBank(scene, adapt));
  GB_RETURN_IF_ERROR(WriteFileAtomic(scene_path, scene.ToJson().dump(2) + "\n"));
  GB_LOG_INFO("wrote the scene description {}", scene_path.string());
  if (f.measure_only) return kExitOk;

  const auto args = tracker::AdaptedBankArgs(plan, adapt, f.out, scene_path, f.assets);
  GB_LOG_INFO(
      "rendering {} samples for the scene ({} adapted) into {}: camera {} "
      "(pitch,yaw,+-pitch,+-yaw deg per eye's view), capture {}",
      adapt.count, adapt.Adapted(), f.out,
      plan.cameras.empty() ? "the recipe's" : plan.CameraFlag(), plan.CaptureFlag());
  GB_ASSIGN_OR_RETURN(const int code, RunSynth(args));
  if (code == kExitIncomplete)
    GB_LOG_WARN("{} is not complete yet; the same command continues where it stopped", f.out);
  return static_cast<ExitCode>(code);
}

}  // namespace

Runner RegisterBankAdapt(CLI::App& app) {
  auto f = std::make_shared<AdaptFlags>();
  auto* cmd = app.add_subcommand(
      "bank-adapt",
      "render a bank for the scene in front of the camera: measure the eyes' view of the camera "
      "and their size over the first seconds of a video, camera or image folder (or from "
      "rendered samples), then render the default recipe there (docs/scene-bank.md)");
  InGroup(cmd, kInputGroup, [&] {
    cmd->add_option("--input", f->input,
                    "video file, /dev/videoN camera, folder of images, or folder of rendered "
                    "samples (UnityEyes layout; default: the first camera)");
    cmd->add_option("--seconds", f->seconds, "video and cameras: measure over this many seconds")
        ->capture_default_str();
    cmd->add_option("--pose-noise", f->pose_noise_deg,
                    "rendered samples: Gaussian noise (deg, per axis) added to each sample's "
                    "head pose, standing in for an estimate's error")
        ->capture_default_str();
    cmd->add_option("--pose-noise-seed", f->pose_noise_seed, "seed of --pose-noise")
        ->capture_default_str();
    cmd->add_option("--bank", f->bank,
                    "video and cameras: the bank to track with while measuring (default: the "
                    "default bank of --assets)");
    cmd->add_option("--landmarks", f->landmarks, "dlib 68-point shape predictor")
        ->capture_default_str();
  });
  InGroup(cmd, kCameraGroup, [&] { f->camera.Add(cmd); });
  InGroup(cmd, kOutputGroup, [&] {
    cmd->add_option("--out", f->out, "the adapted bank file")->required();
    cmd->add_option("--scene-out", f->scene_out,
                    "the scene description (JSON; default: the bank's name + .scene.json)");
    cmd->add_flag("--measure-only", f->measure_only,
                  "write the scene description and render nothing");
  });
  InGroup(cmd, kBankGroup, [&] {
    cmd->add_option("--adapt", f->adapt_what,
                    "what to centre on the scene: pitch, yaw (each eye's view of the camera) and "
                    "eye (its size), or a part of that list; the rest keeps the default recipe's "
                    "range")
        ->capture_default_str();
    cmd->add_option("--count", f->adapt.count, "samples to render")->capture_default_str();
    cmd->add_option("--seed", f->adapt.seed, "random seed of the render")->capture_default_str();
    cmd->add_option("--pose-margin", f->adapt.pose_margin_deg,
                    "deg added to each side of an eye's measured view range (10th-90th "
                    "percentile): the head pose estimate's error")
        ->capture_default_str();
    cmd->add_option("--assets", f->assets,
                    "eye model pack to render with (auto, builtin, unityeyes or a pack folder)");
  });
  return [f] { return ExitCodeOf(RunBankAdapt(*f)); };
}

}  // namespace gazebank::app
