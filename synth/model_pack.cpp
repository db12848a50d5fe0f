// SPDX-License-Identifier: MIT
// Loader for the original UnityEyes asset pack. File formats and the topology lists are those of
// ../shared/unityeyes/SPEC.md sections 2-3 and 8.
#include "synth/model_pack.h"

#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include <charconv>
#include <cstdlib>
#include <sstream>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "core/file_io.h"
#include "core/json_limits.h"
#include "core/paths.h"
#include "synth/unity_frame.h"

#ifndef GAZEBANK_INSTALL_DATA_REL
#define GAZEBANK_INSTALL_DATA_REL "../share/gazebank"
#endif
#ifndef GAZEBANK_SOURCE_DIR
#define GAZEBANK_SOURCE_DIR "."
#endif

namespace gazebank::synth {
namespace fs = std::filesystem;
namespace {

// Parses every number in a text file (separators: space, comma, newline); a NaN or infinity
// (which from_chars reads as numbers) is refused.
StatusOr<std::vector<double>> ReadNumbers(const fs::path& path, size_t* rows = nullptr) {
  GB_ASSIGN_OR_RETURN(auto text, ReadFile(path));
  std::vector<double> out;
  size_t row_count = 0;
  const char* p = text.data();
  const char* end = p + text.size();
  while (p < end) {
    while (p < end && (*p == ' ' || *p == ',' || *p == '\t' || *p == '\r' || *p == '\n')) {
      if (*p == '\n') ++row_count;
      ++p;
    }
    if (p >= end) break;
    double v;
    auto [next, ec] = std::from_chars(p, end, v);
    if (ec != std::errc())
      return Status::Error(
          fmt::format("{}: not a number at byte {}", path.string(), p - text.data()));
    if (!std::isfinite(v))
      return Status::Error(
          fmt::format("{}: not a finite number at byte {}", path.string(), p - text.data()));
    out.push_back(v);
    p = next;
  }
  if (rows) *rows = row_count;
  return out;
}

StatusOr<Subdivision> ReadSubdivision(const fs::path& dir, const std::string& name,
                                      size_t control_count) {
  Subdivision s;
  size_t rows = 0;
  GB_ASSIGN_OR_RETURN(auto idx, ReadNumbers(dir / ("new_v_idxs_" + name + ".txt"), &rows));
  GB_ASSIGN_OR_RETURN(auto w, ReadNumbers(dir / ("new_v_weights_" + name + ".txt")));
  GB_ASSIGN_OR_RETURN(auto tris, ReadNumbers(dir / ("new_tris_" + name + ".txt")));
  if (rows == 0 || idx.size() % rows != 0 || w.size() != idx.size())
    return Status::Error(
        fmt::format("{}: subdivision tables for '{}' have inconsistent sizes", dir.string(), name));
  s.max_terms = static_cast<int>(idx.size() / rows);
  s.control_count = control_count;
  for (double v : idx) {
    if (v < 0 || v >= control_count || v != std::floor(v))
      return Status::Error(
          fmt::format("{}: subdivision index {} is not one of the {} control vertices",
                      dir.string(), v, control_count));
    s.indices.push_back(static_cast<uint32_t>(v));
  }
  s.weights = std::move(w);
  s.even_row.assign(control_count, -1);
  for (size_t r = 0; r < rows; ++r) {
    int best = -1;
    double top = 0, second = 0;
    for (int k = 0; k < s.max_terms; ++k) {
      const double wk = s.weights[r * s.max_terms + k];
      if (wk > top)
        second = top, top = wk, best = static_cast<int>(s.indices[r * s.max_terms + k]);
      else if (wk > second)
        second = wk;
    }
    if (best >= 0 && top >= 0.4 && top > second + 1e-9 && s.even_row[best] < 0)
      s.even_row[best] = static_cast<int>(r);
  }
  if (tris.size() % 3 != 0)
    return Status::Error(
        fmt::format("{}: new_tris_{} is not a list of triangles", dir.string(), name));
  for (size_t i = 0; i < tris.size(); i += 3) {
    std::array<uint32_t, 3> t;
    for (int k = 0; k < 3; ++k) {
      const double v = tris[i + k];
      if (v < 0 || v >= rows || v != std::floor(v))
        return Status::Error(fmt::format("{}: new_tris_{} index {} is not one of the {} vertices",
                                         dir.string(), name, v, rows));
      t[k] = static_cast<uint32_t>(v);
    }
    s.triangles.push_back(t);
  }
  return s;
}

StatusOr<Mesh> ReadSingleMesh(const fs::path& path) {
  GB_ASSIGN_OR_RETURN(auto meshes, Read3ds(path));
  Mesh m = std::move(meshes.front());
  for (auto& p : m.positions) p = FileToUnity(p);
  return m;
}

EyeTopology UnityEyesTopology() {
  EyeTopology t;
  t.interior_margin = {12, 13, 14, 15, 16, 17, 18, 132, 131, 130, 6, 2, 1, 7, 8, 0};
  t.anterior_margin = {27, 24, 23, 22, 21, 20, 19, 93, 112, 113, 5, 4, 3, 9, 10, 11};
  t.caruncle = {28, 27, 25, 32, 31, 30, 33};
  t.loops = {{
      {33, 32, 25, 13, 14, 15, 16, 17, 18, 132, 131, 130, 6, 2, 1, 7, 8, 0, 28, 30},
      {35, 36, 26, 24, 23, 22, 21, 20, 19, 93, 112, 113, 5, 4, 3, 9, 10, 11, 29, 34},
      {83, 82, 77, 62, 61, 60, 37, 38, 39, 92, 139, 136, 40, 41, 42, 43, 44, 45, 46, 84},
      {86, 85, 78, 72, 71, 70, 47, 48, 49, 135, 141, 140, 53, 54, 55, 56, 57, 58, 59, 87},
      {80, 79, 76, 75, 74, 73, 50, 51, 52, 137, 138, 142, 63, 64, 65, 66, 67, 68, 69, 81},
      {101, 102, 103, 104, 105, 88, 89, 90, 91, 146, 145, 143, 94, 95, 96, 217, 97, 98, 99, 100},
  }};
  t.ring_weights = {1.0, 1.0, 1.0, 0.8, 0.4, 0.2};
  t.middleness = {0, .2, .4, .6, .8, 1, 1, .75, .5, .25, 0, .25, .5, .75, 1, 1, .8, .6, .4, .2};
  t.iris = {3,  7,  11, 14, 18, 21, 25, 29, 33, 37,  41,  45,  49,  52,  56,  60,
            64, 68, 72, 76, 80, 84, 88, 92, 96, 100, 104, 108, 112, 116, 120, 124};
  t.wetness_eyeball_ring = {13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0, 15, 14};
  t.wetness_middle_ring = {46, 44, 42, 40, 38, 34, 35, 47, 45, 43, 41, 39, 36, 37, 32, 33};
  t.wetness_anterior_ring = {29, 28, 27, 26, 25, 24, 23, 22, 21, 20, 19, 18, 17, 16, 31, 30};
  t.wetness_weights = {0.25, 0.3, 0.1, 0, 0, 0, 0, 0.2, 0.5, 0.6, 0.8, 0.8, 0.8, 0.8, 0.8, 0.5};
  return t;
}

Status RequireFile(const fs::path& p) {
  std::error_code ec;
  if (!fs::is_regular_file(p, ec))
    return Status::Error(
        fmt::format("the eye model pack is incomplete: {} is missing", p.string()));
  return Status::Ok();
}

}  // namespace

std::vector<glm::dvec3> ShapeModel::Shape(const std::vector<double>& coeffs) const {
  std::vector<glm::dvec3> out = mean;
  for (size_t j = 0; j < components.size() && j < coeffs.size(); ++j) {
    const double c = coeffs[j];
    if (c == 0.0) continue;
    for (size_t i = 0; i < out.size(); ++i) out[i] += c * components[j][i];
  }
  return out;
}

bool UnityEyesHidden() {
  const char* env = std::getenv("GAZEBANK_HIDE_UNITYEYES");
  return env && *env && std::string(env) != "0";
}

StatusOr<fs::path> FindUnityEyesPack(const std::string& explicit_dir) {
  std::vector<fs::path> tried;
  auto usable = [](const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p / "ShapePCA" / "mesh_mean.txt", ec);
  };
  if (!explicit_dir.empty()) {
    if (usable(explicit_dir)) return fs::path(explicit_dir);
    return Status::Error(
        fmt::format("{}: not an eye model pack (no ShapePCA/mesh_mean.txt there)", explicit_dir));
  }
  if (UnityEyesHidden())
    return Status::Error("the UnityEyes asset pack is hidden (GAZEBANK_HIDE_UNITYEYES is set)");
  if (const char* env = std::getenv("GAZEBANK_ASSETS")) {
    if (usable(env)) return fs::path(env);
    tried.push_back(fmt::format("$GAZEBANK_ASSETS={}", env));
  }
  if (const char* env = std::getenv("GAZEBANK_SHARED")) {
    if (usable(fs::path(env) / "unityeyes")) return fs::path(env) / "unityeyes";
    tried.push_back(fmt::format("$GAZEBANK_SHARED/unityeyes={}/unityeyes", env));
  }
  // Beside the source tree (and the working folder) only for tools run from a build tree: an
  // installed tool finds the pack where the user points it.
  if (!InstalledPackDir()) {
    for (const fs::path& p : {fs::path(GAZEBANK_SOURCE_DIR) / ".." / "shared" / "unityeyes",
                              fs::path("..") / "shared" / "unityeyes"}) {
      if (usable(p)) return fs::weakly_canonical(p);
      tried.push_back(p.string());
    }
  }
  std::string list;
  for (const auto& t : tried) list += "\n  " + t.string();
  return Status::Error(
      "the UnityEyes asset pack was not found. Tried:" + list +
      "\nPoint at it with --assets DIR or GAZEBANK_ASSETS=DIR (the folder holding ShapePCA/, "
      "SkinTextures/, Eyeball/ ...).");
}

