// SPDX-License-Identifier: MIT
// Irradiance from panoramas (synth/environment.h) against closed forms: a uniform sky of radiance
// 1 gives E = pi everywhere; a sky lit only above the horizon gives E(n) = pi (1 + n_y) / 2, which
// bands 0-2 of the spherical harmonics represent exactly. And the basis is orthonormal.
#include "synth/environment.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <numbers>

namespace gazebank::synth {
namespace {

constexpr double kPi = std::numbers::pi;

cv::Mat Panorama(int height, bool upper_only) {
  cv::Mat p(height, 2 * height, CV_32FC3, cv::Scalar::all(1.0));
  if (upper_only) p.rowRange(height / 2, height).setTo(cv::Scalar::all(0.0));  // row 0 = top
  return p;
}

TEST(Environment, UniformSkyGivesPiEverywhere) {
  const auto sh = IrradianceSh(Panorama(128, false));
  for (const glm::dvec3 n : {glm::dvec3(0, 1, 0), glm::dvec3(0, -1, 0), glm::dvec3(1, 0, 0),
                             glm::normalize(glm::dvec3(1, -2, 3))}) {
    const glm::dvec3 e = EvalIrradiance(sh, n);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(e[c], kPi, 0.01 * kPi) << n.x << n.y << n.z;
  }
}

TEST(Environment, HemisphereSkyGivesTheClosedForm) {
  const auto sh = IrradianceSh(Panorama(128, true));
  for (double ny : {1.0, 0.5, 0.0, -0.5, -1.0}) {
    const glm::dvec3 n(std::sqrt(1 - ny * ny), ny, 0);
    EXPECT_NEAR(EvalIrradiance(sh, n).y, kPi * (1 + ny) / 2, 0.02 * kPi) << ny;
  }
}

TEST(Environment, PanoramaDirectionsFollowTheDocumentedConvention) {
  EXPECT_NEAR(glm::distance(PanoramaDirection(0.5, 1.0), glm::dvec3(0, 1, 0)), 0, 1e-9);  // top
  EXPECT_NEAR(glm::distance(PanoramaDirection(0.5, 0.5), glm::dvec3(0, 0, 1)), 0, 1e-9);
  EXPECT_NEAR(glm::distance(PanoramaDirection(0.75, 0.5), glm::dvec3(1, 0, 0)), 0, 1e-9);
}

TEST(Environment, ShBasisIsOrthonormalOverTheSphere) {
  const int n_lat = 256, n_lon = 512;
  double gram[9][9] = {};
  for (int i = 0; i < n_lat; ++i) {
    const double lat = -kPi / 2 + kPi * (i + 0.5) / n_lat;
    const double d_omega = (kPi / n_lat) * (2 * kPi / n_lon) * std::cos(lat);
    for (int j = 0; j < n_lon; ++j) {
      const double lon = 2 * kPi * (j + 0.5) / n_lon;
      const glm::dvec3 d(std::cos(lat) * std::sin(lon), std::sin(lat),
                         std::cos(lat) * std::cos(lon));
      const auto y = ShBasis(d);
      for (int a = 0; a < 9; ++a)
        for (int b = 0; b < 9; ++b) gram[a][b] += y[a] * y[b] * d_omega;
    }
  }
  for (int a = 0; a < 9; ++a)
    for (int b = 0; b < 9; ++b) EXPECT_NEAR(gram[a][b], a == b ? 1.0 : 0.0, 1e-3) << a << "," << b;
}

TEST(Environment, AMissingPanoramaIsNamed) {
  auto e = LoadEnvironment("/nonexistent/sky.exr");
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.message().find("/nonexistent/sky.exr"), std::string::npos) << e.message();
}

}  // namespace
}  // namespace gazebank::synth
