// SPDX-License-Identifier: MIT
// Loop subdivision tables (Warren's weights) for the built-in pack's meshes.
#include "synth/builtin_pack_parts.h"

#include <glm/geometric.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "core/angles.h"

namespace gazebank::synth::builtin {

LoopTables LoopSubdivide(size_t vertex_count, const std::vector<Tri>& tris) {
  LoopTables t;
  std::map<std::pair<uint32_t, uint32_t>, std::vector<uint32_t>> edges;  // -> opposite vertices
  for (const Tri& f : tris)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = f[k], b = f[(k + 1) % 3], c = f[(k + 2) % 3];
      edges[{std::min(a, b), std::max(a, b)}].push_back(c);
    }
  std::vector<std::vector<uint32_t>> neighbours(vertex_count), boundary(vertex_count);
  for (const auto& [e, opp] : edges) {
    neighbours[e.first].push_back(e.second), neighbours[e.second].push_back(e.first);
    if (opp.size() == 1)
      boundary[e.first].push_back(e.second), boundary[e.second].push_back(e.first);
  }
  for (size_t v = 0; v < vertex_count; ++v) {
    std::vector<std::pair<uint32_t, double>> row;
    if (boundary[v].size() == 2) {
      row = {{uint32_t(v), 0.75}, {boundary[v][0], 0.125}, {boundary[v][1], 0.125}};
    } else {
      const size_t n = neighbours[v].size();
      const double beta = n == 3 ? 3.0 / 16.0 : 3.0 / (8.0 * n);
      row.push_back({uint32_t(v), 1.0 - n * beta});
      for (uint32_t u : neighbours[v]) row.push_back({u, beta});
    }
    t.rows.push_back(std::move(row));
  }
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> edge_row;
  for (const auto& [e, opp] : edges) {
    edge_row[e] = static_cast<uint32_t>(t.rows.size());
    if (opp.size() == 1)
      t.rows.push_back({{e.first, 0.5}, {e.second, 0.5}});
    else
      t.rows.push_back({{e.first, 0.375}, {e.second, 0.375}, {opp[0], 0.125}, {opp[1], 0.125}});
  }
  for (const auto& r : t.rows) t.max_terms = std::max<int>(t.max_terms, int(r.size()));
  auto mid = [&](uint32_t a, uint32_t b) { return edge_row.at({std::min(a, b), std::max(a, b)}); };
  for (const Tri& f : tris) {
    const uint32_t ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
    t.triangles.push_back({f[0], ab, ca});
    t.triangles.push_back({f[1], bc, ab});
    t.triangles.push_back({f[2], ca, bc});
    t.triangles.push_back({ab, bc, ca});
  }
  return t;
}

}  // namespace gazebank::synth::builtin
