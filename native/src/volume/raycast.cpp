// Exact iso-surface ray casting of the quadratic super spline, thesis
// Section 8.5: blocks and cubes by 3-d DDA (ray_traversal.h) over the
// min-max structure, tetrahedra by the ray's crossings with the six planes
// (7.11), the quadratic through w1, w, w2 per tetrahedron ((8.7)) and its
// first root ((8.8)).
#include "surfvol/raycast.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "surfvol/errors.h"
#include "volume/ray_traversal.h"

namespace surfvol {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The smallest τ in [0, 1] where the quadratic with Bernstein coefficients
// b0, b1, b2 on [0, 1] vanishes, or -1. Power form α τ² + β τ + γ as in
// (8.7); roots by the cancellation-free pair q/α and γ/q, the "numerically
// stable" switch of Section 8.5.
double first_root(double b0, double b1, double b2) {
  if ((b0 > 0 && b1 > 0 && b2 > 0) || (b0 < 0 && b1 < 0 && b2 < 0)) return -1;  // convex hull
  if (b0 == 0) return 0;
  const double alpha = b0 - 2 * b1 + b2, beta = 2 * (b1 - b0), gamma = b0;
  const double scale = std::abs(b0) + std::abs(b1) + std::abs(b2);
  constexpr double slack = 1e-12;  // roots a rounding error outside [0, 1] belong to this segment
  auto in_range = [&](double r) { return r >= -slack && r <= 1 + slack; };
  if (std::abs(alpha) <= 1e-12 * scale) {
    if (beta == 0) return -1;
    const double r = -gamma / beta;
    return in_range(r) ? std::clamp(r, 0.0, 1.0) : -1;
  }
  const double disc = beta * beta - 4 * alpha * gamma;
  if (disc < 0) return -1;
  const double q = -0.5 * (beta + std::copysign(std::sqrt(disc), beta));
  double best = 2;
  for (double r : {q / alpha, q != 0 ? gamma / q : q / alpha})
    if (in_range(r)) best = std::min(best, r);
  return best <= 1 + slack ? std::clamp(best, 0.0, 1.0) : -1;
}

}  // namespace

SuperSplineRaycaster::SuperSplineRaycaster(const SuperSpline& spline, int threads)
    : spline_(spline), ranges_(coefficient_ranges(spline, threads)) {
  detail::BlockRanges blocks = detail::block_ranges(spline.num_cubes(), ranges_.min, ranges_.max);
  blocks_ = blocks.blocks;
  block_min_ = std::move(blocks.min);
  block_max_ = std::move(blocks.max);
}

bool SuperSplineRaycaster::cube_may_hit(std::size_t c, double iso) const {
  return double(ranges_.min[c]) <= iso && iso <= double(ranges_.max[c]);
}

bool SuperSplineRaycaster::block_may_hit(std::size_t b, double iso) const {
  return double(block_min_[b]) <= iso && iso <= double(block_max_[b]);
}

