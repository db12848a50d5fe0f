// SPDX-License-Identifier: MIT
// The eye model pack as loaded: its documented shape, and what a user without one is told.
#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "core/angles.h"
#include "core/eye_sample.h"
#include "core/file_io.h"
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

// A copy of the built-in pack with one text file edited: every number a pack holds must be finite,
// indices whole, deviations non-negative (found while fuzzing the loader: NaN was read as a
// number).
class PackEditTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("gazebank_pack_edit_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::copy(BuiltinPackDir(), dir_, std::filesystem::copy_options::recursive);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  // Replaces the first number of `file` (relative to the pack) with `text`, loads the pack, and
  // puts the file back.
  Status LoadWithFirstNumber(const std::string& file, const std::string& text) {
    auto old = ReadFile(dir_ / file);
    EXPECT_TRUE(old.ok()) << old.message();
    std::string s = *old;
    const size_t end = s.find_first_of(" ,\t\r\n");
    s = text + s.substr(end);
    EXPECT_TRUE(WriteFileAtomic(dir_ / file, s).ok());
    const Status loaded = LoadEyeModelPack(dir_).status();
    EXPECT_TRUE(WriteFileAtomic(dir_ / file, *old).ok());  // for the next edit
    return loaded;
  }
  std::filesystem::path dir_;
};

TEST_F(PackEditTest, TheUneditedCopyLoads) { EXPECT_TRUE(LoadEyeModelPack(dir_).ok()); }

TEST_F(PackEditTest, NonFiniteNumbersAreRefused) {
  for (const char* bad : {"nan", "inf", "-inf"}) {
    const Status s = LoadWithFirstNumber("ShapePCA/mesh_mean.txt", bad);
    ASSERT_FALSE(s.ok()) << bad;
    EXPECT_NE(s.message().find("mesh_mean.txt: not a finite number at byte 0"), std::string::npos)
        << s.message();
  }
}

TEST_F(PackEditTest, AFractionalSubdivisionIndexIsRefused) {
  const Status s = LoadWithFirstNumber("SubdivData/new_v_idxs_eye_region.txt", "1.5");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("subdivision index 1.5 is not one of the"), std::string::npos)
      << s.message();
  const Status t = LoadWithFirstNumber("SubdivData/new_tris_eye_wetness.txt", "0.25");
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.message().find("new_tris_eye_wetness index 0.25"), std::string::npos) << t.message();
}

TEST_F(PackEditTest, ANegativeDeviationIsRefused) {
  const Status s = LoadWithFirstNumber("ShapePCA/transformed_std.txt", "-0.01");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("negative deviation"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace gazebank::synth
