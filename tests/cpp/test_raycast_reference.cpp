// The optimised super spline ray caster (coefficient cache, hull-test bits,
// bricked min-max skipping, blossom middle coefficient) against a plain
// reference written from the thesis' definitions alone: every point where
// the ray crosses a plane of Δ (x, y, z, x ± y, x ± z, y ± z integral in
// grid units) splits it into pieces, each piece's tetrahedron comes from its
// midpoint, and the quadratic through w1, w, w2 at the piece's ends and
// midpoint ((8.7), values by SuperSpline::evaluate_piece) gives the first
// root. No skipping, no cache, no DDA. Hits, depths and normals must agree
// up to round-off, on random data and on a shared volume, for several
// iso-values through one caster (the cache keeps the last iso-value).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "surfvol/raycast.h"

using namespace surfvol;

namespace {

Vec3 unit(const Vec3& v) {
  const double l = std::hypot(v[0], v[1], v[2]);
  return {v[0] / l, v[1] / l, v[2] / l};
}

// The smallest τ in [0, 1] with b0 B0(τ) + b1 B1(τ) + b2 B2(τ) = 0, or -1
// (solved in power form with the stable pair of root formulas).
double reference_first_root(double b0, double b1, double b2) {
  if (b0 == 0) return 0;
  const double alpha = b0 - 2 * b1 + b2, beta = 2 * (b1 - b0), gamma = b0;
  std::vector<double> roots;
  if (std::abs(alpha) <= 1e-12 * (std::abs(b0) + std::abs(b1) + std::abs(b2))) {
    if (beta != 0) roots.push_back(-gamma / beta);
  } else {
    const double disc = beta * beta - 4 * alpha * gamma;
    if (disc >= 0) {
      const double q = -0.5 * (beta + std::copysign(std::sqrt(disc), beta));
      roots.push_back(q / alpha);
      if (q != 0) roots.push_back(gamma / q);
    }
  }
  double best = -1;
  for (double r : roots)
    if (r >= -1e-12 && r <= 1 + 1e-12 && (best < 0 || r < best)) best = std::clamp(r, 0.0, 1.0);
  return best;
}

struct ReferenceHit {
  bool hit = false;
  double t = INFINITY;
  Vec3 normal{};
};

ReferenceHit reference_cast(const SuperSpline& s, const Vec3& o, const Vec3& d, double iso) {
  const auto n = s.num_cubes();
  const Vec3 lo = s.domain_min(), h = s.spacing();
  double g0[3], gd[3], t_in = 0, t_out = INFINITY;
  for (int a = 0; a < 3; ++a) {
    g0[a] = (o[a] - lo[a]) / h[a];
    gd[a] = d[a] / h[a];
    if (gd[a] == 0) {
      if (g0[a] < 0 || g0[a] > n[a]) return {};
      continue;
    }
    double t1 = -g0[a] / gd[a], t2 = (n[a] - g0[a]) / gd[a];
    if (t1 > t2) std::swap(t1, t2);
    t_in = std::max(t_in, t1);
    t_out = std::min(t_out, t2);
  }
  if (!(t_in < t_out)) return {};
  // The nine plane families of Δ: u(t) = base + t rate integral.
  std::vector<double> cuts{t_in, t_out};
  const int pairs[9][3] = {{0, -1, 0}, {1, -1, 0}, {2, -1, 0}, {0, 1, 1}, {0, 1, -1},
                           {0, 2, 1},  {0, 2, -1}, {1, 2, 1},  {1, 2, -1}};
  for (const auto& p : pairs) {
    const double base = g0[p[0]] + (p[1] < 0 ? 0 : p[2] * g0[p[1]]);
    const double rate = gd[p[0]] + (p[1] < 0 ? 0 : p[2] * gd[p[1]]);
    if (rate == 0) continue;
    double u0 = base + t_in * rate, u1 = base + t_out * rate;
    if (u0 > u1) std::swap(u0, u1);
    for (double k = std::ceil(u0); k <= u1; ++k) {
      const double t = (k - base) / rate;
      if (t > t_in && t < t_out) cuts.push_back(t);
    }
  }
  std::sort(cuts.begin(), cuts.end());
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double s0 = cuts[i], s1 = cuts[i + 1];
    if (!(s1 > s0)) continue;
    const double mid = 0.5 * (s0 + s1);
    std::array<int, 3> cube;
    for (int a = 0; a < 3; ++a) cube[a] = std::clamp(int(std::floor(g0[a] + mid * gd[a])), 0, n[a] - 1);
    auto local = [&](double t) {
      return Vec3{g0[0] + t * gd[0] - (cube[0] + 0.5), g0[1] + t * gd[1] - (cube[1] + 0.5),
                  g0[2] + t * gd[2] - (cube[2] + 0.5)};
    };
    const Vec3 lm = local(mid);
    const int tet = type6::locate_tetrahedron(lm[0], lm[1], lm[2]);
    const double w1 = s.evaluate_piece(cube, tet, local(s0)).value - iso;
    const double w = s.evaluate_piece(cube, tet, lm).value - iso;
    const double w2 = s.evaluate_piece(cube, tet, local(s1)).value - iso;
    const double tau = reference_first_root(w1, 2 * w - 0.5 * (w1 + w2), w2);
    if (tau < 0) continue;
    ReferenceHit r;
    r.hit = true;
    r.t = s0 + tau * (s1 - s0);
    const Vec3 g = s.evaluate_piece(cube, tet, local(r.t)).gradient;
    const double len = std::hypot(g[0], g[1], g[2]);
    for (int a = 0; a < 3; ++a) r.normal[a] = -g[a] / len;
    return r;
  }
  return {};
}

