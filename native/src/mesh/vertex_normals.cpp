// Vertex normals from triangle normals: area weights (Taubin 1995, the
// thesis' choice) or corner-angle weights (Thürmer & Wüthrich 1998).
#include <cmath>
#include <string>

#include "common/parallel.h"
#include "common/vec3.h"
#include "common/vertex_corners.h"
#include "surfvol/errors.h"
#include "surfvol/mesh.h"

namespace surfvol {
using detail::V3;

namespace {

V3 normalized_or_zero(const V3& v) {
  const double len = v.norm();
  return len > 0 ? V3(v / len) : V3::Zero();
}

// Contribution of triangle corner c (triangle c/3, corner c%3) to its vertex.
V3 corner_contribution(MeshView mesh, uint32_t c, NormalWeighting weighting) {
  const std::size_t t = c / 3, k = c % 3;
  const V3 x0 = detail::vec3_at(mesh.positions, std::size_t(mesh.triangles[3 * t + k]));
  const V3 x1 = detail::vec3_at(mesh.positions, std::size_t(mesh.triangles[3 * t + (k + 1) % 3]));
  const V3 x2 = detail::vec3_at(mesh.positions, std::size_t(mesh.triangles[3 * t + (k + 2) % 3]));
  const V3 e1 = x1 - x0, e2 = x2 - x0;
  const V3 m = e1.cross(e2);  // |m| = twice the area: area weighting for free
  if (weighting == NormalWeighting::Area) return m;
  const double angle = std::atan2(m.norm(), e1.dot(e2));
  return angle * normalized_or_zero(m);
}

}  // namespace

std::vector<double> vertex_normals(MeshView mesh, NormalWeighting weighting, int threads) {
  validate_mesh(mesh);
  return detail::vertex_normals(mesh, detail::VertexCorners(mesh), weighting, threads);
}

std::vector<double> detail::vertex_normals(MeshView mesh, const VertexCorners& vc, NormalWeighting weighting,
                                           int threads) {
  std::vector<double> normals(mesh.positions.size());
  detail::parallel_for(mesh.num_vertices(), threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
      V3 sum = V3::Zero();
      for (uint32_t i = vc.offsets[v]; i < vc.offsets[v + 1]; ++i) sum += corner_contribution(mesh, vc.corners[i], weighting);
      detail::store_vec3(normals, v, normalized_or_zero(sum));
    }
  });
  return normals;
}

std::vector<double> vertex_normals_from_corners(MeshView mesh, std::span<const double> corner_normals) {
  validate_mesh(mesh);
  if (corner_normals.size() != 3 * mesh.triangles.size())
    throw InvalidInput("corner normals must hold 3 values per triangle corner (" +
                       std::to_string(3 * mesh.triangles.size()) + " values), got " +
                       std::to_string(corner_normals.size()));
  std::vector<V3> sums(mesh.num_vertices(), V3::Zero());
  for (std::size_t c = 0; c < mesh.triangles.size(); ++c) {
    const V3 n = detail::vec3_at(corner_normals, c);
    if (!n.allFinite()) throw InvalidInput("corner normal " + std::to_string(c) + " has a non-finite component");
    sums[std::size_t(mesh.triangles[c])] += n;
  }
  std::vector<double> normals(mesh.positions.size());
  for (std::size_t v = 0; v < sums.size(); ++v) detail::store_vec3(normals, v, normalized_or_zero(sums[v]));
  return normals;
}

}  // namespace surfvol
