// SPDX-License-Identifier: MIT
// Triangle meshes as the synthesizer uses them, and a reader for the Autodesk .3ds files of the
// UnityEyes asset pack (only the chunks those files use: objects, vertices, faces, UVs).
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/status.h"

namespace gazebank::synth {

struct Mesh {
  std::string name;
  std::vector<glm::dvec3> positions;
  std::vector<glm::dvec2> uvs;  // empty when the file has none
  std::vector<std::array<uint32_t, 3>> triangles;
};

// Reads every mesh object of a .3ds file, positions as stored (the file frame F of SPEC.md).
StatusOr<std::vector<Mesh>> Read3ds(const std::filesystem::path& path);

// Area-weighted vertex normals. When `towards` is non-zero the whole set is flipped, if needed,
// so that the mean normal points along it; when `outward_from_origin` is set each normal is
// flipped to point away from the origin (for closed, star-shaped meshes such as the eyeball).
std::vector<glm::dvec3> VertexNormals(const std::vector<glm::dvec3>& positions,
                                      const std::vector<std::array<uint32_t, 3>>& triangles,
                                      const glm::dvec3& towards = glm::dvec3(0.0),
                                      bool outward_from_origin = false);

}  // namespace gazebank::synth
