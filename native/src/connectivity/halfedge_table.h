// Internal: the half-edge structure of a flat triangle array, as the
// connectivity encoder needs it, and the manifold checks it relies on.
//
// Half-edge h = 3 * triangle + k runs from corner k to corner (k + 1) % 3 of
// its triangle, so it needs no storage of its own: only the twin (the
// opposite half-edge in the neighbouring triangle, -1 on the boundary).
// Built from the per-vertex corner lists in O(sum of squared valences),
// which beats hashing for the valences of real meshes and allocates nothing
// per edge. OpenMesh would do the same navigation, but building its kernel
// costs more than the whole encoder (the issue asks for >= 5 M triangles/s).
#pragma once
#include <cstdint>
#include <vector>

#include "surfvol/mesh.h"

namespace surfvol::detail {

// The next and previous half-edge in h's triangle (h >= 0: the unsigned
// remainder is cheaper, and the decoders turn around vertices at every corner).
inline int32_t next_halfedge(int32_t h) { return uint32_t(h) % 3 == 2 ? h - 2 : h + 1; }
inline int32_t prev_halfedge(int32_t h) { return uint32_t(h) % 3 == 0 ? h + 2 : h - 1; }

struct HalfedgeTable {
  std::vector<int32_t> twin;     // 3m, -1 on the boundary

  // Throws InvalidInput unless the mesh is an oriented manifold: no triangle
  // with a repeated vertex, no edge used twice in the same direction (a
  // non-manifold edge or inconsistently oriented neighbours), one fan of
  // triangles around every vertex. Each message names the element.
  explicit HalfedgeTable(MeshView mesh);
};

}  // namespace surfvol::detail
