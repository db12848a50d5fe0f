// SPDX-License-Identifier: MIT
// The built-in eye model pack generator (see builtin_pack.h and docs/builtin-pack.md).
//
// Working frame: U of ../shared/unityeyes/SPEC.md section 0 (x = the subject's right, which is
// the nasal side of this left eye; y up; z out of the face; eyeball centre at the origin), in
// millimetres while designing and metres when written. Files are written in the file frame F,
// (X, Y, Z) = (-x, -z, y), so that the pack loader's F -> U conversion gives the design back.
#include "synth/builtin_pack.h"

#include <xxhash.h>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/angles.h"
#include "core/file_io.h"
#include "core/random.h"
#include "synth/unity_frame.h"

namespace gazebank::synth {
namespace fs = std::filesystem;
namespace {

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

std::array<int, 16> InteriorMargin() {
  std::array<int, 16> m{};
  m[0] = kMedialCorner;
  for (int k = 1; k < 16; ++k) m[k] = Id(0, 2 + k);  // columns 3..17
  return m;
}
std::array<int, 16> AnteriorMargin() {
  std::array<int, 16> m{};
  m[0] = kCaruncleNear;
  for (int k = 1; k < 16; ++k) m[k] = Id(1, 2 + k);
  return m;
}
// Order of the UnityEyes caruncle list: lower-near, centre-near, upper-near, upper-far,
// centre-far, lower-far, tip (the shrink-wrap's decay rules index it so).
std::array<int, 7> Caruncle() {
  return {Id(0, 18), kCaruncleNear, Id(0, 2), Id(0, 1), kCaruncleFar, Id(0, 19), Id(0, 0)};
}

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

double Smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

Anatomy MeanAnatomy() {
  Anatomy a{};
  for (int i = 0; i < kParamCount; ++i) a[i] = AnatomyParameters()[i].mean;
  return a;
}

Anatomy DrawAnatomy(RandomStream& rng) {
  Anatomy a{};
  for (int i = 0; i < kParamCount; ++i) {
    const AnatomyParameter& p = AnatomyParameters()[i];
    double v;
    do v = p.mean + p.sd * rng.Normal();
    while (v < p.lo || v > p.hi);  // truncated normal by rejection
    a[i] = v;
  }
  return a;
}

// The eye-region layout in the face's front plane (mm): where every vertex sits seen from the
// front. Ring 0 is the lid margin and caruncle; rings 1-5 are offset outwards from it by
// anatomical distances; rings 6-9 fan out to a rounded box.
std::vector<V2> Layout(const Anatomy& a) {
  std::vector<V2> p(kRegionVertices);
  // Not DegToRad: x * pi / 180 and DegToRad's x * (pi / 180) differ in the last bit, and this
  // rounding is part of the pack's bytes (content hash 3a83b2ec7731c613, which every built-in
  // figure in the README was measured on).
  const double tilt = a[kCanthalTilt] * M_PI / 180.0, pfl = a[kFissureLength];
  // The canthal line runs below the visual axis: the iris centre sits above the corners, as in
  // MPIIGaze's crops (calibrated with 5k banks: realism 0.582 at -0.8 mm, 0.569 at -2.8 mm).
  const double yc = -2.8;
  const V2 lateral(-0.48 * pfl, yc + 0.5 * pfl * std::tan(tilt));
  const V2 medial_end(0.52 * pfl, yc - 0.5 * pfl * std::tan(tilt));
  const V2 ax = glm::normalize(medial_end - lateral), up(-ax.y, ax.x);
  // The caruncle's visible length shrinks under an epicanthic fold.
  const double cl = 0.11 * pfl * (1.0 - 0.35 * a[kEpicanthus]), ch = 1.6 * pfl / 28.0;
  const V2 m0 = medial_end - ax * cl;
  const double gu = std::log(0.5) / std::log(0.42);  // upper lid apex a little nasal of centre
  auto base = [&](double s) { return m0 + (lateral - m0) * s; };
  auto upper = [&](double s) {
    return base(s) +
           up * (a[kUpperMarginHeight] - yc) * std::pow(std::sin(M_PI * std::pow(s, gu)), 0.85);
  };
  auto lower = [&](double s) {
    return base(s) - up * (a[kLowerMarginHeight] + yc) * std::pow(std::sin(M_PI * s), 0.9);
  };
  for (int k = 1; k <= 7; ++k) p[Id(0, 2 + k)] = upper(k / 8.0);
  p[Id(0, 10)] = lateral;
  for (int k = 1; k <= 7; ++k) p[Id(0, 10 + k)] = lower((8 - k) / 8.0);
  p[kMedialCorner] = m0;
  auto car = [&](double along, double height) {
    return m0 + ax * (along * cl) + up * (height * ch);
  };
  p[Id(0, 2)] = car(0.45, 0.45);
  p[kCaruncleNear] = car(0.45, -0.05);
  p[Id(0, 18)] = car(0.40, -0.60);
  p[Id(0, 1)] = car(0.92, 0.25);
  p[kCaruncleFar] = car(0.80, -0.15);
  p[Id(0, 0)] = car(1.0, -0.15);
  p[Id(0, 19)] = car(0.88, -0.55);

  // Outward normals of ring 0.
  V2 centre(0.0);
  for (int j = 0; j < kCols; ++j) centre += p[Id(0, j)];
  centre /= double(kCols);
  std::array<V2, kCols> n;
  for (int j = 0; j < kCols; ++j) {
    const V2 t = p[Id(0, (j + 1) % kCols)] - p[Id(0, (j + kCols - 1) % kCols)];
    V2 nj = glm::normalize(V2(t.y, -t.x));
    if (glm::dot(nj, p[Id(0, j)] - centre) < 0) nj = -nj;
    n[j] = nj;
  }
  // Ring offsets (mm from the margin): upper lid up to the crease and the fold above it, the
  // lower lid, and the medial (caruncle) side.
  const double crease = a[kCreaseHeight];
  const std::array<double, 6> upper_off = {
      0, 0.9, 1.9, 0.5 * (1.9 + crease), crease, crease + 3.5 - 2.2 * a[kHooding]};
  const std::array<double, 6> lower_off = {0, 0.9, 2.1, 3.6, 5.2, 8.0};
  const std::array<double, 6> medial_off = {0, 0.7, 1.5, 2.4, 3.4, 5.5};
  static constexpr std::array<double, kCols> wu = {0,   0, 0.25, 0.6, 0.9, 1, 1, 1, 0.85, 0.55,
                                                   0.2, 0, 0,    0,   0,   0, 0, 0, 0,    0};
  static constexpr std::array<double, kCols> wm = {1, 1, 1, 0.3, 0, 0, 0, 0,   0, 0,
                                                   0, 0, 0, 0,   0, 0, 0, 0.3, 1, 1};
  for (int i = 1; i <= 5; ++i)
    for (int j = 0; j < kCols; ++j) {
      const double o =
          wm[j] * medial_off[i] + (1 - wm[j]) * (wu[j] * upper_off[i] + (1 - wu[j]) * lower_off[i]);
      p[Id(i, j)] = p[Id(0, j)] + n[j] * o;
    }
  // The epicanthic fold draws the medial skin over the caruncle.
  for (int i = 1; i <= 3; ++i)
    for (int j : {0, 1, 2, 3, 17, 18, 19}) p[Id(i, j)] -= ax * (a[kEpicanthus] * 0.5 * (4 - i));

  // Rings 6-9: towards a rounded box (superellipse) reaching brow, cheek, temple and nose side.
  const V2 box_c(-1.0, -1.5), box_h(36.0, 31.0);
  auto box_value = [&](V2 q) {
    const V2 d = (q - box_c) / box_h;
    return std::pow(std::abs(d.x), 4) + std::pow(std::abs(d.y), 4);
  };
  static constexpr std::array<double, 4> fan = {0.2, 0.42, 0.68, 1.0};
  for (int j = 0; j < kCols; ++j) {
    const V2 p5 = p[Id(5, j)], dir = glm::normalize(p5 - centre);
    double lo = 0, hi = 80;
    for (int it = 0; it < 50; ++it) {
      const double mid = 0.5 * (lo + hi);
      (box_value(centre + dir * mid) < 1 ? lo : hi) = mid;
    }
    const V2 b = centre + dir * lo;
    for (int k = 0; k < 4; ++k) p[Id(6 + k, j)] = p5 + (b - p5) * fan[k];
  }
  return p;
}

// Depth of the face surface (mm, +z towards the viewer) at a front-plane point.
double FaceDepth(V2 q, const Anatomy& a) {
  const double x = q.x, y = q.y, push = -0.5 * (a[kProtrusion] - 16.0);
  // Eye level: lids over the eye, the lateral orbital rim Hertel-distance behind the corneal apex
  // (13 mm), the temple further back; medially the canthal hollow, then the side of the nose.
  const double rim = 13.0 - a[kProtrusion];
  double z = 13.5 + push;
  z += (rim - z) * Smoothstep(-6, -24, x);
  if (x < -24) z -= 0.6 * (-24 - x);
  z -= 3.0 * Smoothstep(9, 15, x) * (1 - Smoothstep(17, 25, x));
  z += 16.0 * std::pow(Smoothstep(21, 38, x), 1.3);
  // Above: the upper sulcus under the orbital rim (filled by hooding), the brow ridge.
  const double eye_window = std::exp(-std::pow((x + 2) / 14.0, 2));
  z -= (1.0 - a[kHooding]) * 1.3 * std::exp(-std::pow((y - 10) / 3.5, 2)) * eye_window;
  z +=
      a[kBrowRidge] * std::exp(-std::pow((y - 17) / 5.5, 2)) * std::exp(-std::pow((x + 3) / 20, 2));
  z += 0.6 * a[kBrowRidge] * Smoothstep(17, 27, y);
  // Below: the tear trough, then the cheek.
  z -= 0.3 * std::exp(-std::pow((y + 10) / 3.0, 2)) * eye_window;
  z += a[kCheek] * std::exp(-std::pow((y + 21) / 7.0, 2)) * std::exp(-std::pow((x + 4) / 14, 2));
  return z;
}

// Vertex positions (U frame, mm) of one eye region.
std::vector<V3> RegionShape(const Anatomy& a) {
  const std::vector<V2> p = Layout(a);
  std::vector<V3> out(p.size());
  // Rest distance of each ring from the eyeball surface (mm). The margin's snap onto the eyeball
  // (SPEC.md section 5, S1) is propagated unchanged to ring 1, so ring 1 keeps its lead over the
  // margin: the lid's thickness at its edge.
  static constexpr std::array<double, 6> lid_thickness = {0.5, 1.5, 2.4, 2.8, 3.3, 5.4};
  auto lid_depth = [&](V2 q, double over) {
    const double r = kScleraMm + over, s = r * r - glm::dot(q, q);
    return s > 0 ? std::sqrt(s) : 0.0;
  };
  for (size_t v = 0; v < p.size(); ++v) {
    const int ring = v < size_t(kMedialCorner) ? int(v) / kCols : 0;
    const int col = v < size_t(kMedialCorner) ? int(v) % kCols : 0;
    const double face = FaceDepth(p[v], a);
    double z;
    // Rings 0-5 lie on shells around the eyeball; where a shell has turned away (the canthi),
    // on the face surface behind the lids.
    if (ring <= 5) {
      const double shell = lid_depth(p[v], lid_thickness[ring]);
      const double r = kScleraMm + lid_thickness[ring];
      const double off = glm::dot(p[v], p[v]) / (r * r);  // 1 where the shell is edge-on
      const double w = Smoothstep(0.75, 0.98, off);
      z = (1 - w) * shell + w * std::max(shell, face - 2.0);
      if (ring == 5) z = std::max(z, face - 1.0);
      // Below the eye the skin flattens into the cheek instead of following the globe.
      const bool lower = col >= 11 && col <= 17;
      if (lower && ring >= 3) z = std::max(z, face - (ring == 3 ? 1.6 : 1.0));
    } else {
      z = face;
    }
    // Hooding: the fold above the crease comes forward.
    if ((ring == 5 || ring == 6) && col >= 3 && col <= 9)
      z += a[kHooding] * (ring == 5 ? 1.2 : 0.6);
    V3 q(p[v], z);
    // Skin starts outside the eyeball: the shrink-wrap casts ignore a sphere that encloses their
    // origin, so a vertex left inside would stay there.
    if (ring >= 1 && ring <= 5) {
      const double min_r = kScleraMm + lid_thickness[ring];
      if (glm::length(q) < min_r) q *= min_r / glm::length(q);
    }
    out[v] = q;
  }
  return out;
}

// Triangle (a, b, c) wound counter-clockwise in the front-plane layout, so its right-hand normal
// points towards the viewer (+z).
Tri FacingViewer(const std::vector<V2>& layout, uint32_t a, uint32_t b, uint32_t c) {
  const V2 e1 = layout[b] - layout[a], e2 = layout[c] - layout[a];
  if (e1.x * e2.y - e1.y * e2.x < 0) std::swap(b, c);
  return {a, b, c};
}

// Triangles of the region, counter-clockwise seen from +z (right-hand normal towards the viewer).
std::vector<Tri> RegionTriangles(const std::vector<V2>& layout) {
  std::vector<Tri> tris;
  auto add = [&](uint32_t a, uint32_t b, uint32_t c) {
    tris.push_back(FacingViewer(layout, a, b, c));
  };
  for (int i = 0; i + 1 < kRings; ++i)
    for (int j = 0; j < kCols; ++j) {
      const uint32_t a = Id(i, j), b = Id(i, (j + 1) % kCols), c = Id(i + 1, (j + 1) % kCols),
                     d = Id(i + 1, j);
      // The shorter diagonal.
      if (glm::length(layout[a] - layout[c]) <= glm::length(layout[b] - layout[d]))
        add(a, b, c), add(a, c, d);
      else
        add(a, b, d), add(b, c, d);
    }
  const uint32_t m0 = kMedialCorner, kn = kCaruncleNear, kf = kCaruncleFar;
  const uint32_t c0 = Id(0, 0), c1 = Id(0, 1), c2 = Id(0, 2), c18 = Id(0, 18), c19 = Id(0, 19);
  const uint32_t m1 = Id(0, 3), m15 = Id(0, 17);
  add(m0, c2, m1), add(m0, m15, c18), add(m0, kn, c2), add(m0, c18, kn), add(kn, c1, c2);
  add(kn, kf, c1), add(kf, c0, c1), add(kf, c19, c0), add(kn, c19, kf), add(kn, c18, c19);
  return tris;
}

// ---------------------------------------------------------------------------------------------
// Loop subdivision tables (Warren's weights), the format of SubdivData/ (SPEC.md section 2.2).
struct LoopTables {
  int max_terms = 0;
  std::vector<std::vector<std::pair<uint32_t, double>>> rows;
  std::vector<Tri> triangles;
};

LoopTables LoopSubdivide(size_t vertex_count, const std::vector<Tri>& tris) {
  LoopTables t;
  std::map<std::pair<uint32_t, uint32_t>, std::vector<uint32_t>> edges;  // -> opposite vertices
  for (const Tri& f : tris)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = f[k], b = f[(k + 1) % 3], c = f[(k + 2) % 3];
      edges[{std::min(a, b), std::max(a, b)}].push_back(c);
    }
  std::vector<std::vector<uint32_t>> neighbours(vertex_count), boundary(vertex_count);
  for (const auto& [e, opp] : edges) {
    neighbours[e.first].push_back(e.second), neighbours[e.second].push_back(e.first);
    if (opp.size() == 1)
      boundary[e.first].push_back(e.second), boundary[e.second].push_back(e.first);
  }
  for (size_t v = 0; v < vertex_count; ++v) {
    std::vector<std::pair<uint32_t, double>> row;
    if (boundary[v].size() == 2) {
      row = {{uint32_t(v), 0.75}, {boundary[v][0], 0.125}, {boundary[v][1], 0.125}};
    } else {
      const size_t n = neighbours[v].size();
      const double beta = n == 3 ? 3.0 / 16.0 : 3.0 / (8.0 * n);
      row.push_back({uint32_t(v), 1.0 - n * beta});
      for (uint32_t u : neighbours[v]) row.push_back({u, beta});
    }
    t.rows.push_back(std::move(row));
  }
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> edge_row;
  for (const auto& [e, opp] : edges) {
    edge_row[e] = static_cast<uint32_t>(t.rows.size());
    if (opp.size() == 1)
      t.rows.push_back({{e.first, 0.5}, {e.second, 0.5}});
    else
      t.rows.push_back({{e.first, 0.375}, {e.second, 0.375}, {opp[0], 0.125}, {opp[1], 0.125}});
  }
  for (const auto& r : t.rows) t.max_terms = std::max<int>(t.max_terms, int(r.size()));
  auto mid = [&](uint32_t a, uint32_t b) { return edge_row.at({std::min(a, b), std::max(a, b)}); };
  for (const Tri& f : tris) {
    const uint32_t ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
    t.triangles.push_back({f[0], ab, ca});
    t.triangles.push_back({f[1], bc, ab});
    t.triangles.push_back({f[2], ca, bc});
    t.triangles.push_back({ab, bc, ca});
  }
  return t;
}

// ---------------------------------------------------------------------------------------------
// Writers. Every file goes through WriteFileAtomic and into the content hash.
class PackWriter {
 public:
  explicit PackWriter(fs::path root) : root_(std::move(root)), hash_(XXH3_createState()) {
    XXH3_64bits_reset(hash_.get());
  }
  Status Text(const std::string& rel, const std::string& text) {
    return Bytes(rel, std::as_bytes(std::span(text.data(), text.size())));
  }
  Status Image(const std::string& rel, const cv::Mat& img) {
    std::vector<uchar> buf;
    if (!cv::imencode(".png", img, buf, {cv::IMWRITE_PNG_COMPRESSION, 6}))
      return Status::Error("cannot encode " + rel);
    return Bytes(rel, std::as_bytes(std::span(buf.data(), buf.size())));
  }
  std::string Hash() { return fmt::format("{:016x}", XXH3_64bits_digest(hash_.get())); }