std::optional<fs::path> InstalledPackDir() {
  static const std::optional<fs::path> dir =
      InstalledDataDir(GAZEBANK_INSTALL_DATA_REL, "packs/builtin/pack.json");
  return dir ? std::optional<fs::path>(*dir / "packs" / "builtin") : std::nullopt;
}

fs::path BuiltinPackDir() {
  if (const char* env = std::getenv("GAZEBANK_BUILTIN_PACK")) return env;
  if (auto installed = InstalledPackDir()) return *installed;
  return GAZEBANK_BUILTIN_PACK_DIR;
}

StatusOr<PackChoice> FindEyeModelPack(const std::string& assets) {
  auto builtin = [](const std::string& why) -> StatusOr<PackChoice> {
    const fs::path dir = BuiltinPackDir();
    std::error_code ec;
    if (!fs::is_regular_file(dir / "pack.json", ec))
      return Status::Error(
          fmt::format("the built-in eye model pack is missing at {} (the build generates it: run "
                      "`cmake --build build`, or `gazebank-make-pack --out DIR` and set "
                      "GAZEBANK_BUILTIN_PACK=DIR)",
                      dir.string()));
    return PackChoice{dir, why};
  };
  if (assets == "builtin") return builtin("asked for with --assets builtin");
  if (assets == "unityeyes") {
    GB_ASSIGN_OR_RETURN(auto dir, FindUnityEyesPack());
    return PackChoice{dir, "asked for with --assets unityeyes"};
  }
  if (assets.empty() || assets == "auto") {
    auto dir = FindUnityEyesPack();
    if (dir.ok()) return PackChoice{*dir, "found beside the project (the default prefers it)"};
    return builtin(UnityEyesHidden() ? "the UnityEyes pack is hidden (GAZEBANK_HIDE_UNITYEYES)"
                                     : "no UnityEyes pack found (--assets DIR points at one)");
  }
  GB_ASSIGN_OR_RETURN(auto dir, FindUnityEyesPack(assets));
  return PackChoice{dir, "given with --assets"};
}

