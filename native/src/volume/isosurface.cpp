// Iso-surface meshes of the quadratic super spline: marching tetrahedra on
// the type-6 partition (thesis 7.2) with crossings at the exact roots of the
// spline's quadratics along the edges (as ray casting does along rays,
// Section 8.5, (8.7)-(8.8)), empty-space skipping by the coefficient ranges
// (the convex hull test of Section 8.5) and normals from ∇s (7.6).
//
// Two passes:
//   1. per row of cubes in parallel, marching tetrahedra over the active
//      cubes (those whose coefficient range holds the iso-value; most
//      others are skipped by the range of their data values before any
//      coefficient is computed); triangles are emitted as keys of the Δ edges their corners lie
//      on (an edge is identified by its midpoint on the lattice of quarter
//      cube steps, which no other edge or vertex of Δ shares);
//   2. the distinct keys become vertices, numbered by the row that owns
//      them (hash tables per row, no global sort); each vertex is computed
//      once from its key: the edge's three coefficients, the root, ∇s there.
// Sign decisions and roots only use coefficients that neighbouring cubes
// compute bit-identically (super_spline_kernel.h), and each root is solved
// in a canonical edge direction, so every tetrahedron that shares an edge
// agrees on it: the output is watertight by construction.
#include "surfvol/isosurface.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "common/parallel.h"
#include "marching_tetrahedra.h"
#include "row_vertices.h"
#include "surfvol/errors.h"

namespace surfvol {
namespace {

namespace q2 = type6::q2;
using type6::detail::kTets;
using detail::kTetCases;
using detail::TetCase;
using Lattice = std::array<int64_t, 3>;  // global quarter-cube lattice, 0 at domain_min

// Position of the tet-vertex pair (u, w) in a tetrahedron's 10 coefficients:
// vertices on the diagonal, edge midpoints off it (bernstein_bezier.h order).
constexpr int kPairIndex[4][4] = {{0, 1, 2, 3}, {1, 4, 5, 6}, {2, 5, 7, 8}, {3, 6, 8, 9}};

// Coefficient index of a local domain point given in quarter units (-2..2).
constexpr std::array<int8_t, 125> make_point_index() {
  std::array<int8_t, 125> index{};
  for (auto& x : index) x = -1;
  for (int c = 0; c < q2::kCoefficientsPerCube; ++c) {
    const auto& p = q2::kDomainPoints[c];
    index[(p[0] + 2) + 5 * (p[1] + 2) + 25 * (p[2] + 2)] = int8_t(c);
  }
  return index;
}
constexpr std::array<int8_t, 125> kPointIndex = make_point_index();

// The crossing parameter on an edge whose quadratic has Bernstein
// coefficients g0, g1, g2 (values minus iso; endpoint 0, midpoint, endpoint
// 1) with g0, g2 on different sides (>= 0 is inside). The crossing is the root
// next to the outside endpoint, so that the segment from there to the
// crossing is outside. Power form α t² + β t + γ as in (8.7); the roots by
// the cancellation-free pair q/α, γ/q (the "numerically stable" switch of 8.5).
double edge_root(double g0, double g1, double g2) {
  const bool inside_first = g0 >= 0;
  const double linear = g0 / (g0 - g2);  // the root if the quadratic term vanished
  const double alpha = g0 - 2 * g1 + g2, beta = 2 * (g1 - g0), gamma = g0;
  if (std::abs(alpha) <= 1e-12 * (std::abs(g0) + std::abs(g1) + std::abs(g2))) return std::clamp(linear, 0.0, 1.0);
  const double disc = std::max(beta * beta - 4 * alpha * gamma, 0.0);
  const double q = -0.5 * (beta + std::copysign(std::sqrt(disc), beta));
  const double roots[2] = {q / alpha, q != 0 ? gamma / q : q / alpha};
  double best = inside_first ? -1 : 2;
  for (double r : roots) {
    if (!(r >= -1e-9 && r <= 1 + 1e-9)) continue;
    r = std::clamp(r, 0.0, 1.0);
    best = inside_first ? std::max(best, r) : std::min(best, r);
  }
  return best >= 0 && best <= 1 ? best : std::clamp(linear, 0.0, 1.0);
}

class Extractor {
 public:
  Extractor(const SuperSpline& s, const IsosurfaceOptions& o) : s_(s), o_(o), n_(s.num_cubes()) {
    for (int a = 0; a < 3; ++a) {
      size_[a] = 4 * int64_t(n_[a]) + 1;
      lo_[a] = s.domain_min()[a];
      quarter_[a] = 0.25 * s.spacing()[a];
    }
  }