 private:
  Status Bytes(const std::string& rel, std::span<const std::byte> b) {
    const fs::path p = root_ / rel;
    GB_RETURN_IF_ERROR(EnsureDirectory(p.parent_path()));
    XXH3_64bits_update(hash_.get(), rel.data(), rel.size());
    XXH3_64bits_update(hash_.get(), b.data(), b.size());
    return WriteFileAtomic(p, b);
  }
  fs::path root_;
  struct FreeState {
    void operator()(XXH3_state_t* s) const { XXH3_freeState(s); }
  };
  std::unique_ptr<XXH3_state_t, FreeState> hash_;
};

// Frame U <-> the files' frame F (SPEC.md section 0): (x_U, y_U, z_U) = (-X, Z, -Y).
V3 UnityToFile(const V3& u) { return {-u.x, -u.z, u.y}; }

std::string Chunk(uint16_t id, const std::string& body) {
  std::string s(6, '\0');
  const uint32_t len = static_cast<uint32_t>(6 + body.size());
  std::memcpy(&s[0], &id, 2);
  std::memcpy(&s[2], &len, 4);
  return s + body;
}
template <typename T>
void Put(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

// A one-object .3ds file. Positions are given in U (metres) and written in F; the faces are
// reversed so that, after the mirror, they keep their orientation.
std::string Make3ds(const std::string& name, const std::vector<V3>& positions_u,
                    const std::vector<V2>& uvs, const std::vector<Tri>& tris) {
  std::string verts, faces, tex;
  Put<uint16_t>(verts, static_cast<uint16_t>(positions_u.size()));
  for (const V3& p : positions_u) {
    const V3 f = UnityToFile(p);
    Put<float>(verts, float(f.x)), Put<float>(verts, float(f.y)), Put<float>(verts, float(f.z));
  }
  Put<uint16_t>(faces, static_cast<uint16_t>(tris.size()));
  for (const Tri& t : tris) {
    Put<uint16_t>(faces, uint16_t(t[0])), Put<uint16_t>(faces, uint16_t(t[2]));
    Put<uint16_t>(faces, uint16_t(t[1])), Put<uint16_t>(faces, 0);
  }
  std::string mesh = Chunk(0x4110, verts) + Chunk(0x4120, faces);
  if (!uvs.empty()) {
    Put<uint16_t>(tex, static_cast<uint16_t>(uvs.size()));
    for (const V2& uv : uvs) Put<float>(tex, float(uv.x)), Put<float>(tex, float(uv.y));
    mesh += Chunk(0x4140, tex);
  }
  const std::string object = Chunk(0x4000, name + std::string(1, '\0') + Chunk(0x4100, mesh));
  return Chunk(0x4D4D, Chunk(0x3D3D, object));
}

Status WriteSubdivision(PackWriter& w, const std::string& name, const LoopTables& t,
                        const std::vector<V3>& control_u) {
  std::string idx, wts, tris, verts;
  for (const auto& row : t.rows) {
    V3 p(0.0);
    for (int k = 0; k < t.max_terms; ++k) {
      const auto [i, wk] = k < int(row.size()) ? row[k] : std::pair<uint32_t, double>{0, 0.0};
      idx += fmt::format("{}{}", k ? "," : "", i);
      wts += fmt::format("{}{:.8f}", k ? "," : "", wk);
      p += wk * control_u[i];
    }
    idx += '\n', wts += '\n';
    const V3 f = UnityToFile(p);
    verts += fmt::format("{:.8f},{:.8f},{:.8f}\n", f.x, f.y, f.z);
  }
  for (const Tri& tr : t.triangles) tris += fmt::format("{}\n{}\n{}\n", tr[0], tr[1], tr[2]);
  GB_RETURN_IF_ERROR(w.Text("SubdivData/new_v_idxs_" + name + ".txt", idx));
  GB_RETURN_IF_ERROR(w.Text("SubdivData/new_v_weights_" + name + ".txt", wts));
  GB_RETURN_IF_ERROR(w.Text("SubdivData/new_tris_" + name + ".txt", tris));
  return w.Text("SubdivData/new_verts_" + name + ".txt", verts);
}

// ---------------------------------------------------------------------------------------------
// Procedural noise: hashed lattice values, smooth interpolation, optional period for tiling.
uint32_t HashInts(int x, int y, uint32_t seed) {
  uint32_t h = seed * 0x9E3779B9u ^ uint32_t(x) * 0x85EBCA6Bu ^ uint32_t(y) * 0xC2B2AE35u;
  h ^= h >> 16, h *= 0x7FEB352Du, h ^= h >> 15, h *= 0x846CA68Bu, h ^= h >> 16;
  return h;
}
double Lattice(int x, int y, uint32_t seed, int period) {
  if (period > 0) x = ((x % period) + period) % period, y = ((y % period) + period) % period;
  return HashInts(x, y, seed) * (2.0 / 4294967295.0) - 1.0;
}
double Noise(double x, double y, uint32_t seed, int period = 0) {
  const double fx = std::floor(x), fy = std::floor(y);
  const int ix = int(fx), iy = int(fy);
  const double tx = x - fx, ty = y - fy;
  const double sx = tx * tx * (3 - 2 * tx), sy = ty * ty * (3 - 2 * ty);
  const double a = Lattice(ix, iy, seed, period), b = Lattice(ix + 1, iy, seed, period);
  const double c = Lattice(ix, iy + 1, seed, period), d = Lattice(ix + 1, iy + 1, seed, period);
  return (a + (b - a) * sx) + ((c + (d - c) * sx) - (a + (b - a) * sx)) * sy;
}
double Fbm(double x, double y, uint32_t seed, int octaves, int period = 0) {
  double sum = 0, amp = 0.5, norm = 0;
  for (int o = 0; o < octaves; ++o) {
    sum += amp * Noise(x, y, seed + o * 101u, period);
    norm += amp;
    x *= 2, y *= 2, amp *= 0.5;
    if (period) period *= 2;
  }
  return sum / norm;
}

// ---------------------------------------------------------------------------------------------
// Skin textures. UV (u, v) <-> front-plane mm: u = 0.5 + x / kUvSpanMm, v = 0.5 + y / kUvSpanMm.
// PNG row 0 is v = 1 (the loader flips, SPEC.md section 2.4).
constexpr double kUvSpanMm = 80.0;
V2 UvOf(V2 mm) { return {0.5 + mm.x / kUvSpanMm, 0.5 + mm.y / kUvSpanMm}; }

// An RGB colour in 0..1 as an 8-bit OpenCV (BGR) pixel.
cv::Vec3b Bgr8(const cv::Vec3d& rgb) {
  return {cv::saturate_cast<uchar>(255 * rgb[2]), cv::saturate_cast<uchar>(255 * rgb[1]),
          cv::saturate_cast<uchar>(255 * rgb[0])};
}

struct SkinStyle {
  std::string id;
  cv::Vec3d tone;  // RGB, gamma space, 0..1
  double pores, wrinkles, pigment;
  cv::Vec3d brow;  // brow hair RGB
  double brow_density;
  double bumpiness;
};

std::vector<SkinStyle> SkinStyles() {
  // Fitzpatrick I-VI, two variants each (a: finer, lighter brows; b: coarser, older skin).
  // Albedo (not lit colour): type II-III bracket the mean of the UnityEyes scans' textures,
  // about (0.53, 0.36, 0.29).
  const std::array<cv::Vec3d, 6> tones = {cv::Vec3d(0.66, 0.50, 0.42), cv::Vec3d(0.60, 0.43, 0.34),
                                          cv::Vec3d(0.55, 0.38, 0.29), cv::Vec3d(0.46, 0.31, 0.22),
                                          cv::Vec3d(0.34, 0.22, 0.16), cv::Vec3d(0.23, 0.15, 0.11)};
  const std::array<cv::Vec3d, 6> brows = {cv::Vec3d(0.55, 0.42, 0.28), cv::Vec3d(0.35, 0.25, 0.17),
                                          cv::Vec3d(0.22, 0.16, 0.11), cv::Vec3d(0.12, 0.09, 0.07),
                                          cv::Vec3d(0.08, 0.06, 0.05), cv::Vec3d(0.06, 0.05, 0.04)};
  std::vector<SkinStyle> out;
  for (int t = 0; t < 6; ++t)
    for (int k = 0; k < 2; ++k) {
      SkinStyle s;
      s.id = fmt::format("fp{}{}", t + 1, k ? 'b' : 'a');
      s.tone = tones[t];
      s.pores = k ? 0.07 : 0.045;
      s.wrinkles = k ? 0.12 : 0.05;
      s.pigment = 0.06 + 0.03 * t;
      s.brow = k ? brows[std::min(5, t + 1)] : brows[t];
      s.brow_density = k ? 1.0 : 0.7;
      s.bumpiness = k ? 0.15 : 0.12;
      out.push_back(s);
    }
  return out;
}

cv::Point MmToTexel(V2 mm, int size) {
  const V2 uv = UvOf(mm);
  return {int(std::lround(uv.x * size - 0.5)), int(std::lround((1 - uv.y) * size - 0.5))};
}
std::vector<cv::Point> MmToTexels(const std::vector<V2>& mm, int size) {
  std::vector<cv::Point> pts;
  for (const V2& q : mm) pts.push_back(MmToTexel(q, size));
  return pts;
}

// Distance (mm) from every texel to a polyline drawn in UV space.
cv::Mat DistanceToCurve(const std::vector<V2>& mm_points, bool closed, int size) {
  cv::Mat mask(size, size, CV_8U, cv::Scalar(255));
  cv::polylines(mask, MmToTexels(mm_points, size), closed, cv::Scalar(0), 1);
  cv::Mat dist;
  cv::distanceTransform(mask, dist, cv::DIST_L2, 5);
  dist.convertTo(dist, CV_64F, kUvSpanMm / size);
  return dist;
}

struct SkinFields {
  int size;
  cv::Mat d_margin, d_crease, inside, caruncle;  // mm, mm, 0/1, 0/1
  std::vector<V2> layout;
};

SkinFields MakeSkinFields(int size) {
  SkinFields f;
  f.size = size;
  f.layout = Layout(MeanAnatomy());
  std::vector<V2> margin;
  for (int k : InteriorMargin()) margin.push_back(f.layout[k]);
  f.d_margin = DistanceToCurve(margin, true, size);
  std::vector<V2> crease;
  for (int j = 3; j <= 9; ++j) crease.push_back(f.layout[Id(4, j)]);
  f.d_crease = DistanceToCurve(crease, false, size);
  auto fill = [&](const std::vector<V2>& poly) {
    cv::Mat m(size, size, CV_8U, cv::Scalar(0));
    cv::fillPoly(m, std::vector<std::vector<cv::Point>>{MmToTexels(poly, size)}, cv::Scalar(1));
    return m;
  };
  f.inside = fill(margin);
  f.caruncle = fill({f.layout[kMedialCorner], f.layout[Id(0, 2)], f.layout[Id(0, 1)],
                     f.layout[Id(0, 0)], f.layout[Id(0, 19)], f.layout[Id(0, 18)]});
  return f;
}

V2 TexelMm(int c, int r, int size) {
  return {((c + 0.5) / size - 0.5) * kUvSpanMm, (0.5 - (r + 0.5) / size) * kUvSpanMm};
}

// Lines (wrinkles, brow hairs) drawn into a float mask, deterministic.
void DrawWrinkles(cv::Mat& mask, const SkinFields& f, RandomStream& rng, double strength) {
  const int n = f.size;
  const V2 lat = f.layout[Id(0, 10)];
  // Crow's feet: fan out from the lateral canthus.
  for (int k = 0; k < 9; ++k) {
    const double ang = M_PI + (-0.9 + 1.8 * k / 8.0) + 0.1 * rng.Normal();
    const double r0 = 3.5 + rng.Uniform(0, 2), r1 = r0 + rng.Uniform(5, 10);
    std::vector<cv::Point> pts;
    for (int s = 0; s <= 8; ++s) {
      const double r = r0 + (r1 - r0) * s / 8.0, bend = 0.04 * rng.Normal();
      pts.push_back(MmToTexel(lat + V2(std::cos(ang + bend * s), std::sin(ang + bend * s)) * r, n));
    }
    cv::polylines(mask, pts, false, cv::Scalar(strength), 1, cv::LINE_AA);
  }
  // Lower-lid lines parallel to the margin.
  for (double off : {2.2, 3.4, 4.8}) {
    std::vector<cv::Point> pts;
    for (int j = 11; j <= 17; ++j) {
      const V2 m = f.layout[Id(0, j)], o = f.layout[Id(1, j)];
      pts.push_back(MmToTexel(m + glm::normalize(o - m) * (off + 0.3 * rng.Normal()), n));
    }
    cv::polylines(mask, pts, false, cv::Scalar(0.7 * strength), 1, cv::LINE_AA);
  }
}

void DrawBrow(cv::Mat& mask, const SkinFields& f, RandomStream& rng, double density) {
  const int n = f.size;
  const int hairs = int(900 * density);
  for (int h = 0; h < hairs; ++h) {
    const double x = rng.Uniform(-24, 17);
    const double base = 12.5 + 3.2 * std::exp(-std::pow((x + 4) / 13.0, 2));
    const double thick = 2.5 + 2.5 * Smoothstep(-24, 12, x);
    const double y = base + rng.Uniform(0, thick);
    // Medial hairs point up, lateral ones sweep temporally (towards -x).
    const double ang = M_PI / 2 + Smoothstep(8, -12, x) * 1.15 + 0.25 * rng.Normal();
    const double len = rng.Uniform(2.5, 5.0);
    const V2 a(x, y), b = a + V2(std::cos(ang), std::sin(ang)) * len;
    cv::line(mask, MmToTexel(a, n), MmToTexel(b, n), cv::Scalar(rng.Uniform(0.6, 1.0)), 1,
             cv::LINE_AA);
  }
}

struct SkinMaps {
  cv::Mat color, look_down, height;
};

SkinMaps MakeSkin(const SkinStyle& s, const SkinFields& f, uint64_t seed, int index) {
  const int n = f.size;
  RandomStream rng(seed, index, "builtin-skin");
  const uint32_t ns = rng.NextU32();
  cv::Mat wrinkle(n, n, CV_64F, cv::Scalar(0)), brow(n, n, CV_64F, cv::Scalar(0));
  DrawWrinkles(wrinkle, f, rng, 1.0);
  DrawBrow(brow, f, rng, s.brow_density);
  cv::GaussianBlur(wrinkle, wrinkle, cv::Size(0, 0), 0.6);
  SkinMaps m;
  m.color.create(n, n, CV_8UC3), m.look_down.create(n, n, CV_8UC3), m.height.create(n, n, CV_8U);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const V2 q = TexelMm(c, r, n);
      const double dm = f.d_margin.at<double>(r, c), dc = f.d_crease.at<double>(r, c);
      const bool above = q.y > f.layout[Id(0, 10)].y - 0.5;
      const double mottle = Fbm(q.x / 9.0, q.y / 9.0, ns, 4);
      const double redness = Fbm(q.x / 5.0, q.y / 5.0, ns + 7, 3);
      const double pore_n = Noise(q.x / 0.22, q.y / 0.22, ns + 13);
      const double pore = std::max(0.0, pore_n - 0.55) / 0.45;
      const double fine = Fbm(q.x / 0.6, q.y / 0.6, ns + 29, 2);
      // Periorbital darkening and pinkness near the lids; a trace of shadow below the eye.
      const double near_lid = std::exp(-dm / 6.0);
      const double below = (!above && dm > 1.0) ? std::exp(-std::pow((dm - 4.5) / 3.0, 2)) : 0.0;
      const double crease = std::exp(-std::pow(dc / 0.7, 2)) * (above ? 1.0 : 0.0);
      const double lid_band = above && dm < f.layout[Id(4, 6)].y - f.layout[Id(0, 6)].y ? 1.0 : 0.0;
      const double hair = std::min(1.0, brow.at<double>(r, c));
      cv::Vec3d rgb = s.tone * (1.0 + 0.07 * mottle);
      rgb[1] *= 1.0 - 0.05 * redness, rgb[2] *= 1.0 - 0.04 * redness;
      rgb *= 1.0 - s.pigment * near_lid * (above ? 1.0 : 0.4);
      rgb[1] *= 1.0 - 0.05 * near_lid, rgb[2] *= 1.0 - 0.03 * near_lid;  // pinker
      rgb *= 1.0 - 0.03 * below;
      rgb[2] *= 1.0 + 0.04 * below;  // a bluish cast
      rgb *= 1.0 - s.pores * pore - 0.02 * fine;
      rgb *= 1.0 - s.wrinkles * wrinkle.at<double>(r, c);
      cv::Vec3d down = rgb;
      rgb *= 1.0 - (0.16 + 0.5 * s.pigment) * crease - 0.3 * s.pigment * lid_band;
      // Looking down the upper lid is stretched: the crease all but disappears, the lid lightens.
      down *= 1.0 - 0.05 * crease - 0.1 * s.pigment * lid_band;
      for (cv::Vec3d* out : {&rgb, &down}) *out = *out * (1.0 - hair) + s.brow * hair;
      // Far outside the mesh: the plain tone (the renderer's caruncle tint reads uv (0, 0)).
      if (std::abs(q.x) > 38.5 || std::abs(q.y) > 38.5) rgb = down = s.tone;
      m.color.at<cv::Vec3b>(r, c) = Bgr8(rgb);
      m.look_down.at<cv::Vec3b>(r, c) = Bgr8(down);
      // Relief amplitudes like the scanned height maps' (grey sd of a few levels).
      const double h = 0.5 + 0.02 * mottle - 0.06 * pore - 0.08 * wrinkle.at<double>(r, c) -
                       0.05 * crease + 0.05 * hair + 0.01 * fine;
      m.height.at<uchar>(r, c) = cv::saturate_cast<uchar>(255 * h);
    }
  return m;
}

cv::Mat MarginMask(const SkinFields& f) {
  cv::Mat m(f.size, f.size, CV_8U);
  for (int r = 0; r < f.size; ++r)
    for (int c = 0; c < f.size; ++c) {
      const double d = f.d_margin.at<double>(r, c);
      double v = f.caruncle.at<uchar>(r, c) || f.inside.at<uchar>(r, c)
                     ? 1.0
                     : 1.0 - Smoothstep(0.45, 0.9, d);
      m.at<uchar>(r, c) = cv::saturate_cast<uchar>(255 * v);
    }
  cv::GaussianBlur(m, m, cv::Size(0, 0), 1.0);
  return m;
}

cv::Mat SkinDetail(int size, uint32_t seed) {
  cv::Mat m(size, size, CV_8U);
  const int period = 16;
  for (int r = 0; r < size; ++r)
    for (int c = 0; c < size; ++c) {
      const double x = double(c) * period / size, y = double(r) * period / size;
      const double pores = std::max(0.0, Noise(4 * x, 4 * y, seed, 4 * period) - 0.5);
      const double h = 0.5 + 0.25 * Fbm(x, y, seed + 3, 4, period) - 0.5 * pores;
      m.at<uchar>(r, c) = cv::saturate_cast<uchar>(255 * h);
    }
  return m;
}

// ---------------------------------------------------------------------------------------------
// Eyeball: sclera sphere, a corneal cap through the apex and the limbus ring, planar front UVs.
constexpr double kEyeUvPerMetre = 24.0;
constexpr int kEyeSegments = 32;
constexpr double kPupilUv = 0.042;  // a 3.5 mm pupil at rest
double LimbusUv() { return kLimbusRMm / 1000.0 * kEyeUvPerMetre; }

struct EyeballMesh {
  std::vector<V3> positions;  // metres, U
  std::vector<V2> uvs;
  std::vector<Tri> triangles;
  std::array<int, 32> limbus{};
};

EyeballMesh MakeEyeball() {
  EyeballMesh e;
  // Rings by polar angle. The corneal sphere through the apex and the limbus circle:
  const double zc = (kApexMm * kApexMm - kLimbusZMm * kLimbusZMm - kLimbusRMm * kLimbusRMm) /
                    (2 * (kApexMm - kLimbusZMm));
  const double rc = kApexMm - zc, phi_l = std::asin(kLimbusRMm / rc);
  const double theta_l = std::asin(kLimbusRMm / kScleraMm);
  std::vector<std::vector<int>> rings;
  auto vertex = [&](V3 mm) {
    e.positions.push_back(mm / 1000.0);
    e.uvs.push_back({0.5 - kEyeUvPerMetre * mm.x / 1000.0, 0.5 + kEyeUvPerMetre * mm.y / 1000.0});
    return int(e.positions.size() - 1);
  };
  const int apex = vertex({0, 0, kApexMm});
  auto ring = [&](double r, double z) {
    std::vector<int> idx;
    for (int k = 0; k < kEyeSegments; ++k) {
      // Element 0 on the nasal side (+x) at eye level, then over the top (SPEC.md section 3).
      const double a = 2 * M_PI * k / kEyeSegments;
      idx.push_back(vertex({r * std::cos(a), r * std::sin(a), z}));
    }
    rings.push_back(idx);
  };
  for (int k = 1; k <= 5; ++k) {
    const double phi = phi_l * k / 6.0;
    ring(rc * std::sin(phi), zc + rc * std::cos(phi));
  }
  ring(kLimbusRMm, kLimbusZMm);
  for (int k = 0; k < 32; ++k) e.limbus[k] = rings.back()[k];
  for (int k = 1; k <= 15; ++k) {
    const double th = theta_l + (M_PI - theta_l) * k / 16.0;
    ring(kScleraMm * std::sin(th), kScleraMm * std::cos(th));
  }
  const int pole = vertex({0, 0, -kScleraMm});
  // Outward right-hand normals.
  auto add = [&](int a, int b, int c) {
    const V3 n = glm::cross(e.positions[b] - e.positions[a], e.positions[c] - e.positions[a]);
    if (glm::dot(n, e.positions[a] + e.positions[b] + e.positions[c]) < 0) std::swap(b, c);
    e.triangles.push_back({uint32_t(a), uint32_t(b), uint32_t(c)});
  };
  const int s = kEyeSegments;
  for (int k = 0; k < s; ++k) add(apex, rings[0][k], rings[0][(k + 1) % s]);
  for (size_t r = 0; r + 1 < rings.size(); ++r)
    for (int k = 0; k < s; ++k) {
      const int a = rings[r][k], b = rings[r][(k + 1) % s], c = rings[r + 1][(k + 1) % s],
                d = rings[r + 1][k];
      add(a, b, c), add(a, c, d);
    }
  for (int k = 0; k < s; ++k) add(pole, rings.back()[(k + 1) % s], rings.back()[k]);
  return e;
}

struct IrisStyle {
  std::string name;
  cv::Vec3d inner, outer;  // RGB
};

std::vector<IrisStyle> IrisStyles() {
  return {{"eyeball_brown", {0.27, 0.16, 0.08}, {0.40, 0.25, 0.13}},
          {"eyeball_blue", {0.45, 0.45, 0.40}, {0.34, 0.47, 0.62}},
          {"eyeball_green", {0.47, 0.39, 0.20}, {0.33, 0.46, 0.29}},
          {"eyeball_grey", {0.47, 0.47, 0.45}, {0.51, 0.55, 0.57}},
          {"eyeball_amber", {0.55, 0.33, 0.11}, {0.68, 0.46, 0.17}},
          {"eyeball_hazel", {0.42, 0.26, 0.12}, {0.42, 0.44, 0.23}}};
}

cv::Mat MakeIris(const IrisStyle& st, int n, uint64_t seed, int index) {
  RandomStream rng(seed, index, "builtin-iris");
  const uint32_t ns = rng.NextU32();
  // Sclera veins: thin red polylines from the periphery towards the limbus.
  cv::Mat veins(n, n, CV_64F, cv::Scalar(0));
  for (int v = 0; v < 70; ++v) {
    double a = rng.Uniform(0, 2 * M_PI), r = rng.Uniform(0.36, 0.5);
    const double r_end = rng.Uniform(0.17, 0.3);
    std::vector<cv::Point> pts;
    while (r > r_end) {
      pts.emplace_back(int((0.5 + r * std::cos(a)) * n), int((0.5 - r * std::sin(a)) * n));
      r -= 0.008, a += 0.04 * rng.Normal();
    }
    if (pts.size() > 1)
      cv::polylines(veins, pts, false, cv::Scalar(rng.Uniform(0.3, 1.0)), 1, cv::LINE_AA);
  }
  // Crypts: dark lozenges in the ciliary zone.
  std::vector<std::array<double, 4>> crypts;  // angle, radius (0..1 of iris), size, depth
  for (int k = 0; k < 28; ++k)
    crypts.push_back({rng.Uniform(0, 2 * M_PI), rng.Uniform(0.3, 0.8), rng.Uniform(0.03, 0.08),
                      rng.Uniform(0.2, 0.5)});
  const double rl = LimbusUv(), rp = kPupilUv;
  cv::Mat img(n, n, CV_8UC3);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const double u = (c + 0.5) / n - 0.5, v = 0.5 - (r + 0.5) / n;
      const double rad = std::hypot(u, v), ang = std::atan2(v, u);
      cv::Vec3d rgb;
      if (rad < rp) {
        rgb = cv::Vec3d(0.03, 0.03, 0.035);
      } else if (rad < rl + 0.004) {
        const double t = (rad - rp) / (rl - rp);
        // Collarette: a wavy ring about a third of the way out.
        const double collar_r = 0.33 + 0.04 * Noise(ang * 6 / M_PI, 0.5, ns + 3);
        const double collar = std::exp(-std::pow((t - collar_r) / 0.035, 2));
        const double zone = Smoothstep(collar_r - 0.05, collar_r + 0.05, t);
        rgb = st.inner * (1 - zone) + st.outer * zone;
        // Radial fibres: high angular frequency, slowly varying with radius.
        const double fib = Fbm(ang * 90 / M_PI, t * 3, ns, 3, 180);
        rgb *= 0.7 * (1.0 + 0.35 * fib);
        rgb *= 1.0 + 0.25 * collar;
        for (const auto& cr : crypts) {
          double da = std::remainder(ang - cr[0], 2 * M_PI) * t * 3;
          const double dr = (t - cr[1]) / (cr[2] * 1.8);
          rgb *= 1.0 - cr[3] * std::exp(-(da * da / (cr[2] * cr[2]) + dr * dr));
        }
        // Pupillary ruff and the dark limbal ring.
        rgb *= 1.0 - 0.5 * std::exp(-std::pow(t / 0.03, 2));
        rgb *= 1.0 - 0.55 * Smoothstep(0.8, 1.02, t);
        if (rad > rl) {  // blend into the sclera
          const double w = (rad - rl) / 0.004;
          rgb = rgb * (1 - w) + cv::Vec3d(0.68, 0.64, 0.60) * w;
        }
      } else {
        const double tint = Fbm(u * 20, v * 20, ns + 9, 3);
        rgb = cv::Vec3d(0.74, 0.70, 0.66) * (1.0 + 0.04 * tint);
        rgb *= 1.0 - 0.12 * Smoothstep(0.2, 0.5, rad);  // greyer towards the back
        const double vein = std::min(1.0, veins.at<double>(r, c));
        rgb = rgb * (1 - 0.6 * vein) + cv::Vec3d(0.65, 0.18, 0.15) * (0.6 * vein);
      }
      img.at<cv::Vec3b>(r, c) = Bgr8(rgb);
    }
  return img;
}

