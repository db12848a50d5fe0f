// SPDX-License-Identifier: MIT
// `gazebank-synth bank`: renders samples straight into a bank of aligned eye crops. Each sample's
// camera is framed on its crop (synth/scene.h, EyeCamera::window_from_image) and rendered at
// `supersample` times the crop size, then area-averaged down to it: no full image is drawn or
// written. The crop transform comes from the sample's own corner landmarks, exactly as
// `gazebank bank-build` cuts crops from full-size images.
//
// Banks always hold left-eye crops (the tracker mirrors right eyes into that space).
// Resumable: the shard's indices are rendered in chunks, each written atomically as its own bank
// under OUT.parts/; a rerun keeps finished chunks, and the last step merges them into OUT
// (coverage checked) and removes the parts.
#pragma once

#include <filesystem>
#include <string>

#include "core/bank.h"
#include "core/default_bank.h"
#include "core/eye_sample.h"
#include "core/index_set.h"
#include "core/status.h"
#include "synth/renderer.h"
#include "synth/scene.h"

namespace gazebank::synth {

// The descriptor new banks name for matching (core/descriptor.h; chosen by held-out gaze error on
// renders through the webcam capture model, docs/results/real-video.md).
inline constexpr const char* kDefaultBankDescriptor = "bandpass:1.5,4";

struct BankJobOptions {
  std::filesystem::path out;  // the bank file
  IndexSet indices{.start = 1, .count = 1};
  uint64_t seed = 1;
  SceneOptions scene;  // scene.eye is ignored: banks hold left eyes
  CropGeometry crop = CropGeometry::Paper();
  // Which points of the eye the crop's corners are (core/eye_crop.h), recorded in the metadata.
  CornerConvention corners = CornerConvention::kLidMargin;
  // What the tracker matches this bank with (core/descriptor.h), recorded in its metadata.
  DescriptorSpec descriptor = DescriptorSpec::Raw();
  // The scene the bank is adapted to (`gazebank bank-adapt`, tracker/scene/scene.h), recorded in
  // the metadata as "scene"; null: none (a generic bank).
  nlohmann::json scene_description;
  int supersample = 3;                // canvas = crop size x this, area-averaged down
  cv::Size reference_size{400, 300};  // the image the landmarks in the metadata refer to
  std::string assets_dir;
  std::filesystem::path hdr_dir;
  Preset preset = Preset::kBalanced;
  uint64_t chunk = 2000;  // samples per resumable chunk
  // Stop after rendering this many chunks (0 = no limit), leaving the rest for a later run: for
  // schedulers with time limits or preemptible machines.
  int max_chunks = 0;
  // Render processes, one GL context each (synth/bank_workers.h); 0: one per CPU core. 1 renders
  // on the calling thread. The bank's bytes do not depend on it. A process that has already used
  // EGL renders on its own thread whatever this says (the CLI asks for one per core).
  int processes = 1;
  bool progress = true;
  Status Check() const;  // OK, or what is wrong
};

struct BankJobResult {
  uint64_t rendered = 0, reused = 0;  // reused: samples in chunks kept from an earlier run
  bool complete = false;              // false when max_chunks stopped it early
  double seconds = 0;
  std::string gl_description;
  int processes = 1;  // render processes used (1: rendered on the calling thread)
};

StatusOr<BankJobResult> RunBankJob(const BankJobOptions& options);

// One sample rendered as a bank crop: the 8-bit grey crop, its record and its metadata (the
// landmarks in reference_size pixels).
struct BankSample {
  cv::Mat crop;
  BankRecord record{};
  EyeSample sample;
  CropTransform transform;
  CaptureParams capture;  // this sample's draw of the capture model (when on)
};
StatusOr<BankSample> RenderBankSample(Renderer& renderer, const EyeModelPack& pack,
                                      const BankJobOptions& options, uint64_t index,
                                      const std::vector<std::string>& environment_names);

// The default bank (core/default_bank.h) as a bank job: the options `bank` parses from the
// recipe's flags (`--count N --seed S --preset P --crop C --scene S`, every other flag at its
// default), so a bank rendered either way is the same bank.
StatusOr<BankJobOptions> RecipeJob(const BankRecipe& recipe, const std::string& assets,
                                   const std::filesystem::path& out);

// Where `recipe`'s bank for `assets` (auto, builtin, unityeyes or a pack folder) lives in the
// user's cache: UserCacheDir()/banks/<BankRecipeFileName(recipe, the pack's name)>.
StatusOr<std::filesystem::path> RecipeBankPath(const BankRecipe& recipe, const std::string& assets);

// What a bank job records as its metadata (everything bank-merge compares, plus "indices").
nlohmann::json BankJobMetadata(const BankJobOptions& options, const std::string& pack_name,
                               const std::vector<std::string>& environment_names);

}  // namespace gazebank::synth