  uint64_t key(const Lattice& L) const { return uint64_t(L[0] + size_[0] * (L[1] + size_[1] * L[2])); }
  Lattice decode(uint64_t k) const {
    return {int64_t(k % uint64_t(size_[0])), int64_t(k / uint64_t(size_[0]) % uint64_t(size_[1])),
            int64_t(k / uint64_t(size_[0] * size_[1]))};
  }
  Vec3 position(const Lattice& L) const {
    return {lo_[0] + double(L[0]) * quarter_[0], lo_[1] + double(L[1]) * quarter_[1],
            lo_[2] + double(L[2]) * quarter_[2]};
  }

  // The cube that holds the edge (or vertex) of a key: the one containing
  // its midpoint, the upper domain faces belonging to the last cubes.
  std::array<int, 3> owner_cube(const Lattice& M) const {
    std::array<int, 3> c;
    for (int d = 0; d < 3; ++d) c[d] = std::min(int(M[d] / 4), n_[d] - 1);
    return c;
  }
  // Its row: it emits every key it owns, since its cube is active for a
  // crossing edge (its coefficient range contains the endpoint values) and
  // holds the boundary faces of a cap corner.
  std::size_t owner_row(uint64_t k) const {
    const auto c = owner_cube(decode(k));
    return std::size_t(c[1]) + std::size_t(n_[1]) * std::size_t(c[2]);
  }

  // Pass 1 for the cubes of row (., j, k): triangle corner keys appended to `out`.
  // A cube is skipped first by the range of its 27 data values widened by
  // the negative weights (SuperSpline::row_sample_ranges), which costs a few
  // operations; the others get their coefficients and are decided by the
  // exact coefficient range (the convex hull test), so the set of active
  // cubes is the one the min-max structure gives.
  void extract_row(int j, int k, std::vector<uint64_t>& out, std::size_t& active, std::size_t& caps) const {
    thread_local std::vector<double> lo, hi;
    lo.resize(std::size_t(n_[0]));
    hi.resize(std::size_t(n_[0]));
    s_.row_sample_ranges(j, k, lo.data(), hi.data());
    double a[65];
    for (int i = 0; i < n_[0]; ++i) {
      // The widening, plus rounding slack for the coefficients' few dozen floating-point operations.
      const double lo_data = lo[std::size_t(i)], hi_data = hi[std::size_t(i)];
      const double margin = SuperSpline::kNegativeWeightSum * (hi_data - lo_data) * (1 + 1e-9) +
                            1e-12 * std::max(std::abs(lo_data), std::abs(hi_data));
      const bool boundary = o_.close_boundary && (i == 0 || j == 0 || k == 0 || i == n_[0] - 1 ||
                                                  j == n_[1] - 1 || k == n_[2] - 1);
      if (hi_data + margin < o_.iso) continue;  // all outside
      bool all_inside = lo_data - margin > o_.iso;
      if (all_inside && !boundary) continue;
      const Lattice centre{4 * int64_t(i) + 2, 4 * int64_t(j) + 2, 4 * int64_t(k) + 2};
      if (!all_inside) {
        s_.cube_coefficients(i, j, k, a);
        const auto [least, largest] = std::minmax_element(a, a + 65);
        if (*largest < o_.iso) continue;
        all_inside = *least > o_.iso;
        if (all_inside && !boundary) continue;
      }
      if (!all_inside) {
        ++active;
        for (int t = 0; t < type6::kTetrahedraPerCube; ++t) march(t, centre, a, out);
      }
      if (boundary) caps += cap(i, j, k, centre, all_inside, a, out);
    }
  }

  // The coefficients of the last cube pass 2 needed: consecutive vertices of
  // a row mostly share their cube.
  struct CubeCache {
    std::array<int, 3> cube{-1, -1, -1};
    double a[65];
  };

