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
#include "synth/builtin_pack_parts.h"
#include "synth/unity_frame.h"

namespace gazebank::synth {
namespace fs = std::filesystem;
namespace {
using namespace builtin;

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

std::string FormatMatrix(const cv::Mat& m) {  // CV_64F rows x cols, space separated
  std::string s;
  for (int r = 0; r < m.rows; ++r) {
    for (int c = 0; c < m.cols; ++c)
      s += fmt::format("{}{:.18e}", c ? " " : "", m.at<double>(r, c));
    s += '\n';
  }
  return s;
}

// The shape model: a PCA over eye regions drawn from the anatomy ranges, written as UnityEyes'
// ShapePCA files. Returns the mean shape in U (what the region mesh is made of).
struct ShapeModel {
  std::vector<V2> canonical;  // the mean anatomy's front-plane layout (mm)
  std::vector<Tri> triangles;
  std::vector<V3> mean_u;  // the PCA mean in U, metres, skin offset added as the loader does
  int components = 0;
  double variance_explained = 0;
};

// A PCA of the rows of `data` (what cv::PCA computes: the covariance scaled by 1 / rows, or the
// rows' Gram matrix when they are fewer than the columns, then OpenCV's own Jacobi
// eigensolver), with every product summed here in a fixed order. cv::PCA's products go through
// the system BLAS (OpenCV's LAPACK layer), whose last bits differ between the reference BLAS and
// OpenBLAS and, for OpenBLAS's threaded build, with its thread count: the pack, and so every
// built-in render and bank, must be the same wherever it is built.
struct ShapePca {
  cv::Mat mean;          // 1 x d
  cv::Mat eigenvalues;   // k x 1, descending
  cv::Mat eigenvectors;  // k x d, unit rows
};

ShapePca FitShapePca(const cv::Mat& data, int max_components) {
  const int n = data.rows, d = data.cols;
  ShapePca p;
  p.mean = cv::Mat::zeros(1, d, CV_64F);
  for (int s = 0; s < n; ++s)
    for (int c = 0; c < d; ++c) p.mean.at<double>(0, c) += data.at<double>(s, c);
  p.mean /= n;
  cv::Mat x(n, d, CV_64F);
  for (int s = 0; s < n; ++s)
    for (int c = 0; c < d; ++c)
      x.at<double>(s, c) = data.at<double>(s, c) - p.mean.at<double>(0, c);
  const bool gram = d > n;  // the eigenvectors of X X^T, carried over by X^T
  const int m = gram ? n : d;
  cv::Mat cov(m, m, CV_64F);
  for (int i = 0; i < m; ++i)
    for (int j = i; j < m; ++j) {
      double sum = 0;
      if (gram) {
        for (int c = 0; c < d; ++c) sum += x.at<double>(i, c) * x.at<double>(j, c);
      } else {
        for (int s = 0; s < n; ++s) sum += x.at<double>(s, i) * x.at<double>(s, j);
      }
      cov.at<double>(i, j) = cov.at<double>(j, i) = sum / n;
    }
  cv::Mat values, vectors;
  cv::eigen(cov, values, vectors);  // symmetric: OpenCV's Jacobi, no BLAS
  const int k = std::min(max_components, m);
  p.eigenvalues = values.rowRange(0, k).clone();
  p.eigenvectors = cv::Mat(k, d, CV_64F);
  for (int i = 0; i < k; ++i) {
    double norm = 0;
    for (int c = 0; c < d; ++c) {
      double v = 0;
      if (gram) {
        for (int s = 0; s < n; ++s) v += vectors.at<double>(i, s) * x.at<double>(s, c);
      } else {
        v = vectors.at<double>(i, c);
      }
      p.eigenvectors.at<double>(i, c) = v;
      norm += v * v;
    }
    norm = std::sqrt(norm);
    for (int c = 0; c < d; ++c) p.eigenvectors.at<double>(i, c) /= norm;
  }
  return p;
}

StatusOr<ShapeModel> WriteShapeModel(PackWriter& w, const BuiltinPackOptions& o) {
  ShapeModel out;
  out.canonical = Layout(MeanAnatomy());
  out.triangles = RegionTriangles(out.canonical);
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
  const ShapePca pca = FitShapePca(data, o.max_components);
  const cv::Mat& ev = pca.eigenvalues;  // column, descending
  double total = 0;
  for (int s = 0; s < data.rows; ++s)
    for (int c = 0; c < data.cols; ++c) {
      const double x = data.at<double>(s, c) - pca.mean.at<double>(0, c);
      total += x * x;
    }
  total /= data.rows - 1;
  int keep = 0;
  double kept = 0;
  while (keep < ev.rows && keep < o.max_components) {
    kept += ev.at<double>(keep);
    ++keep;
    if (kept / total >= o.variance_kept) break;
  }
  out.components = keep;
  out.variance_explained = kept / total;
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

  out.mean_u.resize(nv);
  for (int v = 0; v < nv; ++v) {
    const V3 f(mean_rows.at<double>(v, 0), mean_rows.at<double>(v, 1), mean_rows.at<double>(v, 2));
    out.mean_u[v] = FileToUnity(f) + skin_offset;
  }
  return out;
}

// The region mesh (the mean shape) and its subdivision tables; the wetness strip along the margin.
Status WriteRegionAndWetness(PackWriter& w, const ShapeModel& shape) {
  const std::vector<V2>& canonical = shape.canonical;
  const std::vector<Tri>& tris = shape.triangles;
  const std::vector<V3>& mean_u = shape.mean_u;
  const int nv = kRegionVertices;
  std::vector<V2> uvs;
  for (const V2& q : canonical) uvs.push_back(UvOf(q));
  GB_RETURN_IF_ERROR(w.Text("eye_region.3ds", Make3ds("eye_region", mean_u, uvs, tris)));
  const LoopTables region_sub = LoopSubdivide(nv, tris);
  GB_RETURN_IF_ERROR(WriteSubdivision(w, "eye_region", region_sub, mean_u));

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

  return Status::Ok();
}

// The eyeball mesh and the lash template.
StatusOr<EyeballMesh> WriteEyeballAndLashes(PackWriter& w) {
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
          // (5 - r) / 10, not 0.5 - 0.1 r: a fused multiply-add (-march=native) would make the
          // last row -2.8e-17 instead of 0 depending on how the compiler arranges this code.
          luv.push_back({1.0 - c / 12.0, (5 - r) / 10.0});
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

  return eye;
}

// Every texture: skins, irises, eyeball maps, lashes, the skin shading maps.
Status WriteTextures(PackWriter& w, const BuiltinPackOptions& o) {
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

  return Status::Ok();
}

// pack.json: what the UnityEyes loader hard-codes (topology, file names, bumpiness), and the
// provenance (generator settings, anatomy table, content hash).
nlohmann::ordered_json PackJson(const BuiltinPackOptions& o, const BuiltinPackSummary& sum,
                                const EyeballMesh& eye) {
  const std::vector<SkinStyle> skins = SkinStyles();
  const std::vector<IrisStyle> irises = IrisStyles();
  nlohmann::ordered_json j;
  j["format"] = "gazebank-eye-model-pack";
  j["name"] = "builtin";
  j["version"] = kBuiltinPackVersion;
  j["content_hash"] = sum.content_hash;
  j["generator"] = {{"seed", o.seed},
                    {"training_shapes", o.training_shapes},
                    {"components", sum.components},
                    {"variance_explained", sum.variance_explained},
                    {"skin_size", o.skin_size},
                    {"iris_size", o.iris_size}};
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
  return j;
}

}  // namespace

StatusOr<BuiltinPackSummary> WriteBuiltinPack(const fs::path& dir, const BuiltinPackOptions& o) {
  if (o.training_shapes < 10 || o.max_components < 1 || o.skin_size < 64 || o.iris_size < 64)
    return Status::Error("built-in pack: training shapes >= 10, components >= 1, textures >= 64");
  GB_RETURN_IF_ERROR(EnsureDirectory(dir));
  std::error_code ec;
  fs::remove(dir / "pack.json", ec);  // an unfinished pack has none
  // The files are written (and hashed) in this order; pack.json last marks the pack finished.
  PackWriter w(dir);
  GB_ASSIGN_OR_RETURN(const ShapeModel shape, WriteShapeModel(w, o));
  GB_RETURN_IF_ERROR(WriteRegionAndWetness(w, shape));
  GB_ASSIGN_OR_RETURN(const EyeballMesh eye, WriteEyeballAndLashes(w));
  GB_RETURN_IF_ERROR(WriteTextures(w, o));
  BuiltinPackSummary sum;
  sum.components = shape.components;
  sum.variance_explained = shape.variance_explained;
  sum.vertices = kRegionVertices, sum.triangles = int(shape.triangles.size());
  sum.skins = int(SkinStyles().size()), sum.irises = int(IrisStyles().size());
  sum.content_hash = w.Hash();
  GB_RETURN_IF_ERROR(WriteFileAtomic(dir / "pack.json", PackJson(o, sum, eye).dump(2) + "\n"));
  return sum;
}

}  // namespace gazebank::synth
