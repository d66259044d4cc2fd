// Internal: the vertex normals a normal-based computation reads.
#pragma once
#include <span>
#include <vector>

#include "surfvol/mesh.h"

namespace surfvol::detail {

// The caller's vertex normals (3n, checked), or, when none are given,
// normals estimated with `weighting` and kept in `storage`.
inline std::span<const double> given_or_estimated_normals(MeshView mesh, std::span<const double> given,
                                                          NormalWeighting weighting, int threads,
                                                          std::vector<double>& storage) {
  if (!given.empty()) {
    validate_vertex_normals(mesh, given);
    return given;
  }
  storage = vertex_normals(mesh, weighting, threads);
  return storage;
}

}  // namespace surfvol::detail