  // Pass 2: the vertex of key k, its unit normal.
  void vertex(uint64_t k, double* p, double* normal, CubeCache& cache) const {
    const Lattice M = decode(k);
    int r[3], zeros = 0, odd = 0;
    for (int d = 0; d < 3; ++d) {
      r[d] = int(M[d] % 4);
      zeros += r[d] == 0;
      odd += r[d] % 2;
    }
    const bool is_vertex_of_delta = (zeros == 3) || (zeros == 1 && odd == 0);  // a cube corner or face centre
    if (is_vertex_of_delta) {  // a cap corner: on the domain boundary
      const Vec3 x = position(M);
      Vec3 nrm{};
      for (int d = 0; d < 3; ++d) nrm[d] = M[d] == 0 ? -1.0 : M[d] == size_[d] - 1 ? 1.0 : 0.0;
      const double len = std::hypot(nrm[0], nrm[1], nrm[2]);
      for (int d = 0; d < 3; ++d) {
        p[d] = x[d];
        normal[d] = len > 0 ? nrm[d] / len : 0.0;
      }
      return;
    }
    // An edge midpoint: find the endpoints (each coordinate to its vertex lattice value).
    Lattice A = M, B = M;
    if (zeros == 2) {  // a cube edge: ± 2 along the axis with residue 2
      for (int d = 0; d < 3; ++d)
        if (r[d] == 2) {
          A[d] -= 2;
          B[d] += 2;
        }
    } else {  // corner–face centre, corner–cube centre, face centre–cube centre: odd residues move
      for (int d = 0; d < 3; ++d)
        if (r[d] % 2) {
          // The endpoint nearer a multiple of 4 (a corner or face-centre plane) and the opposite one.
          const int64_t toward_plane = r[d] == 1 ? -1 : 1;
          A[d] += toward_plane;
          B[d] -= toward_plane;
        }
    }
    if (key(A) > key(B)) std::swap(A, B);
    const std::array<int, 3> cube = owner_cube(M);
    if (cache.cube != cube) {
      s_.cube_coefficients(cube[0], cube[1], cube[2], cache.a);
      cache.cube = cube;
    }
    const double* a = cache.a;
    auto coefficient = [&](const Lattice& L) {
      int idx = 0, scale = 1;
      for (int d = 0; d < 3; ++d, scale *= 5) idx += int(L[d] - (4 * int64_t(cube[d]) + 2) + 2) * scale;
      return a[kPointIndex[std::size_t(idx)]];
    };
    const double t = edge_root(coefficient(A) - o_.iso, coefficient(M) - o_.iso, coefficient(B) - o_.iso);
    const Vec3 pa = position(A), pb = position(B);
    Vec3 x;
    for (int d = 0; d < 3; ++d) x[d] = p[d] = pa[d] + t * (pb[d] - pa[d]);
    // ∇s from the piece of the same cube that contains the vertex.
    const Vec3 centre = s_.cube_centre(cube[0], cube[1], cube[2]);
    Vec3 local;
    for (int d = 0; d < 3; ++d) local[d] = (x[d] - centre[d]) / s_.spacing()[d];
    const bb::ValueGradient g =
        evaluate_cube_piece(std::span<const double, 65>(a, 65), type6::locate_tetrahedron(local[0], local[1], local[2]),
                            local, s_.spacing());
    const double len = std::hypot(g.gradient[0], g.gradient[1], g.gradient[2]);
    for (int d = 0; d < 3; ++d) normal[d] = len > 0 && std::isfinite(len) ? -g.gradient[d] / len : 0.0;
  }

 private:
  static Lattice offset(const Lattice& c, const std::array<int, 3>& doubled, int times) {
    return {c[0] + times * doubled[0], c[1] + times * doubled[1], c[2] + times * doubled[2]};
  }
  // Key of the Δ vertex v of tetrahedron t, and of the midpoint of its edge (u, w).
  uint64_t vertex_key(const Lattice& c, int t, int v) const { return key(offset(c, kTets[t].v[v], 2)); }
  uint64_t edge_key(const Lattice& c, int t, int u, int w) const {
    const auto& V = kTets[t].v;
    return key({c[0] + V[u][0] + V[w][0], c[1] + V[u][1] + V[w][1], c[2] + V[u][2] + V[w][2]});
  }
  double value(const double* a, int t, int v) const {
    return a[q2::kTetrahedronCoefficients[std::size_t(t)][std::size_t(kPairIndex[v][v])]];
  }

