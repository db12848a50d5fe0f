// SPDX-License-Identifier: MIT
#include "tracker/screen/calibration.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/angles.h"
#include "tracker/face/head_pose.h"
#include "tracker/outputs/calibration_session.h"

namespace gazebank::tracker {
namespace {
namespace fs = std::filesystem;

// A simulated subject in front of the default screen: its head at a fixed pose, each eye with
// its own distortion of the true (yaw, pitch) (a gain, a cross term that tilts the map, an
// offset), Gaussian noise per sample, and optionally blinks (unmeasured frames) and outliers
// (glances 15-25 deg away).
struct Subject {
  ScreenGeometry screen;
  HeadPose pose;
  std::array<EyeCorrection, 2> distortion;  // true -> measured, as the correction's form
  double noise_deg = 0.7;
  double blink_share = 0, outlier_share = 0;
  int samples_per_target = 30;
  uint32_t seed = 1;

  Subject() {
    pose.translation_mm = {10, 80, 550};
    pose.rotation = RotationFromEulerXYZ(-0.15, 0.2, 0.03);
    distortion[0].a = {{{1.15, 0.10, -9.0}, {0.05, 0.90, 3.0}}};
    distortion[1].a = {{{1.10, 0.08, -11.0}, {-0.04, 0.85, 4.5}}};
  }

  std::vector<CalibrationSample> Look(const std::vector<CalibrationTarget>& targets) const {
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0, noise_deg);
    std::uniform_real_distribution<double> u(0, 1);
    const auto centres = EyeballCentresInCamera(pose);
    std::vector<CalibrationSample> out;
    double t = 0;
    for (int ti = 0; ti < static_cast<int>(targets.size()); ++ti) {
      const glm::dvec3 target = screen.top_centre_mm +
                                (targets[ti].mm.x - screen.width_mm / 2) * screen.u() +
                                targets[ti].mm.y * screen.v();
      for (int k = 0; k < samples_per_target; ++k) {
        CalibrationSample s;
        s.target = ti;
        s.timestamp_s = t += 1.0 / 30;
        s.has_pose = true;
        s.eye_centre_mm = centres;
        const bool blink = u(rng) < blink_share, outlier = u(rng) < outlier_share;
        const double away = 15 + 10 * u(rng);
        for (int e = 0; e < 2; ++e) {
          const glm::dvec3 truth = glm::normalize(target - centres[e]);
          const PitchYaw py = PitchYawFromVector(distortion[e].Apply(truth));
          double yaw = RadToDeg(py.yaw_rad) + noise(rng),
                 pitch = RadToDeg(py.pitch_rad) + noise(rng);
          if (outlier) yaw += away;
          s.gaze[e] = VectorFromPitchYaw({DegToRad(pitch), DegToRad(yaw)});
          s.measured[e] = !blink;
          s.confidence[e] = blink ? 0.0f : 0.9f;
        }
        out.push_back(s);
      }
    }
    return out;
  }
};

// The mean angle that noise alone leaves: |n| for n ~ N(0, sigma^2 I2) has mean sigma sqrt(pi/2)
// per sample. Averaged over the two eyes' gaze, the combined figure's floor is 1/sqrt(2) of that.
double NoiseFloorDeg(double sigma) { return sigma * std::sqrt(kPi / 2); }

TEST(Calibration, DefaultTargetsAreNineFitAndFourValidationPointsInASeededOrder) {
  ScreenGeometry s;
  const auto a = DefaultCalibrationTargets(s, 1), b = DefaultCalibrationTargets(s, 1),
             c = DefaultCalibrationTargets(s, 2);
  ASSERT_EQ(a.size(), 13u);
  int val = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].mm, b[i].mm);
    EXPECT_GE(a[i].mm.x, 0);
    EXPECT_LE(a[i].mm.x, s.width_mm);
    val += a[i].validation;
    EXPECT_EQ(a[i].validation, i >= 9);  // fit targets first
  }
  EXPECT_EQ(val, 4);
  bool differs = false;
  for (size_t i = 0; i < a.size(); ++i) differs |= a[i].mm != c[i].mm;
  EXPECT_TRUE(differs);
}

