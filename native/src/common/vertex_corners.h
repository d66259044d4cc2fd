// Internal: for every vertex the list of triangle corners that reference it
// (corner c = 3 * triangle + k), in compressed-row form. Built by a counting
// sort in O(n + m); this is what lets per-vertex averages be gathered in
// parallel without atomics.
#pragma once
#include <cstdint>
#include <vector>

#include "surfvol/mesh.h"

namespace surfvol::detail {

struct VertexCorners {
  std::vector<uint32_t> offsets;  // n + 1
  std::vector<uint32_t> corners;  // 3m

  explicit VertexCorners(MeshView mesh) : offsets(mesh.num_vertices() + 1, 0), corners(mesh.triangles.size()) {
    for (int32_t v : mesh.triangles) ++offsets[std::size_t(v) + 1];
    for (std::size_t v = 0; v < mesh.num_vertices(); ++v) offsets[v + 1] += offsets[v];
    std::vector<uint32_t> fill(offsets.begin(), offsets.end() - 1);
    for (std::size_t c = 0; c < mesh.triangles.size(); ++c) corners[fill[std::size_t(mesh.triangles[c])]++] = uint32_t(c);
  }
};

// vertex_normals() for a mesh already validated and with its corner table
// built, so that callers which need the table anyway build it once.
std::vector<double> vertex_normals(MeshView mesh, const VertexCorners& vc, NormalWeighting weighting, int threads);

}  // namespace surfvol::detail
