// Ray casting of the trilinear comparison model (thesis 8.5, 8.6.4): the
// traversal and image loop of the super spline's caster (ray_traversal.h),
// with a cubic per cell instead of a quadratic per tetrahedron.
#include <algorithm>
#include <cmath>
#include <string>

#include "surfvol/raycast.h"
#include "volume/ray_traversal.h"

namespace surfvol {
namespace {

using Cubic = std::array<double, 4>;  // c0 + c1 τ + c2 τ² + c3 τ³

Cubic times_linear(const Cubic& p, double a, double b) {  // p (a + b τ), degree stays <= 3 here
  return {p[0] * a, p[1] * a + p[0] * b, p[2] * a + p[1] * b, p[3] * a + p[2] * b};
}

double eval(const Cubic& p, double t) { return ((p[3] * t + p[2]) * t + p[1]) * t + p[0]; }
double slope(const Cubic& p, double t) { return (3 * p[3] * t + 2 * p[2]) * t + p[1]; }

// The first root of p in [0, T], or -1: p is monotone between the roots of
// p', so each piece holds at most one root, bracketed by a sign change and
// found by Newton steps that fall back to bisection outside the bracket.
SURFVOL_INLINE inline double first_cubic_root(const Cubic& p, double T) {
  // The convex hull test of the cubic's Bernstein coefficients on [0, T], as
  // the spline caster's first_root does for its quadratics: cells whose
  // range holds iso are often crossed where the cubic keeps one sign.
  const double d1 = p[1] * T, d2 = p[2] * T * T, d3 = p[3] * T * T * T;
  const double b0 = p[0], b1 = b0 + d1 / 3, b2 = b1 + (d1 + d2) / 3, b3 = b0 + d1 + d2 + d3;
  if ((b0 > 0 && b1 > 0 && b2 > 0 && b3 > 0) || (b0 < 0 && b1 < 0 && b2 < 0 && b3 < 0)) return -1;
  double breaks[4] = {0, 0, 0, T};
  int m = 1;
  // p'(τ) = p1 + 2 p2 τ + 3 p3 τ², stable roots.
  const double a = 3 * p[3], b = 2 * p[2], c = p[1];
  if (a != 0) {
    const double disc = b * b - 4 * a * c;
    if (disc > 0) {
      const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
      double r[2] = {q / a, q != 0 ? c / q : q / a};
      if (r[0] > r[1]) std::swap(r[0], r[1]);
      for (double x : r)
        if (x > 0 && x < T) breaks[m++] = x;
    }
  } else if (b != 0) {
    const double x = -c / b;
    if (x > 0 && x < T) breaks[m++] = x;
  }
  breaks[m++] = T;
  for (int s = 0; s + 1 < m; ++s) {
    double lo = breaks[s], hi = breaks[s + 1];
    double flo = eval(p, lo), fhi = eval(p, hi);
    if (flo == 0) return lo;
    if ((flo > 0) == (fhi > 0) && fhi != 0) continue;
    double x = 0.5 * (lo + hi);
    for (int it = 0; it < 100 && hi - lo > 1e-13 * T; ++it) {
      const double fx = eval(p, x);
      if (fx == 0) return x;
      ((fx > 0) == (flo > 0) ? lo : hi) = x;
      const double d = slope(p, x), newton = d != 0 ? x - fx / d : lo - 1;
      x = newton > lo && newton < hi ? newton : 0.5 * (lo + hi);
    }
    return x;
  }
  return -1;
}

}  // namespace

template <>
SURFVOL_RAY_CLONES
RayHit CellRaycaster<Trilinear>::cast_in(const Vec3& origin, const Vec3& direction, double iso, bool skip,
                                         double t_max, const detail::GridBox& box) const {
  RayHit hit;
  double g0[3], gd[3], t_in, t_out;
  if (!detail::ray_in_grid(origin, direction, model_.domain_min(), model_.spacing(), box, t_max, g0, gd, t_in, t_out))
    return hit;
  auto in_cell = [&](const int* c, double t_a, double t_b) SURFVOL_INLINE {
    const auto v = model_.cell_corners(c[0], c[1], c[2]);
    // f = Σ c_m monomials of the local (x, y, z) in [0, 1]^3, with x = xa + τ dx, τ = t - t_a.
    const double c000 = v[0], c100 = v[1] - v[0], c010 = v[2] - v[0], c001 = v[4] - v[0];
    const double c110 = v[3] - v[1] - v[2] + v[0], c101 = v[5] - v[1] - v[4] + v[0], c011 = v[6] - v[2] - v[4] + v[0];
    const double c111 = v[7] - v[3] - v[5] - v[6] + v[1] + v[2] + v[4] - v[0];
    double xa[3];
    for (int a = 0; a < 3; ++a) xa[a] = g0[a] + t_a * gd[a] - c[a];
    const Cubic one{1, 0, 0, 0};
    const Cubic X = times_linear(one, xa[0], gd[0]), Y = times_linear(one, xa[1], gd[1]),
                Z = times_linear(one, xa[2], gd[2]);
    const Cubic XY = times_linear(X, xa[1], gd[1]), XZ = times_linear(X, xa[2], gd[2]),
                YZ = times_linear(Y, xa[2], gd[2]);
    const Cubic XYZ = times_linear(XY, xa[2], gd[2]);
    Cubic p{};
    for (int d = 0; d < 4; ++d)
      p[std::size_t(d)] =
          c100 * X[d] + c010 * Y[d] + c001 * Z[d] + c110 * XY[d] + c101 * XZ[d] + c011 * YZ[d] + c111 * XYZ[d];
    p[0] += c000 - iso;
    const double tau = first_cubic_root(p, t_b - t_a);
    if (tau < 0) return false;
    hit.hit = true;
    hit.t = t_a + tau;
    for (int d = 0; d < 3; ++d) hit.point[d] = origin[d] + hit.t * direction[d];
    const bb::ValueGradient g = model_.evaluate(hit.point);
    const double len = std::hypot(g.gradient[0], g.gradient[1], g.gradient[2]);
    for (int d = 0; d < 3; ++d) hit.normal[d] = len > 0 && std::isfinite(len) ? -g.gradient[d] / len : 0.0;
    return true;
  };
  detail::traverse_ranges(g0, gd, t_in, t_out, ranges_, iso, skip, in_cell);
  return hit;
}

}  // namespace surfvol