cv::Mat EyeballGloss(int n) {
  cv::Mat m(n, n, CV_8U, cv::Scalar(199));
  cv::circle(m, {n / 2, n / 2}, int(std::lround(0.15 * n)), cv::Scalar(255), cv::FILLED,
             cv::LINE_AA);
  return m;
}

cv::Mat EyeballHeight(int n, uint32_t seed) {
  cv::Mat m(n, n, CV_8U);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const double u = (c + 0.5) / n - 0.5, v = 0.5 - (r + 0.5) / n;
      const double w = Smoothstep(LimbusUv(), LimbusUv() + 0.03, std::hypot(u, v));
      m.at<uchar>(r, c) =
          cv::saturate_cast<uchar>(255 * (0.5 + 0.08 * w * Fbm(u * 60, v * 60, seed, 3)));
    }
  return m;
}

// Eyelash strands: RGBA, roots along v = 0.5 (PNG row n/2), tips towards v = 0 (the last row).
cv::Mat LashTexture(int n, bool top, uint64_t seed, int index) {
  RandomStream rng(seed, index, "builtin-lashes");
  cv::Mat alpha(n, n, CV_8U, cv::Scalar(0));
  // Thin, nearly straight strands, denser on the upper lid; the tips taper and fade.
  const int strands = top ? 170 : 90;
  for (int s = 0; s < strands; ++s) {
    double x = rng.Uniform(0.02, 0.98) * n, y = n / 2.0 + rng.Uniform(0, 4);
    const double len = rng.Uniform(top ? 0.55 : 0.35, top ? 0.95 : 0.7) * (n / 2.0 - 8);
    const double dx = 0.05 * rng.Normal();
    const int steps = 16;
    for (int k = 0; k < steps; ++k) {
      const double nx = x + dx * len / steps, ny = y + len / steps;
      const int w = k < steps / 3 ? 2 : 1;
      const double a = 230.0 * (1.0 - 0.6 * k / steps);
      cv::line(alpha, cv::Point(int(x), int(y)), cv::Point(int(nx), int(ny)), cv::Scalar(a), w,
               cv::LINE_AA);
      x = nx, y = ny;
    }
  }
  // The roots crowd into a dark line along the lid margin.
  for (int k = 0; k < (top ? 400 : 150); ++k) {
    const double x = rng.Uniform(0.0, 1.0) * n, y = n / 2.0 + rng.Uniform(0, 3);
    const double len = rng.Uniform(0.04, 0.1) * n / 2.0;
    cv::line(alpha, cv::Point(int(x), int(y)),
             cv::Point(int(x + 0.05 * len * rng.Normal()), int(y + len)), cv::Scalar(240),
             top ? 3 : 2, cv::LINE_AA);
  }
  cv::Mat out(n, n, CV_8UC4, cv::Scalar(14, 16, 20, 0));
  cv::Mat ch[4];
  cv::split(out, ch);
  ch[3] = alpha;
  cv::merge(ch, 4, out);
  return out;
}