TEST(Calibration, ASimulatedSubjectsDistortionIsRemovedDownToTheNoiseFloor) {
  Subject subject;
  const auto targets = DefaultCalibrationTargets(subject.screen, 7);
  auto r = FitCalibration(subject.screen, targets, subject.Look(targets));
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->model, CalibrationModel::kAffine);  // the distortion has gain and a cross term
  const double floor = NoiseFloorDeg(subject.noise_deg);
  for (int e = 0; e < 2; ++e) {
    EXPECT_GT(r->before.eyes[e].accuracy_deg, 8.0);  // the subject's bias is large
    // Within 0.3 deg of what noise alone gives (the fit's own error on 9 targets' means).
    EXPECT_LT(r->after.eyes[e].accuracy_deg, floor + 0.3) << "eye " << e;
    EXPECT_GT(r->after.eyes[e].accuracy_deg, 0.5 * floor);  // not better than the noise allows
    // The same bound on the screen: the angle at the eye's distance (under 620 mm here), in px.
    const double px_per_mm = subject.screen.width_px / subject.screen.width_mm;
    EXPECT_LT(r->after.eyes[e].accuracy_px, std::tan(DegToRad(floor + 0.3)) * 620 * px_per_mm);
  }
  EXPECT_LT(r->after.eyes[2].accuracy_deg, floor / std::sqrt(2.0) + 0.3);
  // Precision is the noise between successive samples: sqrt(2) sigma per axis, so the RMS of the
  // step angle is 2 sigma, whatever the correction (which barely scales it).
  EXPECT_NEAR(r->after.eyes[0].precision_deg, 2 * subject.noise_deg, 0.35);
  std::printf(
      "simulated subject: accuracy before %.2f / %.2f / %.2f deg, after %.2f / %.2f / "
      "%.2f deg (%.1f px combined), precision %.2f deg; noise floor per eye %.2f deg\n",
      r->before.eyes[0].accuracy_deg, r->before.eyes[1].accuracy_deg,
      r->before.eyes[2].accuracy_deg, r->after.eyes[0].accuracy_deg, r->after.eyes[1].accuracy_deg,
      r->after.eyes[2].accuracy_deg, r->after.eyes[2].accuracy_px, r->after.eyes[2].precision_deg,
      floor);
}

TEST(Calibration, BlinksAndOutliersAreRejectedAndDoNotMoveTheFit) {
  Subject clean;
  Subject dirty = clean;
  dirty.blink_share = 0.15;
  dirty.outlier_share = 0.08;
  const auto targets = DefaultCalibrationTargets(clean.screen, 3);
  auto a = FitCalibration(clean.screen, targets, clean.Look(targets));
  auto b = FitCalibration(dirty.screen, targets, dirty.Look(targets));
  ASSERT_TRUE(a.ok() && b.ok()) << a.message() << b.message();
  EXPECT_GT(b->rejected_unmeasured, 0);
  EXPECT_GT(b->rejected_outlier, 0);
  EXPECT_EQ(a->rejected_outlier, 0);  // 5 deg is 7 sigma of the clean noise
  EXPECT_LT(std::abs(a->after.eyes[2].accuracy_deg - b->after.eyes[2].accuracy_deg), 0.25);
  for (int e = 0; e < 2; ++e)
    for (int r = 0; r < 2; ++r) EXPECT_NEAR(a->eyes[e].a[r][2], b->eyes[e].a[r][2], 1.0);
}

TEST(Calibration, AnOffsetOnlySubjectGetsAnOffsetOrAnAffineNearTheIdentity) {
  Subject s;
  s.distortion[0].a = {{{1, 0, -8}, {0, 1, 2}}};
  s.distortion[1].a = {{{1, 0, -6}, {0, 1, 3}}};
  const auto targets = DefaultCalibrationTargets(s.screen, 5);
  auto r = FitCalibration(s.screen, targets, s.Look(targets));
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_NE(r->model, CalibrationModel::kNone);
  EXPECT_NEAR(r->eyes[0].a[0][0], 1.0, 0.1);
  EXPECT_LT(r->after.eyes[2].accuracy_deg, NoiseFloorDeg(s.noise_deg) / std::sqrt(2.0) + 0.3);
}

TEST(Calibration, DegenerateSessionsAreRefusedWithTheReason) {
  Subject s;
  const auto targets = DefaultCalibrationTargets(s.screen, 1);
  // The tracker never moved: every target gave the same gaze.
  auto frozen = s.Look(targets);
  for (auto& x : frozen) x.gaze = frozen[0].gaze;
  auto a = FitCalibration(s.screen, targets, frozen);
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.message().find("same gaze"), std::string::npos) << a.message();
  // Eyes closed nearly all the time.
  Subject blinky = s;
  blinky.blink_share = 0.95;
  auto b = FitCalibration(s.screen, targets, blinky.Look(targets));
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.message().find("usable samples"), std::string::npos) << b.message();
  // Frames the tracker disowns (confidence 0: no bank crop within its pixel-error limit).
  auto low = s.Look(targets);
  for (auto& x : low) x.confidence = {0.0f, 0.0f};
  EXPECT_FALSE(FitCalibration(s.screen, targets, low).ok());
  // A fit that does not help: the validation targets' gaze follows another distortion than the
  // fit targets' (as when the user moved their head between the two), so no correction validates
  // better than none.
  Subject fit_only = s, truthful = s;
  truthful.distortion = {EyeCorrection{}, EyeCorrection{}};
  truthful.noise_deg = 0.3;
  auto mixed = fit_only.Look(targets);
  const auto honest = truthful.Look(targets);
  for (size_t i = 0; i < mixed.size(); ++i)
    if (targets[mixed[i].target].validation) mixed[i] = honest[i];
  auto c = FitCalibration(s.screen, targets, mixed);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.message().find("does not help"), std::string::npos) << c.message();
  // A sample naming a target that does not exist.
  auto bad = s.Look(targets);
  bad[3].target = 99;
  EXPECT_FALSE(FitCalibration(s.screen, targets, bad).ok());
}

