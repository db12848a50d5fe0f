// SPDX-License-Identifier: MIT
#include "core/eye_sample.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

#include "core/angles.h"
#include "core/eye_crop.h"
#include "core/file_io.h"
#include "tests/test_paths.h"

namespace gazebank {
namespace {

std::filesystem::path SampleJsonPath() {
  return testing::SharedDir() / "unityeyes" / "sample_output" / "1.json";
}

// A synthetic sample that exercises every field, built in code (no shared data needed).
EyeSample MakeSample(bool with_extras) {
  EyeSample s;
  s.image_size = {400, 300};
  for (int i = 0; i < kInteriorMarginCount; ++i)
    s.interior_margin.push_back({{100.25 + i, 150.5 - i}, 88.5 + i * 0.1});
  for (int i = 0; i < kCaruncleCount; ++i) s.caruncle.push_back({{90.0 + i, 149.0}, 88.0});
  for (int i = 0; i < kIrisCount; ++i)
    s.iris.push_back(
        {{200 + 30 * std::cos(i * kPi / 16), 150 + 30 * std::sin(i * kPi / 16)}, 90.0});
  s.gaze_in_camera = glm::normalize(glm::dvec3(0.2, -0.3, -0.9));
  s.pupil_size = -0.0123456;
  s.iris_size = 0.95;
  s.iris_texture = "eyeball_green";
  s.lighting = {"studio", 1.1, 231, 0.9, {30, 248.5, 0}, 0.85};
  for (int j = 0; j < 20; ++j) s.pca_shape_coeffs.push_back((j - 10) * 1e-3);
  s.primary_skin_texture = "m03_color";
  s.camera_pitch_rad = DegToRad(-4.9);
  s.camera_yaw_rad = DegToRad(23.8);
  if (with_extras) {
    SampleExtras e;
    e.seed = 42;
    e.index = (1ull << 40) + 7;  // beyond 32 bits: must survive exactly
    e.eye_side = Eye::kRight;
    e.model_pack = "unityeyes";
    e.medial_corner_px = {120, 151};
    e.medial_canthus_px = glm::dvec2(112.5, 150);
    e.lateral_corner_px = {280, 149};
    e.eyeball_radius_mm = 12.0;
    e.pixels_per_mm = 3.75;
    e.shape_coeffs_sigma = {0.5, -1.0};
    e.details = {{"preset", "balanced"}};
    s.extras = e;
  }
  return s;
}

TEST(EyeSampleTest, ReadsTheRealUnityEyesSampleAsGazeMLWould) {
  const auto path = SampleJsonPath();
  GB_REQUIRE_SHARED_FILE(path);
  // Original files do not record the image size; SPEC.md: the sample is 800x600.
  auto sample = ReadEyeSampleFile(path, cv::Size(800, 600));
  ASSERT_TRUE(sample.ok()) << sample.message();
  const PitchYaw py = PitchYawFromVector(sample->gaze_in_camera);
  // GazeML (src/datasources/unityeyes.py) gives pitch 0.3983 rad, yaw -0.3782 rad for it.
  EXPECT_NEAR(py.pitch_rad, 0.3983, 5e-4);
  EXPECT_NEAR(py.yaw_rad, -0.3782, 5e-4);
  EXPECT_NEAR(RadToDeg(sample->camera_pitch_rad), -4.923, 1e-3);
  EXPECT_NEAR(RadToDeg(sample->camera_yaw_rad), 23.845, 1e-3);
  EXPECT_EQ(sample->iris_texture, "eyeball_brown");
  EXPECT_EQ(sample->primary_skin_texture, "f02_color");
  EXPECT_EQ(sample->pca_shape_coeffs.size(), 20u);
  EXPECT_NEAR(sample->pca_shape_coeffs[0], -0.01061361, 1e-12);
  EXPECT_NEAR(sample->iris_size, 0.9349335, 1e-9);
  EXPECT_EQ(sample->lighting.skybox_texture, "bergen_2k");
  EXPECT_NEAR(sample->lighting.light_rotation_deg.y, 248.5, 1e-9);
  // First margin landmark "(371.4855, 296.4230, 8.8595)": bottom-left origin -> OpenCV.
  EXPECT_NEAR(sample->interior_margin[0].px.x, 371.4855 - 0.5, 1e-9);
  EXPECT_NEAR(sample->interior_margin[0].px.y, 600 - 296.4230 - 0.5, 1e-9);
  EXPECT_NEAR(sample->interior_margin[0].depth_mm, 88.595, 1e-9);
  // The iris ring: element 8 is topmost in the image (smallest OpenCV y).
  double min_y = 1e9;
  int top = -1;
  for (int i = 0; i < kIrisCount; ++i)
    if (sample->iris[i].px.y < min_y) min_y = sample->iris[i].px.y, top = i;
  EXPECT_EQ(top, 8);
  // Without extras a sample is aligned by its control-mesh vertices: margin[0] and margin[8] by
  // default (the lid margin), the medial canthus caruncle[6] (vertex 33, "(346.2976, 282.7485,
  // 8.8394)") and margin[8] for canthi (issue 29).
  auto corners = AlignmentCorners(*sample, CornerConvention::kCanthi);
  ASSERT_TRUE(corners.ok());
  EXPECT_NEAR(corners->lateral.x, 489.8072 - 0.5, 1e-9);
  EXPECT_NEAR(corners->medial.x, 346.2976 - 0.5, 1e-9);
  EXPECT_NEAR(corners->medial.y, 600 - 282.7485 - 0.5, 1e-9);
  EXPECT_EQ(corners->eye, Eye::kLeft);
  auto lid_margin = AlignmentCorners(*sample);
  ASSERT_TRUE(lid_margin.ok());
  EXPECT_NEAR(lid_margin->medial.x, 371.4855 - 0.5, 1e-9);
  EXPECT_NEAR(lid_margin->lateral.x, 489.8072 - 0.5, 1e-9);
}

TEST(EyeSampleTest, RealSampleRoundTripsByteForByteInTheUnityEyesPart) {
  const auto path = SampleJsonPath();
  GB_REQUIRE_SHARED_FILE(path);
  auto text = ReadFile(path);
  ASSERT_TRUE(text.ok());
  auto sample = ParseEyeSampleJson(*text, cv::Size(800, 600));
  ASSERT_TRUE(sample.ok()) << sample.message();
  const auto original = nlohmann::json::parse(*text);
  const auto written = nlohmann::json::parse(EyeSampleToJson(*sample));
  // Same keys, same string values: an existing UnityEyes consumer cannot tell them apart.
  EXPECT_EQ(written, original);
}

TEST(EyeSampleTest, RoundTripWithExtras) {
  const EyeSample s = MakeSample(true);
  auto back = ParseEyeSampleJson(EyeSampleToJson(s));
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_EQ(back->image_size, s.image_size);
  // Landmarks are written with 4 decimals.
  for (int i = 0; i < kInteriorMarginCount; ++i) {
    EXPECT_NEAR(back->interior_margin[i].px.x, s.interior_margin[i].px.x, 5e-5);
    EXPECT_NEAR(back->interior_margin[i].px.y, s.interior_margin[i].px.y, 5e-5);
    EXPECT_NEAR(back->interior_margin[i].depth_mm, s.interior_margin[i].depth_mm, 5e-4);
  }
  EXPECT_LT(AngularDistanceRad(back->gaze_in_camera, s.gaze_in_camera), 1e-3);
  EXPECT_NEAR(back->camera_pitch_rad, s.camera_pitch_rad, 1e-5);
  EXPECT_NEAR(back->camera_yaw_rad, s.camera_yaw_rad, 1e-5);
  EXPECT_NEAR(back->pupil_size, s.pupil_size, 1e-9);
  ASSERT_TRUE(back->extras.has_value());
  EXPECT_EQ(back->extras->seed, 42u);
  EXPECT_EQ(back->extras->index, (1ull << 40) + 7);
  EXPECT_EQ(back->extras->eye_side, Eye::kRight);
  EXPECT_EQ(back->extras->details["preset"], "balanced");
  auto corners = AlignmentCorners(*back, CornerConvention::kCanthi);
  ASSERT_TRUE(corners.ok());
  ASSERT_TRUE(back->extras->medial_canthus_px.has_value());
  EXPECT_EQ(corners->medial, cv::Point2d(112.5, 150));  // the canthus, as written
  EXPECT_EQ(corners->eye, Eye::kRight);
  auto lid_margin = AlignmentCorners(*back);
  ASSERT_TRUE(lid_margin.ok());
  EXPECT_EQ(lid_margin->medial, cv::Point2d(120, 151));
  // A file written before the canthus was recorded: the control-mesh caruncle[6] stands in.
  EyeSample older = *back;
  older.extras->medial_canthus_px.reset();
  auto fallback = AlignmentCorners(older, CornerConvention::kCanthi);
  ASSERT_TRUE(fallback.ok());
  EXPECT_EQ(fallback->medial, cv::Point2d(96, 149));
  // Writing what was read gives the same text: the format is a fixed point.
  EXPECT_EQ(EyeSampleToJson(*back),
            EyeSampleToJson(ParseEyeSampleJson(EyeSampleToJson(*back)).value()));
}

TEST(EyeSampleTest, WithoutExtrasOrSizeTheErrorSaysWhatToDo) {
  auto r = ParseEyeSampleJson(EyeSampleToJson(MakeSample(false)));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("image size"), std::string::npos) << r.message();
}

// Malformed input: each error names the key to look at.
struct Corruption {
  std::string name;
  std::function<void(nlohmann::ordered_json&)> apply;
  std::string expected_key;
};

// Each corruption of a valid sample's JSON is refused with a message naming its key.
void ExpectEachRefused(const std::vector<Corruption>& cases) {
  for (const auto& c : cases) {
    auto j = nlohmann::ordered_json::parse(EyeSampleToJson(MakeSample(true)));
    c.apply(j);
    auto r = ParseEyeSampleJson(j.dump());
    ASSERT_FALSE(r.ok()) << c.name;
    EXPECT_NE(r.message().find(c.expected_key), std::string::npos) << c.name << ": " << r.message();
  }
}

TEST(EyeSampleTest, MalformedJsonNamesTheKey) {
  const std::vector<Corruption> cases = {
      {"missing look_vec", [](auto& j) { j["eye_details"].erase("look_vec"); },
       "eye_details.look_vec"},
      {"non-numeric pupil", [](auto& j) { j["eye_details"]["pupil_size"] = "abc"; },
       "eye_details.pupil_size"},
      {"NaN exposure", [](auto& j) { j["lighting_details"]["skybox_exposure"] = "NaN"; },
       "lighting_details.skybox_exposure"},
      {"inf coefficient",
       [](auto& j) { j["eye_region_details"]["pca_shape_coeffs"][3] = "Infinity"; },
       "eye_region_details.pca_shape_coeffs[3]"},
      {"short tuple", [](auto& j) { j["interior_margin_2d"][5] = "(1.0, 2.0)"; },
       "interior_margin_2d[5]"},
      {"NaN in tuple", [](auto& j) { j["iris_2d"][0] = "(nan, 2.0, 3.0)"; }, "iris_2d[0]"},
      {"too few iris points", [](auto& j) { j["iris_2d"].erase(0); }, "iris_2d"},
      {"missing head pose", [](auto& j) { j.erase("head_pose"); }, "head_pose"},
      {"bad eye side", [](auto& j) { j["gazebank"]["eye_side"] = "middle"; }, "gazebank.eye_side"},
      {"missing image size", [](auto& j) { j["gazebank"].erase("image_size"); },
       "gazebank.image_size"},
  };
  ExpectEachRefused(cases);
}

// Values that parse as numbers but no generator or physics would produce: refused with the key,
// not rendered into NaNs (look_vec of 1e308 once passed the unit check as an infinite length).
TEST(EyeSampleTest, PhysicallyImpossibleValuesAreRefused) {
  const std::vector<Corruption> cases = {
      {"huge look_vec", [](auto& j) { j["eye_details"]["look_vec"] = "(1e308, 1e308, -1e308, 0)"; },
       "eye_details.look_vec"},
      {"long look_vec", [](auto& j) { j["eye_details"]["look_vec"] = "(0.9, 0.9, 0.9, 0)"; },
       "eye_details.look_vec"},
      {"huge head pose", [](auto& j) { j["head_pose"] = "(1e30, 180, 0)"; }, "head_pose"},
      {"huge coefficient", [](auto& j) { j["eye_region_details"]["pca_shape_coeffs"][2] = "1e30"; },
       "eye_region_details.pca_shape_coeffs[2]"},
      {"huge pupil", [](auto& j) { j["eye_details"]["pupil_size"] = "1e30"; },
       "eye_details.pupil_size"},
      {"zero iris", [](auto& j) { j["eye_details"]["iris_size"] = "0"; }, "eye_details.iris_size"},
      {"negative iris", [](auto& j) { j["eye_details"]["iris_size"] = "-3"; },
       "eye_details.iris_size"},
      {"far corner", [](auto& j) { j["interior_margin_2d"][0] = "(1e300, 2.0, 3.0)"; },
       "far outside"},
      {"negative light", [](auto& j) { j["lighting_details"]["light_intensity"] = "-1"; },
       "lighting_details.light_intensity"},
      {"path as iris", [](auto& j) { j["eye_details"]["iris_texture"] = "../../../../etc/passwd"; },
       "eye_details.iris_texture"},
      {"path as skin",
       [](auto& j) { j["eye_region_details"]["primary_skin_texture"] = "/etc/passwd"; },
       "eye_region_details.primary_skin_texture"},
  };
  ExpectEachRefused(cases);
  // Nesting that would exhaust the stack is refused before parsing.
  auto deep = ParseEyeSampleJson(std::string(100000, '[') + std::string(100000, ']'));
  ASSERT_FALSE(deep.ok());
  EXPECT_NE(deep.message().find("deeper than"), std::string::npos) << deep.message();
}

TEST(EyeSampleTest, NotJsonAtAll) {
  EXPECT_FALSE(ParseEyeSampleJson("{ \"interior_margin_2d\": [", cv::Size(10, 10)).ok());
  EXPECT_FALSE(ParseEyeSampleJson("[1, 2]", cv::Size(10, 10)).ok());
  auto r = ReadEyeSampleFile("/nonexistent/1.json", cv::Size(10, 10));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("/nonexistent/1.json"), std::string::npos);
}

TEST(EyeSampleTest, SchemaNumberFormats) {
  EXPECT_EQ(FormatGeneral(1.924006e-17), "1.924006E-17");
  EXPECT_EQ(FormatGeneral(0.1020631), "0.1020631");
  EXPECT_EQ(FormatGeneral(231.0), "231");
  EXPECT_EQ(FormatFixed(-0.00001, 4), "0.0000");
  EXPECT_EQ(FormatFixed(248.46, 1), "248.5");
  auto t = ParseTuple(" (1.5, -2, +3e-2 ) ", 3);
  ASSERT_TRUE(t.ok()) << t.message();
  EXPECT_EQ((*t)[2], 0.03);
  EXPECT_FALSE(ParseTuple("1, 2, 3", 3).ok());
  EXPECT_FALSE(ParseNumber("1,5").ok());  // decimal comma: locale-independent parsing
  EXPECT_FALSE(ParseNumber("").ok());
}

}  // namespace
}  // namespace gazebank
