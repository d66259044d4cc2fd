// Exact iso-surface ray casting of the quadratic super spline, thesis
// Section 8.5: blocks and cubes by 3-d DDA (Amanatides & Woo 1987) over the
// min-max structure, tetrahedra by the ray's crossings with the six planes
// (7.11), the quadratic through w1, w, w2 per tetrahedron ((8.7)) and its
// first root ((8.8)).
#include "surfvol/raycast.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/parallel.h"
#include "surfvol/errors.h"

namespace surfvol {
namespace {

constexpr int kBlock = 8;  // cubes per block edge of the coarse min-max level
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

// 3-d DDA over cells of edge `cell` (grid units) along g0 + t gd, t in
// [t_in, t_out]: visit(cell index, t_a, t_b) in ray order; a true return stops it.
template <class Visit>
bool traverse(const double g0[3], const double gd[3], double t_in, double t_out, int cell, const std::array<int, 3>& count,
              const Visit& visit) {
  int idx[3], step[3];
  double t_next[3], t_delta[3];
  for (int a = 0; a < 3; ++a) {
    const double p = (g0[a] + t_in * gd[a]) / cell;
    int i = int(std::floor(p));
    if (gd[a] < 0 && p == double(i)) --i;  // on a boundary, moving down: the lower cell
    idx[a] = std::clamp(i, 0, count[a] - 1);
    step[a] = gd[a] > 0 ? 1 : -1;
    if (gd[a] == 0) {
      t_next[a] = kInf;
      t_delta[a] = kInf;
    } else {
      const double boundary = double(idx[a] + (gd[a] > 0 ? 1 : 0)) * cell;
      t_next[a] = (boundary - g0[a]) / gd[a];
      t_delta[a] = cell / std::abs(gd[a]);
    }
  }
  double t = t_in;
  while (true) {
    const int axis = t_next[0] <= t_next[1] && t_next[0] <= t_next[2] ? 0 : t_next[1] <= t_next[2] ? 1 : 2;
    const double t_b = std::min(t_next[axis], t_out);
    if (t_b >= t && visit(idx, t, t_b)) return true;
    if (t_b >= t_out) return false;
    t = t_b;
    idx[axis] += step[axis];
    if (idx[axis] < 0 || idx[axis] >= count[axis]) return false;
    t_next[axis] += t_delta[axis];
  }
}

Vec3 normalized(const Vec3& v) {
  const double l = std::hypot(v[0], v[1], v[2]);
  return {v[0] / l, v[1] / l, v[2] / l};
}
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

}  // namespace

SuperSplineRaycaster::SuperSplineRaycaster(const SuperSpline& spline, int threads)
    : spline_(spline), ranges_(coefficient_ranges(spline, threads)) {
  const auto n = spline.num_cubes();
  for (int a = 0; a < 3; ++a) blocks_[a] = (n[a] + kBlock - 1) / kBlock;
  const std::size_t count = std::size_t(blocks_[0]) * std::size_t(blocks_[1]) * std::size_t(blocks_[2]);
  block_min_.assign(count, std::numeric_limits<float>::infinity());
  block_max_.assign(count, -std::numeric_limits<float>::infinity());
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const std::size_t c = std::size_t(i) + std::size_t(n[0]) * (std::size_t(j) + std::size_t(n[1]) * std::size_t(k));
        const std::size_t b = std::size_t(i / kBlock) +
                              std::size_t(blocks_[0]) * (std::size_t(j / kBlock) + std::size_t(blocks_[1]) * std::size_t(k / kBlock));
        block_min_[b] = std::min(block_min_[b], ranges_.min[c]);
        block_max_[b] = std::max(block_max_[b], ranges_.max[c]);
      }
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
    if (!std::isfinite(g0[a]) || !std::isfinite(gd[a])) return hit;
    if (gd[a] == 0) {
      if (g0[a] < 0 || g0[a] > n[a]) return hit;
      continue;
    }
    double t1 = (0 - g0[a]) / gd[a], t2 = (n[a] - g0[a]) / gd[a];
    if (t1 > t2) std::swap(t1, t2);
    t_in = std::max(t_in, t1);
    t_out = std::min(t_out, t2);
  }
  if (!(t_in <= t_out)) return hit;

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
  traverse(g0, gd, t_in, t_out, kBlock, blocks_, [&](const int* b, double tb_a, double tb_b) {
    const std::size_t block = std::size_t(b[0]) + std::size_t(blocks_[0]) * (std::size_t(b[1]) + std::size_t(blocks_[1]) * std::size_t(b[2]));
    if (skip && !block_may_hit(block, iso)) return false;
    return traverse(g0, gd, tb_a, tb_b, 1, n, [&](const int* c, double t_a, double t_b) {
      const std::size_t cube = std::size_t(c[0]) + std::size_t(n[0]) * (std::size_t(c[1]) + std::size_t(n[1]) * std::size_t(c[2]));
      if (skip && !cube_may_hit(cube, iso)) return false;
      return in_cube({c[0], c[1], c[2]}, t_a, t_b);
    });
  });
  return hit;
}