// Casts `rays` random rays at each iso-value through one caster (so the
// cache sees the iso-value change) and compares with the reference.
void expect_agreement(const SuperSpline& s, const std::vector<double>& isos, int rays, unsigned seed) {
  const SuperSplineRaycaster caster(s, 1);
  const Vec3 lo = s.domain_min(), hi = s.domain_max();
  std::mt19937 rng(seed);
  int hits = 0, total = 0;
  for (int round = 0; round < 2; ++round)  // twice: entries cached for one iso-value are reused for the next
    for (double iso : isos)
      for (int n = 0; n < rays; ++n) {
        Vec3 o, target;
        for (int a = 0; a < 3; ++a) {
          const double pad = 0.5 * (hi[a] - lo[a]);
          o[a] = std::uniform_real_distribution<double>(lo[a] - pad, hi[a] + pad)(rng);
          target[a] = std::uniform_real_distribution<double>(lo[a], hi[a])(rng);
        }
        const Vec3 d = unit({target[0] - o[0], target[1] - o[1], target[2] - o[2]});
        const RayHit fast = caster.cast(o, d, iso);
        const ReferenceHit ref = reference_cast(s, o, d, iso);
        ++total;
        ASSERT_EQ(fast.hit, ref.hit) << "iso " << iso << " ray " << n << " reference t " << ref.t << " fast t "
                                     << fast.t;
        if (!ref.hit) continue;
        ++hits;
        const double scale = std::max(1.0, std::abs(ref.t));
        EXPECT_NEAR(fast.t, ref.t, 1e-9 * scale) << "iso " << iso << " ray " << n;
        for (int a = 0; a < 3; ++a) EXPECT_NEAR(fast.normal[a], ref.normal[a], 1e-7) << "iso " << iso << " ray " << n;
      }
  EXPECT_GT(hits, total / 5);
  EXPECT_LT(hits, total);
}

}  // namespace

TEST(RaycastReference, RandomDataSeveralIsoValues) {
  Volume v;
  v.dims = {12, 9, 10};
  v.spacing = {1, 0.5, 1.5};
  v.origin = {-3, 2, 0.25};
  v.values.resize(v.num_samples());
  std::mt19937 rng(7);
  for (float& x : v.values) x = std::uniform_real_distribution<float>(0, 1)(rng);
  const SuperSpline s(v, {VolumeBoundary::Clamp});
  expect_agreement(s, {0.55, 0.3, 0.55, 0.7}, 400, 11);
}

TEST(RaycastReference, SharedVolume) {
  const std::string path = std::string(SURFVOL_SHARED_DATA) + "/volumes/neghip.nrrd";
  const Volume v = read_volume(path);  // throws (fails the test) if the shared volume is missing
  const SuperSpline s(v, {VolumeBoundary::Clamp});
  expect_agreement(s, {64.5, 120}, 300, 12);
}

