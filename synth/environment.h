// SPDX-License-Identifier: MIT
// Image-based lighting from HDR equirectangular panoramas (paper section 5): each environment is
// loaded once, reduced to a small mip-mapped panorama for reflections, and to 9 spherical-harmonic
// coefficients of its diffuse irradiance (Ramamoorthi and Hanrahan, "An efficient representation
// for irradiance environment maps", SIGGRAPH 2001).
//
// Direction convention (frame U, y up): longitude = atan2(d.x, d.z), latitude = asin(d.y);
// u = 0.5 + longitude / 2pi, v = 0.5 + latitude / pi (v = 1 at the top row).
#pragma once

#include <glm/vec3.hpp>
#include <opencv2/core/mat.hpp>

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "core/status.h"

namespace gazebank::synth {

struct Environment {
  std::string name;  // file stem
  cv::Mat panorama;  // CV_32FC3, RGB, rows top (v = 1) first, width = 2 x height
  std::array<glm::dvec3, 9>
      irradiance_sh{};  // E(n) = sum c_i Y_i(n), RGB; divide by pi for radiance
};

// The default panoramas: Debian's blender-data studio lights.
std::filesystem::path DefaultHdrDir();

// Loads every .exr / .hdr file of a folder (sorted by name), scaled to `width` pixels wide.
StatusOr<std::vector<Environment>> LoadEnvironments(const std::filesystem::path& dir,
                                                    int width = 256);

// Loads one panorama file.
StatusOr<Environment> LoadEnvironment(const std::filesystem::path& file, int width = 256);

// Projects a panorama onto the 9 irradiance SH coefficients.
std::array<glm::dvec3, 9> IrradianceSh(const cv::Mat& panorama_rgb32f);
// Evaluates irradiance for a unit normal (frame U).
// The real spherical harmonics of bands 0-2 (Ramamoorthi and Hanrahan 2001, eq. 3), in the order
// the shader evaluates them: Y00, Y1-1 (y), Y10 (z), Y11 (x), Y2-2 (xy), Y2-1 (yz), Y20 (3z^2 - 1),
// Y21 (xz), Y22 (x^2 - y^2). kShConstants are their normalisation constants; ShBasis gives the
// nine values at a unit direction. The renderer folds the constants into the coefficients and
// the shader (shaders.cpp, ambientSH) multiplies by the polynomials alone.
inline constexpr std::array<double, 9> kShConstants = {
    0.282095, 0.488603, 0.488603, 0.488603, 1.092548, 1.092548, 0.315392, 1.092548, 0.546274};
inline std::array<double, 9> ShBasis(const glm::dvec3& d) {
  const auto& k = kShConstants;
  return {k[0],
          k[1] * d.y,
          k[2] * d.z,
          k[3] * d.x,
          k[4] * d.x * d.y,
          k[5] * d.y * d.z,
          k[6] * (3 * d.z * d.z - 1),
          k[7] * d.x * d.z,
          k[8] * (d.x * d.x - d.y * d.y)};
}

glm::dvec3 EvalIrradiance(const std::array<glm::dvec3, 9>& sh, const glm::dvec3& n);

// Panorama lookup direction for a pixel centre and back (exposed for tests).
glm::dvec3 PanoramaDirection(double u, double v);

}  // namespace gazebank::synth
