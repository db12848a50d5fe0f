// SPDX-License-Identifier: MIT
// The canonical eye crop of the paper's matcher (section 7): an eye is warped by a similarity
// transform that puts its two corners at fixed crop positions, converted to grey, and normalised
// to zero mean and unit variance. This lives in core because both sides of the bank contract use
// it: synth renders bank crops framed by it, the tracker cuts real eyes with it.
//
// Right eyes are mirrored into the left-eye space: their transform includes a reflection, so
// every crop in a bank looks like a left eye and one half-bank serves both eyes. A gaze vector
// crosses between camera and crop frames with the same 2-D linear map (rotation, and the
// reflection for a right eye), about the camera's z axis.
#pragma once

#include <glm/vec3.hpp>
#include <opencv2/core/mat.hpp>
#include <opencv2/core/matx.hpp>
#include <opencv2/core/types.hpp>

#include <cstdint>
#include <string>

#include "core/eye.h"
#include "core/status.h"

namespace gazebank {

struct EyeSample;

// Where the corners of a left eye go in the crop (OpenCV pixels, pixel centres at integers). In a
// left eye seen from the front, the medial (nasal) corner is on the image's left.
struct CropGeometry {
  cv::Size size{60, 38};
  cv::Point2d medial{6.0, 19.0}, lateral{53.0, 19.0};

  // The paper's 60x38 crop with the corner placement derived for MPIIGaze's eyes (docs/formats.md).
  static CropGeometry Paper();
  // MPIIGaze's normalised 60x36 eye images, corners where they fall on average there.
  static CropGeometry MpiiGaze();
  // "paper", "mpiigaze" or "WxH:mx,my,lx,ly".
  static StatusOr<CropGeometry> Parse(const std::string& text);
  std::string ToString() const;  // in Parse's explicit form
  Status Check() const;          // OK, or what is wrong
  int descriptor_length() const { return size.area(); }
  bool operator==(const CropGeometry&) const = default;
};

struct CropOptions {
  // Corners closer than this (image pixels) give no crop: the eye is too small to match.
  double min_corner_distance_px = 4.0;
  // The eye's roll (angle of the medial-to-lateral line) must be within this of upright; more
  // means the corners are swapped or the face is upside down.
  double max_roll_deg = 60.0;
  Status Check() const;  // OK, or what is wrong
};

// crop_px = crop_from_image * [image_px; 1]. For a right eye the linear part has det < 0.
class CropTransform {
 public:
  CropTransform() = default;
  CropTransform(const cv::Matx23d& crop_from_image, Eye eye);

  const cv::Matx23d& crop_from_image() const { return crop_from_image_; }
  cv::Matx23d image_from_crop() const;
  Eye eye() const { return eye_; }
  double scale() const { return scale_; }  // crop pixels per image pixel
  // Rotation of the eye in the image (radians, positive = lateral corner lower in the image).
  double roll_rad() const { return roll_rad_; }

  cv::Point2d ToCrop(const cv::Point2d& image_px) const;
  cv::Point2d ToImage(const cv::Point2d& crop_px) const;
  // Gaze (or any direction) between the camera's frame and the crop's frame.
  glm::dvec3 GazeToCrop(const glm::dvec3& gaze_in_camera) const;
  glm::dvec3 GazeToCamera(const glm::dvec3& gaze_in_crop) const;
  // The transform with the crop pixels scaled by `factor` (for supersampled rendering: pixel
  // centres stay aligned, so a factor-times-larger canvas area-downsamples onto the crop).
  CropTransform Supersampled(int factor) const;

