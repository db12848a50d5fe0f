// SPDX-License-Identifier: MIT
#include "synth/eye_geometry.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/angles.h"
#include "core/geometry.h"
#include "synth/unity_frame.h"

namespace gazebank::synth {
namespace {

double Clamp01(double t) { return std::clamp(t, 0.0, 1.0); }
glm::dvec3 Lerp(const glm::dvec3& a, const glm::dvec3& b, double t) {
  return a + (b - a) * Clamp01(t);
}

// R(k, alpha) of SPEC.md: Rodrigues on U numerics, alpha in degrees.
glm::dvec3 Rotate(const glm::dvec3& axis, double alpha_deg, const glm::dvec3& v) {
  return RotationFromAxisAngle(axis, DegToRad(alpha_deg)) * v;
}

double UnsignedAngleDeg(const glm::dvec3& a, const glm::dvec3& b) {
  return RadToDeg(AngularDistanceRad(a, b));
}

// Nearest positive hit of a ray with a sphere, skipping spheres that enclose the origin.
std::optional<double> RaySphere(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& c,
                                double r) {
  const glm::dvec3 oc = o - c;
  const double c2 = glm::dot(oc, oc) - r * r;
  if (c2 < 0) return std::nullopt;  // origin inside: ignored
  const double b = glm::dot(oc, d);
  const double disc = b * b - c2;
  if (disc < 0) return std::nullopt;
  const double t = -b - std::sqrt(disc);
  if (t < 0) return std::nullopt;
  return t;
}

// Moller-Trumbore; returns distance along the unit direction.
std::optional<double> RayTriangle(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& a,
                                  const glm::dvec3& b, const glm::dvec3& c, glm::dvec3* normal) {
  const glm::dvec3 e1 = b - a, e2 = c - a;
  const glm::dvec3 p = glm::cross(d, e2);
  const double det = glm::dot(e1, p);
  if (std::abs(det) < 1e-18) return std::nullopt;
  const double inv = 1.0 / det;
  const glm::dvec3 s = o - a;
  const double u = glm::dot(s, p) * inv;
  if (u < 0 || u > 1) return std::nullopt;
  const glm::dvec3 q = glm::cross(s, e1);
  const double v = glm::dot(d, q) * inv;
  if (v < 0 || u + v > 1) return std::nullopt;
  const double t = glm::dot(e2, q) * inv;
  if (t <= 0) return std::nullopt;
  *normal = glm::normalize(glm::cross(e1, e2));
  return t;
}

struct LashSpec {
  int first_column;
  double margin_offset;  // mu
  double start_angle_deg;
  double bend_deg;      // beta per segment
  double length_world;  // total hair length, world units
  int texture;
};
constexpr LashSpec kLashSpecs[4] = {{3, 0.4, 35, -20, 0.8, 0},
                                    {3, 0.8, 35, -18, 0.8, 1},
                                    {11, 0.1, 45, -20, 0.5, 2},
                                    {11, 0.2, 45, -18, 0.5, 3}};

}  // namespace

glm::dmat3 EulerXYToMatrix(double euler_x_deg, double euler_y_deg) {
  return RotationFromAxisAngle({0, 1, 0}, DegToRad(euler_y_deg)) *
         RotationFromAxisAngle({1, 0, 0}, DegToRad(euler_x_deg));
}

glm::dvec3 EyeGazeInUnity(double euler_x_deg, double euler_y_deg) {
  return EulerXYToMatrix(euler_x_deg, euler_y_deg) * glm::dvec3(0, 0, 1);
}

double CastEyeball(const EyeModelPack& pack, const glm::dmat3& eye_rotation,
                   const glm::dvec3& origin_world, const glm::dvec3& dir_world) {
  const glm::dvec3 d = glm::normalize(dir_world);
  const glm::dvec3 cornea_c =
      eye_rotation * glm::dvec3(0, 0, pack.cornea_offset_m * kWorldPerMetre);
  double best = -1;
  for (auto hit :
       {RaySphere(origin_world, d, glm::dvec3(0.0), pack.sclera_radius_m * kWorldPerMetre),
        RaySphere(origin_world, d, cornea_c, pack.cornea_radius_m * kWorldPerMetre)}) {
    if (hit && (best < 0 || *hit < best)) best = *hit;
  }
  return best;
}

namespace {

// Eyelid rotation (SPEC.md section 5, E1-E2; paper eq. 6): the inner loops turn about the
// pivot with the eyeball's pitch. Returns the downness d that later stages scale by.
double RotateEyelids(const EyeModelPack& pack, double eye_euler_x_deg,
                     std::vector<glm::dvec3>* P_out) {
  const EyeTopology& topo = pack.topology;
  std::vector<glm::dvec3>& P = *P_out;
  std::vector<glm::dvec3> delta(P.size(), glm::dvec3(0.0));
  const auto& L = topo.loops;
  // theta > 0 = looking down.
  const double theta = WrapAngleDeg(eye_euler_x_deg);
  const double d = 0.4 + 0.6 * Clamp01((theta + 20.0) / 40.0);
  const glm::dvec3 p16 = P[topo.upper_lid_apex_vertex];
  const double kappa = UnsignedAngleDeg(p16, p16 - glm::dvec3(0, 0.0062, 0)) / 20.0;
  const int pivot = topo.pivot_vertex;
  for (int i = 0; i < 4; ++i) {
    const double s = topo.ring_weights[i];
    const int corner = L[i][topo.lateral_loop_column];
    P[corner] = Rotate({0, 0, 1}, theta * s * 0.15 * d, P[corner]);
    const glm::dvec3 axis = P[pivot] - P[corner];
    for (int j = 0; j < 20; ++j) {
      const int v = L[i][j];
      const glm::dvec3 q = (1.0 - topo.middleness[j]) * P[pivot];
      double alpha = theta * s * kappa * d;
      if (j > topo.last_upper_column) alpha /= 3.0;
      const glm::dvec3 moved = q + Rotate(axis, alpha, P[v] - q);
      delta[v] = moved - P[v];
      P[v] = moved;
    }
  }
  for (int i = 3; i <= 4; ++i)
    for (int j = 0; j < 20; ++j) {
      delta[L[i + 1][j]] = 0.5 * delta[L[i][j]];
      P[L[i + 1][j]] += delta[L[i + 1][j]];
    }

  return d;
}

// A ray from just outside `p_local` (metres, U) towards the eyeball centre: where it meets the
// rotated eyeball (world units) and after how far; false on a miss.
bool CastRadial(const EyeModelPack& pack, const glm::dmat3& R, const glm::dvec3& p_local,
                glm::dvec3* hit_world, double* t_out) {
  const glm::dvec3 n = glm::normalize(p_local);
  const glm::dvec3 o = kWorldPerMetre * p_local + n;
  const double t = CastEyeball(pack, R, o, -n);
  if (t < 0) return false;
  *hit_world = o - n * t;
  *t_out = t;
  return true;
}

// Shrink-wrap (S1-S5): the margin onto the eyeball, the medial corner and caruncle after it, the
// skin held off the eyeball, and the margin's motion propagated outwards. d: the downness.
void ShrinkWrap(const EyeModelPack& pack, const glm::dmat3& R, double d,
                std::vector<glm::dvec3>* P_out) {
  const EyeTopology& topo = pack.topology;
  std::vector<glm::dvec3>& P = *P_out;
  const auto& L = topo.loops;
  std::vector<glm::dvec3> delta(P.size(), glm::dvec3(0.0));
  for (int v : topo.interior_margin) {  // S1
    glm::dvec3 hit;
    double t;
    if (CastRadial(pack, R, P[v], &hit, &t)) {
      delta[v] = -glm::normalize(P[v]) * (t - 1.0) / kWorldPerMetre;
      P[v] += delta[v];
    }
  }
  {  // S2: the medial corner vertex
    const int v12 = topo.interior_margin[0];
    const glm::dvec3 gm = 0.5 * (P[topo.interior_margin[15]] + P[topo.interior_margin[1]]);
    const glm::dvec3 o = kWorldPerMetre * gm + glm::dvec3(0, 0, 1);
    const double t = CastEyeball(pack, R, o, {0, 0, -1});
    if (t >= 0 && t - 1.0 < 0) {
      P[v12] = (o + glm::dvec3(0, 0, -t)) / kWorldPerMetre;
    } else {
      // The original moved the vertex to the origin on a miss; keep the midpoint instead.
      P[v12] = gm;
    }
  }
  {                                 // S3: caruncle follows the margin, decaying
    const auto& c = topo.caruncle;  // 28, 27, 25, 32, 31, 30, 33
    const auto& m = topo.interior_margin;
    const glm::dvec3 d12 = delta[m[0]], d13 = delta[m[1]], d0 = delta[m[15]];
    delta[c[1]] = 0.9 * d12;                // 27
    delta[c[2]] = 0.9 * 0.5 * (d13 + d12);  // 25
    delta[c[0]] = 0.9 * 0.5 * (d0 + d12);   // 28
    const glm::dvec3 mid = 0.9 * (delta[c[2]] + delta[c[1]] + delta[c[0]]) / 3.0;
    delta[c[5]] = delta[c[4]] = delta[c[3]] = mid;          // 30, 31, 32
    delta[c[6]] = 0.9 * 0.5 * (delta[c[3]] + delta[c[5]]);  // 33
    for (int v : c) P[v] += delta[v];
  }
  for (int i = 2; i <= 4; ++i)  // S4: skin stand-off from the eyeball
    for (int j = 0; j < 20; ++j) {
      const int v = L[i][j];
      const double tau = d * (j <= topo.last_upper_column ? 0.25 : 0.125);
      glm::dvec3 hit;
      double t;
      glm::dvec3 next = P[v];  // a miss keeps the vertex (the original moved it to the origin)
      if (CastRadial(pack, R, P[v], &hit, &t) && t - 1.0 < tau)
        next = (hit + tau * glm::normalize(P[v])) / kWorldPerMetre;
      delta[v] = next - P[v];
      P[v] = next;
    }
  for (int i = 1; i <= 5; ++i)  // S5: propagate the margin's motion outwards
    for (int j = 0; j < 20; ++j) P[L[i][j]] += topo.ring_weights[i] * delta[L[0][j]];
}

// The eyeball: iris scale about the limbus centroid, then the eye rotation.
std::vector<glm::dvec3> PlaceEyeball(const EyeModelPack& pack, double iris_scale,
                                     const glm::dmat3& R) {
  const EyeTopology& topo = pack.topology;
  std::vector<glm::dvec3> eyeball = pack.eyeball.positions;
  glm::dvec3 centroid(0.0);
  for (int i : topo.iris) centroid += eyeball[i];
  centroid /= static_cast<double>(topo.iris.size());
  for (int i : topo.iris) eyeball[i] = centroid + iris_scale * (eyeball[i] - centroid);
  for (auto& p : eyeball) p = R * p;

  return eyeball;
}

// The wetness strip (SPEC.md section 8) along the deformed margin.
std::vector<glm::dvec3> BuildWetness(const EyeModelPack& pack, const std::vector<glm::dvec3>& P,
                                     const glm::dmat3& R) {
  const EyeTopology& topo = pack.topology;
  std::vector<glm::dvec3> wetness(pack.wetness.positions.size(), glm::dvec3(0.0));
  for (int i = 0; i < 16; ++i) {
    const glm::dvec3 pm = P[topo.interior_margin[i]];
    const glm::dvec3 po = P[topo.anterior_margin[i]];
    const glm::dvec3 inward = Lerp(-glm::normalize(pm), {0, 0, 1}, 0.8);
    const glm::dvec3 q = pm + 0.0012 * inward;
    glm::dvec3 hit;
    double t;
    // The original put a missed cast at the origin; keep the offset point instead.
    const glm::dvec3 e = CastRadial(pack, R, q, &hit, &t) ? hit / kWorldPerMetre : q;
    const glm::dvec3 a = Lerp(pm, po, topo.wetness_weights[i]);
    // The original offset this ring along the normal of eye-region vertex `i` (a wetness index
    // used as a vertex index); the intended vertex is margin element i.
    const glm::dvec3 b = 0.5 * (e + a) + 0.0005 * inward;
    wetness[topo.wetness_eyeball_ring[i]] = e;
    wetness[topo.wetness_anterior_ring[i]] = a;
    wetness[topo.wetness_middle_ring[i]] = b;
  }

  return wetness;
}

std::vector<LashStrip> BuildLashes(const EyeModelPack& pack, const std::vector<glm::dvec3>& P,
                                   const glm::dmat3& R) {
  const auto& L = pack.topology.loops;
  std::vector<LashStrip> lashes;
  // Eyelashes (SPEC.md section 8): seven guide hairs per strip, five segments each, bent per
  // segment and deflected off the eye-region mesh and the eyeball.
  const auto& tris = pack.eye_region.triangles;
  auto blocked = [&](const glm::dvec3& o, const glm::dvec3& dir, double max_t, glm::dvec3* n) {
    bool hit = false;
    double best = max_t;
    glm::dvec3 tri_n;
    for (const auto& t : tris) {
      auto h = RayTriangle(o, dir, kWorldPerMetre * P[t[0]], kWorldPerMetre * P[t[1]],
                           kWorldPerMetre * P[t[2]], &tri_n);
      if (h && *h < best) best = *h, hit = true, *n = tri_n;
    }
    const double te = CastEyeball(pack, R, o, dir);
    if (te >= 0 && te < best) {
      hit = true;
      const glm::dvec3 p = o + dir * te;
      *n = glm::normalize(p);
    }
    // Face the normal against the ray so the deflection pushes away from the surface.
    if (hit && glm::dot(*n, dir) > 0) *n = -*n;
    return hit;
  };
  for (const LashSpec& spec : kLashSpecs) {
    LashStrip strip;
    strip.texture = spec.texture;
    std::array<std::array<glm::dvec3, 6>, 7> hairs;
    const double seg = spec.length_world / 5.0;
    for (int k = 0; k < 7; ++k) {
      const int c = spec.first_column + k;
      const glm::dvec3 l1 = P[L[1][c]], l2 = P[L[2][c]];
      const glm::dvec3 axis = P[L[1][c - 1]] - P[L[1][c + 1]];
      glm::dvec3 dir = Rotate(axis, spec.start_angle_deg, glm::normalize(l1));
      glm::dvec3 p = kWorldPerMetre * Lerp(l1, l2, spec.margin_offset) - 0.01 * dir;
      hairs[k][0] = p;
      for (int s = 1; s <= 5; ++s) {
        glm::dvec3 candidate = p + seg * glm::normalize(dir);
        for (int attempt = 0; attempt < 50; ++attempt) {
          glm::dvec3 n;
          const glm::dvec3 u = glm::normalize(dir);
          if (!blocked(p + 0.0001 * u, u, 2 * seg, &n)) break;
          dir = dir + 0.02 * n;
          candidate = p + seg * glm::normalize(dir);
        }
        hairs[k][s] = candidate;
        p = candidate;
        dir = Rotate(axis, spec.bend_deg, dir);
      }
    }
    for (int row = 0; row < LashStrip::kRows; ++row) {
      std::array<glm::dvec3, LashStrip::kColumns> col;
      for (int x = 0; x < LashStrip::kColumns; ++x)
        col[x] =
            (x % 2 == 0) ? hairs[x / 2][row] : 0.5 * (hairs[x / 2][row] + hairs[x / 2 + 1][row]);
      for (int x = 1; x < LashStrip::kColumns - 1; ++x)
        col[x] = 0.5 * col[x] + 0.25 * col[x - 1] + 0.25 * col[x + 1];
      for (int x = 0; x < LashStrip::kColumns; ++x)
        strip.points[row * LashStrip::kColumns + x] = col[x] / kWorldPerMetre;
    }
    lashes.push_back(strip);
  }
  return lashes;
}

}  // namespace

EyeGeometry BuildEyeGeometry(const EyeModelPack& pack, const EyeGeometryParams& params) {
  EyeGeometry g;
  g.eye_rotation = EulerXYToMatrix(params.eye_euler_x_deg, params.eye_euler_y_deg);
  g.region = pack.shape.Shape(params.shape_coeffs);
  g.downness = RotateEyelids(pack, params.eye_euler_x_deg, &g.region);
  ShrinkWrap(pack, g.eye_rotation, g.downness, &g.region);
  g.eyeball = PlaceEyeball(pack, params.iris_scale, g.eye_rotation);
  g.wetness = BuildWetness(pack, g.region, g.eye_rotation);
  if (params.lashes) g.lashes = BuildLashes(pack, g.region, g.eye_rotation);
  return g;
}

}  // namespace gazebank::synth
