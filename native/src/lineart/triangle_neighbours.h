// Internal: triangle adjacency across edges, for walking on the mesh
// (streamlines) and finding silhouette edges.
#pragma once
#include <algorithm>
#include <cstdint>
#include <tuple>
#include <vector>

#include "surfvol/mesh.h"

namespace surfvol::detail {

// 3 per triangle: the triangle across the edge opposite corner i, or -1 for
// boundary and non-manifold edges (more than two triangles).
inline std::vector<int32_t> triangle_neighbours(MeshView mesh) {
  struct EdgeRec {
    int32_t a, b, t, corner;
  };
  const std::size_t m = mesh.num_triangles();
  std::vector<EdgeRec> edges;
  edges.reserve(3 * m);
  for (std::size_t t = 0; t < m; ++t)
    for (int i = 0; i < 3; ++i) {
      const int32_t u = mesh.triangles[3 * t + std::size_t(i + 1) % 3], w = mesh.triangles[3 * t + std::size_t(i + 2) % 3];
      edges.push_back({std::min(u, w), std::max(u, w), int32_t(t), i});
    }
  std::sort(edges.begin(), edges.end(),
            [](const EdgeRec& l, const EdgeRec& r) { return std::tie(l.a, l.b, l.t) < std::tie(r.a, r.b, r.t); });
  std::vector<int32_t> across(3 * m, -1);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].a == edges[i].a && edges[j].b == edges[i].b) ++j;
    if (j - i == 2) {
      across[3 * std::size_t(edges[i].t) + std::size_t(edges[i].corner)] = edges[i + 1].t;
      across[3 * std::size_t(edges[i + 1].t) + std::size_t(edges[i + 1].corner)] = edges[i].t;
    }
    i = j;
  }
  return across;
}

}  // namespace surfvol::detail
