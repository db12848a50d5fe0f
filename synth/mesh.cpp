// SPDX-License-Identifier: MIT
// .3ds chunk layout: u16 id, u32 length (header included). Containers used by these files:
// 0x4D4D main -> 0x3D3D editor -> 0x4000 object (a C string name, then chunks) -> 0x4100 mesh ->
// 0x4110 vertices (u16 n, n x 3 f32), 0x4120 faces (u16 n, n x 4 u16 with a flags word),
// 0x4140 UVs (u16 n, n x 2 f32). Everything else is skipped.
#include "synth/mesh.h"

#include <glm/geometric.hpp>

#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "core/file_io.h"

namespace gazebank::synth {
namespace {

class Reader {
 public:
  Reader(const std::string& data, std::string path) : data_(data), path_(std::move(path)) {}

  // Containers nest a few levels in real files; a file of nothing but nested headers would
  // otherwise recurse once per 6 bytes.
  static constexpr int kMaxDepth = 16;

  Status ParseChunks(size_t begin, size_t end, Mesh* mesh, std::vector<Mesh>* out, int depth = 0) {
    if (depth > kMaxDepth)
      return Status::Error(fmt::format("{}: chunks nested deeper than {}", path_, kMaxDepth));
    size_t pos = begin;
    while (pos + 6 <= end) {
      const uint16_t id = U16(pos);
      const uint32_t len = U32(pos + 2);
      if (len < 6 || pos + len > end)
        return Status::Error(fmt::format("{}: corrupt chunk 0x{:04X} at byte {}", path_, id, pos));
      const size_t body = pos + 6, stop = pos + len;
      switch (id) {
        case 0x4D4D:
        case 0x3D3D:
        case 0x4100:
          GB_RETURN_IF_ERROR(ParseChunks(body, stop, mesh, out, depth + 1));
          break;
        case 0x4000: {
          Mesh m;
          size_t p = body;
          while (p < stop && data_[p] != '\0') m.name += data_[p++];
          GB_RETURN_IF_ERROR(ParseChunks(p + 1, stop, &m, out, depth + 1));
          if (!m.positions.empty()) out->push_back(std::move(m));
          break;
        }
        case 0x4110: {
          if (!mesh) break;
          if (body + 2 > stop) return Truncated(id);
          const uint16_t n = U16(body);
          if (body + 2 + size_t{n} * 12 > stop) return Truncated(id);
          for (uint16_t i = 0; i < n; ++i) {
            const glm::dvec3 v{F32(body + 2 + i * 12), F32(body + 6 + i * 12),
                               F32(body + 10 + i * 12)};
            if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
              return NotFinite(id, i);
            mesh->positions.push_back(v);
          }
          break;
        }
        case 0x4120: {
          if (!mesh) break;
          if (body + 2 > stop) return Truncated(id);
          const uint16_t n = U16(body);
          if (body + 2 + size_t{n} * 8 > stop) return Truncated(id);
          for (uint16_t i = 0; i < n; ++i) {
            const size_t f = body + 2 + i * 8;
            mesh->triangles.push_back({U16(f), U16(f + 2), U16(f + 4)});
          }
          break;
        }
        case 0x4140: {
          if (!mesh) break;
          if (body + 2 > stop) return Truncated(id);
          const uint16_t n = U16(body);
          if (body + 2 + size_t{n} * 8 > stop) return Truncated(id);
          for (uint16_t i = 0; i < n; ++i) {
            const glm::dvec2 uv{F32(body + 2 + i * 8), F32(body + 6 + i * 8)};
            if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) return NotFinite(id, i);
            mesh->uvs.push_back(uv);
          }
          break;
        }
        default:
          break;
      }
      pos = stop;
    }
    return Status::Ok();
  }

 private:
  Status NotFinite(uint16_t id, int element) const {
    return Status::Error(
        fmt::format("{}: chunk 0x{:04X} element {} is not a finite number", path_, id, element));
  }
  Status Truncated(uint16_t id) const {
    return Status::Error(
        fmt::format("{}: chunk 0x{:04X} is shorter than its element count", path_, id));
  }
  uint16_t U16(size_t p) const {
    uint16_t v;
    std::memcpy(&v, data_.data() + p, 2);
    return v;
  }
  uint32_t U32(size_t p) const {
    uint32_t v;
    std::memcpy(&v, data_.data() + p, 4);
    return v;
  }
  double F32(size_t p) const {
    float v;
    std::memcpy(&v, data_.data() + p, 4);
    return v;
  }
  const std::string& data_;
  std::string path_;
};

}  // namespace

StatusOr<std::vector<Mesh>> Read3ds(const std::filesystem::path& path) {
  GB_ASSIGN_OR_RETURN(auto data, ReadFile(path));
  if (data.size() < 6 || static_cast<uint8_t>(data[0]) != 0x4D ||
      static_cast<uint8_t>(data[1]) != 0x4D)
    return Status::Error(fmt::format("{}: not a .3ds file", path.string()));
  std::vector<Mesh> meshes;
  Reader r(data, path.string());
  GB_RETURN_IF_ERROR(r.ParseChunks(0, data.size(), nullptr, &meshes));
  for (const Mesh& m : meshes) {
    for (const auto& t : m.triangles)
      for (uint32_t v : t)
        if (v >= m.positions.size())
          return Status::Error(
              fmt::format("{}: object '{}' has a face index {} past its {} vertices", path.string(),
                          m.name, v, m.positions.size()));
    if (!m.uvs.empty() && m.uvs.size() != m.positions.size())
      return Status::Error(fmt::format("{}: object '{}' has {} UVs for {} vertices", path.string(),
                                       m.name, m.uvs.size(), m.positions.size()));
  }
  if (meshes.empty()) return Status::Error(fmt::format("{}: no mesh objects", path.string()));
  return meshes;
}

std::vector<glm::dvec3> VertexNormals(const std::vector<glm::dvec3>& positions,
                                      const std::vector<std::array<uint32_t, 3>>& triangles,
                                      const glm::dvec3& towards, bool outward_from_origin) {
  std::vector<glm::dvec3> n(positions.size(), glm::dvec3(0.0));
  for (const auto& t : triangles) {
    // The cross product's length is twice the area: an area-weighted sum.
    const glm::dvec3 fn =
        glm::cross(positions[t[1]] - positions[t[0]], positions[t[2]] - positions[t[0]]);
    for (uint32_t v : t) n[v] += fn;
  }
  glm::dvec3 mean(0.0);
  for (auto& v : n) {
    const double len = glm::length(v);
    v = len > 0 ? v / len : glm::dvec3(0, 0, 1);
    mean += v;
  }
  if (glm::length(towards) > 0 && glm::dot(mean, towards) < 0)
    for (auto& v : n) v = -v;
  if (outward_from_origin)
    for (size_t i = 0; i < n.size(); ++i)
      if (glm::dot(n[i], positions[i]) < 0) n[i] = -n[i];
  return n;
}

}  // namespace gazebank::synth
