// Iso-surfaces of the comparison models (trilinear, triquadratic B-spline,
// linear on Δ, quadratic C0 on the Freudenthal partition), and the super
// spline's coarser mesh (isosurface_kuhn): marching tetrahedra on the Kuhn
// split of the grid cells with the crossings at roots of the model itself
// (see isosurface.h).
//
// Three passes, like the spline's:
//   1. the model's values at the grid nodes (in parallel), which decide the
//      signs;
//   2. per row of cells in parallel, marching tetrahedra; triangle corners
//      are emitted as edge keys (lower node, direction bits), each row into
//      its own buffer, so the output does not depend on the thread count;
//   3. the distinct keys become vertices, numbered row by row by the rows
//      that own them (row_vertices.h); each vertex is computed once (in
//      parallel): the root along its edge, solved from the lower node to the
//      upper one, and the normal there.
// With close_boundary, boundary cells also emit caps: the Kuhn triangles of
// their domain faces clipped to the inside, with the crossings of the same
// edge keys and the grid nodes as corners (key: node << 3, direction 0).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "common/parallel.h"
#include "marching_tetrahedra.h"
#include "row_vertices.h"
#include "surfvol/errors.h"
#include "surfvol/isosurface.h"

namespace surfvol {
namespace {

using detail::kTetCases;

// The Kuhn split of a cell: the 6 tetrahedra (0, e_a, e_a + e_b, 1,1,1) for
// the permutations (a, b, c) of the axes, as cell corners b = bx + 2 by + 4 bz,
// with the middle vertices swapped for odd permutations so that every
// tetrahedron is positively oriented (the case table assumes that).
constexpr std::array<std::array<int, 4>, 6> kKuhnTets = {{
    {0, 1, 3, 7},  // x, y, z (even)
    {0, 3, 2, 7},  // y, x, z (odd: 2, 3 swapped)
    {0, 2, 6, 7},  // y, z, x (even)
    {0, 6, 4, 7},  // z, y, x (odd)
    {0, 4, 5, 7},  // z, x, y (even)
    {0, 5, 1, 7},  // x, z, y (odd)
}};

// The two triangles of each cell face that the Kuhn tetrahedra have there,
// counter-clockwise seen from outside: on the low face of axis d (0, e_a,
// e_a + e_b), on the high face (e_d, e_d + e_b, 1,1,1), a, b the other axes.
using FaceTriangles = std::array<std::array<std::array<int, 3>, 2>, 6>;  // [2 d + side][triangle][corner]
constexpr FaceTriangles make_face_triangles() {
  FaceTriangles out{};
  for (int d = 0; d < 3; ++d)
    for (int side = 0; side < 2; ++side)
      for (int t = 0; t < 2; ++t) {
        const int a = t == 0 ? (d + 1) % 3 : (d + 2) % 3, b = t == 0 ? (d + 2) % 3 : (d + 1) % 3;
        std::array<int, 3> tri = side == 0 ? std::array<int, 3>{0, 1 << a, (1 << a) | (1 << b)}
                                           : std::array<int, 3>{1 << d, (1 << d) | (1 << b), 7};
        // Orientation: (B - A) x (C - A) must point along the outward normal ±e_d.
        int u[3], w[3];
        for (int c = 0; c < 3; ++c) {
          u[c] = (tri[1] >> c & 1) - (tri[0] >> c & 1);
          w[c] = (tri[2] >> c & 1) - (tri[0] >> c & 1);
        }
        const int normal_d = u[(d + 1) % 3] * w[(d + 2) % 3] - u[(d + 2) % 3] * w[(d + 1) % 3];
        if ((normal_d > 0) != (side == 1)) {
          const int swap = tri[1];
          tri[1] = tri[2];
          tri[2] = swap;
        }
        out[std::size_t(2 * d + side)][std::size_t(t)] = tri;
      }
  return out;
}
constexpr FaceTriangles kFaceTriangles = make_face_triangles();

// The model's value at p: by its value-only path where it has one.
template <class Model>
double model_value(const Model& m, const Vec3& p) {
  if constexpr (requires { m.value(p); })
    return m.value(p);
  else
    return m.evaluate(p).value;
}

// The model along one edge of the grid, for the root and the normal there:
// by default the model's own evaluation.
template <class Model>
class EdgeEvaluator {
 public:
  EdgeEvaluator(const Model& model, const Vec3&, const Vec3&) : m_(model) {}
  double value(const Vec3& p) const { return model_value(m_, p); }
  bb::ValueGradient evaluate(const Vec3& p) const { return m_.evaluate(p); }