// Pre-integrated skin scattering (Penner 2011): for N.L = 2u - 1 and a ring of radius r, the
// diffusion profile of d'Eon and Luebke (GPU Gems 3, ch. 14: six Gaussians) integrated around
// the ring. The shader reads v = curvature = 0.2 / r_cm, so r = 2 mm / v.
cv::Mat ScatterLut(int n) {
  static constexpr double kVar[6] = {0.0064, 0.0484, 0.187, 0.567, 1.99, 7.41};
  static constexpr double kW[6][3] = {{0.233, 0.455, 0.649}, {0.100, 0.336, 0.344},
                                      {0.118, 0.198, 0.0},   {0.113, 0.007, 0.007},
                                      {0.358, 0.004, 0.0},   {0.078, 0.0, 0.0}};
  cv::Mat m(n, n, CV_8UC3);
  for (int row = 0; row < n; ++row) {
    const double v = 1.0 - (row + 0.5) / n, radius = 2.0 / std::max(v, 1e-3);
    for (int col = 0; col < n; ++col) {
      const double theta = std::acos(std::clamp(2.0 * (col + 0.5) / n - 1.0, -1.0, 1.0));
      double num[3] = {0, 0, 0}, den[3] = {0, 0, 0};
      const int steps = 180;
      for (int k = 0; k < steps; ++k) {
        const double x = -M_PI + 2 * M_PI * (k + 0.5) / steps;
        const double d = 2 * radius * std::sin(std::abs(x) / 2);
        const double light = std::max(0.0, std::cos(theta + x));
        for (int g = 0; g < 6; ++g) {
          const double prof = std::exp(-d * d / (2 * kVar[g])) / (2 * M_PI * kVar[g]);
          for (int ch = 0; ch < 3; ++ch) {
            num[ch] += kW[g][ch] * prof * light;
            den[ch] += kW[g][ch] * prof;
          }
        }
      }
      cv::Vec3b px;
      for (int ch = 0; ch < 3; ++ch) {
        const double lin = den[ch] > 0 ? num[ch] / den[ch] : 0.0;
        px[2 - ch] = cv::saturate_cast<uchar>(255 * std::pow(lin, 1 / 2.2));
      }
      m.at<cv::Vec3b>(row, col) = px;
    }
  }
  return m;
}

