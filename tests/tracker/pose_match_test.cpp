// SPDX-License-Identifier: MIT
#include "tracker/gaze/pose_match.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/angles.h"
#include "tracker/gaze/neighbor_preferences.h"

namespace gazebank::tracker {
namespace {

namespace fs = std::filesystem;

// A frontal face 600 mm away, 100 mm above the lens: each eye sees the camera 3 deg to its nasal
// side and 9.4 deg below; in the stored (left-eye) frame the two eyes read the same.
TEST(PoseMatch, EyeCameraPoseOfAFrontalFace) {
  HeadPose pose;  // identity rotation: looking into the camera
  pose.translation_mm = {0, -100, 600};
  const auto centres = EyeballCentresInCamera(pose);
  const glm::dvec2 right = EyeCameraPose(pose, centres[0], Eye::kRight),
                   left = EyeCameraPose(pose, centres[1], Eye::kLeft);
  const double nasal = RadToDeg(std::atan2(31.5, 607.0));  // eyeball centres 7 mm behind
  EXPECT_NEAR(RadToDeg(right.y), nasal, 0.05);
  EXPECT_NEAR(RadToDeg(left.y), nasal, 0.05);
  // The eyeball centres sit 1 mm above the corners: 101 mm above the lens.
  const double below =
      -RadToDeg(std::asin(101.0 / std::sqrt(31.5 * 31.5 + 101.0 * 101.0 + 607.0 * 607.0)));
  EXPECT_NEAR(RadToDeg(right.x), below, 0.05);
  EXPECT_NEAR(RadToDeg(left.x), below, 0.05);
}

// A head turned 20 deg brings the camera to one eye's nasal side and the other's temporal side:
// the two eyes' yaws move 20 deg in opposite directions (so an error in head yaw pulls their
// matches apart), their pitch stays.
TEST(PoseMatch, HeadYawMovesTheEyesOppositeWays) {
  HeadPose level, turned;
  level.translation_mm = turned.translation_mm = {0, 0, 600};
  turned.rotation = RotationFromEulerXYZ(0, DegToRad(20), 0);
  const auto lc = EyeballCentresInCamera(level), tc = EyeballCentresInCamera(turned);
  double moved[2];
  for (int e = 0; e < 2; ++e) {
    const Eye eye = e == 0 ? Eye::kRight : Eye::kLeft;
    const glm::dvec2 a = EyeCameraPose(level, lc[e], eye), b = EyeCameraPose(turned, tc[e], eye);
    moved[e] = RadToDeg(b.y - a.y);
    EXPECT_NEAR(std::abs(moved[e]), 20, 0.6) << e;
    EXPECT_NEAR(RadToDeg(b.x - a.x), 0, 0.2) << e;
  }
  EXPECT_LT(moved[0] * moved[1], 0);  // one eye's nasal side, the other's temporal side
}

// Rows keep their order of distance; compatible ones come first, the others fill up to k; a
// right eye's row is compared in its stored (mirrored) frame.
TEST(PoseMatch, CompatibleRowsFirstThenTheRest) {
  const fs::path path = fs::path(::testing::TempDir()) / "pose_match.bank";
  const CropGeometry crop = CropGeometry::Paper();
  auto w = BankWriter::Create(path, crop);
  ASSERT_TRUE(w.ok()) << w.message();
  const std::vector<uint8_t> row(DescriptorStride(crop), 0);
  // (pitch, yaw) in degrees, and the eye.
  const struct {
    double pitch, yaw;
    uint8_t eye;
  } rows[] = {{0, 30, 0}, {2, -4, 0}, {-3, 4, 1}, {20, 2, 0}, {1, 2, 1}};
  for (size_t i = 0; i < std::size(rows); ++i) {
    BankRecord r{};
    r.head_pitch_rad = static_cast<float>(DegToRad(rows[i].pitch));
    r.head_yaw_rad = static_cast<float>(DegToRad(rows[i].yaw));
    r.eye = rows[i].eye;
    r.index = i;
    ASSERT_TRUE((*w)->Add(row, r).ok());
  }
  ASSERT_TRUE((*w)->Finish({}).ok());
  auto bank = Bank::Open(path);
  ASSERT_TRUE(bank.ok()) << bank.message();
  EXPECT_NEAR(RadToDeg(RowCameraPose((*bank)->record(2)).y), -4, 1e-4);  // a right eye, mirrored
  std::vector<Neighbor> nb;
  for (uint64_t i = 0; i < std::size(rows); ++i) nb.push_back({.row = i});
  PoseMatchOptions o;
  o.window_deg = 5;
  const glm::dvec2 pose(0, DegToRad(-2));
  auto rows_of = [](const std::vector<Neighbor>& v) {
    std::vector<uint64_t> r;
    for (const auto& n : v) r.push_back(n.row);
    return r;
  };
  // Within 5 deg of (0, -2) on both axes: rows 1 (2, -4), 2 (-3, -4 stored), 4 (1, -2 stored).
  EXPECT_EQ(rows_of(KeepPreferred(**bank, nb, 3, pose, o, 0, {})),
            (std::vector<uint64_t>{1, 2, 4}));
  EXPECT_EQ(rows_of(KeepPreferred(**bank, nb, 4, pose, o, 0, {})),
            (std::vector<uint64_t>{1, 2, 4, 0}));
  o.yaw_only = true;  // row 3 (pitch 20, yaw 2: 4 deg off in yaw) now counts too
  EXPECT_EQ(rows_of(KeepPreferred(**bank, nb, 5, pose, o, 0, {})),
            (std::vector<uint64_t>{1, 2, 3, 4, 0}));
  o.yaw_only = false;
  o.pitch_only = true;  // all but row 3 (pitch 20) are within 5 deg of pitch 0
  EXPECT_EQ(rows_of(KeepPreferred(**bank, nb, 5, pose, o, 0, {})),
            (std::vector<uint64_t>{0, 1, 2, 4, 3}));
  EXPECT_EQ(KeepPreferred(**bank, {}, 5, pose, o, 0, {}).size(), 0u);
  o.yaw_only = true;
  EXPECT_FALSE(o.Check().ok());  // not both
  EXPECT_FALSE(PoseMatchOptions{.window_deg = -1}.Check().ok());
  EXPECT_FALSE((PoseMatchOptions{.window_deg = 5, .candidates = 0}.Check().ok()));
}

}  // namespace
}  // namespace gazebank::tracker