 private:
  const Model& m_;
};

// The super spline's grid is the grid of its cube corners, so every Kuhn edge
// lies in one cube: its 65 coefficients are computed once per edge, not at
// every step of the root finder (as SuperSpline::evaluate would).
template <>
class EdgeEvaluator<SuperSpline> {
 public:
  EdgeEvaluator(const SuperSpline& spline, const Vec3& p0, const Vec3& p1) : h_(spline.spacing()) {
    const Vec3 lo = spline.domain_min();
    std::array<int, 3> cube;
    for (int a = 0; a < 3; ++a) {
      const double middle = 0.5 * (p0[a] + p1[a]);
      cube[a] = std::clamp(int(std::floor((middle - lo[a]) / h_[a])), 0, spline.num_cubes()[a] - 1);
    }
    centre_ = spline.cube_centre(cube[0], cube[1], cube[2]);
    spline.cube_coefficients(cube[0], cube[1], cube[2], a_);
  }
  double value(const Vec3& p) const { return evaluate(p).value; }
  bb::ValueGradient evaluate(const Vec3& p) const {
    Vec3 local;
    for (int a = 0; a < 3; ++a) local[a] = (p[a] - centre_[a]) / h_[a];
    return evaluate_cube_piece(a_, type6::locate_tetrahedron(local[0], local[1], local[2]), local, h_);
  }

 private:
  Vec3 h_, centre_;
  std::array<double, 65> a_;
};

template <class Model>
class ModelIsosurface {
 public:
  ModelIsosurface(const Model& model, const IsosurfaceOptions& options) : m_(model), o_(options) {
    if (!std::isfinite(o_.iso)) throw InvalidInput("iso-value must be finite, got " + std::to_string(o_.iso));
    if (o_.threads < 0) throw InvalidInput("threads must be >= 0 (0: all cores)");
    lo_ = m_.domain_min();
    hi_ = m_.domain_max();
    h_ = m_.spacing();
    for (int a = 0; a < 3; ++a) {
      // The domains are whole multiples of the spacing; the slack absorbs rounding.
      nodes_[a] = std::max<int64_t>(2, int64_t(std::floor((hi_[a] - lo_[a]) / h_[a] + 1e-6)) + 1);
    }
    // Node coordinates per axis. A model's domain test may round differently
    // from lo + i h, so the end nodes are moved inwards by a few ulps until
    // the model is defined there.
    const Vec3 middle{(lo_[0] + hi_[0]) / 2, (lo_[1] + hi_[1]) / 2, (lo_[2] + hi_[2]) / 2};
    for (int a = 0; a < 3; ++a) {
      auto& c = coordinates_[std::size_t(a)];
      c.resize(std::size_t(nodes_[a]));
      for (int64_t i = 0; i < nodes_[a]; ++i) c[std::size_t(i)] = std::min(hi_[a], lo_[a] + double(i) * h_[a]);
      for (double* end : {&c.front(), &c.back()}) {
        Vec3 probe = middle;
        probe[std::size_t(a)] = *end;
        for (int step = 0; step < 64 && !std::isfinite(model_value(m_, probe)); ++step)
          probe[std::size_t(a)] = std::nextafter(probe[std::size_t(a)], middle[std::size_t(a)]);
        *end = probe[std::size_t(a)];
      }
    }
  }

  IsosurfaceMesh run() {
    node_values();
    // Pass 2 per row of cells, each into its own buffer (row_vertices.h).
    std::vector<detail::RowOutput> rows(std::size_t((nodes_[1] - 1) * (nodes_[2] - 1)));
    auto owner = [&](uint64_t key) { return owner_row(key); };
    detail::parallel_for(
        rows.size(), o_.threads,
        [&](std::size_t begin, std::size_t end) {
          std::vector<uint64_t> corner_keys;
          for (std::size_t r = begin; r < end; ++r) {
            corner_keys.clear();
            march_row(int64_t(r), corner_keys, rows[r].active, rows[r].caps);
            detail::number_row_corners(corner_keys, r, owner, rows[r]);
          }
        },
        o_.progress, 0.3, 0.6);

    IsosurfaceMesh mesh;
    const detail::HugePageVector<uint64_t> keys = detail::join_rows(rows, owner, o_.threads, mesh);
    detail::parallel_for(
        keys.size(), o_.threads,
        [&](std::size_t begin, std::size_t end) {
          for (std::size_t v = begin; v < end; ++v) vertex(keys[v], &mesh.positions[3 * v], &mesh.normals[3 * v]);
        },
        o_.progress, 0.6, 1.0);
    return mesh;
  }

 private:
  int64_t node_index(int64_t i, int64_t j, int64_t k) const { return i + nodes_[0] * (j + nodes_[1] * k); }

  std::array<int64_t, 3> node_indices(int64_t n) const {
    return {n % nodes_[0], (n / nodes_[0]) % nodes_[1], n / (nodes_[0] * nodes_[1])};
  }