std::string FormatMatrix(const cv::Mat& m) {  // CV_64F rows x cols, space separated
  std::string s;
  for (int r = 0; r < m.rows; ++r) {
    for (int c = 0; c < m.cols; ++c)
      s += fmt::format("{}{:.18e}", c ? " " : "", m.at<double>(r, c));
    s += '\n';
  }
  return s;
}

}  // namespace

const std::vector<AnatomyParameter>& AnatomyParameters() {
  static const std::vector<AnatomyParameter> params = {
      {"palpebral_fissure_length", "mm", 30.0, 1.7, 25.0, 35.0,
       "Farkas, Anthropometry of the Head and Face (1994): adult en-ex about 27-33 mm"},
      {"upper_margin_reflex_distance", "mm", 3.8, 0.9, 1.5, 6.5,
       "MRD1 of oculoplastic practice: 4-5 mm normal, below 2 mm ptosis"},
      {"lower_margin_reflex_distance", "mm", 4.8, 0.7, 3.0, 7.0,
       "MRD2 about 5-6 mm; with MRD1 a fissure height of 8-12 mm (Farkas ps-pi)"},
      {"canthal_tilt", "deg", 4.0, 3.0, -4.0, 12.0,
       "Rhee et al., Aesthetic Plast Surg 2012: intercanthal axis tilt about 4-8 deg, "
       "population-dependent"},
      {"upper_lid_crease_height", "mm", 7.0, 2.0, 2.5, 11.0,
       "lid crease above the margin: 7-11 mm in Caucasian, 2-6 mm in East Asian lids"},
      {"upper_lid_hooding", "0..1", 0.3, 0.25, 0.0, 1.0,
       "dermatochalasis / fold overhang, from none (0) to a fold reaching the crease (1)"},
      {"epicanthic_fold", "0..1", 0.2, 0.3, 0.0, 1.0,
       "medial fold covering the caruncle, from none (0) to pronounced (1)"},
      {"eye_protrusion_hertel", "mm", 16.0, 2.0, 12.0, 21.0,
       "Hertel exophthalmometry: corneal apex 12-21 mm ahead of the lateral orbital rim"},
      {"brow_ridge", "mm", 3.0, 1.5, 0.0, 7.0,
       "supraorbital ridge projection over the brow line (larger in males)"},
      {"cheek_prominence", "mm", 2.0, 1.2, 0.0, 5.0, "malar projection below the infraorbital rim"},
  };
  return params;
}

