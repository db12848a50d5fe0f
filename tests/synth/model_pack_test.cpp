// SPDX-License-Identifier: MIT
// The eye model pack as loaded: its documented shape, and what a user without one is told.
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

class ModelPackTest : public testing_support::PackTest {};

TEST_F(ModelPackTest, PackHasTheDocumentedShape) {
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
  EXPECT_NE(f.message().find("/nonexistent/pack: not an eye model pack"), std::string::npos)
      << f.message();
}

}  // namespace
}  // namespace gazebank::synth
