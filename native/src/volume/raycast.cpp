// Exact iso-surface ray casting of the quadratic super spline, thesis
// Section 8.5: blocks and cubes by 3-d DDA (ray_traversal.h) over the
// min-max structure, tetrahedra by the ray's crossings with the six planes
// (7.11), the quadratic through w1, w, w2 per tetrahedron ((8.7)) and its
// first root ((8.8)).
#include "surfvol/raycast.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>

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

// type6::locate_tetrahedron with the six plane sums as three SSE2 pairs
// (x ± y, x ± z, y ± z) and their signs gathered by movmskpd: the same sums
// and the same P >= 0 rule, so the same tetrahedron, in about a third of the
// scalar version's instructions (its six compare, set, shift and or chains
// were 43 instructions per piece).
int locate_tetrahedron(const Vec3& p) {
#if defined(__SSE2__)
  using Pair = double __attribute__((vector_size(16)));
  const Pair xx = {p[0], p[0]}, yy = {p[1], p[1]}, y_y = {p[1], -p[1]}, z_z = {p[2], -p[2]}, zero = {0, 0};
  const int code = __builtin_ia32_movmskpd(Pair(xx + y_y >= zero)) | __builtin_ia32_movmskpd(Pair(xx + z_z >= zero)) << 2 |
                   __builtin_ia32_movmskpd(Pair(yy + z_z >= zero)) << 4;
  return type6::detail::kLocationTable[std::size_t(code)];
#else
  return type6::locate_tetrahedron(p[0], p[1], p[2]);
#endif
}

// A direct-mapped cache of cube coefficients per thread: neighbouring rays
// (8 x 8 pixel tiles) cross the same cubes, and computing a cube's 65
// coefficients costs more than the rest of its visit. Tagged with the ray
// caster's id, so that a thread switching ray casters starts afresh.
// 512 slots (288 KiB per thread) stay in the L2 cache beside the min-max
// bricks; more slots hardly raise the hit rate (a cube is crossed by only
// the few rays through its footprint).
constexpr std::size_t kCacheSlots = 512;
std::atomic<uint64_t> next_caster_id{1};

// Tetrahedron t's quadratic in the cube's local coordinates x in
// [-1/2, 1/2]^3: q(x) = x^T M x + 2 h.x + c, M symmetric (m = m00 m11 m22
// m01 m02 m12), c = the centre coefficient a_vQ (every tetrahedron's vertex
// 0 is the cube centre, where λ = (1, 0, 0, 0)). With the ray's local
// points p0, p1 of a piece, u = M p1 + h gives both the end value
// q(p1) = p1.u + h.p1 + c and the blossom p0.u + h.p1 + c: 18
// multiplications from 9 contiguous numbers instead of two L-table
// barycentrics, a 10-coefficient gather and a de Casteljau step.
struct TetQuadratic {
  double m[6], h[3];
};

