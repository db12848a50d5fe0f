// SPDX-License-Identifier: MIT
// The procedural eye-region geometry of one sample (paper sections 3-4; the exact rules are those
// of ../shared/unityeyes/SPEC.md sections 5, 6 and 8): PCA shape -> eyelids rotated with the
// eyeball's pitch (paper eq. 6) -> inner loops shrink-wrapped onto the eyeball with a skin
// thickness -> wetness strip along the margin -> eyelash strips grown from the lids.
// Everything is in the pack's frame U (metres), the eyeball centre at the origin.
//
// Where SPEC.md records a defect of the original we do the right thing instead, and say so at
// the line that differs:
//   - a missed ray cast in shrink-wrap steps S2/S4 and the wetness ring moved the vertex to the
//     origin; here the vertex keeps its position;
//   - the wetness middle ring offset used a wetness index as an eye-region vertex index; here it
//     uses the margin vertex the element belongs to.
// The landmarks of a sample are unaffected (the sample JSON reproduces: tests/synth).
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <vector>

#include "synth/model_pack.h"

namespace gazebank::synth {

struct EyeGeometryParams {
  std::vector<double> shape_coeffs;  // raw PCA coefficients (metres)
  double eye_euler_x_deg = 0.0;      // eyeball pitch, Unity Euler x: positive = looking down
  double eye_euler_y_deg = 0.0;      // eyeball yaw, Unity Euler y: positive = towards +x_U
  double iris_scale = 1.0;           // sigma in [0.9, 1.0]: limbus ring scaled about its centroid
  bool lashes = true;                // grow the eyelash strips (ray casts; skip when not drawn)
};

// One lash strip: a 13 x 6 grid of points (columns x rows; row 0 at the root), two-sided.
struct LashStrip {
  static constexpr int kColumns = 13, kRows = 6;
  std::array<glm::dvec3, kColumns * kRows> points{};
  int texture = 0;  // index into EyeModelPack::lashes
};

struct EyeGeometry {
  std::vector<glm::dvec3> region;   // control-mesh positions after lids and shrink-wrap
  glm::dmat3 eye_rotation{1.0};     // eyeball local -> U
  std::vector<glm::dvec3> eyeball;  // eyeball positions after iris scaling and rotation
  std::vector<glm::dvec3> wetness;  // wetness control strip
  std::vector<LashStrip> lashes;    // empty when not requested
  double downness = 0.0;            // d of SPEC.md section 5, for the skin texture blend
};

EyeGeometry BuildEyeGeometry(const EyeModelPack& pack, const EyeGeometryParams& params);

// Gaze of an eyeball with the given Unity Euler angles, in frame U: Ry(y) Rx(x) (0, 0, 1).
glm::dvec3 EyeGazeInUnity(double euler_x_deg, double euler_y_deg);
glm::dmat3 EulerXYToMatrix(double euler_x_deg, double euler_y_deg);  // Ry(y) * Rx(x)

// The first hit of a ray with the eyeball's collider (the union of sclera and cornea spheres),
// in world units (1 = 1 cm, world = 100 x local) as SPEC.md section 5 defines a "cast"; a sphere
// whose surface encloses the origin is ignored. Returns the distance, or a negative value.
double CastEyeball(const EyeModelPack& pack, const glm::dmat3& eye_rotation,
                   const glm::dvec3& origin_world, const glm::dvec3& dir_world);

}  // namespace gazebank::synth
