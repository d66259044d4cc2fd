// Ray casting of the piecewise linear model on the type-6 partition (thesis
// 8.6.3): the traversal of the other casters (ray_traversal.h) over the
// sample cells, the ray's pieces in a cell's tetrahedra (type6_ray_pieces.h),
// and on each piece the exact root of a linear function.
#include <cmath>
#include <optional>

#include "surfvol/raycast.h"
#include "volume/ray_traversal.h"
#include "volume/type6_ray_pieces.h"

namespace surfvol {

template <>
SURFVOL_RAY_CLONES
RayHit CellRaycaster<LinearType6>::cast_in(const Vec3& origin, const Vec3& direction, double iso, bool skip,
                                           double t_max, const detail::GridBox& box) const {
  RayHit hit;
  // Grid coordinates: cell c spans [c, c + 1] on each axis, its local coordinates are centred.
  double g0[3], gd[3], t_in, t_out;
  if (!detail::ray_in_grid(origin, direction, model_.domain_min(), model_.spacing(), box, t_max, g0, gd, t_in, t_out))
    return hit;
  std::optional<detail::Type6RayPlanes> planes;  // set up at the first cell that may hold iso
  auto in_cell = [&](const int* c, double t_a, double t_b) SURFVOL_INLINE {
    if (!planes) planes.emplace(gd);
    const auto corners = model_.cell_corners(c[0], c[1], c[2]);
    const Vec3 origin_local{g0[0] - (c[0] + 0.5), g0[1] - (c[1] + 0.5), g0[2] - (c[2] + 0.5)};
    // The value at the end of the previous piece, the next one's start (the
    // model is C0; one value per point keeps a root on a face from being lost).
    double carried = NAN;
    return detail::for_each_type6_piece(*planes, origin_local, t_a, t_b,
                                        [&](int tet, double s0, double s1) SURFVOL_INLINE {
      if (tet < 0) {
        carried = NAN;
        return false;
      }
      const auto f = LinearType6::tetrahedron_values(corners, tet);
      auto value_at = [&](double t) {
        const auto l = type6::barycentric_in_cube(tet, origin_local[0] + t * gd[0], origin_local[1] + t * gd[1],
                                                  origin_local[2] + t * gd[2]);
        return l[0] * f[0] + l[1] * f[1] + l[2] * f[2] + l[3] * f[3] - iso;
      };
      const double w1 = std::isnan(carried) ? value_at(s0) : carried, w2 = value_at(s1);
      carried = w2;
      if ((w1 > 0 && w2 > 0) || (w1 < 0 && w2 < 0)) return false;
      const double tau = w1 == 0 ? 0 : w1 / (w1 - w2);
      hit.hit = true;
      hit.t = s0 + tau * (s1 - s0);
      for (int d = 0; d < 3; ++d) hit.point[d] = origin[d] + hit.t * direction[d];
      const Vec3 g = model_.tetrahedron_gradient(f, tet);
      const double len = std::hypot(g[0], g[1], g[2]);
      for (int d = 0; d < 3; ++d) hit.normal[d] = len > 0 ? -g[d] / len : 0.0;
      return true;
    });
  };
  detail::traverse_ranges(g0, gd, t_in, t_out, ranges_, iso, skip, in_cell);
  return hit;
}

}  // namespace surfvol