RaycastImage SuperSplineRaycaster::render(const RaycastOptions& o) const {
  const Camera& cam = o.camera;
  if (cam.width < 1 || cam.height < 1) throw InvalidInput("camera width and height must be >= 1");
  if (!(cam.fov_y_degrees > 0 && cam.fov_y_degrees < 180)) throw InvalidInput("camera fov_y_degrees must be in (0, 180)");
  if (!std::isfinite(o.iso)) throw InvalidInput("iso-value must be finite");
  const Vec3 view{cam.target[0] - cam.eye[0], cam.target[1] - cam.eye[1], cam.target[2] - cam.eye[2]};
  if (!(std::hypot(view[0], view[1], view[2]) > 0)) throw InvalidInput("camera eye and target must differ");
  const Vec3 forward = normalized(view);
  const Vec3 side = cross(forward, cam.up);
  if (!(std::hypot(side[0], side[1], side[2]) > 1e-12)) throw InvalidInput("camera up must not be parallel to the view");
  const Vec3 right = normalized(side), up = cross(right, forward);
  const double tan_half = std::tan(0.5 * cam.fov_y_degrees * M_PI / 180), aspect = double(cam.width) / cam.height;

  RaycastImage img;
  img.width = cam.width;
  img.height = cam.height;
  const std::size_t pixels = std::size_t(cam.width) * std::size_t(cam.height);
  img.rgb.assign(3 * pixels, 0.0f);
  img.depth.assign(pixels, std::numeric_limits<float>::infinity());
  img.normals.assign(3 * pixels, 0.0f);
  const int tiles_x = (cam.width + 7) / 8, tiles_y = (cam.height + 7) / 8;
  detail::parallel_for(
      std::size_t(tiles_x) * std::size_t(tiles_y), o.threads,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t tile = begin; tile < end; ++tile) {
          const int x0 = int(tile % std::size_t(tiles_x)) * 8, y0 = int(tile / std::size_t(tiles_x)) * 8;
          for (int y = y0; y < std::min(y0 + 8, cam.height); ++y)
            for (int x = x0; x < std::min(x0 + 8, cam.width); ++x) {
              const double px = (2 * (x + 0.5) / cam.width - 1) * tan_half * aspect;
              const double py = (1 - 2 * (y + 0.5) / cam.height) * tan_half;
              const Vec3 dir = normalized({forward[0] + px * right[0] + py * up[0], forward[1] + px * right[1] + py * up[1],
                                           forward[2] + px * right[2] + py * up[2]});
              const std::size_t p = std::size_t(y) * std::size_t(cam.width) + std::size_t(x);
              const RayHit h = cast(cam.eye, dir, o.iso, o.skip_empty_space);
              float* rgb = &img.rgb[3 * p];
              if (!h.hit) {
                for (int c = 0; c < 3; ++c) rgb[c] = float(o.shading.background[c]);
                continue;
              }
              img.depth[p] = float(h.t);
              for (int c = 0; c < 3; ++c) img.normals[3 * p + std::size_t(c)] = float(h.normal[c]);
              // Phong with a headlight, two-sided: the normal is turned towards the viewer.
              const Vec3 to_eye{-dir[0], -dir[1], -dir[2]};
              const double facing = dot(h.normal, to_eye);
              const double nl = std::abs(facing);
              const double spec = std::pow(std::max(0.0, 2 * nl * nl - 1), o.shading.shininess);  // (r·v) for l = v
              for (int c = 0; c < 3; ++c)
                rgb[c] = float(std::clamp(o.shading.colour[c] * (o.shading.ambient + o.shading.diffuse * nl) +
                                              o.shading.specular * spec,
                                          0.0, 1.0));
            }
        }
      },
      o.progress);
  for (float d : img.depth) img.hits += std::isfinite(d);
  return img;
}

}  // namespace surfvol
