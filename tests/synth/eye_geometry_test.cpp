// SPDX-License-Identifier: MIT
// The deformed eye region (synth/eye_geometry.h) at the extremes: lids stay outside the eyeball
// and follow its pitch.
#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>

#include "core/angles.h"
#include "core/eye_sample.h"
#include "synth/eye_geometry.h"
#include "synth/model_pack.h"
#include "synth/scene.h"
#include "tests/synth/shared_pack.h"
#include "tests/test_paths.h"

namespace gazebank::synth {
namespace {

class EyeGeometryTest : public testing_support::PackTest {};

// At the extremes of the gaze and shape ranges no lid vertex may end up inside the eyeball.
TEST_F(EyeGeometryTest, NoLidVertexInsideTheEyeballAtTheExtremes) {
  const double sclera = pack_->sclera_radius_m, cornea = pack_->cornea_radius_m;
  for (double pitch : {-45.0, -30.0, 0.0, 30.0, 45.0})
    for (double yaw : {-45.0, 0.0, 45.0})
      for (double sigma : {-4.0, -2.0, 0.0, 2.0, 4.0})
        for (int comp : {0, 1, 2}) {
          std::vector<double> coeffs(pack_->shape.num_components(), 0.0);
          coeffs[comp] = sigma * pack_->shape.coeff_std[comp];
          const EyeGeometry g = BuildEyeGeometry(*pack_, {coeffs, pitch, yaw, 1.0, false});
          const glm::dvec3 cc = g.eye_rotation * glm::dvec3(0, 0, pack_->cornea_offset_m);
          for (size_t v = 0; v < g.region.size(); ++v) {
            const glm::dvec3 p = g.region[v];
            ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
            const double depth = std::max(sclera - glm::length(p), cornea - glm::length(p - cc));
            // 1e-6 m slack: margin vertices are placed exactly on the surface.
            if (depth > 1e-6 && glm::length(p) > 1e-9) {
              ADD_FAILURE() << pack_->name << ": vertex " << v << " " << depth * 1e3
                            << " mm inside the eyeball at pitch " << pitch << " yaw " << yaw
                            << " comp " << comp << " sigma " << sigma;
              return;
            }
          }
        }
}

// Looking down lowers the upper lid (paper eq. 6): the upper margin apex moves down in y_U.
TEST_F(EyeGeometryTest, UpperLidFollowsPitch) {
  std::vector<double> mean(pack_->shape.num_components(), 0.0);
  const int apex = pack_->topology.interior_margin[4];
  const double up = BuildEyeGeometry(*pack_, {mean, -25, 0, 1.0, false}).region[apex].y;
  const double mid = BuildEyeGeometry(*pack_, {mean, 0, 0, 1.0, false}).region[apex].y;
  const double down = BuildEyeGeometry(*pack_, {mean, 25, 0, 1.0, false}).region[apex].y;
  EXPECT_GT(up, mid);
  EXPECT_GT(mid, down);
}

}  // namespace
}  // namespace gazebank::synth
