// SPDX-License-Identifier: MIT
// libFuzzer target: the .3ds mesh reader (synth/mesh.h) on arbitrary file contents. Whatever it
// accepts must be a mesh the renderer can use: finite positions and UVs, every face index inside
// its object's vertices, as many UVs as vertices (or none); anything else aborts as a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "synth/mesh.h"
#include "tests/fuzz/scratch.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const auto path = gazebank::fuzz::ScratchPath("3ds", ".3ds");
  if (!gazebank::fuzz::WriteInput(path, data, size)) return 0;
  auto meshes = gazebank::synth::Read3ds(path);
  if (!meshes.ok()) return 0;
  if (meshes->empty()) std::abort();
  for (const auto& m : *meshes) {
    for (const auto& p : m.positions)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) std::abort();
    for (const auto& uv : m.uvs)
      if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) std::abort();
    if (!m.uvs.empty() && m.uvs.size() != m.positions.size()) std::abort();
    for (const auto& t : m.triangles)
      for (uint32_t v : t)
        if (v >= m.positions.size()) std::abort();
  }
  return 0;
}
