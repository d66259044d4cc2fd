// Exact iso-surface ray casting of the quadratic super spline, thesis
// Section 8.5: blocks and cubes by 3-d DDA (ray_traversal.h) over the
// min-max structure, tetrahedra by the ray's crossings with the six planes
// (7.11), the quadratic through w1, w, w2 per tetrahedron ((8.7)) and its
// first root ((8.8)).
#include "surfvol/raycast.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "surfvol/errors.h"
#include "volume/quadratic_piece.h"
#include "volume/ray_traversal.h"
#include "volume/tetrahedron_hull.h"
#include "volume/type6_ray_pieces.h"

namespace surfvol {
namespace {

// A direct-mapped cache of cube coefficients per thread: neighbouring rays
// (8 x 8 pixel tiles) cross the same cubes, and computing a cube's 65
// coefficients costs more than the rest of its visit. Tagged with the ray
// caster's id, so that a thread switching ray casters starts afresh.
// 512 slots (288 KiB per thread) stay in the L2 cache beside the min-max
// bricks; more slots hardly raise the hit rate (a cube is crossed by only
// the few rays through its footprint).
constexpr std::size_t kCacheSlots = 512;
std::atomic<uint64_t> next_caster_id{1};

// A cube's coefficients, and which of its tetrahedra pass the convex hull
// test for the iso-value last asked (tetrahedron_hull.h): classified at a
// cache fill or a new iso-value, 64 comparisons, then one AND per
// tetrahedron met.
struct alignas(64) CachedCube {
  std::size_t tag;  // cube index + 1; 0: empty
  double iso;
  uint64_t off_side;  // detail::off_centre_side(a, iso)
  std::array<double, 65> a;

  void classify(double new_iso) {
    iso = new_iso;
    off_side = detail::off_centre_side(a.data(), iso);
  }
  bool straddles(int t) const { return detail::hull_holds_iso(off_side, t); }
};

struct CoefficientCache {
  uint64_t owner = 0;
  std::vector<CachedCube> entries;

  // The thread's cache for ray caster `id`, emptied when the thread moves on
  // to another one. Looked up once per ray: thread_local access costs a
  // call in position-independent code.
  static CoefficientCache& of_thread(uint64_t id) {
    thread_local CoefficientCache cache;
    if (cache.owner != id) {
      cache.owner = id;
      cache.entries.assign(kCacheSlots, CachedCube{});
    }
    return cache;
  }

