// SPDX-License-Identifier: MIT
// The built-in eye model pack: generated deterministically, loadable by the one pack loader, a
// topology the eyelid, shrink-wrap, subdivision and landmark code works on unchanged, and a
// shape model that is a proper PCA. The behaviour every pack must share (rendering, landmarks
// on the rendered lid edge, banks) is tested on TestPack(), which is this pack when the suite
// runs with the UnityEyes pack hidden (scripts/test does both runs).
#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <unistd.h>
#include <cstdlib>
#include <map>
#include <opencv2/imgcodecs.hpp>

#include <nlohmann/json.hpp>

#include "core/file_io.h"
#include "synth/builtin_pack.h"
#include "synth/eye_geometry.h"
#include "synth/model_pack.h"
#include "tests/synth/shared_pack.h"

namespace gazebank::synth {
namespace {
namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("gazebank_builtin_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

BuiltinPackOptions SmallOptions() {
  BuiltinPackOptions o;
  o.training_shapes = 60;
  o.skin_size = 96;
  o.iris_size = 96;
  return o;
}

class BuiltinPackTest : public ::testing::Test {
 protected:
  void SetUp() override {
    pack_ = testing_support::BuiltinPack();
    if (!pack_) GTEST_SKIP() << "the build did not generate build/packs/builtin";
  }
  const EyeModelPack* pack_ = nullptr;
};

TEST(BuiltinPackGenerator, SameOptionsGiveTheSameBytesAndAnotherSeedDiffers) {
  const fs::path a = TempDir("a"), b = TempDir("b"), c = TempDir("c");
  auto ra = WriteBuiltinPack(a, SmallOptions());
  auto rb = WriteBuiltinPack(b, SmallOptions());
  ASSERT_TRUE(ra.ok()) << ra.message();
  ASSERT_TRUE(rb.ok()) << rb.message();
  EXPECT_EQ(ra->content_hash, rb->content_hash);
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    auto x = ReadFile(e.path()), y = ReadFile(b / rel);
    ASSERT_TRUE(y.ok()) << rel << " missing from the second run";
    EXPECT_TRUE(*x == *y) << rel << " differs between two runs";
  }
  BuiltinPackOptions other = SmallOptions();
  other.seed += 1;
  auto rc = WriteBuiltinPack(c, other);
  ASSERT_TRUE(rc.ok()) << rc.message();
  EXPECT_NE(rc->content_hash, ra->content_hash);
  for (const auto& d : {a, b, c}) fs::remove_all(d);
}

TEST_F(BuiltinPackTest, TheBuildsPackIsWhatTheGeneratorWritesToday) {
  // The build regenerates the pack when the generator changes; this checks the artifact in the
  // build tree is current and its recorded hash is the content's.
  auto text = ReadFile(BuiltinPackDir() / "pack.json");
  ASSERT_TRUE(text.ok()) << text.message();
  const auto j = nlohmann::json::parse(*text);
  EXPECT_EQ(j.at("version").get<int>(), kBuiltinPackVersion);
  const fs::path fresh = TempDir("fresh");
  auto r = WriteBuiltinPack(fresh);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(j.at("content_hash").get<std::string>(), r->content_hash);
  fs::remove_all(fresh);
  EXPECT_EQ(pack_->name, "builtin-v" + std::to_string(kBuiltinPackVersion));
}

TEST_F(BuiltinPackTest, TopologyIsAManifoldWithTheMarginOnItsInnerBoundary) {
  const auto& tris = pack_->eye_region.triangles;
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = t[k], b = t[(k + 1) % 3];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  std::map<int, int> boundary_degree;
  for (const auto& [e, n] : edges) {
    ASSERT_LE(n, 2) << "edge " << e.first << "-" << e.second << " is shared by " << n << " faces";
    if (n == 1) ++boundary_degree[int(e.first)], ++boundary_degree[int(e.second)];
  }
  // The 16 margin vertices form the closed inner boundary, in order.
  const auto& m = pack_->topology.interior_margin;
  for (int i = 0; i < 16; ++i) {
    const uint32_t a = m[i], b = m[(i + 1) % 16];
    auto it = edges.find({std::min(a, b), std::max(a, b)});
    ASSERT_NE(it, edges.end()) << "margin elements " << i << " and " << (i + 1) % 16
                               << " are not joined";
    EXPECT_EQ(it->second, 1) << "margin edge " << i << " is not on the boundary";
  }
  // Every control vertex has its moved copy on the subdivided surface (landmarks use it).
  for (int v : m) EXPECT_GE(pack_->eye_region_subdivision.even_row[v], 0) << v;
  for (int v : pack_->topology.caruncle) EXPECT_GE(pack_->eye_region_subdivision.even_row[v], 0);
  EXPECT_EQ(pack_->eye_region_subdivision.triangles.size(), 4 * tris.size());
  // Corners: element 0 medial (+x in U), element 8 lateral; the upper lid above the lower.
  const auto& mean = pack_->shape.mean;
  EXPECT_GT(mean[m[0]].x, 0.0);
  EXPECT_LT(mean[m[8]].x, 0.0);
  EXPECT_GT(mean[m[4]].y, mean[m[12]].y + 0.006);
}

TEST_F(BuiltinPackTest, ShapeModelIsAnOrthonormalPcaWithFallingVariances) {
  const ShapeModel& s = pack_->shape;
  ASSERT_GE(s.num_components(), 5u);
  for (size_t i = 0; i < s.num_components(); ++i) {
    for (size_t j = 0; j <= i; ++j) {
      double dot = 0;
      for (size_t v = 0; v < s.mean.size(); ++v)
        dot += glm::dot(s.components[i][v], s.components[j][v]);
      EXPECT_NEAR(dot, i == j ? 1.0 : 0.0, 1e-9) << i << "," << j;
    }
    if (i > 0) {
      EXPECT_LE(s.coeff_std[i], s.coeff_std[i - 1]);
    }
    EXPECT_GT(s.coeff_std[i], 0.0);
  }
  // The first mode moves the region by millimetres, not metres or microns.
  EXPECT_GT(s.coeff_std[0], 0.002);
  EXPECT_LT(s.coeff_std[0], 0.05);
  for (const auto& p : AnatomyParameters()) {
    EXPECT_LT(p.lo, p.mean) << p.name;
    EXPECT_LT(p.mean, p.hi) << p.name;
    EXPECT_FALSE(p.source.empty()) << p.name;
  }
}

TEST_F(BuiltinPackTest, LidsFollowTheEyeAndStayOutsideItAtTheExtremes) {
  const EyeTopology& t = pack_->topology;
  double previous_apex = 1e9;
  for (double pitch : {-30.0, -10.0, 10.0, 30.0, 45.0}) {
    for (double sd : {-3.0, 0.0, 3.0}) {
      EyeGeometryParams p;
      p.eye_euler_x_deg = pitch;
      p.eye_euler_y_deg = 20.0;
      p.shape_coeffs.assign(pack_->shape.num_components(), 0.0);
      for (size_t j = 0; j < p.shape_coeffs.size(); ++j)
        p.shape_coeffs[j] = sd * pack_->shape.coeff_std[j] * (j % 2 ? -1 : 1);
      const EyeGeometry g = BuildEyeGeometry(*pack_, p);
      for (const auto& v : g.region) ASSERT_TRUE(std::isfinite(v.x + v.y + v.z));
      for (const auto& v : g.wetness) ASSERT_TRUE(std::isfinite(v.x + v.y + v.z));
      // Margin snapped onto the eyeball: between the sclera and the cornea's reach.
      for (int v : t.interior_margin) {
        const double r = glm::length(g.region[v]);
        EXPECT_GT(r, pack_->sclera_radius_m - 1e-4) << "pitch " << pitch << " sd " << sd;
        EXPECT_LT(r, 0.0135) << "pitch " << pitch << " sd " << sd;
      }
      if (sd == 0.0) {
        const double apex = g.region[t.upper_lid_apex_vertex].y;
        EXPECT_LT(apex, previous_apex) << "the upper lid must fall as the eye looks down";
        previous_apex = apex;
      }
    }
  }
}

TEST_F(BuiltinPackTest, TexturesHoldWhatTheRendererReads) {
  // The pupil disc is found where the generator drew it (the pupil metadata depends on it).
  for (const auto& iris : pack_->irises)
    EXPECT_NEAR(iris.pupil_radius_uv, 0.042, 0.006) << iris.name;
  EXPECT_EQ(pack_->irises.size(), 6u);
  EXPECT_EQ(pack_->skins.size(), 12u);
  // The renderer tints the caruncle with the colour at uv (0, 0): the plain skin tone there.
  for (const auto& s : pack_->skins) {
    const cv::Mat c = cv::imread(s.color.string());
    ASSERT_FALSE(c.empty()) << s.color;
    EXPECT_EQ(c.at<cv::Vec3b>(c.rows - 1, 0), c.at<cv::Vec3b>(0, c.cols - 1)) << s.id;
  }
  // Scattering LUT: brighter as N.L grows, on every row.
  const cv::Mat lut = cv::imread(pack_->skin_scatter_lut.string());
  ASSERT_FALSE(lut.empty());
  for (int r = 0; r < lut.rows; r += 16)
    for (int c = 8; c < lut.cols; c += 8)
      EXPECT_GE(lut.at<cv::Vec3b>(r, c)[2] + 1, lut.at<cv::Vec3b>(r, c - 8)[2]) << r << "," << c;
}

TEST(BuiltinPackLoader, CorruptDescriptionAndMissingFilesAreNamed) {
  const fs::path d = TempDir("corrupt");
  ASSERT_TRUE(WriteBuiltinPack(d, SmallOptions()).ok());
  ASSERT_TRUE(LoadEyeModelPack(d).ok());
  ASSERT_TRUE(
      WriteFileAtomic(d / "pack.json", std::string("{\"format\": \"gazebank-eye-model-pack\""))
          .ok());
  auto bad = LoadEyeModelPack(d);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("pack.json"), std::string::npos) << bad.message();
  ASSERT_TRUE(WriteBuiltinPack(d, SmallOptions()).ok());
  fs::remove(d / "IrisTextures" / "eyeball_blue.png");
  auto missing = LoadEyeModelPack(d);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("eyeball_blue.png"), std::string::npos) << missing.message();
  fs::remove_all(d);
}

