// SPDX-License-Identifier: MIT
// Analytic and behavioural tests of the renderer on whatever EGL gives (llvmpipe in CI).
#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "core/angles.h"
#include "core/file_io.h"
#include "synth/render_job.h"
#include "synth/renderer.h"
#include "tests/synth/shared_pack.h"
#include "tests/test_paths.h"

namespace gazebank::synth {
namespace {
namespace fs = std::filesystem;

class RenderTest : public ::testing::Test {
 protected:
  // A renderer of the test pack with small textures and panoramas (tests need no detail).
  static std::unique_ptr<Renderer> NewRenderer(Preset preset, int max_texture_size,
                                               int panorama_width) {
    auto envs = LoadEnvironments(DefaultHdrDir(), panorama_width);
    EXPECT_TRUE(envs.ok()) << envs.message();
    if (!envs.ok()) return nullptr;
    RenderOptions ro = RenderOptions::FromPreset(preset);
    ro.max_texture_size = max_texture_size;
    auto r = Renderer::Create(*pack_, std::move(*envs), ro);
    EXPECT_TRUE(r.ok()) << r.message();
    return r.ok() ? std::move(r).value() : nullptr;
  }
  static void SetUpTestSuite() {
    pack_ = testing_support::TestPack();
    if (!pack_) return;
    renderer_ = NewRenderer(Preset::kFast, 256, 64).release();
  }
  static void TearDownTestSuite() { delete renderer_; }
  void SetUp() override {
    if (!pack_) GTEST_SKIP() << "needs an eye model pack (the build generates build/packs/builtin)";
    ASSERT_NE(renderer_, nullptr) << "the renderer could not be created (see above)";
  }

  struct Shot {
    cv::Mat image;
    EyeSample sample;
  };
  static Shot Render(SceneParams s, cv::Size size = {400, 300}) {
    const EyeGeometry g = BuildSceneGeometry(*pack_, s, false);
    const EyeCamera cam = MakeCamera(s.camera_pitch_deg, s.camera_yaw_deg, size);
    auto img = renderer_->Render(s, g, cam);
    EXPECT_TRUE(img.ok()) << img.message();
    return {img.ok() ? *img : cv::Mat(), DescribeScene(*pack_, s, g, cam)};
  }
  static SceneParams Scene(uint64_t index, double pitch_deg, double yaw_deg) {
    SceneOptions o;
    o.camera_dpitch_deg = o.camera_dyaw_deg = 0;
    SceneParams s = SampleScene(o, *pack_, 5, index, renderer_->environment_names());
    s.eye_euler_x_deg = -pitch_deg;
    s.eye_euler_y_deg = yaw_deg;
    s.lighting.light_intensity = 0.8;
    return s;
  }
  static cv::Mat Mask(const std::vector<ImageLandmark>& lms, cv::Size size) {
    std::vector<cv::Point> pts;
    for (const auto& l : lms) pts.emplace_back(cvRound(l.px.x), cvRound(l.px.y));
    cv::Mat m = cv::Mat::zeros(size, CV_8U);
    cv::fillPoly(m, std::vector<std::vector<cv::Point>>{pts}, 255);
    return m;
  }

