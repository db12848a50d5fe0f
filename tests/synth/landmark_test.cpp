// SPDX-License-Identifier: MIT
// Analytic test of the 2-D landmarks against the rendered image: in a label render (skin red,
// eyeball green), the rendered interior-margin landmarks in our extras lie on the boundary
// between lid and eyeball (median 1 px), and the eye corners where the visible eyeball ends (2 px),
// at 400x300, across gaze pitch -20..25 and yaw +-45 deg and four head poses. The
// UnityEyes-compatible interior_margin_2d (control-mesh vertices, as the original) is off that
// edge by up to several pixels; that is measured and printed, not asserted.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <fmt/format.h>

#include <glm/geometric.hpp>

#include "core/eye_crop.h"
#include "synth/renderer.h"
#include "synth/scene.h"
#include "tests/synth/shared_pack.h"

namespace gazebank::synth {
namespace {

// Distance (px) from each pixel to the nearest pixel of `mask`.
cv::Mat DistanceTo(const cv::Mat& mask) {
  cv::Mat inv = mask == 0, d;
  cv::distanceTransform(inv, d, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  return d;
}

// The label image is rendered at kSuper times 400x300, so slivers of eyeball thinner than a
// 400x300 pixel (near a corner of a half-closed eye) still show; distances are reported in
// 400x300 pixels.
constexpr int kSuper = 4;
// Looking down, the upper lid rolls over the eyeball and, seen from level or above, its own
// thickness (about 1.2 mm, 4.5 px at 400x300) hides the margin: the visible edge is the lid's
// outer silhouette; at +-45 deg of yaw the eyeball's bulge does the same to a few margin points.
// Every margin landmark must be within this; the median of a view's 16 within 1 px.
constexpr float kLidThickness = 5.0f;
float At(const cv::Mat& d, const glm::dvec2& p) {
  const double sx = kSuper * (p.x + 0.5) - 0.5, sy = kSuper * (p.y + 0.5) - 0.5;
  const int x = std::clamp(static_cast<int>(std::lround(sx)), 0, d.cols - 1);
  const int y = std::clamp(static_cast<int>(std::lround(sy)), 0, d.rows - 1);
  return d.at<float>(y, x) / kSuper;
}

TEST(Landmarks, MarginAndCornersLieOnTheRenderedLidEdge) {
  GB_REQUIRE_TEST_PACK();
  const EyeModelPack& pack = *testing_support::TestPack();
  RenderOptions ro = RenderOptions::FromPreset(Preset::kFast);
  ro.segmentation = true;
  ro.msaa_samples = 1;
  auto envs = LoadEnvironments(DefaultHdrDir(), 32);
  ASSERT_TRUE(envs.ok()) << envs.message();
  auto r = Renderer::Create(pack, std::move(*envs), ro);
  ASSERT_TRUE(r.ok()) << r.message();
  float worst_margin = 0, worst_corner = 0, worst_control = 0, worst_median = 0;
  int cases = 0;
  for (double cam_pitch : {0.0, 15.0})
    for (double cam_yaw : {0.0, -30.0})
      for (double pitch : {-20.0, 0.0, 25.0})
        for (double yaw : {-45.0, 0.0, 45.0}) {
          SceneParams s =
              SampleScene({}, pack, 3, static_cast<uint64_t>(++cases), (*r)->environment_names());
          s.camera_pitch_deg = cam_pitch;
          s.camera_yaw_deg = cam_yaw;
          s.eye_euler_x_deg = -pitch;
          s.eye_euler_y_deg = yaw;
          const EyeGeometry g = BuildSceneGeometry(pack, s, false);
          const EyeCamera cam = MakeCamera(cam_pitch, cam_yaw, {400, 300});
          auto img =
              (*r)->Render(s, g, MakeCamera(cam_pitch, cam_yaw, {400 * kSuper, 300 * kSuper}));
          ASSERT_TRUE(img.ok()) << img.message();
          const EyeSample sample = DescribeScene(pack, s, g, cam);
          std::vector<cv::Mat> ch;
          cv::split(*img, ch);  // B, G, R
          const cv::Mat eye = (ch[1] > 200) & (ch[2] < 60);
          const cv::Mat skin = (ch[2] > 200) & (ch[1] < 60);
          ASSERT_GT(cv::countNonZero(eye), 50) << "no eyeball visible";
          const cv::Mat to_eye = DistanceTo(eye), to_skin = DistanceTo(skin);
          const std::string where =
              fmt::format("camera ({}, {}) gaze ({}, {})", cam_pitch, cam_yaw, pitch, yaw);
          // The rendered margin in our extras: on the edge, both lid and eyeball within 1.5 px.
          const auto& rendered = sample.extras->details.at("interior_margin_rendered_px");
          ASSERT_EQ(rendered.size(), 16u);
          std::vector<float> margin;
          for (size_t i = 0; i < rendered.size(); ++i) {
            const glm::dvec2 p(rendered[i][0].get<double>(), rendered[i][1].get<double>());
            const float d = std::max(At(to_eye, p), At(to_skin, p));
            worst_margin = std::max(worst_margin, d);
            margin.push_back(d);
            EXPECT_LE(d, kLidThickness) << where << " margin " << i;
          }
          // Most of the margin is on the edge; a few points may hide behind the lid's thickness.
          std::nth_element(margin.begin(), margin.begin() + 8, margin.end());
          // (Looking down, the upper half of the margin can be hidden: no median bound there.)
          if (pitch >= 0) {
            worst_median = std::max(worst_median, margin[8]);
            EXPECT_LE(margin[8], 1.0f) << where << ": median margin landmark off the edge";
          }
          // The corners the JSON's extras give (what alignment uses) within 2 px of the eyeball.
          for (const glm::dvec2& p :
               {sample.extras->medial_corner_px, sample.extras->lateral_corner_px}) {
            const float d = At(to_eye, p);
            worst_corner = std::max(worst_corner, d);
            EXPECT_LE(d, pitch < 0 ? kLidThickness : 2.0f) << where << " corner";
          }
          // The UnityEyes-compatible interior_margin_2d (control-mesh vertices) is off the
          // rendered edge, as in the original (SPEC.md section 11); recorded, not asserted.
          for (const auto& lm : sample.interior_margin)
            worst_control =
                std::max(worst_control, std::max(At(to_eye, lm.px), At(to_skin, lm.px)));
        }
  std::printf(
      "%s pack, %d views: worst rendered-margin landmark %.2f px from the lid edge (worst view "
      "median %.2f px), worst corner %.2f px from the visible eyeball; control-mesh "
      "interior_margin_2d up to %.2f px\n",
      pack.name.c_str(), cases, worst_margin, worst_median, worst_corner, worst_control);
}

// Issue 29: the medial corner of `--corners canthi` banks is the medial canthus as iBUG (and so
// dlib) defines it: where the upper and lower lid margins meet, medial of the caruncle. In the mesh
// that is the lid-margin ring's column 0; on the rendered (subdivided) surface, across gaze and
// head poses: it is the most medial point of the whole ring and of the caruncle, the ring's upper
// half (columns 1-9) and lower half (11-19) meet there, one from above and one from below, and it
// lies medial of the lid margin's own medial end (interior_margin[0], the earlier convention).
TEST(Landmarks, TheMedialCanthusIsWhereTheLidsMeetMedialOfTheCaruncle) {
  GB_REQUIRE_TEST_PACK();
  const EyeModelPack& pack = *testing_support::TestPack();
  const EyeTopology& topo = pack.topology;
  const Subdivision& sub = pack.eye_region_subdivision;
  int cases = 0;
  double least_margin_gap_px = 1e9;
  for (double cam_pitch : {-10.0, 15.0})
    for (double cam_yaw : {0.0, -30.0, 25.0})
      for (double pitch : {-25.0, 0.0, 25.0})
        for (double yaw : {-30.0, 0.0, 30.0}) {
          SceneParams s = SampleScene({}, pack, 5, static_cast<uint64_t>(++cases), {"sky"});
          s.camera_pitch_deg = cam_pitch;
          s.camera_yaw_deg = cam_yaw;
          s.eye_euler_x_deg = -pitch;
          s.eye_euler_y_deg = yaw;
          const EyeGeometry g = BuildSceneGeometry(pack, s, false);
          const EyeCamera cam = MakeCamera(cam_pitch, cam_yaw, {400, 300});
          auto px = [&](int v) { return cam.Project(sub.PositionOf(g.region, v)).px; };
          const std::string where =
              fmt::format("camera ({}, {}) gaze ({}, {})", cam_pitch, cam_yaw, pitch, yaw);
          const glm::dvec2 canthus = px(topo.loops[0][0]);
          const glm::dvec2 lateral = px(topo.interior_margin[kLateralCornerMarginIndex]);
          const glm::dvec2 medial_dir = glm::normalize(canthus - lateral);
          // Perpendicular to the eye's axis, towards the top of the image (its y runs down).
          glm::dvec2 up(-medial_dir.y, medial_dir.x);
          if (up.y > 0) up = -up;
          auto medial_of = [&](const glm::dvec2& p) { return glm::dot(p - canthus, medial_dir); };
          for (int v : topo.caruncle)
            EXPECT_LE(medial_of(px(v)), 1e-9) << where << ": caruncle vertex " << v;
          for (int j = 1; j < 20; ++j)
            EXPECT_LT(medial_of(px(topo.loops[0][j])), 0) << where << ": margin column " << j;
          // The upper half's first column lies above the lower half's last: the two lids close in
          // on the canthus from either side.
          EXPECT_GT(glm::dot(px(topo.loops[0][1]) - px(topo.loops[0][19]), up), 0)
              << where << ": the lids do not meet from above and below";
          const double gap = medial_of(canthus) - medial_of(px(topo.interior_margin[0]));
          least_margin_gap_px = std::min(least_margin_gap_px, gap);
          EXPECT_GT(gap, 0) << where << ": the lid margin's end is not lateral of the canthus";
          // What the sample JSON records and what banks align by.
          const EyeSample sample = DescribeScene(pack, s, g, cam);
          ASSERT_TRUE(sample.extras && sample.extras->medial_canthus_px);
          EXPECT_NEAR(glm::length(*sample.extras->medial_canthus_px - canthus), 0, 1e-9) << where;
          auto corners = AlignmentCorners(sample, CornerConvention::kCanthi);
          ASSERT_TRUE(corners.ok()) << corners.message();
          EXPECT_NEAR(corners->medial.x, canthus.x, 1e-9);
          auto old = AlignmentCorners(sample);  // the default: the lid margin
          ASSERT_TRUE(old.ok());
          EXPECT_NEAR(old->medial.x, sample.extras->medial_corner_px.x, 1e-9);
        }
  fmt::print("the canthus lies at least {:.2f} px (400x300) medial of the lid margin's end\n",
             least_margin_gap_px);
}

}  // namespace
}  // namespace gazebank::synth
