// SPDX-License-Identifier: MIT
// The built-in pack generator's parts, shared by its files (internal: nothing outside
// builtin_*.cpp includes this): the topology and anatomy (builtin_anatomy.cpp), the Loop
// subdivision tables (builtin_subdivision.cpp), the textures (builtin_textures.cpp); the writers
// and WriteBuiltinPack are in builtin_pack.cpp. Frames and units as builtin_pack.cpp says.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/random.h"
#include "synth/builtin_pack.h"

namespace gazebank::synth::builtin {

using V2 = glm::dvec2;
using V3 = glm::dvec3;
using Tri = std::array<uint32_t, 3>;

// ---------------------------------------------------------------------------------------------
// Topology: 10 rings x 20 columns around the eye opening, plus the medial canthus vertex and two
// inner caruncle vertices. Rings 0-5 are the named loops of the UnityEyes topology (SPEC.md
// section 3: margin, anterior margin, fold apex, between fold and crease, crease, outer); rings
// 6-9 reach out to the brow, cheek, temple and nose side. Columns: 0-2 and 18-19 medial
// (caruncle), 3-9 upper lid medial -> lateral, 10 the lateral canthus, 11-17 lower lid lateral
// -> medial.
constexpr int kCols = 20, kRings = 10;
constexpr int Id(int ring, int col) { return ring * kCols + col; }
// Eyeball (mm): sclera sphere, corneal apex, limbus ring (SPEC.md section 2.3).
constexpr double kScleraMm = 12.05, kApexMm = 13.03, kLimbusZMm = 10.75, kLimbusRMm = 5.87;
constexpr int kMedialCorner = kRings * kCols;  // interior margin element 0
constexpr int kCaruncleNear = kMedialCorner + 1;
constexpr int kCaruncleFar = kMedialCorner + 2;
constexpr int kRegionVertices = kMedialCorner + 3;

// ---------------------------------------------------------------------------------------------
// Anatomy.
enum Param {
  kFissureLength,
  kUpperMarginHeight,
  kLowerMarginHeight,
  kCanthalTilt,
  kCreaseHeight,
  kHooding,
  kEpicanthus,
  kProtrusion,
  kBrowRidge,
  kCheek,
  kParamCount
};
using Anatomy = std::array<double, kParamCount>;

constexpr double kUvSpanMm = 80.0;
constexpr double kEyeUvPerMetre = 24.0;
constexpr int kEyeSegments = 32;
constexpr double kPupilUv = 0.042;  // a 3.5 mm pupil at rest

// ---------------------------------------------------------------------------------------------
// Loop subdivision tables (Warren's weights), the format of SubdivData/ (SPEC.md section 2.2).
struct LoopTables {
  int max_terms = 0;
  std::vector<std::vector<std::pair<uint32_t, double>>> rows;
  std::vector<Tri> triangles;
};

struct SkinStyle {
  std::string id;
  cv::Vec3d tone;  // RGB, gamma space, 0..1
  double pores, wrinkles, pigment;
  cv::Vec3d brow;  // brow hair RGB
  double brow_density;
  double bumpiness;
};

struct SkinFields {
  int size;
  cv::Mat d_margin, d_crease, inside, caruncle;  // mm, mm, 0/1, 0/1
  std::vector<V2> layout;
};

struct SkinMaps {
  cv::Mat color, look_down, height;
};

struct EyeballMesh {
  std::vector<V3> positions;  // metres, U
  std::vector<V2> uvs;
  std::vector<Tri> triangles;
  std::array<int, 32> limbus{};
};

struct IrisStyle {
  std::string name;
  cv::Vec3d inner, outer;  // RGB
};

// Topology (builtin_anatomy.cpp).
std::array<int, 16> InteriorMargin();
std::array<int, 16> AnteriorMargin();
std::array<int, 7> Caruncle();

// Anatomy, layout and the region's shape (builtin_anatomy.cpp).
double Smoothstep(double e0, double e1, double x);
Anatomy MeanAnatomy();
Anatomy DrawAnatomy(RandomStream& rng);
std::vector<V2> Layout(const Anatomy& a);
double FaceDepth(V2 q, const Anatomy& a);
std::vector<V3> RegionShape(const Anatomy& a);
Tri FacingViewer(const std::vector<V2>& layout, uint32_t a, uint32_t b, uint32_t c);
std::vector<Tri> RegionTriangles(const std::vector<V2>& layout);
EyeballMesh MakeEyeball();
double LimbusUv();  // the limbus radius in eyeball texture units

// Loop subdivision tables (builtin_subdivision.cpp).
LoopTables LoopSubdivide(size_t vertex_count, const std::vector<Tri>& tris);

// Textures (builtin_textures.cpp).
double Noise(double x, double y, uint32_t seed, int period = 0);
double Fbm(double x, double y, uint32_t seed, int octaves, int period = 0);
V2 UvOf(V2 mm);
std::vector<SkinStyle> SkinStyles();
SkinFields MakeSkinFields(int size);
SkinMaps MakeSkin(const SkinStyle& s, const SkinFields& f, uint64_t seed, int index);
cv::Mat MarginMask(const SkinFields& f);
cv::Mat SkinDetail(int size, uint32_t seed);
std::vector<IrisStyle> IrisStyles();
cv::Mat MakeIris(const IrisStyle& st, int n, uint64_t seed, int index);
cv::Mat EyeballGloss(int n);
cv::Mat EyeballHeight(int n, uint32_t seed);
cv::Mat LashTexture(int n, bool top, uint64_t seed, int index);
cv::Mat ScatterLut(int n);

}  // namespace gazebank::synth::builtin