// From the 10 Bernstein–Bézier coefficients: q = λ^T A λ with A_ij the
// coefficient at (v_i + v_j) / 2 and λ = G x + (1, 0, 0, 0), G the rows
// ∇λ_i (entries 0, ±1, ±2), so M = G^T A G and h = G^T A e_0. One
// instance per tetrahedron: with G and the coefficient map known at compile
// time the zero terms drop out and ±1 factors become additions (a generic
// loop cost about 170 instructions per conversion, as much as 3 pieces).
template <int T>
TetQuadratic tet_quadratic(const double* a) {
  constexpr auto G = type6::detail::kBarycentricGradients[std::size_t(T)];
  constexpr auto map = type6::q2::kTetrahedronCoefficients[std::size_t(T)];
  constexpr int index[4][4] = {{0, 1, 2, 3}, {1, 4, 5, 6}, {2, 5, 7, 8}, {3, 6, 8, 9}};
  double ag[4][3];  // A G
#pragma GCC unroll 4
  for (int i = 0; i < 4; ++i)
#pragma GCC unroll 3
    for (int e = 0; e < 3; ++e) {
      double sum = 0;
#pragma GCC unroll 4
      for (int j = 0; j < 4; ++j)
        if (G[std::size_t(j)][std::size_t(e)] != 0)
          sum += a[map[std::size_t(index[i][j])]] * double(G[std::size_t(j)][std::size_t(e)]);
      ag[i][e] = sum;
    }
  TetQuadratic q;
  constexpr int pairs[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
#pragma GCC unroll 6
  for (int k = 0; k < 6; ++k) {
    double sum = 0;
#pragma GCC unroll 4
    for (int i = 0; i < 4; ++i)
      if (G[std::size_t(i)][std::size_t(pairs[k][0])] != 0)
        sum += double(G[std::size_t(i)][std::size_t(pairs[k][0])]) * ag[i][pairs[k][1]];
    q.m[k] = sum;
  }
  for (int d = 0; d < 3; ++d) q.h[d] = ag[0][d];
  return q;
}

template <std::size_t... T>
constexpr std::array<TetQuadratic (*)(const double*), sizeof...(T)> tet_quadratic_table(std::index_sequence<T...>) {
  return {&tet_quadratic<int(T)>...};
}
constexpr auto kTetQuadratic = tet_quadratic_table(std::make_index_sequence<type6::kTetrahedraPerCube>{});

// A cube's coefficients, and which of its tetrahedra pass the convex hull
// test for the iso-value last asked (bit t known: tested; bit t straddling:
// the 10 coefficients are not all on one side of iso, and quad[t] holds its
// quadratic). Tested when a ray first meets the tetrahedron: most of the 24
// are never met, and only the cache lines of the quadratics written are
// ever loaded. The tag and the test bits share the first cache line.
struct alignas(64) CachedCube {
  std::size_t tag;  // cube index + 1; 0: empty
  double iso;
  uint32_t known, straddling;
  std::array<double, 65> a;
  std::array<TetQuadratic, type6::kTetrahedraPerCube> quad;

  // Whether tetrahedron t passes the convex hull test for the entry's iso.
  bool straddles(int t) {
    const uint32_t bit = uint32_t(1) << t;
    if (!(known & bit)) {
      double lo = kInf, hi = -kInf;
      for (uint8_t q : type6::q2::kTetrahedronCoefficients[std::size_t(t)]) {
        lo = std::min(lo, a[q]);
        hi = std::max(hi, a[q]);
      }
      known |= bit;
      if (lo <= iso && iso <= hi) {
        straddling |= bit;
        quad[std::size_t(t)] = kTetQuadratic[std::size_t(t)](a.data());
      } else {
        straddling &= ~bit;
      }
    }
    return straddling & bit;
  }
};

struct CoefficientCache {
  uint64_t owner = 0;
  // Default-initialised: emptying a cache sets the tags only, the
  // quadratics (1.7 KiB per entry) are written when a tetrahedron is met.
  std::unique_ptr<CachedCube[]> entries;

  // The thread's cache for ray caster `id`, emptied when the thread moves on
  // to another one. Looked up once per ray: thread_local access costs a
  // call in position-independent code.
  static CoefficientCache& of_thread(uint64_t id) {
    thread_local CoefficientCache cache;
    if (cache.owner != id) {
      cache.owner = id;
      if (!cache.entries) cache.entries.reset(new CachedCube[kCacheSlots]);
      for (std::size_t i = 0; i < kCacheSlots; ++i) {
        cache.entries[i].tag = 0;
        cache.entries[i].iso = NAN;
      }
    }
    return cache;
  }

  CachedCube& get(const SuperSpline& spline, const int* c, std::size_t cube, double iso) {
    CachedCube& e = entries[(cube * 0x9E3779B97F4A7C15ull >> 55) & (kCacheSlots - 1)];
    if (e.tag != cube + 1) {
      spline.cube_coefficients(c[0], c[1], c[2], e.a);
      e.tag = cube + 1;
      e.known = 0;
    }
    if (!(e.iso == iso)) {
      e.iso = iso;
      e.known = 0;
    }
    return e;
  }
};

}  // namespace

