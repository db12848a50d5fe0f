// SPDX-License-Identifier: MIT
// Golden images: a few fixed samples rendered with the default pack and compared with committed
// PNGs (tests/golden/<pack>/: unityeyes, or builtin when the UnityEyes pack is absent or hidden).
// Tolerance, per image: mean absolute difference <= 1.0 grey level and at most 1% of pixels off by
// more than 24 levels (room for another llvmpipe build or CPU; a change to the model or shaders
// moves far more). GAZEBANK_UPDATE_GOLDEN=1 rewrites them; say why in the commit.
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdlib>

#include "synth/renderer.h"
#include "tests/synth/shared_pack.h"
#include "tests/test_paths.h"

namespace gazebank::synth {
namespace {

struct Golden {
  const char* name;
  uint64_t index;
  double gaze_pitch_deg, gaze_yaw_deg;
};

class GoldenTest : public ::testing::TestWithParam<Golden> {};

TEST_P(GoldenTest, MatchesTheCommittedImage) {
  GB_REQUIRE_TEST_PACK();
  const EyeModelPack& pack = *testing_support::TestPack();
  static Renderer* renderer = [&] {
    auto envs = LoadEnvironments(DefaultHdrDir(), 64);
    EXPECT_TRUE(envs.ok()) << envs.message();
    auto r = Renderer::Create(pack, std::move(*envs), RenderOptions::FromPreset(Preset::kBalanced));
    EXPECT_TRUE(r.ok()) << r.message();
    return r.ok() ? r->release() : nullptr;
  }();
  ASSERT_NE(renderer, nullptr);
  const Golden g = GetParam();
  SceneParams s = SampleScene({}, pack, 7, g.index, renderer->environment_names());
  s.eye_euler_x_deg = -g.gaze_pitch_deg;
  s.eye_euler_y_deg = g.gaze_yaw_deg;
  const EyeGeometry geo = BuildSceneGeometry(pack, s, true);
  auto img = renderer->Render(s, geo, MakeCamera(s.camera_pitch_deg, s.camera_yaw_deg, {200, 150}));
  ASSERT_TRUE(img.ok()) << img.message();
  const auto path = gazebank::testing::SourceDir() / "tests/golden" /
                    gazebank::testing::DefaultPackName() / (std::string(g.name) + ".png");
  if (const char* u = std::getenv("GAZEBANK_UPDATE_GOLDEN"); u && std::string(u) == "1") {
    ASSERT_TRUE(cv::imwrite(path.string(), *img));
    std::printf("updated %s\n", path.c_str());
    return;
  }
  const cv::Mat expected = cv::imread(path.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(expected.empty()) << path << " missing (GAZEBANK_UPDATE_GOLDEN=1 creates it)";
  ASSERT_EQ(expected.size(), img->size());
  cv::Mat diff, grey;
  cv::absdiff(*img, expected, diff);
  cv::cvtColor(diff, grey, cv::COLOR_BGR2GRAY);
  const double mean = cv::mean(diff)[0];
  const double off = cv::countNonZero(grey > 24) / static_cast<double>(grey.total());
  std::printf("%s: mean abs diff %.3f, %.4f of pixels off by > 24\n", g.name, mean, off);
  EXPECT_LE(mean, 1.0);
  EXPECT_LE(off, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Samples, GoldenTest,
                         ::testing::Values(Golden{"straight", 1, 0, 0},
                                           Golden{"up_left", 2, 25, 30},
                                           Golden{"down_right", 3, -30, -35}),
                         [](const ::testing::TestParamInfo<Golden>& p) {
                           return std::string(p.param.name);
                         });

}  // namespace
}  // namespace gazebank::synth