TEST(Calibration, ProfilesRoundTripAndDamagedOnesAreRefused) {
  Subject s;
  const auto targets = DefaultCalibrationTargets(s.screen, 1);
  auto r = FitCalibration(s.screen, targets, s.Look(targets));
  ASSERT_TRUE(r.ok());
  CalibrationProfile p;
  p.screen = s.screen;
  p.model = r->model;
  p.eyes = r->eyes;
  p.before = r->before;
  p.after = r->after;
  p.bank = {{"rows", 20000}};
  const fs::path path =
      fs::temp_directory_path() / ("gazebank_profile_test_" + std::to_string(::getpid()) + ".json");
  ASSERT_TRUE(SaveProfile(path, p).ok());
  auto back = LoadProfile(path);
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_EQ(back->model, p.model);
  EXPECT_FALSE(back->created.empty());
  const glm::dvec3 g = glm::normalize(glm::dvec3(0.1, 0.2, -1));
  for (int e = 0; e < 2; ++e) EXPECT_LT(glm::length(back->Correct(e, g) - p.Correct(e, g)), 1e-12);
  EXPECT_NEAR(back->after.eyes[2].accuracy_deg, p.after.eyes[2].accuracy_deg, 1e-12);

  auto text = [&](const std::string& t) {
    std::ofstream(path) << t;
    return LoadProfile(path);
  };
  nlohmann::json j = ProfileToJson(p);
  j["version"] = 2;
  EXPECT_NE(text(j.dump()).message().find("version"), std::string::npos);
  j = ProfileToJson(p);
  j["eyes"][0][0][0] = 1e9;
  EXPECT_NE(text(j.dump()).message().find("out of range"), std::string::npos);
  j = ProfileToJson(p);
  j["screen"]["size_mm"][0] = -5;
  EXPECT_FALSE(text(j.dump()).ok());
  j = ProfileToJson(p);
  j.erase("eyes");
  EXPECT_FALSE(text(j.dump()).ok());
  EXPECT_FALSE(text("{not json").ok());
  EXPECT_FALSE(text("").ok());
  fs::remove(path);
  EXPECT_FALSE(LoadProfile(path).ok());
}

// The session's timetable, fed frame by frame at 30 fps by the simulated subject, whose eyes
// reach each new target 0.3 s after it appears (before that they are still on the last one):
// samples come only from settled frames, so the late saccade does not enter the fit.
TEST(Calibration, ASessionTakesSamplesOnlyAfterTheEyeHasSettled) {
  Subject subject;
  subject.samples_per_target = 1;
  const auto targets = DefaultCalibrationTargets(subject.screen, 11);
  CalibrationSchedule schedule;  // 0.8 s settle, 1.2 s dwell
  ASSERT_TRUE(schedule.Check().ok());
  CalibrationSession session(targets, schedule);
  const auto centres = EyeballCentresInCamera(subject.pose);
  int frames = 0;
  for (double t = 0; !session.Done(t); t = ++frames / 30.0) {
    const int shown = session.TargetAt(t);
    const double since = session.PhaseAt(t) * schedule.per_target_s();
    const int looked_at = since < 0.3 && shown > 0 ? shown - 1 : shown;
    // One sample of the subject looking at `looked_at`, as the pipeline would report it.
    Subject one = subject;
    one.seed = static_cast<uint32_t>(frames + 1);
    const CalibrationSample s = one.Look({targets[looked_at]})[0];
    GazeResult r;
    r.faces.resize(frames % 50 == 7 ? 0 : 1);  // now and then a frame without a face
    if (!r.faces.empty()) {
      FaceResult& f = r.faces[0];
      f.has_head_pose = true;
      f.head_pose = subject.pose;
      for (int e = 0; e < 2; ++e) {
        f.eyes[e].measured = f.eyes[e].has_gaze = true;
        f.eyes[e].gaze = s.gaze[e];
        f.eyes[e].confidence = 0.9f;
      }
    }
    session.Add(t, r);
  }
  EXPECT_NEAR(frames / 30.0, 13 * schedule.per_target_s(), 0.05);
  std::vector<int> per_target(targets.size(), 0);
  for (const CalibrationSample& s : session.samples()) {
    ++per_target[s.target];
    EXPECT_GE(session.PhaseAt(s.timestamp_s) * schedule.per_target_s(), schedule.settle_s - 1e-9);
    EXPECT_LT(glm::distance(s.eye_centre_mm[0], centres[0]), 1e-9);
  }
  for (int n : per_target) EXPECT_NEAR(n, 36, 2);  // 1.2 s at 30 fps, less a faceless frame
  EXPECT_GT(session.frames_without_face(), 0);
  auto fit = FitCalibration(subject.screen, session.targets(), session.samples());
  ASSERT_TRUE(fit.ok()) << fit.message();
  EXPECT_LT(fit->after.eyes[2].accuracy_deg,
            NoiseFloorDeg(subject.noise_deg) / std::sqrt(2.0) + 0.3);
}

}  // namespace
}  // namespace gazebank::tracker
