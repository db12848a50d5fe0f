// SPDX-License-Identifier: MIT
#include "synth/environment.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "core/angles.h"

namespace gazebank::synth {
namespace fs = std::filesystem;

namespace {
constexpr double kMeanLuminance = 0.3;  // see LoadEnvironment
}  // namespace

fs::path DefaultHdrDir() { return "/usr/share/blender/datafiles/studiolights/world"; }

glm::dvec3 PanoramaDirection(double u, double v) {
  const double lon = (u - 0.5) * 2.0 * kPi, lat = (v - 0.5) * kPi;
  return {std::sin(lon) * std::cos(lat), std::sin(lat), std::cos(lon) * std::cos(lat)};
}

std::array<glm::dvec3, 9> IrradianceSh(const cv::Mat& pano) {
  std::array<glm::dvec3, 9> L{};
  const int h = pano.rows, w = pano.cols;
  for (int y = 0; y < h; ++y) {
    const double v = 1.0 - (y + 0.5) / h;  // row 0 is the top
    const double lat = (v - 0.5) * kPi;
    const double d_omega = (2 * kPi / w) * (kPi / h) * std::cos(lat);
    const cv::Vec3f* row = pano.ptr<cv::Vec3f>(y);
    for (int x = 0; x < w; ++x) {
      const glm::dvec3 d = PanoramaDirection((x + 0.5) / w, v);
      const glm::dvec3 c(row[x][0], row[x][1], row[x][2]);
      const std::array<double, 9> basis = ShBasis(d);
      for (int i = 0; i < 9; ++i) L[i] += c * (basis[i] * d_omega);
    }
  }
  // Convolution with the clamped cosine: A0 = pi, A1 = 2pi/3, A2 = pi/4.
  const double a[9] = {kPi,     2 * kPi / 3, 2 * kPi / 3, 2 * kPi / 3, kPi / 4,
                       kPi / 4, kPi / 4,     kPi / 4,     kPi / 4};
  for (int i = 0; i < 9; ++i) L[i] *= a[i];
  return L;
}

glm::dvec3 EvalIrradiance(const std::array<glm::dvec3, 9>& c, const glm::dvec3& d) {
  const std::array<double, 9> b = ShBasis(d);
  return c[0] * b[0] + c[1] * b[1] + c[2] * b[2] + c[3] * b[3] + c[4] * b[4] + c[5] * b[5] +
         c[6] * b[6] + c[7] * b[7] + c[8] * b[8];
}

StatusOr<Environment> LoadEnvironment(const fs::path& file, int width) {
  // OpenCV decodes OpenEXR (including Blender's DWAB-compressed files) only when asked to.
  setenv("OPENCV_IO_ENABLE_OPENEXR", "1", 0);
  cv::Mat img;
  try {
    img = cv::imread(file.string(), cv::IMREAD_ANYDEPTH | cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    return Status::Error(
        fmt::format("{}: cannot decode HDR panorama: {}", file.string(), e.what()));
  }
  if (img.empty())
    return Status::Error(
        fmt::format("{}: unreadable HDR panorama (expected an equirectangular "
                    ".exr or .hdr image)",
                    file.string()));
  cv::Mat f;
  img.convertTo(f, CV_32F);
  cv::cvtColor(f, f, cv::COLOR_BGR2RGB);
  cv::patchNaNs(f, 0.0);
  cv::max(f, 0.0, f);
  cv::min(f, 1e4, f);  // clamp the sun's few pixels so the mip chain stays meaningful
  cv::Mat small;
  cv::resize(f, small, cv::Size(width, width / 2), 0, 0, cv::INTER_AREA);
  // The panoramas of different sources differ by orders of magnitude in absolute level (the
  // original's 18 HDRs are not available to compare). Normalise each to the same mean luminance
  // so that --exposure-like draws mean the same thing for every environment; the panorama keeps
  // its colour, contrast and highlights.
  const cv::Scalar mean = cv::mean(small);
  const double lum = 0.2126 * mean[0] + 0.7152 * mean[1] + 0.0722 * mean[2];
  if (lum > 0) small *= kMeanLuminance / lum;
  Environment env;
  env.name = file.stem().string();
  env.panorama = small;
  env.irradiance_sh = IrradianceSh(small);
  return env;
}

StatusOr<std::vector<Environment>> LoadEnvironments(const fs::path& dir, int width) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    return Status::Error(
        fmt::format("HDR panorama folder {}: not a folder (the default panoramas come with "
                    "Debian's blender-data package)",
                    dir.string()));
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (ext == ".exr" || ext == ".hdr") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty())
    return Status::Error(fmt::format("{}: no .exr or .hdr panoramas in this folder", dir.string()));
  std::vector<Environment> envs;
  for (const auto& f : files) {
    GB_ASSIGN_OR_RETURN(auto env, LoadEnvironment(f, width));
    envs.push_back(std::move(env));
  }
  return envs;
}

}  // namespace gazebank::synth