namespace {

// What differs between packs that share the folder layout: the UnityEyes pack hard-codes it
// (SPEC.md), other packs describe it in pack.json.
struct PackDescription {
  std::string name = "unityeyes";
  EyeTopology topology = UnityEyesTopology();
  std::vector<std::pair<std::string, double>> skins;  // id, height-map bumpiness
  std::vector<std::string> irises = {"eyeball_amber", "eyeball_brown", "eyeball_green",
                                     "eyeball_grey", "eyeball_grey_1"};
  std::string scatter_lut = "Skin_Shading/DiffuseScatteringOnRing.png";
  std::string detail_height = "Skin_Shading/bukkit_skindetail.jpg";
  std::string margin_mask = "Skin_Shading/margin_mask_color_2.png";
  double detail_bumpiness = 0.08, eyeball_bumpiness = 0.01;
};

PackDescription UnityEyesDescription() {
  PackDescription d;
  for (const char* id : {"f01", "f02", "f03", "f04", "f05", "m01", "m02", "m03", "m04", "m05",
                         "m06", "m07", "m08", "m09", "m10", "m11", "m12", "m13", "m14", "m15"}) {
    const std::string sid = id;
    d.skins.push_back({sid, (sid == "f04" || sid == "m02" || sid == "m05") ? 0.10
                            : (sid == "f05" || sid == "m03")               ? 0.12
                                                                           : 0.15});
  }
  return d;
}

// `list` is the JSON value of topology.<name>, which must hold exactly N integers.
template <size_t N>
Status ReadIndexList(const nlohmann::json* list, const std::string& name, std::array<int, N>* out) {
  if (!list || !list->is_array() || list->size() != N)
    return Status::Error(fmt::format("pack.json: topology.{} must list {} indices", name, N));
  for (size_t i = 0; i < N; ++i) {
    if (!(*list)[i].is_number_integer())
      return Status::Error(fmt::format("pack.json: topology.{}[{}] is not an index", name, i));
    (*out)[i] = (*list)[i].get<int>();
  }
  return Status::Ok();
}
template <size_t N>
Status ReadIndexList(const nlohmann::json& topology, const char* key, std::array<int, N>* out) {
  return ReadIndexList(topology.contains(key) ? &topology[key] : nullptr, key, out);
}

StatusOr<PackDescription> ReadPackJson(const fs::path& path) {
  GB_ASSIGN_OR_RETURN(auto text, ReadFile(path));
  PackDescription d;
  GB_ASSIGN_OR_RETURN(const nlohmann::json j, ParseJsonLimited(text, path.string()));
  if (!j.is_object()) return Status::Error(path.string() + ": not a JSON object");
  // Counts, indices and the version are integers; a float read as int is undefined behaviour.
  if (!JsonNumbersAreIntegers(j.value("topology", nlohmann::json::object())) ||
      !j.value("version", nlohmann::json(1)).is_number_integer())
    return Status::Error(path.string() + ": the version and topology must be integers");
  try {
    if (j.value("format", "") != "gazebank-eye-model-pack")
      return Status::Error(path.string() + ": not a gazebank eye model pack description");
    d.name = fmt::format("{}-v{}", j.at("name").get<std::string>(), j.at("version").get<int>());
    const auto& t = j.at("topology");
    GB_RETURN_IF_ERROR(ReadIndexList(t, "interior_margin", &d.topology.interior_margin));
    GB_RETURN_IF_ERROR(ReadIndexList(t, "anterior_margin", &d.topology.anterior_margin));
    GB_RETURN_IF_ERROR(ReadIndexList(t, "caruncle", &d.topology.caruncle));
    GB_RETURN_IF_ERROR(ReadIndexList(t, "iris", &d.topology.iris));
    GB_RETURN_IF_ERROR(ReadIndexList(t, "wetness_eyeball_ring", &d.topology.wetness_eyeball_ring));
    GB_RETURN_IF_ERROR(ReadIndexList(t, "wetness_middle_ring", &d.topology.wetness_middle_ring));
    GB_RETURN_IF_ERROR(
        ReadIndexList(t, "wetness_anterior_ring", &d.topology.wetness_anterior_ring));
    if (!t.at("loops").is_array() || t.at("loops").size() != 6)
      return Status::Error("pack.json: topology.loops must hold 6 rings of 20");
    for (int i = 0; i < 6; ++i)
      GB_RETURN_IF_ERROR(
          ReadIndexList(&t["loops"][i], fmt::format("loops[{}]", i), &d.topology.loops[i]));
    d.topology.pivot_vertex = t.at("pivot_vertex").get<int>();
    d.topology.upper_lid_apex_vertex = t.at("upper_lid_apex_vertex").get<int>();
    d.skins.clear();
    for (const auto& s : j.at("skins"))
      d.skins.push_back({s.at("id").get<std::string>(), s.value("bumpiness", 0.15)});
    d.irises = j.at("irises").get<std::vector<std::string>>();
    const auto& f = j.at("files");
    d.scatter_lut = f.at("skin_scatter_lut").get<std::string>();
    d.detail_height = f.at("skin_detail_height").get<std::string>();
    d.margin_mask = f.at("margin_mask").get<std::string>();
    d.detail_bumpiness = j.value("skin_detail_bumpiness", 0.08);
    d.eyeball_bumpiness = j.value("eyeball_bumpiness", 0.01);
  } catch (const std::exception& e) {
    return Status::Error(fmt::format("{}: {}", path.string(), e.what()));
  }
  if (d.skins.empty() || d.irises.empty())
    return Status::Error(path.string() + ": a pack needs at least one skin and one iris");
  return d;
}

}  // namespace

