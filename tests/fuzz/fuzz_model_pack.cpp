// SPDX-License-Identifier: MIT
// libFuzzer target: the eye-model pack loader (synth/model_pack.h: pack.json, the PCA text
// files, the subdivision tables and the four .3ds meshes). A whole, valid pack is copied once into
// a scratch folder (the built-in pack, from GAZEBANK_FUZZ_PACK, which scripts/fuzz sets; images
// become empty files, which the loader only checks for); each input then replaces one of its
// files: the first byte picks which, the rest is the file's new contents. Whatever the loader
// accepts must be usable: finite positions, weights and PCA values, every index inside what it
// indexes; anything else aborts as a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "synth/model_pack.h"
#include "tests/fuzz/scratch.h"

namespace fs = std::filesystem;
namespace {

// The files an input may replace (the pack's non-image files).
const char* const kFiles[] = {
    "pack.json",
    "ShapePCA/mesh_mean.txt",
    "ShapePCA/pca_components.txt",
    "ShapePCA/transformed_mean.txt",
    "ShapePCA/transformed_std.txt",
    "SubdivData/new_v_idxs_eye_region.txt",
    "SubdivData/new_v_weights_eye_region.txt",
    "SubdivData/new_tris_eye_region.txt",
    "SubdivData/new_v_idxs_eye_wetness.txt",
    "SubdivData/new_v_weights_eye_wetness.txt",
    "SubdivData/new_tris_eye_wetness.txt",
    "eye_region.3ds",
    "Eyeball/eyeball.3ds",
    "Wetness/eye_wetness_1.3ds",
    "Lashes/eye_lashes.3ds",
};
constexpr size_t kFileCount = sizeof kFiles / sizeof kFiles[0];

std::string ReadWhole(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void WriteWhole(const fs::path& p, const char* data, size_t size) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
}

struct Scratch {
  fs::path dir;
  std::vector<std::string> originals;  // kFiles' contents
};

const Scratch& MakeScratch() {
  static const Scratch scratch = [] {
    const char* src_env = std::getenv("GAZEBANK_FUZZ_PACK");
    if (!src_env || !fs::is_regular_file(fs::path(src_env) / "pack.json")) {
      std::fprintf(stderr,
                   "fuzz_model_pack: set GAZEBANK_FUZZ_PACK to a built-in pack folder "
                   "(build/packs/builtin, made by scripts/setup)\n");
      std::exit(2);
    }
    Scratch s;
    s.dir = gazebank::fuzz::ScratchPath("pack");
    fs::remove_all(s.dir);
    for (const auto& e : fs::recursive_directory_iterator(src_env)) {
      const fs::path rel = fs::relative(e.path(), src_env), to = s.dir / rel;
      if (e.is_directory()) {
        fs::create_directories(to);
        continue;
      }
      fs::create_directories(to.parent_path());
      const std::string ext = e.path().extension().string();
      if (ext == ".png" || ext == ".jpg" || ext == ".exr" || ext == ".hdr")
        WriteWhole(to, "", 0);  // present, not decoded by the loader
      else
        fs::copy_file(e.path(), to, fs::copy_options::overwrite_existing);
    }
    for (const char* f : kFiles) s.originals.push_back(ReadWhole(s.dir / f));
    // The unmodified pack must load, or every input would be refused for the wrong reason.
    if (!gazebank::synth::LoadEyeModelPack(s.dir).ok()) {
      std::fprintf(stderr, "fuzz_model_pack: the pack in %s does not load\n", src_env);
      std::exit(2);
    }
    return s;
  }();
  return scratch;
}

bool Finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

void CheckUsable(const gazebank::synth::EyeModelPack& p) {
  const auto& s = p.shape;
  for (const auto& v : s.mean)
    if (!Finite(v)) std::abort();
  for (const auto& c : s.components) {
    if (c.size() != s.mean.size()) std::abort();
    for (const auto& v : c)
      if (!Finite(v)) std::abort();
  }
  for (double v : s.coeff_mean)
    if (!std::isfinite(v)) std::abort();
  for (double v : s.coeff_std)
    if (!std::isfinite(v) || v < 0) std::abort();
  for (const auto* m : {&p.eye_region, &p.eyeball, &p.wetness, &p.lash_template})
    for (const auto& v : m->positions)
      if (!Finite(v)) std::abort();
  for (const auto* sub : {&p.eye_region_subdivision, &p.wetness_subdivision}) {
    for (double w : sub->weights)
      if (!std::isfinite(w)) std::abort();
    for (uint32_t i : sub->indices)
      if (i >= sub->control_count) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const Scratch& s = MakeScratch();
  const size_t which = data[0] % kFileCount;
  const fs::path file = s.dir / kFiles[which];
  WriteWhole(file, reinterpret_cast<const char*>(data + 1), size - 1);
  auto pack = gazebank::synth::LoadEyeModelPack(s.dir);
  if (pack.ok()) CheckUsable(*pack);
  WriteWhole(file, s.originals[which].data(), s.originals[which].size());
  return 0;
}