TEST(RaycastReference, ImagesOfTwoCastersInOneThread) {
  // Two casters of different volumes alternating in one thread: the
  // per-thread cache must not hand one caster the other's coefficients.
  Volume a, b;
  for (Volume* v : {&a, &b}) {
    v->dims = {10, 10, 10};
    v->values.resize(v->num_samples());
  }
  std::mt19937 rng(5);
  for (float& x : a.values) x = std::uniform_real_distribution<float>(0, 1)(rng);
  for (float& x : b.values) x = std::uniform_real_distribution<float>(0, 1)(rng);
  const SuperSpline sa(a), sb(b);
  const SuperSplineRaycaster ca(sa, 1), cb(sb, 1);
  RaycastOptions o;
  o.iso = 0.5;
  o.camera.eye = {16, -10, 14};
  o.camera.target = {4.5, 4.5, 4.5};
  o.camera.up = {0, 0, 1};
  o.camera.width = 40;
  o.camera.height = 30;
  o.threads = 1;
  const RaycastImage a1 = ca.render(o), b1 = cb.render(o), a2 = ca.render(o);
  EXPECT_EQ(a1.depth, a2.depth);
  EXPECT_NE(a1.depth, b1.depth);
  // Pixel by pixel against the reference for b.
  std::size_t compared = 0;
  for (int y = 0; y < 30; y += 3)
    for (int x = 0; x < 40; x += 3) {
      const Vec3 f = unit({4.5 - 16, 4.5 + 10, 4.5 - 14});
      const Vec3 up{0, 0, 1};
      const Vec3 side = unit({f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2], f[0] * up[1] - f[1] * up[0]});
      const Vec3 u{side[1] * f[2] - side[2] * f[1], side[2] * f[0] - side[0] * f[2], side[0] * f[1] - side[1] * f[0]};
      const double th = std::tan(0.5 * o.camera.fov_y_degrees * M_PI / 180), aspect = 40.0 / 30.0;
      const double px = (2 * (x + 0.5) / 40 - 1) * th * aspect, py = (1 - 2 * (y + 0.5) / 30) * th;
      const Vec3 d = unit({f[0] + px * side[0] + py * u[0], f[1] + px * side[1] + py * u[1],
                           f[2] + px * side[2] + py * u[2]});
      const ReferenceHit r = reference_cast(sb, o.camera.eye, d, o.iso);
      const float depth = b1.depth[std::size_t(y) * 40 + std::size_t(x)];
      ASSERT_EQ(std::isfinite(depth), r.hit) << x << ", " << y;
      if (r.hit) EXPECT_NEAR(depth, r.t, 1e-5 * r.t);
      ++compared;
    }
  EXPECT_GT(compared, 100u);
}

TEST(RaycastReference, RaysThroughEdgesAndAlongPlanes) {
  // Rays that lie in planes of Δ or pass through its edges and vertices: the
  // crossings of several planes coincide (or are absent), so the piece
  // order and the tetrahedra of the fast caster (plane bits flipped along
  // the sorted crossings) must still match the reference's midpoint location.
  Volume v;
  v.dims = {7, 6, 8};
  v.values.resize(v.num_samples());
  std::mt19937 rng(21);
  for (float& x : v.values) x = std::uniform_real_distribution<float>(0, 1)(rng);
  const SuperSpline s(v, {VolumeBoundary::Clamp});
  const SuperSplineRaycaster caster(s, 1);
  const Vec3 lo = s.domain_min();
  const std::vector<Vec3> directions{{1, 0, 0},  {0, 1, 0},  {0, 0, -1}, {1, 1, 0},  {1, -1, 0}, {0, 1, 1},
                                     {-1, 0, 1}, {1, 1, 1},  {1, -1, 1}, {2, 1, 0},  {1, 2, 2}, {-1, -1, 1}};
  int hits = 0, total = 0;
  for (const Vec3& raw : directions) {
    const Vec3 d = unit(raw);
    for (int n = 0; n < 60; ++n) {
      // A point on the half-integer lattice of cube centres, face centres,
      // edge midpoints and corners, and the ray through it from outside.
      Vec3 p;
      for (int a = 0; a < 3; ++a)
        p[a] = lo[a] + 0.5 * std::uniform_int_distribution<int>(1, 2 * v.dims[a] - 1)(rng);
      const Vec3 o{p[0] - 20 * d[0], p[1] - 20 * d[1], p[2] - 20 * d[2]};
      for (double iso : {0.45, 0.6}) {
        const RayHit fast = caster.cast(o, d, iso);
        const ReferenceHit ref = reference_cast(s, o, d, iso);
        ++total;
        ASSERT_EQ(fast.hit, ref.hit) << "direction " << raw[0] << " " << raw[1] << " " << raw[2] << " ray " << n;
        if (!ref.hit) continue;
        ++hits;
        EXPECT_NEAR(fast.t, ref.t, 1e-9 * std::abs(ref.t)) << "ray " << n;
        for (int a = 0; a < 3; ++a) EXPECT_NEAR(fast.normal[a], ref.normal[a], 1e-7) << "ray " << n;
      }
    }
  }
  EXPECT_GT(hits, total / 3);
}
