// SPDX-License-Identifier: MIT
// The capture model: what a webcam does to an eye between the scene and the tracker's crop.
//
// A rendered eye is sharp, noise-free and as large as the render makes it; a webcam eye is
// 12-60 px between the corners, softened by the lens and by motion, noisy, JPEG- or
// MJPEG-compressed, exposed by an automatic gain, and often lit by a lamp near the face whose
// light falls off across it. Each of these is a per-sample distribution, drawn from its own
// random stream (seed, index, "capture"), and off unless asked for. Applied in this order:
//   1. lamp and exposure, on linear light (sRGB-like gamma 2.2): a gain ramp 1 + a * d along a
//      direction across the eye (d = -1..1 over the eye's width), then a global gain;
//   2. the sensor's resolution: the image area-resampled so that the eye is `eye_px` wide;
//   3. optical blur (Gaussian) and motion blur (a line of `motion_px`), at sensor resolution;
//   4. sensor noise (Gaussian, in grey levels), quantised to 8 bits;
//   5. JPEG at `jpeg` quality;
//   6. resampled back (bilinear) to the size it came in at, as the tracker's crop cut does.
// White balance is not modelled: the matcher sees grey crops.
//
// Spec text (bank metadata, --capture): "off", "webcam" (the preset below), or comma-separated
// key=value with ranges as lo:hi, e.g. "eye=15:40,blur=0:1,noise=0:4,jpeg=60:95,lamp=-0.5:0.5".
// Keys: eye (px, drawn log-uniform), blur (sigma px), motion (px), noise (grey levels), jpeg
// (quality), gain (log2 stops), lamp (ramp amplitude a). A value without ':' is fixed.
// "webcam,key=value,..." is the webcam preset with those parts changed (e.g. "webcam,eye=16:20":
// its model at one eye size, as a bank adapted to a scene renders it).
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <string>

#include "core/status.h"

namespace gazebank::synth {

struct Range {
  double lo = 0, hi = 0;
  bool operator==(const Range&) const = default;
};

struct CaptureOptions {
  Range eye_px;     // eye width at the sensor; {0, 0} = the render's own resolution
  Range blur_px;    // optical blur sigma at sensor resolution
  Range motion_px;  // motion blur length at sensor resolution (direction uniform)
  Range noise;      // sensor noise sigma, grey levels of 255
  Range jpeg;       // JPEG quality; {0, 0} = no compression
  Range gain_log2;  // exposure, stops
  Range lamp;       // near-lamp gain ramp amplitude across the eye (signed: which side is lit)
  static CaptureOptions Webcam();  // a laptop or desktop webcam (values in the .cpp)
  static StatusOr<CaptureOptions> Parse(const std::string& text);
  std::string ToString() const;  // canonical spec text ("off" when nothing is on)
  bool enabled() const;
  Status Check() const;
  bool operator==(const CaptureOptions&) const = default;
};

// One sample's draw.
struct CaptureParams {
  double eye_px = 0;  // 0: no resampling
  double blur_px = 0, motion_px = 0, motion_deg = 0, noise = 0, gain_log2 = 0, lamp = 0,
         lamp_deg = 0;
  int jpeg = 0;  // 0: none
  uint64_t noise_seed = 0;
  nlohmann::json ToJson() const;
};

CaptureParams SampleCapture(const CaptureOptions& options, uint64_t seed, uint64_t index);

// Applies `params` to an 8-bit grey or BGR image in which the eye is `eye_width_px` wide (corner
// to corner) and centred at `eye_centre`; the result has the input's size and type.
cv::Mat ApplyCapture(const cv::Mat& image, double eye_width_px, const cv::Point2d& eye_centre,
                     const CaptureParams& params);

}  // namespace gazebank::synth