  void march(int t, const Lattice& centre, const double* a, std::vector<uint64_t>& out) const {
    int mask = 0;
    for (int v = 0; v < 4; ++v) mask |= int(value(a, t, v) >= o_.iso) << v;
    const TetCase& c = kTetCases[std::size_t(mask)];
    for (int tri = 0; tri < c.triangles; ++tri)
      for (const auto& e : c.corners[std::size_t(tri)]) out.push_back(edge_key(centre, t, e[0], e[1]));
  }

  // Caps on the domain faces of a boundary cube: per face triangle (v1, v2, v3)
  // of the tetrahedra over that face, counter-clockwise seen from outside, the
  // part inside the region s >= iso.
  std::size_t cap(int i, int j, int k, const Lattice& centre, bool all_inside, const double* a,
                  std::vector<uint64_t>& out) const {
    const int index[3] = {i, j, k};
    std::size_t emitted = 0;
    for (int f = 0; f < 6; ++f) {
      const int axis = f / 2, side = f % 2;
      if (index[axis] != (side ? n_[axis] - 1 : 0)) continue;
      for (int e = 0; e < 4; ++e) {
        const int t = 4 * f + e;
        const int ring[3] = {1, 2, 3};  // (v1, v2, v3) faces away from v0, the cube centre
        bool in[3];
        for (int m = 0; m < 3; ++m) in[m] = all_inside || value(a, t, ring[m]) >= o_.iso;
        emitted += detail::clip_cap_triangle(
            in, [&](int m) { return vertex_key(centre, t, ring[m]); },
            [&](int m, int n) { return edge_key(centre, t, ring[m], ring[n]); }, out);
      }
    }
    return emitted;
  }

  const SuperSpline& s_;
  const IsosurfaceOptions& o_;
  std::array<int, 3> n_;
  int64_t size_[3];
  double lo_[3], quarter_[3];
};

}  // namespace

IsosurfaceMesh isosurface(const SuperSpline& spline, const IsosurfaceOptions& options) {
  if (!std::isfinite(options.iso)) throw InvalidInput("iso-value must be finite");
  const auto n = spline.num_cubes();
  auto stage = [&](double from, double to) {
    if (!options.progress) return ProgressCallback();
    return ProgressCallback([&, from, to](double f) { return options.progress(from + (to - from) * f); });
  };
  const Extractor x(spline, options);

  // Pass 1: per row of cubes, each into its own buffer, so that the output
  // order does not depend on the threads. Every key has an owner row (the
  // row of the cube holding its edge, Extractor::owner_row), which is
  // certain to emit it too (row_vertices.h).
  const std::size_t num_rows = std::size_t(n[1]) * std::size_t(n[2]);
  std::vector<detail::RowOutput> rows(num_rows);
  auto owner_row = [&](uint64_t k) { return x.owner_row(k); };
  detail::parallel_for(
      num_rows, options.threads,
      [&](std::size_t begin, std::size_t end) {
        std::vector<uint64_t> corner_keys;
        for (std::size_t r = begin; r < end; ++r) {
          detail::RowOutput& out = rows[r];
          corner_keys.clear();
          x.extract_row(int(r % std::size_t(n[1])), int(r / std::size_t(n[1])), corner_keys, out.active, out.caps);
          detail::number_row_corners(corner_keys, r, owner_row, out);
        }
      },
      stage(0.0, 0.7));

  // Pass 2: vertices numbered row by row, then computed.
  IsosurfaceMesh mesh;
  const detail::HugePageVector<uint64_t> keys = detail::join_rows(rows, owner_row, options.threads, mesh);
  detail::parallel_for(
      keys.size(), options.threads,
      [&](std::size_t begin, std::size_t end) {
        Extractor::CubeCache cache;
        for (std::size_t v = begin; v < end; ++v)
          x.vertex(keys[v], &mesh.positions[3 * v], &mesh.normals[3 * v], cache);
      },
      stage(0.7, 1.0));
  return mesh;
}

}  // namespace surfvol