  Vec3 node_position(int64_t n) const {
    const std::array<int64_t, 3> index = node_indices(n);
    Vec3 p;
    for (int a = 0; a < 3; ++a) p[std::size_t(a)] = coordinates_[std::size_t(a)][std::size_t(index[std::size_t(a)])];
    return p;
  }

  // The row of cells that owns the edge (or cap corner) `key`: the cell with
  // the edge's lower node as corner 0, moved inwards at the upper domain
  // faces. The edge is one of that cell's Kuhn edges (the lower node's
  // offset in the cell has no bit of the edge's direction), so a crossing
  // there makes the cell active and its row emit the key; a cap corner is a
  // corner of that boundary cell, whose caps emit it.
  std::size_t owner_row(uint64_t key) const {
    const std::array<int64_t, 3> index = node_indices(int64_t(key >> 3));
    const int64_t j = std::min(index[1], nodes_[1] - 2), k = std::min(index[2], nodes_[2] - 2);
    return std::size_t(j + (nodes_[1] - 1) * k);
  }

  void node_values() {
    values_.resize(std::size_t(nodes_[0] * nodes_[1] * nodes_[2]));
    auto fill = [&](const auto& value_of_node) {
      detail::parallel_for(
          values_.size(), o_.threads,
          [&](std::size_t begin, std::size_t end) {
            for (std::size_t n = begin; n < end; ++n) values_[n] = value_of_node(int64_t(n)) - o_.iso;
          },
          o_.progress, 0.0, 0.3);
    };
    // The super spline's nodes are its cube corners, where s is a coefficient
    // (SuperSpline::corner_value): 8 samples per node instead of a cube's 65
    // coefficients.
    bool filled = false;
    if constexpr (requires { m_.corner_value(0, 0, 0); }) {
      const auto cubes = m_.num_cubes();
      if (nodes_[0] == cubes[0] + 1 && nodes_[1] == cubes[1] + 1 && nodes_[2] == cubes[2] + 1) {
        fill([&](int64_t n) {
          const std::array<int64_t, 3> index = node_indices(n);
          return m_.corner_value(int(index[0]), int(index[1]), int(index[2]));
        });
        filled = true;
      }
    }
    if (!filled) fill([&](int64_t n) { return model_value(m_, node_position(n)); });
    for (std::size_t n = 0; n < values_.size(); ++n) {
      if (!std::isfinite(values_[n]))
        throw Error("iso-surface: the model is not finite at grid node " + std::to_string(n));
    }
  }

  // Marching tetrahedra over the cells of row (., j, k): corner keys to out.
  void march_row(int64_t row, std::vector<uint64_t>& out, std::size_t& active, std::size_t& caps) const {
    const int64_t j = row % (nodes_[1] - 1), k = row / (nodes_[1] - 1);
    for (int64_t i = 0; i + 1 < nodes_[0]; ++i) {
      std::array<int64_t, 8> corner{};
      int inside = 0;
      for (int b = 0; b < 8; ++b) {
        corner[std::size_t(b)] = node_index(i + (b & 1), j + (b >> 1 & 1), k + (b >> 2 & 1));
        inside |= (values_[std::size_t(corner[std::size_t(b)])] >= 0) << b;
      }
      if (inside == 0) continue;
      const int64_t cell[3] = {i, j, k};
      if (o_.close_boundary) caps += cap(cell, corner, inside, out);
      if (inside == 255) continue;
      ++active;
      for (const auto& tet : kKuhnTets) {
        int mask = 0;
        for (int v = 0; v < 4; ++v) mask |= (inside >> tet[std::size_t(v)] & 1) << v;
        const auto& c = kTetCases[std::size_t(mask)];
        for (int t = 0; t < c.triangles; ++t) {
          for (const auto& [u, w] : c.corners[std::size_t(t)]) {
            out.push_back(edge_key(corner, tet[std::size_t(u)], tet[std::size_t(w)]));
          }
        }
      }
    }
  }

  // The key of the Kuhn edge between cell corners a and b (one is a bit
  // subset of the other): its lower node and direction bits.
  static uint64_t edge_key(const std::array<int64_t, 8>& corner, int a, int b) {
    const int low = a & b, high = a | b;
    return uint64_t(corner[std::size_t(low)]) << 3 | uint64_t(high ^ low);
  }

