// SPDX-License-Identifier: MIT
// The .3ds reader on files written here, byte by byte, and vertex normals on shapes whose normals
// are known.
#include "synth/mesh.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "core/file_io.h"

namespace gazebank::synth {
namespace {
namespace fs = std::filesystem;

// A little-endian .3ds chunk: u16 id, u32 length (header included), then the body.
std::string Chunk(uint16_t id, const std::string& body) {
  std::string c(6, '\0');
  const uint32_t len = static_cast<uint32_t>(6 + body.size());
  std::memcpy(&c[0], &id, 2);
  std::memcpy(&c[2], &len, 4);
  return c + body;
}
template <typename T>
std::string Bytes(T v) {
  std::string s(sizeof v, '\0');
  std::memcpy(&s[0], &v, sizeof v);
  return s;
}

// One object "quad": 4 vertices, 2 faces (a, b, c, flags each), 4 UVs.
std::string QuadFile(const std::vector<uint16_t>& face_words = {0, 1, 2, 0, 0, 2, 3, 0}) {
  std::string verts = Bytes<uint16_t>(4), uvs = Bytes<uint16_t>(4), faces = Bytes<uint16_t>(2);
  const float p[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (const auto& v : p)
    for (float x : v) verts += Bytes(x);
  for (const auto& v : p) uvs += Bytes(v[0]) + Bytes(v[1]);
  for (uint16_t f : face_words) faces += Bytes(f);
  const std::string mesh = Chunk(0x4100, Chunk(0x4110, verts) + Chunk(0x4120, faces) +
                                             Chunk(0x4140, uvs) + Chunk(0x4171, "skip me"));
  return Chunk(0x4D4D, Chunk(0x3D3D, Chunk(0x4000, std::string("quad") + '\0' + mesh)));
}

class MeshTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gazebank_mesh_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path Write(const std::string& name, const std::string& bytes) {
    EXPECT_TRUE(WriteFileAtomic(dir_ / name, bytes).ok());
    return dir_ / name;
  }
  fs::path dir_;
};

TEST_F(MeshTest, ReadsObjectsVerticesFacesAndUvsAndSkipsOtherChunks) {
  auto meshes = Read3ds(Write("quad.3ds", QuadFile()));
  ASSERT_TRUE(meshes.ok()) << meshes.message();
  ASSERT_EQ(meshes->size(), 1u);
  const Mesh& m = meshes->front();
  EXPECT_EQ(m.name, "quad");
  ASSERT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.positions[2], glm::dvec3(1, 1, 0));
  ASSERT_EQ(m.uvs.size(), 4u);
  EXPECT_EQ(m.uvs[3], glm::dvec2(0, 1));
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.triangles[1], (std::array<uint32_t, 3>{0, 2, 3}));
}

TEST_F(MeshTest, TruncatedForeignAndMissingFilesAreNamed) {
  const std::string good = QuadFile();
  auto cut = Read3ds(Write("cut.3ds", good.substr(0, good.size() - 9)));
  ASSERT_FALSE(cut.ok());
  EXPECT_NE(cut.message().find("cut.3ds"), std::string::npos) << cut.message();
  auto foreign = Read3ds(Write("png.3ds", "\x89PNG\r\n\x1a\n not a mesh"));
  ASSERT_FALSE(foreign.ok());
  EXPECT_NE(foreign.message().find("png.3ds"), std::string::npos) << foreign.message();
  auto missing = Read3ds(dir_ / "none.3ds");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("none.3ds"), std::string::npos) << missing.message();
}

TEST_F(MeshTest, AFaceIndexPastTheVerticesIsRefused) {
  // The second face's last index is 9, of 4 vertices.
  auto r = Read3ds(Write("bad.3ds", QuadFile({0, 1, 2, 0, 0, 2, 9, 0})));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("face index 9"), std::string::npos) << r.message();
}

// Found by fuzz_3ds: a NaN coordinate was read as a vertex and reached the renderer.
TEST_F(MeshTest, NonFiniteVerticesAndUvsAreRefused) {
  std::string file = QuadFile();
  const float nan = std::nanf(""), inf = INFINITY;
  // The first vertex's y: after the headers of 0x4D4D, 0x3D3D, 0x4000 + "quad\0", 0x4100, 0x4110
  // and its u16 count.
  const size_t first_vertex = 6 + 6 + 6 + 5 + 6 + 6 + 2;
  std::string bad = file;
  std::memcpy(&bad[first_vertex + 4], &nan, 4);
  auto r = Read3ds(Write("nan.3ds", bad));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("not a finite number"), std::string::npos) << r.message();
  // The last UV (the file ends with the UV chunk's body, then the 13-byte skipped chunk).
  bad = file;
  std::memcpy(&bad[file.size() - 13 - 4], &inf, 4);
  r = Read3ds(Write("inf.3ds", bad));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("not a finite number"), std::string::npos) << r.message();
}

TEST_F(MeshTest, DeeplyNestedChunksAndEmptyCountChunksAreRefused) {
  std::string nested = Chunk(0x4100, "");
  for (int i = 0; i < 40; ++i) nested = Chunk(0x3D3D, nested);  // 16 levels are allowed
  auto r = Read3ds(Write("deep.3ds", Chunk(0x4D4D, nested)));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("nested deeper"), std::string::npos) << r.message();
  // A vertex chunk too short to hold its own count, at the very end of the file.
  const std::string empty_count = Chunk(
      0x4D4D,
      Chunk(0x3D3D, Chunk(0x4000, std::string("e") + '\0' + Chunk(0x4100, Chunk(0x4110, "")))));
  r = Read3ds(Write("short.3ds", empty_count));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("shorter than its element count"), std::string::npos) << r.message();
}

TEST(VertexNormals, FlatQuadFacesTheWayAsked) {
  const std::vector<glm::dvec3> p = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const std::vector<std::array<uint32_t, 3>> t = {{0, 1, 2}, {0, 2, 3}};
  for (const glm::dvec3& n : VertexNormals(p, t, {0, 0, 1})) EXPECT_EQ(n, glm::dvec3(0, 0, 1));
  for (const glm::dvec3& n : VertexNormals(p, t, {0, 0, -1})) EXPECT_EQ(n, glm::dvec3(0, 0, -1));
}

TEST(VertexNormals, OctahedronNormalsPointOutwardAlongTheVertices) {
  const std::vector<glm::dvec3> p = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                     {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  // Faces in mixed winding: outward_from_origin must fix each normal on its own.
  const std::vector<std::array<uint32_t, 3>> t = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {0, 4, 3},
                                                  {0, 5, 2}, {2, 5, 1}, {1, 5, 3}, {3, 5, 0}};
  const auto n = VertexNormals(p, t, glm::dvec3(0.0), /*outward_from_origin=*/true);
  ASSERT_EQ(n.size(), p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(glm::length(n[i]), 1.0, 1e-12);
    EXPECT_GT(glm::dot(n[i], p[i]), 0.99) << i;  // by symmetry, along the vertex itself
  }
}

}  // namespace
}  // namespace gazebank::synth