StatusOr<BuiltinPackSummary> WriteBuiltinPack(const fs::path& dir, const BuiltinPackOptions& o) {
  if (o.training_shapes < 10 || o.max_components < 1 || o.skin_size < 64 || o.iris_size < 64)
    return Status::Error("built-in pack: training shapes >= 10, components >= 1, textures >= 64");
  GB_RETURN_IF_ERROR(EnsureDirectory(dir));
  std::error_code ec;
  fs::remove(dir / "pack.json", ec);  // an unfinished pack has none
  PackWriter w(dir);
  BuiltinPackSummary sum;

  // Shape model: PCA over eye regions drawn from the anatomy ranges.
  const std::vector<V2> canonical = Layout(MeanAnatomy());
  const std::vector<Tri> tris = RegionTriangles(canonical);
  const int nv = kRegionVertices;
  const V3 skin_offset(0, 0, -0.0005);  // the loader adds this to the mean (SPEC.md 2.1)
  cv::Mat data(o.training_shapes, 3 * nv, CV_64F);
  for (int s = 0; s < o.training_shapes; ++s) {
    RandomStream rng(o.seed, s, "builtin-anatomy");
    const std::vector<V3> shape = RegionShape(DrawAnatomy(rng));
    for (int v = 0; v < nv; ++v) {
      const V3 f = UnityToFile(shape[v] / 1000.0 - skin_offset);
      for (int k = 0; k < 3; ++k) data.at<double>(s, 3 * v + k) = f[k];
    }
  }
  cv::PCA pca(data, cv::noArray(), cv::PCA::DATA_AS_ROW, o.max_components);
  const cv::Mat& ev = pca.eigenvalues;  // column, descending
  double total = 0;
  {
    cv::Mat centred = data - cv::repeat(pca.mean, data.rows, 1);
    total = cv::sum(centred.mul(centred))[0] / (data.rows - 1);
  }
  int keep = 0;
  double kept = 0;
  while (keep < ev.rows && keep < o.max_components) {
    kept += ev.at<double>(keep);
    ++keep;
    if (kept / total >= o.variance_kept) break;
  }
  sum.components = keep;
  sum.variance_explained = kept / total;
  cv::Mat mean_rows = pca.mean.reshape(1, nv);             // nv x 3
  cv::Mat comps = pca.eigenvectors.rowRange(0, keep).t();  // 3nv x keep
  std::string cmean, cstd;
  for (int j = 0; j < keep; ++j) {
    cmean += fmt::format("{:.18e}\n", 0.0);
    cstd += fmt::format("{:.18e}\n", std::sqrt(ev.at<double>(j)));
  }
  GB_RETURN_IF_ERROR(w.Text("ShapePCA/mesh_mean.txt", FormatMatrix(mean_rows)));
  GB_RETURN_IF_ERROR(w.Text("ShapePCA/pca_components.txt", FormatMatrix(comps)));
  GB_RETURN_IF_ERROR(w.Text("ShapePCA/transformed_mean.txt", cmean));
  GB_RETURN_IF_ERROR(w.Text("ShapePCA/transformed_std.txt", cstd));

  // Region mesh (positions: the mean shape), its subdivision.
  std::vector<V3> mean_u(nv);
  for (int v = 0; v < nv; ++v) {
    const V3 f(mean_rows.at<double>(v, 0), mean_rows.at<double>(v, 1), mean_rows.at<double>(v, 2));
    mean_u[v] = FileToUnity(f) + skin_offset;
  }
  std::vector<V2> uvs;
  for (const V2& q : canonical) uvs.push_back(UvOf(q));
  GB_RETURN_IF_ERROR(w.Text("eye_region.3ds", Make3ds("eye_region", mean_u, uvs, tris)));
  const LoopTables region_sub = LoopSubdivide(nv, tris);
  GB_RETURN_IF_ERROR(WriteSubdivision(w, "eye_region", region_sub, mean_u));
  sum.vertices = nv, sum.triangles = int(tris.size());

  // Wetness strip: three rings of 16 along the margin (eyeball, middle, anterior).
  std::vector<V3> wet(48);
  std::vector<V2> wet2(48);
  const auto margin = InteriorMargin(), anterior = AnteriorMargin();
  for (int i = 0; i < 16; ++i) {
    const V3 m = mean_u[margin[i]], a = mean_u[anterior[i]];
    wet[i] = m, wet[16 + i] = 0.5 * (m + a), wet[32 + i] = a;
    const V2 cm = canonical[margin[i]], ca = canonical[anterior[i]];
    wet2[i] = cm, wet2[16 + i] = 0.5 * (cm + ca), wet2[32 + i] = ca;
  }
  std::vector<Tri> wet_tris;
  auto wet_add = [&](uint32_t a, uint32_t b, uint32_t c) {
    wet_tris.push_back(FacingViewer(wet2, a, b, c));
  };
  for (uint32_t i = 0; i < 16; ++i) {
    const uint32_t k = (i + 1) % 16;
    for (uint32_t ring = 0; ring < 2; ++ring) {
      const uint32_t a = 16 * ring + i, b = 16 * ring + k, c = 16 * (ring + 1) + k,
                     d = 16 * (ring + 1) + i;
      wet_add(a, b, c), wet_add(a, c, d);
    }
  }
  GB_RETURN_IF_ERROR(
      w.Text("Wetness/eye_wetness_1.3ds", Make3ds("eye_wetness", wet, {}, wet_tris)));
  GB_RETURN_IF_ERROR(WriteSubdivision(w, "eye_wetness", LoopSubdivide(48, wet_tris), wet));

  // Eyeball.
  const EyeballMesh eye = MakeEyeball();
  GB_RETURN_IF_ERROR(
      w.Text("Eyeball/eyeball.3ds", Make3ds("Eyeball", eye.positions, eye.uvs, eye.triangles)));

  // Lash template: a 13 x 6 grid sheet, two-sided (SPEC.md section 2.3).
  {
    std::vector<V3> lp;
    std::vector<V2> luv;
    std::vector<Tri> lt;
    for (int side = 0; side < 2; ++side)
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 13; ++c) {
          lp.push_back(V3(-(-0.00858 + 0.00166 * c), 0.00105, 0.01398 + 0.0025 * (5 - r)));
          luv.push_back({1.0 - c / 12.0, 0.5 - 0.1 * r});
        }
    for (int side = 0; side < 2; ++side)
      for (int r = 0; r < 5; ++r)
        for (int c = 0; c < 12; ++c) {
          const uint32_t a = side * 78 + r * 13 + c, b = a + 1, d = a + 13, e = d + 1;
          if (side == 0)
            lt.push_back({a, b, e}), lt.push_back({a, e, d});
          else
            lt.push_back({a, e, b}), lt.push_back({a, d, e});
        }
    GB_RETURN_IF_ERROR(w.Text("Lashes/eye_lashes.3ds", Make3ds("eye_lashes", lp, luv, lt)));
  }

  // Textures.
  const SkinFields fields = MakeSkinFields(o.skin_size);
  const std::vector<SkinStyle> skins = SkinStyles();
  for (size_t i = 0; i < skins.size(); ++i) {
    const SkinMaps m = MakeSkin(skins[i], fields, o.seed, int(i));
    GB_RETURN_IF_ERROR(w.Image("SkinTextures/" + skins[i].id + "_color.png", m.color));
    GB_RETURN_IF_ERROR(
        w.Image("SkinTextures/" + skins[i].id + "_color_look_down.png", m.look_down));
    GB_RETURN_IF_ERROR(w.Image("SkinTextures/" + skins[i].id + "_disp.png", m.height));
  }
  const std::vector<IrisStyle> irises = IrisStyles();
  for (size_t i = 0; i < irises.size(); ++i)
    GB_RETURN_IF_ERROR(w.Image("IrisTextures/" + irises[i].name + ".png",
                               MakeIris(irises[i], o.iris_size, o.seed, int(i))));
  GB_RETURN_IF_ERROR(w.Image("Eyeball/eyeball_glossmap.png", EyeballGloss(o.iris_size)));
  GB_RETURN_IF_ERROR(
      w.Image("Eyeball/eyeball_heightmap.png", EyeballHeight(o.iris_size, uint32_t(o.seed) + 77)));
  const char* lash_names[4] = {"lashes_top_1", "lashes_top_2", "lashes_bottom_1",
                               "lashes_bottom_2"};
  for (int i = 0; i < 4; ++i)
    GB_RETURN_IF_ERROR(w.Image(std::string("Lashes/") + lash_names[i] + ".png",
                               LashTexture(1024, i < 2, o.seed, i)));
  GB_RETURN_IF_ERROR(w.Image("Skin_Shading/scatter_lut.png", ScatterLut(256)));
  GB_RETURN_IF_ERROR(
      w.Image("Skin_Shading/skin_detail.png", SkinDetail(512, uint32_t(o.seed) + 5)));
  GB_RETURN_IF_ERROR(w.Image("Skin_Shading/margin_mask.png", MarginMask(fields)));
  sum.skins = int(skins.size()), sum.irises = int(irises.size());
  sum.content_hash = w.Hash();

  // pack.json last: what the UnityEyes loader hard-codes, and the provenance.
  nlohmann::ordered_json j;
  j["format"] = "gazebank-eye-model-pack";
  j["name"] = "builtin";
  j["version"] = kBuiltinPackVersion;
  j["content_hash"] = sum.content_hash;
  j["generator"] = {{"seed", o.seed},           {"training_shapes", o.training_shapes},
                    {"components", keep},       {"variance_explained", sum.variance_explained},
                    {"skin_size", o.skin_size}, {"iris_size", o.iris_size}};
  nlohmann::ordered_json params = nlohmann::ordered_json::array();
  for (const auto& p : AnatomyParameters())
    params.push_back({{"name", p.name},
                      {"unit", p.unit},
                      {"mean", p.mean},
                      {"sd", p.sd},
                      {"min", p.lo},
                      {"max", p.hi},
                      {"source", p.source}});
  j["anatomy"] = params;
  nlohmann::ordered_json t;
  t["interior_margin"] = InteriorMargin();
  t["anterior_margin"] = AnteriorMargin();
  t["caruncle"] = Caruncle();
  std::vector<std::array<int, 20>> loops(6);
  for (int i = 0; i < 6; ++i)
    for (int c = 0; c < kCols; ++c) loops[i][c] = Id(i, c);
  t["loops"] = loops;
  t["pivot_vertex"] = Id(1, 19);
  t["upper_lid_apex_vertex"] = InteriorMargin()[4];
  t["iris"] = eye.limbus;
  std::array<int, 16> e{}, b{}, a{};
  for (int i = 0; i < 16; ++i) e[i] = i, b[i] = 16 + i, a[i] = 32 + i;
  t["wetness_eyeball_ring"] = e;
  t["wetness_middle_ring"] = b;
  t["wetness_anterior_ring"] = a;
  j["topology"] = t;
  nlohmann::ordered_json sk = nlohmann::ordered_json::array();
  for (const auto& s : skins) sk.push_back({{"id", s.id}, {"bumpiness", s.bumpiness}});
  j["skins"] = sk;
  nlohmann::ordered_json ir = nlohmann::ordered_json::array();
  for (const auto& s : irises) ir.push_back(s.name);
  j["irises"] = ir;
  j["files"] = {{"skin_scatter_lut", "Skin_Shading/scatter_lut.png"},
                {"skin_detail_height", "Skin_Shading/skin_detail.png"},
                {"margin_mask", "Skin_Shading/margin_mask.png"}};
  j["skin_detail_bumpiness"] = 0.08;
  j["eyeball_bumpiness"] = 0.01;
  GB_RETURN_IF_ERROR(WriteFileAtomic(dir / "pack.json", j.dump(2) + "\n"));
  return sum;
}

}  // namespace gazebank::synth