TEST(PackChoice, HiddenUnityEyesFallsBackToTheBuiltinPackAndSaysSo) {
  const char* old = std::getenv("GAZEBANK_HIDE_UNITYEYES");
  const std::string saved = old ? old : "";
  ::setenv("GAZEBANK_HIDE_UNITYEYES", "1", 1);
  auto choice = FindEyeModelPack("");
  auto explicit_ue = FindEyeModelPack("unityeyes");
  auto builtin = FindEyeModelPack("builtin");
  if (old)
    ::setenv("GAZEBANK_HIDE_UNITYEYES", saved.c_str(), 1);
  else
    ::unsetenv("GAZEBANK_HIDE_UNITYEYES");
  ASSERT_TRUE(choice.ok()) << choice.message();
  EXPECT_EQ(choice->dir, BuiltinPackDir());
  EXPECT_NE(choice->why.find("hidden"), std::string::npos) << choice->why;
  EXPECT_FALSE(explicit_ue.ok());
  ASSERT_TRUE(builtin.ok());
  EXPECT_EQ(builtin->dir, BuiltinPackDir());
  auto nowhere = FindEyeModelPack("/nonexistent/pack");
  ASSERT_FALSE(nowhere.ok());
  EXPECT_NE(nowhere.message().find("/nonexistent/pack"), std::string::npos);
}

}  // namespace
}  // namespace gazebank::synth