  static const EyeModelPack* pack_;
  static Renderer* renderer_;
};
const EyeModelPack* RenderTest::pack_ = nullptr;
Renderer* RenderTest::renderer_ = nullptr;

// The iris polygon written to the JSON covers the rendered iris: inside the eye opening, the
// pixels within the iris ring are darker than the sclera beside them, across the gaze range.
TEST_F(RenderTest, IrisLandmarksLieOnTheRenderedIris) {
  int index = 0;
  for (double pitch : {-25.0, 0.0, 25.0})
    for (double yaw : {-45.0, -20.0, 0.0, 20.0, 45.0}) {
      const Shot shot = Render(Scene(index++, pitch, yaw));
      cv::Mat gray;
      cv::cvtColor(shot.image, gray, cv::COLOR_BGR2GRAY);
      // The opening as rendered (our extras): the control-mesh interior_margin_2d is off the
      // drawn lid edge by a few pixels (see landmark_test.cpp) and would take in lid skin.
      std::vector<ImageLandmark> rendered_margin;
      for (const auto& p : shot.sample.extras->details.at("interior_margin_rendered_px"))
        rendered_margin.push_back({glm::dvec2(p[0].get<double>(), p[1].get<double>())});
      const cv::Mat opening = Mask(rendered_margin, gray.size());
      const cv::Mat iris = Mask(shot.sample.iris, gray.size());
      cv::Mat iris_in, iris_grown, sclera;
      cv::erode(iris, iris_in, cv::Mat(), {-1, -1}, 2);
      cv::bitwise_and(iris_in, opening, iris_in);
      cv::dilate(iris, iris_grown, cv::Mat(), {-1, -1}, 3);
      cv::bitwise_and(opening, ~iris_grown, sclera);
      cv::Mat opening_in;
      cv::erode(opening, opening_in, cv::Mat(), {-1, -1}, 2);
      cv::bitwise_and(sclera, opening_in, sclera);
      if (cv::countNonZero(iris_in) < 30 || cv::countNonZero(sclera) < 30) continue;
      // Medians: a corneal reflection of the environment can cover much of a sliver of iris.
      auto median = [&](const cv::Mat& mask) {
        std::vector<uchar> v;
        for (int y = 0; y < gray.rows; ++y)
          for (int x = 0; x < gray.cols; ++x)
            if (mask.at<uchar>(y, x)) v.push_back(gray.at<uchar>(y, x));
        std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
        return static_cast<double>(v[v.size() / 2]);
      };
      const double iris_median = median(iris_in), sclera_median = median(sclera);
      EXPECT_LT(iris_median + 15, sclera_median) << "pitch " << pitch << " yaw " << yaw;
    }
}

// The gaze written is the rendered eyeball's direction: when only the gaze changes, the dark iris
// blob moves as the projected iris landmarks say. Displacements between two gazes are compared, so
// the blob's fixed bias (dark lid shadows inside the opening) cancels.
TEST_F(RenderTest, RenderedIrisMovesWithTheWrittenGaze) {
  auto centres = [&](double pitch, double yaw) {
    const Shot shot = Render(Scene(3, pitch, yaw));
    cv::Mat gray;
    cv::cvtColor(shot.image, gray, cv::COLOR_BGR2GRAY);
    const cv::Mat opening = Mask(shot.sample.interior_margin, gray.size());
    const double thr = cv::mean(gray, opening)[0] * 0.8;
    const cv::Moments m = cv::moments((gray < thr) & opening, true);
    EXPECT_GT(m.m00, 30);
    const cv::Moments mi = cv::moments(Mask(shot.sample.iris, gray.size()) & opening, true);
    return std::pair{glm::dvec2(m.m10 / m.m00, m.m01 / m.m00),
                     glm::dvec2(mi.m10 / mi.m00, mi.m01 / mi.m00)};
  };
  for (auto [a, b] : {std::pair{std::pair{0.0, -20.0}, std::pair{0.0, 20.0}},
                      std::pair{std::pair{-10.0, 0.0}, std::pair{10.0, 0.0}},
                      std::pair{std::pair{-10.0, -15.0}, std::pair{5.0, 15.0}}}) {
    const auto [blob_a, ring_a] = centres(a.first, a.second);
    const auto [blob_b, ring_b] = centres(b.first, b.second);
    const glm::dvec2 ring_move = ring_b - ring_a, blob_move = blob_b - blob_a;
    ASSERT_GT(glm::length(ring_move), 5.0);
    EXPECT_LT(glm::length(blob_move - ring_move), 0.3 * glm::length(ring_move) + 2.0)
        << "from (" << a.first << ", " << a.second << ") to (" << b.first << ", " << b.second
        << "): blob moved (" << blob_move.x << ", " << blob_move.y << "), landmarks ("
        << ring_move.x << ", " << ring_move.y << ")";
  }
}

TEST_F(RenderTest, SameSceneSamePixels) {
  const SceneParams s = Scene(9, 5, -5);
  const Shot a = Render(s), b = Render(s);
  EXPECT_EQ(cv::norm(a.image, b.image, cv::NORM_INF), 0.0);
  EXPECT_EQ(EyeSampleToJson(a.sample), EyeSampleToJson(b.sample));
}

// Extremes give finite, non-empty images: the eye region is drawn over the background.
TEST_F(RenderTest, ExtremesRenderSomething) {
  std::vector<SceneParams> scenes;
  for (double cp : {-90.0, 90.0}) {
    SceneParams s = Scene(1, 0, 0);
    s.camera_pitch_deg = cp;  // the poles of the camera sphere
    scenes.push_back(s);
  }
  for (double sigma : {-4.0, 4.0}) {
    SceneParams s = Scene(2, 45, -45);
    for (size_t j = 0; j < s.shape_coeffs.size(); ++j)
      s.shape_coeffs[j] = sigma * pack_->shape.coeff_std[j];
    scenes.push_back(s);
  }
  for (double pupil : {-1.0, 1.0}) {
    SceneParams s = Scene(3, -45, 45);
    s.pupil = pupil;
    s.iris_scale = pupil > 0 ? 1.0 : 0.9;
    scenes.push_back(s);
  }
  for (double exposure : {0.0, 20.0}) {
    SceneParams s = Scene(4, 0, 0);
    s.lighting.exposure = exposure;
    s.lighting.light_intensity = exposure > 1 ? 5.0 : 0.0;
    scenes.push_back(s);
  }
  for (const SceneParams& s : scenes) {
    const Shot shot = Render(s);
    ASSERT_FALSE(shot.image.empty());
    cv::Mat gray;
    cv::cvtColor(shot.image, gray, cv::COLOR_BGR2GRAY);
    const int bg = cvRound(renderer_->options().background * 255);
    const int changed = cv::countNonZero(cv::abs(gray - bg) > 3);
    EXPECT_GT(changed, 400) << "camera " << s.camera_pitch_deg << " pupil " << s.pupil;
    for (const auto& l : shot.sample.iris)
      ASSERT_TRUE(std::isfinite(l.px.x) && std::isfinite(l.px.y));
  }
}

TEST_F(RenderTest, RightEyeIsTheMirrorOfTheLeft) {
  SceneParams left = Scene(6, 5, 15);
  SceneParams right = left;
  right.eye = Eye::kRight;
  const Shot l = Render(left), r = Render(right);
  cv::Mat flipped;
  cv::flip(l.image, flipped, 1);
  EXPECT_EQ(cv::norm(flipped, r.image, cv::NORM_INF), 0.0);
  EXPECT_NEAR(r.sample.gaze_in_camera.x, -l.sample.gaze_in_camera.x, 1e-12);
  EXPECT_EQ(r.sample.extras->eye_side, Eye::kRight);
  EXPECT_NEAR(r.sample.iris[0].px.x, 399 - l.sample.iris[0].px.x, 1e-9);
}

// Renderers share the process's EGL display: destroying one must leave the others working
// (it used to terminate the display under them, and their renders came back blank or stale).
TEST_F(RenderTest, ARendererOutlivesAnotherOnTheSameDisplay) {
  const SceneParams s = Scene(5, 10, -10);
  const cv::Mat before = Render(s, {200, 150}).image.clone();
  ASSERT_NE(NewRenderer(Preset::kFast, 64, 32), nullptr);  // made and destroyed
  const cv::Mat after = Render(s, {200, 150}).image;
  EXPECT_EQ(cv::norm(before, after, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(after, cv::NORM_INF), 0.0);
}

// The full preset draws a shadow map and lashes; each is skipped exactly when it cannot show: the
// shadow pass when the directional light is off, the lashes when every strip is outside the frame.
TEST_F(RenderTest, PassesThatCannotShowAreSkipped) {
  auto envs = LoadEnvironments(DefaultHdrDir(), 64);
  ASSERT_TRUE(envs.ok()) << envs.message();
  RenderOptions ro = RenderOptions::FromPreset(Preset::kFull);
  ro.max_texture_size = 256;
  ro.shadow_map_size = 256;
  ASSERT_GT(ro.shadow_map_size, 0);
  ASSERT_TRUE(ro.lashes);
  auto full = Renderer::Create(*pack_, std::move(*envs), ro);
  ASSERT_TRUE(full.ok()) << full.message();
  Renderer& r = **full;
  SceneParams s = Scene(7, 0, 0);
  const EyeGeometry g = BuildSceneGeometry(*pack_, s, /*lashes=*/true);
  ASSERT_FALSE(g.lashes.empty());
  const EyeCamera whole = MakeCamera(0, 0, {200, 150});

  s.lighting.light_intensity = 1.0;
  ASSERT_TRUE(r.Render(s, g, whole).ok());
  EXPECT_EQ(r.stats().shadow_passes, 1);
  EXPECT_EQ(r.stats().shadow_skipped, 0);
  EXPECT_EQ(r.stats().lash_draws, 1);
  EXPECT_EQ(r.stats().lash_skipped, 0);

  s.lighting.light_intensity = 0.0;  // the light is off: nothing to cast a shadow
  ASSERT_TRUE(r.Render(s, g, whole).ok());
  EXPECT_EQ(r.stats().shadow_passes, 1);
  EXPECT_EQ(r.stats().shadow_skipped, 1);
  EXPECT_EQ(r.stats().lash_draws, 2);

  // A frame on the pupil between the lids, centred on the eyeball and shorter than the gap
  // between the upper and lower lash strips: every strip is outside it, though the eyeball is in.
  double gap_m = 1e9;  // the nearest strip edge to the eyeball's centre line
  for (const LashStrip& strip : g.lashes) {
    double lo = 1e9, hi = -1e9;
    for (const glm::dvec3& p : strip.points) lo = std::min(lo, p.y), hi = std::max(hi, p.y);
    ASSERT_TRUE(lo > 0 || hi < 0) << "a lash strip crosses the eye's centre line";
    gap_m = std::min(gap_m, lo > 0 ? lo : -hi);
  }
  s.lighting.light_intensity = 1.0;
  const EyeCamera aside = MakeCamera(0, 0, {200, 150}, /*ortho_half_height_cm=*/50.0 * gap_m);
  ASSERT_TRUE(r.Render(s, g, aside).ok());
  EXPECT_EQ(r.stats().shadow_passes, 2);
  EXPECT_EQ(r.stats().lash_draws, 2);
  EXPECT_EQ(r.stats().lash_skipped, 1);
  EXPECT_EQ(r.stats().lash_strips_culled, static_cast<int>(g.lashes.size()));
}

// The pupil radius written to the JSON is the pupil the image shows: head-on and zoomed in, the
// dark disc's edge (steepest rise in brightness along rays from the eyeball centre, median of 64)
// lies at pupil_radius_mm within 15%, for a contracted and a dilated pupil.
TEST_F(RenderTest, WrittenPupilRadiusMatchesTheRenderedPupil) {
  for (double rho : {-0.3, 0.0, 0.4}) {
    SceneParams s = Scene(11, 0, 0);
    s.pupil = rho;
    s.iris = 1;  // brown: a dark pupil on a mid-dark iris
    s.lighting.light_intensity = 0.3;
    const EyeGeometry g = BuildSceneGeometry(*pack_, s, false);
    const EyeCamera cam = MakeCamera(0, 0, {400, 300}, 1.0);  // 15 px per mm
    auto img = renderer_->Render(s, g, cam);
    ASSERT_TRUE(img.ok());
    const EyeSample sample = DescribeScene(*pack_, s, g, cam);
    const double expected_px = sample.extras->pupil_radius_mm * sample.extras->pixels_per_mm;
    const double iris_px = sample.extras->iris_radius_mm * sample.extras->pixels_per_mm;
    cv::Mat grey;
    cv::cvtColor(*img, grey, cv::COLOR_BGR2GRAY);
    cv::GaussianBlur(grey, grey, {5, 5}, 1.0);
    const glm::dvec2 c = sample.extras->eyeball_center_px;
    std::vector<double> radii;
    for (int k = 0; k < 64; ++k) {
      const double a = 2 * M_PI * k / 64;
      auto at = [&](double r) {
        return static_cast<double>(
            grey.at<uint8_t>(static_cast<int>(std::lround(c.y + r * std::sin(a))),
                             static_cast<int>(std::lround(c.x + r * std::cos(a)))));
      };
      double best = 0, best_r = 0;
      for (double r = 0.2 * iris_px; r < 0.9 * iris_px; r += 0.5)
        if (double rise = at(r + 2) - at(r - 2); rise > best) best = rise, best_r = r;
      radii.push_back(best_r);
    }
    std::nth_element(radii.begin(), radii.begin() + 32, radii.end());
    std::printf("rho %.1f: pupil %.1f px rendered, %.1f px written\n", rho, radii[32], expected_px);
    EXPECT_NEAR(radii[32], expected_px, 0.15 * expected_px) << "rho " << rho;
  }
}

// Lash strips outside a crop window are culled, and culling them changes no pixel: the window
// on a corner of the image far from the lids comes out the same as with lashes off.
TEST_F(RenderTest, LashesOutsideTheFrameAreNotDrawn) {
  auto envs = LoadEnvironments(DefaultHdrDir(), 32);
  ASSERT_TRUE(envs.ok());
  RenderOptions with = RenderOptions::FromPreset(Preset::kBalanced), without = with;
  with.max_texture_size = without.max_texture_size = 256;
  without.lashes = false;
  auto a = Renderer::Create(*pack_, *envs, with), b = Renderer::Create(*pack_, *envs, without);
  ASSERT_TRUE(a.ok() && b.ok());
  const SceneParams s = Scene(3, 0, 0);
  const EyeGeometry g = BuildSceneGeometry(*pack_, s, true);
  ASSERT_FALSE(g.lashes.empty());
  EyeCamera cam = MakeCamera(s.camera_pitch_deg, s.camera_yaw_deg, {400, 300});
  // Image pixels (0..60, 250..290) onto a 60x40 window: the lower-left corner, skin only.
  cam.window_from_image = cv::Matx23d(1, 0, 0, 0, 1, -250);
  cam.window_size = {60, 40};
  auto ia = (*a)->Render(s, g, cam), ib = (*b)->Render(s, g, cam);
  ASSERT_TRUE(ia.ok() && ib.ok());
  EXPECT_EQ((*a)->stats().lash_strips_culled, static_cast<int>(g.lashes.size()));
  EXPECT_EQ((*a)->stats().lash_draws, 0);
  EXPECT_EQ(cv::norm(*ia, *ib, cv::NORM_INF), 0.0);
  // The full frame draws them.
  cam.window_from_image.reset();
  ASSERT_TRUE((*a)->Render(s, g, cam).ok());
  EXPECT_EQ((*a)->stats().lash_draws, 1);
}

// ---- the render job: shards, resume, bad input ------------------------------------------------

class RenderJobTest : public RenderTest {
 protected:
  void SetUp() override {
    RenderTest::SetUp();
    dir_ = fs::temp_directory_path() /
           ("gazebank_job_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  RenderJobOptions Job(const fs::path& out) {
    RenderJobOptions o;
    o.out_dir = out;
    o.indices.count = 4;
    o.size = {160, 120};
    o.preset = Preset::kFast;
    o.assets_dir = pack_->root.string();
    o.progress = false;
    o.format = "png";
    return o;
  }
  fs::path dir_;
};

TEST_F(RenderJobTest, TwoShardsEqualOneRunAndResumeRedoesOnlyWhatIsMissing) {
  RenderJobOptions one = Job(dir_ / "one");
  ASSERT_TRUE(RunRenderJob(one).ok());
  for (int k = 0; k < 2; ++k) {
    RenderJobOptions sh = Job(dir_ / "sharded");
    sh.indices.shard_index = k;
    sh.indices.shard_count = 2;
    auto r = RunRenderJob(sh);
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_EQ(r->rendered, 2u);
  }
  for (int i = 1; i <= 4; ++i) {
    EXPECT_EQ(ReadFile(dir_ / "one" / fmt::format("{}.json", i)).value(),
              ReadFile(dir_ / "sharded" / fmt::format("{}.json", i)).value());
    EXPECT_EQ(ReadFile(dir_ / "one" / fmt::format("{}.png", i)).value(),
              ReadFile(dir_ / "sharded" / fmt::format("{}.png", i)).value());
  }
  // A sample whose JSON is missing (a crash between image and JSON) is redone; the rest skipped.
  fs::remove(dir_ / "one" / "3.json");
  auto again = RunRenderJob(one);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->rendered, 1u);
  EXPECT_EQ(again->skipped, 3u);
  EXPECT_EQ(ReadFile(dir_ / "one" / "3.json").value(),
            ReadFile(dir_ / "sharded" / "3.json").value());
  auto ds = ReadFile(dir_ / "one" / "dataset.json");
  ASSERT_TRUE(ds.ok());
  EXPECT_NE(ds->find("\"renderer\""), std::string::npos);
}

TEST_F(RenderJobTest, BadInputIsRefusedWithAMessage) {
  fs::create_directories(dir_);
  ASSERT_TRUE(WriteFileAtomic(dir_ / "file", "x").ok());
  RenderJobOptions o = Job(dir_ / "file");
  auto r = RunRenderJob(o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("not a directory"), std::string::npos) << r.message();

  o = Job(dir_ / "out");
  o.scene.gaze_dpitch_deg = 200;
  r = RunRenderJob(o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("gaze pitch"), std::string::npos) << r.message();

  o = Job(dir_ / "out");
  o.size = {0, 300};
  EXPECT_FALSE(RunRenderJob(o).ok());
  o = Job(dir_ / "out");
  o.hdr_dir = dir_ / "no-hdrs-here";
  r = RunRenderJob(o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("no-hdrs-here"), std::string::npos) << r.message();
  o = Job(dir_ / "out");
  o.assets_dir = (dir_ / "no-assets").string();
  r = RunRenderJob(o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("no-assets"), std::string::npos) << r.message();

  EXPECT_FALSE(ParseImageSize("0x3").ok());
  EXPECT_FALSE(ParseImageSize("400").ok());
  ASSERT_TRUE(ParseImageSize("400x300").ok());
  EXPECT_EQ(*ParseImageSize("400x300"), cv::Size(400, 300));
  IndexSet set;
  EXPECT_FALSE(ParseShard("2/2", &set).ok());
  ASSERT_TRUE(ParseShard("1/3", &set).ok());
  EXPECT_EQ(set.shard_index, 1);
  EXPECT_EQ(set.shard_count, 3);
  EXPECT_FALSE(ParseRange4("0,0,30").ok());
  auto range = ParseRange4("1,-2,30,40.5");
  ASSERT_TRUE(range.ok());
  EXPECT_EQ(*range, (std::array<double, 4>{1, -2, 30, 40.5}));
}

TEST_F(RenderJobTest, UnreadableHdrIsNamed) {
  fs::create_directories(dir_ / "hdr");
  ASSERT_TRUE(WriteFileAtomic(dir_ / "hdr" / "broken.exr", "not an exr").ok());
  RenderJobOptions o = Job(dir_ / "out");
  o.hdr_dir = dir_ / "hdr";
  auto r = RunRenderJob(o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("broken.exr"), std::string::npos) << r.message();
}

}  // namespace
}  // namespace gazebank::synth