RayHit SuperSplineRaycaster::cast(const Vec3& origin, const Vec3& direction, double iso, bool skip, double t_max) const {
  if (!std::isfinite(iso)) throw InvalidInput("iso-value must be finite");
  RayHit hit;
  const auto n = spline_.num_cubes();
  const Vec3 lo = spline_.domain_min(), h = spline_.spacing();
  // Grid coordinates: cube c spans [c, c + 1] on each axis.
  double g0[3], gd[3], t_in = 0, t_out = t_max;
  for (int a = 0; a < 3; ++a) {
    g0[a] = (origin[a] - lo[a]) / h[a];
    gd[a] = direction[a] / h[a];
  }
  if (!detail::clip_to_grid(g0, gd, n, t_in, t_out)) return hit;

  double a[65];
  auto local_at = [&](const std::array<int, 3>& c, double t) {
    return Vec3{g0[0] + t * gd[0] - (c[0] + 0.5), g0[1] + t * gd[1] - (c[1] + 0.5), g0[2] + t * gd[2] - (c[2] + 0.5)};
  };
  auto value = [&](int tet, const double* coeff, const Vec3& l) {
    const auto lambda = type6::barycentric_in_cube(tet, l[0], l[1], l[2]);
    return bb::de_casteljau_value_and_derivatives<2>(coeff, lambda.data()).value;
  };
  // The tetrahedra of one cube along [t_a, t_b]: split at the six planes (7.11).
  auto in_cube = [&](const std::array<int, 3>& c, double t_a, double t_b) {
    spline_.cube_coefficients(c[0], c[1], c[2], a);
    const Vec3 l0 = local_at(c, 0);
    double cuts[8];
    int m = 0;
    cuts[m++] = t_a;
    constexpr int planes[6][3] = {{0, 1, 1}, {0, 1, -1}, {0, 2, 1}, {0, 2, -1}, {1, 2, 1}, {1, 2, -1}};
    for (const auto& P : planes) {
      const double at0 = l0[P[0]] + P[2] * l0[P[1]], rate = gd[P[0]] + P[2] * gd[P[1]];
      if (rate == 0) continue;
      const double t = -at0 / rate;
      if (t > t_a && t < t_b) cuts[m++] = t;
    }
    // At most six crossings: insertion sort.
    for (int i = 2; i < m; ++i)
      for (int j = i; j > 1 && cuts[j] < cuts[j - 1]; --j) std::swap(cuts[j], cuts[j - 1]);
    cuts[m++] = t_b;
    for (int s = 0; s + 1 < m; ++s) {
      const double s0 = cuts[s], s1 = cuts[s + 1];
      if (!(s1 > s0)) continue;
      const double mid = 0.5 * (s0 + s1);
      const Vec3 lm = local_at(c, mid);
      const int tet = type6::locate_tetrahedron(lm[0], lm[1], lm[2]);
      double coeff[10];
      double lo_c = kInf, hi_c = -kInf;
      for (int q = 0; q < 10; ++q) {
        coeff[q] = a[type6::q2::kTetrahedronCoefficients[std::size_t(tet)][std::size_t(q)]];
        lo_c = std::min(lo_c, coeff[q]);
        hi_c = std::max(hi_c, coeff[q]);
      }
      if (lo_c > iso || hi_c < iso) continue;  // convex hull test per tetrahedron
      // (8.7): the quadratic through w1, w, w2 at s0, mid, s1, in Bernstein form on [s0, s1].
      const double w1 = value(tet, coeff, local_at(c, s0)) - iso, w = value(tet, coeff, lm) - iso,
                   w2 = value(tet, coeff, local_at(c, s1)) - iso;
      const double tau = first_root(w1, 2 * w - 0.5 * (w1 + w2), w2);
      if (tau < 0) continue;
      hit.hit = true;
      hit.t = s0 + tau * (s1 - s0);
      for (int d = 0; d < 3; ++d) hit.point[d] = origin[d] + hit.t * direction[d];
      const bb::ValueGradient g = evaluate_cube_piece(a, tet, local_at(c, hit.t), h);
      const double len = std::hypot(g.gradient[0], g.gradient[1], g.gradient[2]);
      for (int d = 0; d < 3; ++d) hit.normal[d] = len > 0 ? -g.gradient[d] / len : 0.0;
      return true;
    }
    return false;
  };
  detail::traverse(g0, gd, t_in, t_out, detail::kRayBlock, blocks_, [&](const int* b, double tb_a, double tb_b) {
    const std::size_t block = std::size_t(b[0]) + std::size_t(blocks_[0]) * (std::size_t(b[1]) + std::size_t(blocks_[1]) * std::size_t(b[2]));
    if (skip && !block_may_hit(block, iso)) return false;
    return detail::traverse(g0, gd, tb_a, tb_b, 1, n, [&](const int* c, double t_a, double t_b) {
      const std::size_t cube = std::size_t(c[0]) + std::size_t(n[0]) * (std::size_t(c[1]) + std::size_t(n[1]) * std::size_t(c[2]));
      if (skip && !cube_may_hit(cube, iso)) return false;
      return in_cube({c[0], c[1], c[2]}, t_a, t_b);
    });
  });
  return hit;
}

RaycastImage SuperSplineRaycaster::render(const RaycastOptions& o) const {
  return detail::render_image(o, [&](const Vec3& eye, const Vec3& dir) { return cast(eye, dir, o.iso, o.skip_empty_space); });
}

}  // namespace surfvol