SuperSplineRaycaster::SuperSplineRaycaster(const SuperSpline& spline, int threads)
    : spline_(spline), domain_min_(spline.domain_min()), id_(next_caster_id++) {
  const CubeRanges r = coefficient_ranges(spline, threads);
  ranges_ = detail::range_bricks(spline.num_cubes(), r.min, r.max);
}

RayHit SuperSplineRaycaster::cast(const Vec3& origin, const Vec3& direction, double iso, bool skip,
                                  double t_max) const {
  if (!std::isfinite(iso)) throw InvalidInput("iso-value must be finite");
  RayHit hit;
  const auto n = spline_.num_cubes();
  const Vec3& lo = domain_min_;
  const Vec3& h = spline_.spacing();
  // Grid coordinates: cube c spans [c, c + 1] on each axis.
  double g0[3], gd[3], t_in = 0, t_out = t_max;
  for (int a = 0; a < 3; ++a) {
    g0[a] = (origin[a] - lo[a]) / h[a];
    gd[a] = direction[a] / h[a];
  }
  if (!detail::clip_to_grid(g0, gd, n, t_in, t_out)) return hit;

  // The per-ray set-up of the cube visits waits for the first cube that may
  // hold iso: most rays cross only empty blocks and cubes, and six divisions
  // and a thread_local access cost as much as a short traversal.
  CoefficientCache* cache = nullptr;
  // The six planes (7.11) as local-coordinate pairs; their rates along the ray are fixed.
  constexpr int planes[6][3] = {{0, 1, 1}, {0, 1, -1}, {0, 2, 1}, {0, 2, -1}, {1, 2, 1}, {1, 2, -1}};
  double inverse_rate[6];
  // The tetrahedra of one cube along [t_a, t_b]: split at the six planes.
  auto in_cube = [&](const std::array<int, 3>& c, std::size_t cube, double t_a, double t_b) {
    if (!cache) {
      cache = &CoefficientCache::of_thread(id_);
      for (int p = 0; p < 6; ++p) {
        const double rate = gd[planes[p][0]] + planes[p][2] * gd[planes[p][1]];
        inverse_rate[p] = rate != 0 ? 1 / rate : NAN;  // parallel to the plane: no crossing (NaN compares false)
      }
    }
    CachedCube& entry = cache->get(spline_, c.data(), cube, iso);
    // The ray in local coordinates: o + t gd.
    const double o[3] = {g0[0] - (c[0] + 0.5), g0[1] - (c[1] + 0.5), g0[2] - (c[2] + 0.5)};
    auto local_at = [&](double t) { return Vec3{o[0] + t * gd[0], o[1] + t * gd[1], o[2] + t * gd[2]}; };
    // cuts[1..6]: the six crossings, those outside (t_a, t_b) moved to t_b
    // (NaN, no crossing, too), sorted by a network of min/max pairs. Both
    // steps are branch-free: which planes a ray crosses in a cube, and in
    // which order, is unpredictable, and an insertion sort's mispredicted
    // branches cost more than the network's 24 min/max operations.
    double cuts[8];
    cuts[0] = t_a;
    for (int p = 0; p < 6; ++p) {
      const double t = -(o[planes[p][0]] + planes[p][2] * o[planes[p][1]]) * inverse_rate[p];
      // t if t > t_a, else t_b, by a bit mask: GCC turns `t > t_a ? t : t_b` into a branch.
      const uint64_t keep = uint64_t(0) - uint64_t(t > t_a);
      const double after_entry =
          std::bit_cast<double>((std::bit_cast<uint64_t>(t) & keep) | (std::bit_cast<uint64_t>(t_b) & ~keep));
      cuts[p + 1] = std::min(t_b, after_entry);
    }
    // A 12-comparator network for six values: it sorts all 64 inputs of 0s
    // and 1s, hence every input (the 0-1 principle).
    constexpr int network[12][2] = {{1, 6}, {2, 4}, {3, 5}, {2, 3}, {4, 5}, {1, 4},
                                    {3, 6}, {1, 2}, {3, 4}, {5, 6}, {2, 3}, {4, 5}};
    for (const auto& [i, j] : network) {
      const double lo = std::min(cuts[i], cuts[j]), hi = std::max(cuts[i], cuts[j]);
      cuts[i] = lo;
      cuts[j] = hi;
    }
    cuts[7] = t_b;
    const double centre = entry.a[64] - iso;  // q's constant c, shifted by iso
    // The value at the end of the previous piece, reused as the next piece's
    // start (the spline is C0, and one value per point keeps roots on the
    // shared face from being lost or counted twice).
    double carried = NAN;
    for (int s = 0; s < 7 && cuts[s] < t_b; ++s) {  // the moved crossings sort to the end
      const double s0 = cuts[s], s1 = cuts[s + 1];
      if (!(s1 > s0)) continue;
      const int tet = locate_tetrahedron(local_at(0.5 * (s0 + s1)));
      if (!entry.straddles(tet)) {  // convex hull test per tetrahedron
        carried = NAN;
        continue;
      }
      // (8.7): the quadratic of the piece on [s0, s1] in Bernstein form: the
      // values w1, w2 at the ends and the blossom at (s0, s1) in the middle
      // (what the three-point form 2 w - (w1 + w2) / 2 with the midpoint
      // value w equals), from the tetrahedron's quadratic (TetQuadratic).
      const TetQuadratic& q = entry.quad[std::size_t(tet)];
      const Vec3 p0 = local_at(s0), p1 = local_at(s1);
      const double u[3] = {q.m[0] * p1[0] + q.m[3] * p1[1] + q.m[4] * p1[2] + q.h[0],
                           q.m[3] * p1[0] + q.m[1] * p1[1] + q.m[5] * p1[2] + q.h[1],
                           q.m[4] * p1[0] + q.m[5] * p1[1] + q.m[2] * p1[2] + q.h[2]};
      const double k = q.h[0] * p1[0] + q.h[1] * p1[1] + q.h[2] * p1[2] + centre;
      double w1 = carried;
      if (std::isnan(carried)) {
        const double u0[3] = {q.m[0] * p0[0] + q.m[3] * p0[1] + q.m[4] * p0[2] + 2 * q.h[0],
                              q.m[3] * p0[0] + q.m[1] * p0[1] + q.m[5] * p0[2] + 2 * q.h[1],
                              q.m[4] * p0[0] + q.m[5] * p0[1] + q.m[2] * p0[2] + 2 * q.h[2]};
        w1 = p0[0] * u0[0] + p0[1] * u0[1] + p0[2] * u0[2] + centre;
      }
      const double w2 = p1[0] * u[0] + p1[1] * u[1] + p1[2] * u[2] + k;
      const double middle = p0[0] * u[0] + p0[1] * u[1] + p0[2] * u[2] + k;
      carried = w2;
      const double tau = first_root(w1, middle, w2);
      if (tau < 0) continue;
      hit.hit = true;
      hit.t = s0 + tau * (s1 - s0);
      for (int d = 0; d < 3; ++d) hit.point[d] = origin[d] + hit.t * direction[d];
      const bb::ValueGradient g = evaluate_cube_piece(entry.a, tet, local_at(hit.t), h);
      const double len = std::hypot(g.gradient[0], g.gradient[1], g.gradient[2]);
      for (int d = 0; d < 3; ++d) hit.normal[d] = len > 0 ? -g.gradient[d] / len : 0.0;
      return true;
    }
    return false;
  };
  detail::traverse_ranges(g0, gd, t_in, t_out, ranges_, iso, skip, [&](const int* c, double t_a, double t_b) {
    const std::size_t cube =
        std::size_t(c[0]) + std::size_t(n[0]) * (std::size_t(c[1]) + std::size_t(n[1]) * std::size_t(c[2]));
    return in_cube({c[0], c[1], c[2]}, cube, t_a, t_b);
  });
  return hit;
}

RaycastImage SuperSplineRaycaster::render(const RaycastOptions& o) const {
  return detail::render_image(
      o, [&](const Vec3& eye, const Vec3& dir) { return cast(eye, dir, o.iso, o.skip_empty_space); });
}

}  // namespace surfvol
