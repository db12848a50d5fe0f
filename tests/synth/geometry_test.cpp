// SPDX-License-Identifier: MIT
// Geometry of the eye model against the original UnityEyes tool and at the extremes.
#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>

#include "core/angles.h"
#include "core/eye_sample.h"
#include "synth/eye_geometry.h"
#include "synth/model_pack.h"
#include "synth/scene.h"
#include "tests/synth/shared_pack.h"
#include "tests/test_paths.h"

namespace gazebank::synth {
namespace {

class GeometryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    GB_REQUIRE_TEST_PACK();
    pack_ = testing_support::TestPack();
  }
  const EyeModelPack* pack_ = nullptr;
};

TEST_F(GeometryTest, PackHasTheDocumentedShape) {
  GB_REQUIRE_SHARED_PACK();  // the original pack's documented counts (SPEC.md)
  EXPECT_EQ(pack_->eye_region.positions.size(), 229u);
  EXPECT_EQ(pack_->eye_region.triangles.size(), 414u);
  EXPECT_EQ(pack_->eyeball.positions.size(), 626u);
  EXPECT_EQ(pack_->shape.num_components(), 20u);
  EXPECT_EQ(pack_->eye_region_subdivision.rows(), 872u);
  EXPECT_EQ(pack_->eye_region_subdivision.triangles.size(), 1656u);
  EXPECT_EQ(pack_->wetness.positions.size(), 48u);
  EXPECT_EQ(pack_->wetness_subdivision.rows(), 160u);
  EXPECT_EQ(pack_->skins.size(), 20u);
  EXPECT_EQ(pack_->irises.size(), 5u);
  EXPECT_NEAR(pack_->shape.coeff_std[0], 0.03285, 1e-4);
}

// Needs no pack: it is about what a user without one is told.
TEST(PackLoaderTest, MissingPackFileIsNamed) {
  auto r = LoadEyeModelPack("/nonexistent/pack");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("/nonexistent/pack"), std::string::npos) << r.message();
  auto f = FindUnityEyesPack("/nonexistent/pack");
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.message().find("--assets"), std::string::npos) << f.message();
}

// Acceptance against the original tool: re-deriving the scene from its metadata reproduces all
// 55 landmarks (16 margin, 7 caruncle, 32 iris) of sample_output/1.json at 800x600 within 0.5 px.
TEST_F(GeometryTest, ReproducesTheOriginalSampleLandmarks) {
  GB_REQUIRE_SHARED_PACK();
  const auto path = testing::SharedDir() / "unityeyes" / "sample_output" / "1.json";
  GB_REQUIRE_SHARED_FILE(path);
  auto sample = ReadEyeSampleFile(path, cv::Size(800, 600));
  ASSERT_TRUE(sample.ok()) << sample.message();
  auto scene = SceneFromSample(*sample, *pack_, {});
  ASSERT_TRUE(scene.ok()) << scene.message();
  EyeGeometryParams gp{scene->shape_coeffs, scene->eye_euler_x_deg, scene->eye_euler_y_deg,
                       scene->iris_scale, false};
  const EyeGeometry geo = BuildEyeGeometry(*pack_, gp);
  const EyeCamera cam = MakeCamera(scene->camera_pitch_deg, scene->camera_yaw_deg, {800, 600});
  const EyeSample ours = DescribeScene(*pack_, *scene, geo, cam);
  double worst = 0;
  auto compare = [&](const std::vector<ImageLandmark>& a, const std::vector<ImageLandmark>& b,
                     const char* what) {
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
      const double err = glm::length(a[i].px - b[i].px);
      worst = std::max(worst, err);
      EXPECT_LT(err, 0.5) << what << "[" << i << "]";
      EXPECT_NEAR(a[i].depth_mm, b[i].depth_mm, 0.05) << what << "[" << i << "]";
    }
  };
  compare(ours.interior_margin, sample->interior_margin, "interior_margin");
  compare(ours.caruncle, sample->caruncle, "caruncle");
  compare(ours.iris, sample->iris, "iris");
  RecordProperty("worst_landmark_error_px", std::to_string(worst));
  EXPECT_LT(AngularDistanceRad(ours.gaze_in_camera, sample->gaze_in_camera), DegToRad(0.05));
}