namespace {

// The PCA shape model (ShapePCA/*.txt), positions turned into frame U.
Status LoadShapeModel(const fs::path& dir, EyeModelPack* pack_out) {
  EyeModelPack& pack = *pack_out;
  const fs::path pca = dir / "ShapePCA";
  GB_ASSIGN_OR_RETURN(auto mean, ReadNumbers(pca / "mesh_mean.txt"));
  GB_ASSIGN_OR_RETURN(auto comps, ReadNumbers(pca / "pca_components.txt"));
  GB_ASSIGN_OR_RETURN(auto cmean, ReadNumbers(pca / "transformed_mean.txt"));
  GB_ASSIGN_OR_RETURN(auto cstd, ReadNumbers(pca / "transformed_std.txt"));
  const size_t v = mean.size() / 3, k = cstd.size();
  if (mean.size() % 3 || v == 0 || k == 0 || comps.size() != v * 3 * k || cmean.size() != k)
    return Status::Error(
        fmt::format("{}: PCA files disagree in size ({} mean values, {} component "
                    "values, {} stds)",
                    pca.string(), mean.size(), comps.size(), k));
  for (double sd : cstd)
    if (sd < 0)
      return Status::Error(
          fmt::format("{}: transformed_std.txt holds a negative deviation {}", pca.string(), sd));
  pack.shape.coeff_mean = cmean;
  pack.shape.coeff_std = cstd;
  const glm::dvec3 offset(0.0, 0.0, pack.skin_offset_z_m);
  for (size_t i = 0; i < v; ++i)
    pack.shape.mean.push_back(FileToUnity({mean[3 * i], mean[3 * i + 1], mean[3 * i + 2]}) +
                              offset);
  pack.shape.components.assign(k, std::vector<glm::dvec3>(v));
  for (size_t i = 0; i < v; ++i)
    for (size_t j = 0; j < k; ++j)
      pack.shape.components[j][i] = FileToUnity(
          {comps[(3 * i) * k + j], comps[(3 * i + 1) * k + j], comps[(3 * i + 2) * k + j]});

  return Status::Ok();
}

// The region, eyeball, wetness and lash meshes, and the region's and wetness strip's
// subdivision tables.
Status LoadMeshes(const fs::path& dir, EyeModelPack* pack_out) {
  EyeModelPack& pack = *pack_out;
  const size_t v = pack.shape.mean.size();
  GB_ASSIGN_OR_RETURN(auto region, ReadSingleMesh(dir / "eye_region.3ds"));
  pack.eye_region = std::move(region);
  if (pack.eye_region.positions.size() != v || pack.eye_region.uvs.size() != v)
    return Status::Error(fmt::format("{}: eye_region.3ds has {} vertices, the PCA model {}",
                                     dir.string(), pack.eye_region.positions.size(), v));
  GB_ASSIGN_OR_RETURN(auto eyeball, ReadSingleMesh(dir / "Eyeball" / "eyeball.3ds"));
  pack.eyeball = std::move(eyeball);
  GB_ASSIGN_OR_RETURN(auto wet, ReadSingleMesh(dir / "Wetness" / "eye_wetness_1.3ds"));
  pack.wetness = std::move(wet);
  GB_ASSIGN_OR_RETURN(auto lashes, ReadSingleMesh(dir / "Lashes" / "eye_lashes.3ds"));
  pack.lash_template = std::move(lashes);

  GB_ASSIGN_OR_RETURN(auto sub, ReadSubdivision(dir / "SubdivData", "eye_region", v));
  pack.eye_region_subdivision = std::move(sub);
  GB_ASSIGN_OR_RETURN(
      auto wsub, ReadSubdivision(dir / "SubdivData", "eye_wetness", pack.wetness.positions.size()));
  pack.wetness_subdivision = std::move(wsub);

  return Status::Ok();
}

// Every topology index the pack description names lies inside the mesh it indexes.
Status CheckTopology(const fs::path& dir, const EyeModelPack& pack) {
  const size_t v = pack.shape.mean.size();
  const EyeTopology& topo = pack.topology;
  std::vector<int> region_indices = {topo.pivot_vertex, topo.upper_lid_apex_vertex};
  for (const auto& loop : topo.loops)
    region_indices.insert(region_indices.end(), loop.begin(), loop.end());
  for (const auto* list : {&topo.interior_margin, &topo.anterior_margin})
    region_indices.insert(region_indices.end(), list->begin(), list->end());
  region_indices.insert(region_indices.end(), topo.caruncle.begin(), topo.caruncle.end());
  for (int i : region_indices)
    if (i < 0 || static_cast<size_t>(i) >= v)
      return Status::Error(fmt::format(
          "{}: eye-region topology index {} out of range ({} vertices)", dir.string(), i, v));
  for (const auto* list :
       {&topo.wetness_eyeball_ring, &topo.wetness_middle_ring, &topo.wetness_anterior_ring})
    for (int i : *list)
      if (i < 0 || static_cast<size_t>(i) >= pack.wetness.positions.size())
        return Status::Error(fmt::format("{}: wetness index {} out of range", dir.string(), i));
  for (int i : pack.topology.iris)
    if (i < 0 || static_cast<size_t>(i) >= pack.eyeball.positions.size())
      return Status::Error("iris index out of range for this pack's eyeball mesh");

  return Status::Ok();
}

// The textures: located and checked here, loaded on demand by the renderer.
Status FindTextures(const fs::path& dir, const PackDescription& desc, EyeModelPack* pack_out) {
  EyeModelPack& pack = *pack_out;
  const fs::path skin_dir = dir / "SkinTextures";
  for (const auto& [id, bump] : desc.skins) {
    SkinTextureSet s;
    s.id = id;
    s.color = skin_dir / fmt::format("{}_color.png", id);
    s.color_look_down = skin_dir / fmt::format("{}_color_look_down.png", id);
    s.height = skin_dir / fmt::format("{}_disp.png", id);
    s.bumpiness = bump;
    for (const auto& p : {s.color, s.color_look_down, s.height}) GB_RETURN_IF_ERROR(RequireFile(p));
    pack.skins.push_back(std::move(s));
  }
  for (const std::string& name : desc.irises) {
    IrisTexture t{name, dir / "IrisTextures" / (name + ".png")};
    GB_RETURN_IF_ERROR(RequireFile(t.path));
    t.pupil_radius_uv = MeasurePupilRadiusUv(t.path);
    pack.irises.push_back(std::move(t));
  }
  pack.eyeball_gloss = dir / "Eyeball" / "eyeball_glossmap.png";
  pack.eyeball_height = dir / "Eyeball" / "eyeball_heightmap.png";
  pack.lashes = {dir / "Lashes" / "lashes_top_1.png", dir / "Lashes" / "lashes_top_2.png",
                 dir / "Lashes" / "lashes_bottom_1.png", dir / "Lashes" / "lashes_bottom_2.png"};
  pack.skin_scatter_lut = dir / desc.scatter_lut;
  pack.skin_detail_height = dir / desc.detail_height;
  pack.margin_mask = dir / desc.margin_mask;
  pack.skin_detail_bumpiness = desc.detail_bumpiness;
  pack.eyeball_bumpiness = desc.eyeball_bumpiness;
  for (const auto& p : {pack.eyeball_gloss, pack.eyeball_height, pack.skin_scatter_lut,
                        pack.skin_detail_height, pack.margin_mask})
    GB_RETURN_IF_ERROR(RequireFile(p));
  for (const auto& p : pack.lashes) GB_RETURN_IF_ERROR(RequireFile(p));
  return Status::Ok();
}

}  // namespace

