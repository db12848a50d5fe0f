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
glm::dvec3 EvalIrradiance(const std::array<glm::dvec3, 9>& sh, const glm::dvec3& n);

// Panorama lookup direction for a pixel centre and back (exposed for tests).
glm::dvec3 PanoramaDirection(double u, double v);

}  // namespace gazebank::synth
