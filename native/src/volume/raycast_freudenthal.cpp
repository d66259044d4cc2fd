// Ray casting of quadratic C0 interpolation on the Freudenthal partition
// (thesis 8.6.3): the traversal of the other casters (ray_traversal.h) over
// the model's cubes of 2 x 2 x 2 samples, the ray's pieces in a cube's 6
// tetrahedra, and on each piece the exact first root of its quadratic, as
// the super spline's caster finds it ((8.7), (8.8)).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "surfvol/raycast.h"
#include "volume/quadratic_piece.h"
#include "volume/ray_traversal.h"

namespace surfvol {
namespace {

// The six tetrahedra of a cube: one per order of the axes (FreudenthalQuadratic::tetrahedron_order).
constexpr std::array<std::array<int, 3>, 6> kOrders{{{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};

}  // namespace

template <>
CellRaycaster<FreudenthalQuadratic>::CellRaycaster(const FreudenthalQuadratic& model, int threads)
    : model_(model) {
  ranges_ = detail::range_bricks(model.num_cubes(), threads, [&](int j, int k, float* lo, float* hi) {
    for (int i = 0; i < model.num_cubes()[0]; ++i) {
      double low = std::numeric_limits<double>::infinity(), high = -low;
      for (const auto& order : kOrders)
        for (const double a : model.tetrahedron_coefficients(i, j, k, order)) {
          low = std::min(low, a);
          high = std::max(high, a);
        }
      lo[i] = detail::float_at_most(low);
      hi[i] = -detail::float_at_most(-high);
    }
  });
}

template <>
SURFVOL_RAY_CLONES
RayHit CellRaycaster<FreudenthalQuadratic>::cast_in(const Vec3& origin, const Vec3& direction, double iso,
                                                    bool skip, double t_max, const detail::GridBox& box) const {
  RayHit hit;
  // Grid coordinates in cubes (2 samples wide): cube c spans [c, c + 1] on each axis.
  const Vec3& h = model_.spacing();
  const Vec3 cube_size{2 * h[0], 2 * h[1], 2 * h[2]};
  double g0[3], gd[3], t_in, t_out;
  if (!detail::ray_in_grid(origin, direction, model_.domain_min(), cube_size, box, t_max, g0, gd, t_in, t_out))
    return hit;
  auto in_cube = [&](const int* c, double t_a, double t_b) SURFVOL_INLINE {
    // Local coordinates u = u0 + t gd; the tetrahedron changes where two of them are equal.
    const double u0[3] = {g0[0] - c[0], g0[1] - c[1], g0[2] - c[2]};
    auto u_at = [&](double t) {
      return std::array<double, 3>{u0[0] + t * gd[0], u0[1] + t * gd[1], u0[2] + t * gd[2]};
    };
    double cuts[5] = {t_a, t_b, t_b, t_b, t_b};
    int count = 1;
    constexpr int planes[3][2] = {{0, 1}, {1, 2}, {0, 2}};
    for (const auto& [p, q] : planes) {
      if (gd[p] == gd[q]) continue;  // parallel to the plane
      const double t = (u0[q] - u0[p]) / (gd[p] - gd[q]);
      if (t > t_a && t < t_b) cuts[count++] = t;
    }
    cuts[count] = t_b;
    std::sort(cuts + 1, cuts + count);
    // The value at the end of the previous piece, the next one's start (the
    // model is C0; one value per point keeps a root on a face from being lost).
    double carried = NAN;
    for (int s = 0; s < count; ++s) {
      const double s0 = cuts[s], s1 = cuts[s + 1];
      if (!(s1 > s0)) continue;
      // The piece's tetrahedron from the order of u at its middle, its
      // quadratic from the blossom (quadratic_piece.h).
      const std::array<int, 3> order = FreudenthalQuadratic::tetrahedron_order(u_at(0.5 * (s0 + s1)));
      const std::array<double, 10> a = model_.tetrahedron_coefficients(c[0], c[1], c[2], order);
      const std::array<double, 4> l0 = FreudenthalQuadratic::barycentric(order, u_at(s0)),
                                  l1 = FreudenthalQuadratic::barycentric(order, u_at(s1));
      double a1[4];
      detail::times_lambda(a.data(), l1, a1);
      double w1 = carried;
      if (std::isnan(carried)) {
        double a0[4];
        detail::times_lambda(a.data(), l0, a0);
        w1 = detail::dot4(l0, a0) - iso;
      }
      const double w2 = detail::dot4(l1, a1) - iso;
      carried = w2;
      const double tau = detail::first_root(w1, detail::dot4(l0, a1) - iso, w2);
      if (tau < 0) continue;
      hit.hit = true;
      hit.t = s0 + tau * (s1 - s0);
      for (int d = 0; d < 3; ++d) hit.point[d] = origin[d] + hit.t * direction[d];
      const bb::ValueGradient g = model_.evaluate(hit.point);
      const double len = std::hypot(g.gradient[0], g.gradient[1], g.gradient[2]);
      for (int d = 0; d < 3; ++d) hit.normal[d] = len > 0 && std::isfinite(len) ? -g.gradient[d] / len : 0.0;
      return true;
    }
    return false;
  };
  detail::traverse_ranges(g0, gd, t_in, t_out, ranges_, iso, skip, in_cube);
  return hit;
}

}  // namespace surfvol