// At the extremes of the gaze and shape ranges no lid vertex may end up inside the eyeball.
TEST_F(GeometryTest, NoLidVertexInsideTheEyeballAtTheExtremes) {
  const double sclera = pack_->sclera_radius_m, cornea = pack_->cornea_radius_m;
  for (double pitch : {-45.0, -30.0, 0.0, 30.0, 45.0})
    for (double yaw : {-45.0, 0.0, 45.0})
      for (double sigma : {-4.0, -2.0, 0.0, 2.0, 4.0})
        for (int comp : {0, 1, 2}) {
          std::vector<double> coeffs(pack_->shape.num_components(), 0.0);
          coeffs[comp] = sigma * pack_->shape.coeff_std[comp];
          const EyeGeometry g = BuildEyeGeometry(*pack_, {coeffs, pitch, yaw, 1.0, false});
          const glm::dvec3 cc = g.eye_rotation * glm::dvec3(0, 0, pack_->cornea_offset_m);
          for (size_t v = 0; v < g.region.size(); ++v) {
            const glm::dvec3 p = g.region[v];
            ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
            const double depth = std::max(sclera - glm::length(p), cornea - glm::length(p - cc));
            // 1e-6 m slack: margin vertices are placed exactly on the surface.
            if (depth > 1e-6 && glm::length(p) > 1e-9) {
              ADD_FAILURE() << pack_->name << ": vertex " << v << " " << depth * 1e3
                            << " mm inside the eyeball at pitch " << pitch << " yaw " << yaw
                            << " comp " << comp << " sigma " << sigma;
              return;
            }
          }
        }
}

// Looking down lowers the upper lid (paper eq. 6): the upper margin apex moves down in y_U.
TEST_F(GeometryTest, UpperLidFollowsPitch) {
  std::vector<double> mean(pack_->shape.num_components(), 0.0);
  const int apex = pack_->topology.interior_margin[4];
  const double up = BuildEyeGeometry(*pack_, {mean, -25, 0, 1.0, false}).region[apex].y;
  const double mid = BuildEyeGeometry(*pack_, {mean, 0, 0, 1.0, false}).region[apex].y;
  const double down = BuildEyeGeometry(*pack_, {mean, 25, 0, 1.0, false}).region[apex].y;
  EXPECT_GT(up, mid);
  EXPECT_GT(mid, down);
}

TEST_F(GeometryTest, SampledDistributionsMatchTheRequestedRanges) {
  SceneOptions o;
  o.gaze_pitch_deg = 5;
  o.gaze_dpitch_deg = 20;
  o.camera_dyaw_deg = 10;
  const int n = 4000;
  double min_p = 1e9, max_p = -1e9, sum_p = 0, sum_z = 0, sum_z2 = 0, max_cy = 0;
  for (int i = 0; i < n; ++i) {
    const SceneParams s = SampleScene(o, *pack_, 7, i, {"a", "b"});
    const double pitch = -s.eye_euler_x_deg;
    min_p = std::min(min_p, pitch);
    max_p = std::max(max_p, pitch);
    sum_p += pitch;
    max_cy = std::max(max_cy, std::abs(s.camera_yaw_deg));
    sum_z += s.shape_coeffs_sigma[0];
    sum_z2 += s.shape_coeffs_sigma[0] * s.shape_coeffs_sigma[0];
    ASSERT_GE(s.iris_scale, 0.9);
    ASSERT_LT(s.iris_scale, 1.0);
  }
  EXPECT_GE(min_p, -15.0);
  EXPECT_LT(max_p, 25.0);
  EXPECT_LT(min_p, -14.5);  // the whole range is covered
  EXPECT_GT(max_p, 24.5);
  // Mean of U(-15, 25) is 5, standard error 20/sqrt(3)/sqrt(n) = 0.18: 5 sigma.
  EXPECT_NEAR(sum_p / n, 5.0, 0.9);
  EXPECT_LE(max_cy, 10.0);
  EXPECT_NEAR(sum_z / n, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(sum_z2 / n, 1.0, 5 * std::sqrt(2.0 / n));
}

TEST_F(GeometryTest, SceneIsAPureFunctionOfSeedAndIndex) {
  const SceneOptions o;
  const SceneParams a = SampleScene(o, *pack_, 11, 12345, {"x"});
  const SceneParams b = SampleScene(o, *pack_, 11, 12345, {"x"});
  EXPECT_EQ(a.shape_coeffs, b.shape_coeffs);
  EXPECT_EQ(a.eye_euler_x_deg, b.eye_euler_x_deg);
  EXPECT_EQ(a.lighting.light_dir_u, b.lighting.light_dir_u);
  EXPECT_NE(SampleScene(o, *pack_, 11, 12346, {"x"}).eye_euler_x_deg, a.eye_euler_x_deg);
}

TEST_F(GeometryTest, RejectsRangesPastTheLimits) {
  SceneOptions o;
  o.gaze_dpitch_deg = 200;
  EXPECT_NE(o.Check().find("--gaze"), std::string::npos);
  o = SceneOptions();
  o.camera_dyaw_deg = -1;
  EXPECT_NE(o.Check().find("negative"), std::string::npos);
  EXPECT_EQ(SceneOptions().Check(), "");
}

}  // namespace
}  // namespace gazebank::synth