  // Caps on the domain faces of cell `cell`: per face triangle, the part
  // inside (the corners with value >= 0 and the crossings between).
  std::size_t cap(const int64_t cell[3], const std::array<int64_t, 8>& corner, int inside,
                  std::vector<uint64_t>& out) const {
    std::size_t emitted = 0;
    for (int f = 0; f < 6; ++f) {
      const int d = f / 2, side = f % 2;
      if (cell[d] != (side ? nodes_[d] - 2 : 0)) continue;
      for (const auto& tri : kFaceTriangles[std::size_t(f)]) {
        bool in[3];
        for (int m = 0; m < 3; ++m) in[m] = (inside >> tri[std::size_t(m)] & 1) != 0;
        emitted += detail::clip_cap_triangle(
            in, [&](int m) { return uint64_t(corner[std::size_t(tri[std::size_t(m)])]) << 3; },
            [&](int m, int n) { return edge_key(corner, tri[std::size_t(m)], tri[std::size_t(n)]); }, out);
      }
    }
    return emitted;
  }

  // The crossing on edge `key` and the normal there; a cap corner (direction
  // 0) is its grid node, with the domain faces' outward normal.
  void vertex(uint64_t key, double* position, double* normal) const {
    const int64_t low = int64_t(key >> 3);
    const int d = int(key & 7);
    if (d == 0) {
      const Vec3 p = node_position(low);
      const std::array<int64_t, 3> index = node_indices(low);
      double outward[3];
      for (int c = 0; c < 3; ++c)
        outward[c] = index[std::size_t(c)] == 0 ? -1.0 : index[std::size_t(c)] == nodes_[std::size_t(c)] - 1 ? 1.0 : 0.0;
      const double length = std::hypot(outward[0], outward[1], outward[2]);
      for (int c = 0; c < 3; ++c) {
        position[c] = p[std::size_t(c)];
        normal[c] = outward[c] / length;
      }
      return;
    }
    const int64_t high = low + (d & 1) + (d >> 1 & 1) * nodes_[0] + (d >> 2 & 1) * nodes_[0] * nodes_[1];
    const Vec3 p0 = node_position(low), p1 = node_position(high);
    const EdgeEvaluator<Model> edge(m_, p0, p1);
    auto at = [&](double t) {
      return Vec3{p0[0] + t * (p1[0] - p0[0]), p0[1] + t * (p1[1] - p0[1]), p0[2] + t * (p1[2] - p0[2])};
    };
    // Illinois regula falsi on [0, 1]; the ends are on different sides
    // (>= 0 is inside), the iterates keep a bracket.
    double a = 0, b = 1, fa = values_[std::size_t(low)], fb = values_[std::size_t(high)];
    const double tolerance = 1e-12 * (std::abs(fa) + std::abs(fb));
    double t = fa == 0 ? 0 : fb == 0 ? 1 : 0.5;
    int kept = 0;  // which end stayed in the last step (-1: a, +1: b)
    for (int iteration = 0; iteration < 200 && fa != 0 && fb != 0; ++iteration) {
      t = (a * fb - b * fa) / (fb - fa);
      const double ft = edge.value(at(t)) - o_.iso;
      if (std::abs(ft) <= tolerance || b - a <= 1e-14) break;
      if ((ft >= 0) == (fb >= 0)) {
        b = t, fb = ft;
        if (kept == -1) fa *= 0.5;
        kept = -1;
      } else {
        a = t, fa = ft;
        if (kept == 1) fb *= 0.5;
        kept = 1;
      }
    }
    const Vec3 p = at(t);
    const bb::ValueGradient r = edge.evaluate(p);
    const double length = std::hypot(r.gradient[0], r.gradient[1], r.gradient[2]);
    for (int c = 0; c < 3; ++c) {
      position[c] = p[std::size_t(c)];
      normal[c] = length > 0 && std::isfinite(length) ? -r.gradient[std::size_t(c)] / length : 0.0;
    }
  }

  const Model& m_;
  const IsosurfaceOptions& o_;
  Vec3 lo_{}, hi_{}, h_{};
  std::array<int64_t, 3> nodes_{};
  std::array<std::vector<double>, 3> coordinates_;  // of the nodes, per axis
  detail::HugePageVector<double> values_;  // model value - iso at each node
};

}  // namespace

IsosurfaceMesh isosurface(const Trilinear& model, const IsosurfaceOptions& options) {
  return ModelIsosurface<Trilinear>(model, options).run();
}
IsosurfaceMesh isosurface(const TriquadraticBSpline& model, const IsosurfaceOptions& options) {
  return ModelIsosurface<TriquadraticBSpline>(model, options).run();
}
IsosurfaceMesh isosurface(const LinearType6& model, const IsosurfaceOptions& options) {
  return ModelIsosurface<LinearType6>(model, options).run();
}
IsosurfaceMesh isosurface(const FreudenthalQuadratic& model, const IsosurfaceOptions& options) {
  return ModelIsosurface<FreudenthalQuadratic>(model, options).run();
}
IsosurfaceMesh isosurface_kuhn(const SuperSpline& spline, const IsosurfaceOptions& options) {
  return ModelIsosurface<SuperSpline>(spline, options).run();
}

}  // namespace surfvol
