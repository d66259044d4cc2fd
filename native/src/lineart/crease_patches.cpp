// Crease patches for the fishbone segmentation (thesis 3.5.2: regions are
// bounded by silhouettes *and feature lines*). See fishbone_hatching.h.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "common/vec3.h"
#include "lineart/triangle_neighbours.h"
#include "surfvol/errors.h"
#include "surfvol/fishbone_hatching.h"

namespace surfvol {
using detail::V3;

std::vector<int32_t> crease_patches(MeshView mesh, double crease_degrees) {
  validate_mesh(mesh);
  if (!(crease_degrees > 0 && crease_degrees <= 180))
    throw InvalidInput("crease_patches: crease_degrees must be in (0, 180], got " + std::to_string(crease_degrees));
  const std::size_t m = mesh.num_triangles();
  std::vector<V3> normal(m);
  for (std::size_t t = 0; t < m; ++t) {
    const auto at = [&](int k) { return detail::vec3_at(mesh.positions, std::size_t(mesh.triangles[3 * t + std::size_t(k)])); };
    const V3 n = (at(1) - at(0)).cross(at(2) - at(0));
    normal[t] = n.norm() > 0 ? V3(n.normalized()) : V3::Zero();
  }
  const std::vector<int32_t> across = detail::triangle_neighbours(mesh);
  // Joined across an edge where the face normals turn by less than the crease
  // angle; a degenerate triangle (zero normal) joins its neighbours, so slivers
  // do not cut a smooth patch.
  const double cos_crease = std::cos(crease_degrees * M_PI / 180);
  std::vector<int32_t> patch(m, -1), stack;
  int32_t count = 0;
  for (std::size_t seed = 0; seed < m; ++seed) {
    if (patch[seed] >= 0) continue;
    patch[seed] = count;
    stack.assign(1, int32_t(seed));
    while (!stack.empty()) {
      const auto t = std::size_t(stack.back());
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const int32_t u = across[3 * t + std::size_t(k)];
        if (u < 0 || patch[std::size_t(u)] >= 0) continue;
        const bool degenerate = normal[t].isZero() || normal[std::size_t(u)].isZero();
        if (!degenerate && normal[t].dot(normal[std::size_t(u)]) < cos_crease) continue;
        patch[std::size_t(u)] = count;
        stack.push_back(u);
      }
    }
    ++count;
  }
  return patch;
}

}  // namespace surfvol