StatusOr<std::string> ReadEyeModelPackName(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    return Status::Error(fmt::format("eye model pack {}: no such folder", dir.string()));
  if (!fs::exists(dir / "pack.json", ec)) return UnityEyesDescription().name;
  GB_ASSIGN_OR_RETURN(const PackDescription desc, ReadPackJson(dir / "pack.json"));
  return desc.name;
}

StatusOr<EyeModelPack> LoadEyeModelPack(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    return Status::Error(fmt::format("eye model pack {}: no such folder", dir.string()));
  PackDescription desc;
  if (fs::exists(dir / "pack.json", ec)) {
    GB_ASSIGN_OR_RETURN(desc, ReadPackJson(dir / "pack.json"));
  } else {
    desc = UnityEyesDescription();
  }
  EyeModelPack pack;
  pack.name = desc.name;
  pack.root = dir;
  pack.topology = desc.topology;
  GB_RETURN_IF_ERROR(LoadShapeModel(dir, &pack));
  GB_RETURN_IF_ERROR(LoadMeshes(dir, &pack));
  GB_RETURN_IF_ERROR(CheckTopology(dir, pack));
  GB_RETURN_IF_ERROR(FindTextures(dir, desc, &pack));
  return pack;
}

double MeasurePupilRadiusUv(const fs::path& path) {
  const cv::Mat img = cv::imread(path.string(), cv::IMREAD_REDUCED_GRAYSCALE_4);
  if (img.empty()) return 0;
  const double cx = (img.cols - 1) / 2.0, cy = (img.rows - 1) / 2.0, n = img.cols;
  auto at = [&](double r, double a) {
    const int x = static_cast<int>(std::lround(cx + r * std::cos(a)));
    const int y = static_cast<int>(std::lround(cy + r * std::sin(a)));
    return (x < 0 || y < 0 || x >= img.cols || y >= img.rows)
               ? 255.0
               : static_cast<double>(img.at<uint8_t>(y, x));
  };
  // The pupil's edge is the steepest rise in brightness between 2% and 12% of the texture from
  // its centre (the limbus, further out, falls to the sclera's white at about 13%).
  std::vector<double> radii;
  for (int k = 0; k < 64; ++k) {
    const double a = 2 * M_PI * k / 64;
    double best = 0, best_r = 0;
    for (double r = 0.02 * n; r < 0.12 * n; r += 0.25) {
      const double rise = at(r + 1.0, a) - at(r - 1.0, a);
      if (rise > best) best = rise, best_r = r;
    }
    if (best > 0) radii.push_back(best_r / n);
  }
  if (radii.empty()) return 0;
  std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
  return radii[radii.size() / 2];
}

}  // namespace gazebank::synth