 private:
  cv::Matx23d crop_from_image_ = cv::Matx23d::eye();
  cv::Matx22d linear_unit_ = cv::Matx22d::eye();  // linear part divided by the scale
  Eye eye_ = Eye::kLeft;
  double scale_ = 1.0;
  double roll_rad_ = 0.0;
};

// The transform that puts the corners where `geometry` says; an error says why there is none:
// a non-finite corner, corners too close together, swapped (rolled past max_roll_deg), or
// outside the image (when image_size is not empty).
StatusOr<CropTransform> CropTransformFromCorners(const cv::Point2d& medial_px,
                                                 const cv::Point2d& lateral_px, Eye eye,
                                                 const CropGeometry& geometry,
                                                 cv::Size image_size = {},
                                                 const CropOptions& options = {});

// Cuts the crop (8-bit grey, geometry.size) out of a grey or BGR 8-bit image. Downscaling is
// area-averaged (no aliasing when the eye is much larger than the crop); pixels outside the image
// repeat the border.
StatusOr<cv::Mat> CutEyeCrop(const cv::Mat& image, const CropTransform& transform,
                             const CropGeometry& geometry);

// Zero mean, unit variance (population) float crop. A crop carrying no pattern is refused with the
// reason: a non-finite pixel, a flat one (standard deviation under `min_stddev` grey levels,
// e.g. a closed eye in the dark), or a saturated one (more than half its pixels clipped).
struct NormaliseOptions {
  double min_stddev = 2.0;  // grey levels of 255
  double max_clipped_fraction = 0.5;
};
StatusOr<cv::Mat1f> NormaliseCrop(const cv::Mat& crop, const NormaliseOptions& options = {});

// Descriptors are stored as u8: q = clamp(round(offset + scale * v)), covering v in [-4, 4]
// sigma; the bytes past the crop's pixels up to the row stride are zero.
inline constexpr float kDescriptorQuantScale = 32.0f;
inline constexpr float kDescriptorQuantOffset = 128.0f;
// Bytes per stored descriptor: the crop's pixel count rounded up to 64 (SIMD rows).
int DescriptorStride(const CropGeometry& geometry);
void QuantiseDescriptor(const cv::Mat1f& normalised, uint8_t* out, int stride);
cv::Mat1f DequantiseDescriptor(const uint8_t* q, cv::Size size);

// Which points of the eye the crop's two corners are (issue 29). A bank names its convention in
// its metadata ("corners"); queries are aligned by the same one.
//   kCanthi: the ends of the palpebral fissure as iBUG's 68-point annotation marks them, and so
//     dlib's points 39/42 (medial) and 36/45 (lateral): the medial canthus, where the upper and
//     lower lid margins meet medial of the caruncle, and the lateral canthus. In the eye-region
//     mesh the medial canthus is the lid-margin ring's column 0 (where its upper half, columns
//     0-10, and lower half, columns 10-19 and 0, meet; SPEC.md section 3), the caruncle's most
//     medial vertex; the lateral canthus is column 10, interior_margin[8]. `gazebank-synth bank
//     --corners canthi`; measured in docs/results/vergence.md.
//   kLidMargin: the medial end of the lid margin proper, interior_margin[0], lateral of the
//     caruncle (5.4 mm from the canthus in the UnityEyes mesh, 4.7 in the built-in one), and the
//     same lateral canthus. The default: every bank so far.
enum class CornerConvention { kCanthi, kLidMargin };
const char* CornerConventionName(CornerConvention convention);  // "canthi", "lid-margin"
// A bank's convention from its metadata's "corners": "canthi"; "rendered-surface" (lid margin on
// the rendered surface) or none (lid margin on the control mesh, the oldest banks) are
// kLidMargin; anything else is an error naming the value.
StatusOr<CornerConvention> BankCornerConvention(const std::string& corners_metadata);

// The caruncle landmark (EyeSample::caruncle, UnityEyes' caruncle_2d order 28 27 25 32 31 30 33)
// that is the medial canthus: vertex 33, the lid-margin ring's column 0.
inline constexpr int kMedialCanthusCaruncleIndex = 6;

// The corners a rendered sample is aligned by in `convention`, and the eye it shows. Ours: the
// points on the rendered (subdivided) surface from the extras (the medial canthus from
// `medial_canthus_px`, the lid-margin corner from `medial_corner_px`); files written before the
// canthus was recorded, and the original tool's files, give the control-mesh vertex
// caruncle[6] for the canthus and interior_margin[0] for the lid-margin corner (the original's
// files are left eyes).
struct SampleCorners {
  cv::Point2d medial, lateral;
  Eye eye = Eye::kLeft;
};
StatusOr<SampleCorners> AlignmentCorners(
    const EyeSample& sample, CornerConvention convention = CornerConvention::kLidMargin);

// A rendered sample's eye width at the sensor, corner to corner: the capture model's eye size
// (gazebank.details.capture.eye_px) where it shrank the eye (it never enlarges one, so never above
// the render's own width between the lid-margin corners); 0 where the sample records none.
double SensorEyeWidthPx(const EyeSample& sample);

}  // namespace gazebank