  CachedCube& get(const SuperSpline& spline, const int* c, std::size_t cube, double iso) {
    CachedCube& e = entries[(cube * 0x9E3779B97F4A7C15ull >> 55) & (kCacheSlots - 1)];
    if (e.tag != cube + 1) {
      spline.cube_coefficients(c[0], c[1], c[2], e.a);
      e.tag = cube + 1;
      e.classify(iso);
    } else if (!(e.iso == iso)) {
      e.classify(iso);
    }
    return e;
  }
};

}  // namespace

SuperSplineRaycaster::SuperSplineRaycaster(const SuperSpline& spline, int threads)
    : spline_(spline), domain_min_(spline.domain_min()), id_(next_caster_id++) {
  ranges_ = detail::range_bricks(spline.num_cubes(), threads, [&](int j, int k, float* lo, float* hi) {
    cube_float_ranges(spline, j, k, lo, hi);
  });
}

SURFVOL_RAY_CLONES
RayHit SuperSplineRaycaster::cast_in(const Vec3& origin, const Vec3& direction, double iso, bool skip,
                                     double t_max, const detail::GridBox& box) const {
  RayHit hit;
  const auto n = spline_.num_cubes();
  const Vec3& h = spline_.spacing();
  // Grid coordinates: cube c spans [c, c + 1] on each axis.
  double g0[3], gd[3], t_in, t_out;
  if (!detail::ray_in_grid(origin, direction, domain_min_, h, box, t_max, g0, gd, t_in, t_out)) return hit;

  // The per-ray set-up of the cube visits waits for the first cube that may
  // hold iso: most rays cross only empty blocks and cubes, and six divisions
  // and a thread_local access cost as much as a short traversal.
  CoefficientCache* cache = nullptr;
  const double* a = nullptr;
  // λ of tetrahedron tet at origin_local + t gd (local coordinates of the cube).
  auto lambda_at = [&](const Vec3& origin_local, int tet, double t) {
    return type6::barycentric_in_cube(tet, origin_local[0] + t * gd[0], origin_local[1] + t * gd[1],
                                      origin_local[2] + t * gd[2]);
  };
  std::optional<detail::Type6RayPlanes> planes;
  // The tetrahedra of one cube along [t_a, t_b].
  auto in_cube = [&](const std::array<int, 3>& c, std::size_t cube, double t_a, double t_b) SURFVOL_INLINE {
    if (!cache) {
      cache = &CoefficientCache::of_thread(id_);
      planes.emplace(gd);
    }
    CachedCube& entry = cache->get(spline_, c.data(), cube, iso);
    a = entry.a.data();
    // The value at the end of the previous piece, reused as the next piece's
    // start (the spline is C0, and one value per point keeps roots on the
    // shared face from being lost or counted twice).
    double carried = NAN;
    // The ray in the cube's local coordinates.
    const Vec3 origin_local{g0[0] - (c[0] + 0.5), g0[1] - (c[1] + 0.5), g0[2] - (c[2] + 0.5)};
    return detail::for_each_type6_piece(*planes, origin_local, t_a, t_b,
                                        [&](int tet, double s0, double s1) SURFVOL_INLINE {
      if (tet < 0 || !entry.straddles(tet)) {  // convex hull test per tetrahedron
        carried = NAN;
        return false;
      }
      double coeff[10];
      for (int q = 0; q < 10; ++q) coeff[q] = a[type6::q2::kTetrahedronCoefficients[std::size_t(tet)][std::size_t(q)]];
      // (8.7): the quadratic of the piece on [s0, s1] in Bernstein form: the
      // values w1, w2 at the ends and the blossom at (s0, s1) in the middle
      // (what the three-point form 2 w - (w1 + w2) / 2 with the midpoint
      // value w equals, with one de Casteljau step fewer).
      const auto l0 = lambda_at(origin_local, tet, s0), l1 = lambda_at(origin_local, tet, s1);
      double a1[4], a0[4]{};  // A λ1, and A λ0 where needed: without a carried start value, and at a root
      detail::times_lambda(coeff, l1, a1);
      const bool start_known = !std::isnan(carried);
      double w1 = carried;
      if (!start_known) {
        detail::times_lambda(coeff, l0, a0);
        w1 = detail::dot4(l0, a0) - iso;
      }
      const double w2 = detail::dot4(l1, a1) - iso, middle = detail::dot4(l0, a1) - iso;
      carried = w2;
      const double tau = detail::first_root(w1, middle, w2);
      if (tau < 0) return false;
      hit.hit = true;
      hit.t = s0 + tau * (s1 - s0);
      for (int d = 0; d < 3; ++d) hit.point[d] = origin[d] + hit.t * direction[d];
      // The normal from the spline's gradient at the root. A λ is linear in
      // λ, and λ is linear along the piece: A λ there is (1 - τ) A λ0 + τ A λ1.
      if (start_known) detail::times_lambda(coeff, l0, a0);
      double b[4];
      for (int q = 0; q < 4; ++q) b[q] = a0[q] + tau * (a1[q] - a0[q]);
      const Vec3 g = cube_piece_gradient(tet, bb::edge_derivatives_from_linear<2>(b), h);
      const double len = std::hypot(g[0], g[1], g[2]);
      for (int d = 0; d < 3; ++d) hit.normal[d] = len > 0 ? -g[d] / len : 0.0;
      return true;
    });
  };
  auto visit = [&](const int* c, double t_a, double t_b) SURFVOL_INLINE {
    const std::size_t cube =
        std::size_t(c[0]) + std::size_t(n[0]) * (std::size_t(c[1]) + std::size_t(n[1]) * std::size_t(c[2]));
    return in_cube({c[0], c[1], c[2]}, cube, t_a, t_b);
  };
  detail::traverse_ranges(g0, gd, t_in, t_out, ranges_, iso, skip, visit);
  return hit;
}

RayHit SuperSplineRaycaster::cast(const Vec3& origin, const Vec3& direction, double iso, bool skip, double t_max) const {
  if (!std::isfinite(iso)) throw InvalidInput("iso-value must be finite");  // render_image checks it for render
  return cast_in(origin, direction, iso, skip, t_max, detail::whole_grid(ranges_.cells));
}

RaycastImage SuperSplineRaycaster::render(const RaycastOptions& o) const {
  RaycastImage img;
  render(o, img);
  return img;
}

void SuperSplineRaycaster::render(const RaycastOptions& o, RaycastImage& out) const {
  detail::render_in_active_box(ranges_, o, [&](auto&&... args) { return cast_in(args...); }, out);
}

}  // namespace surfvol
