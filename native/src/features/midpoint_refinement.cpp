// 1-to-4 midpoint subdivision, the resampling step that thesis 3.4.2 asks
// for before topological operators are applied to a coarse or irregular
// mesh ("otherwise the input mesh should be resampled or remeshed").
//
// Midpoints keep the geometry exactly (flat faces stay flat, creases stay
// where they are) while every input edge becomes a chain of 2^levels edges,
// so that the 1-ring operators act on a fraction of an input edge, and every
// face gets interior vertices whose curvature is zero. Each refined vertex
// remembers the input corner it is closest to in barycentric terms, which is
// how feature_lines_from_curvature maps its lines back.
#include <algorithm>
#include <array>
#include <string>

#include "common/vertex_corners.h"
#include "surfvol/errors.h"
#include "surfvol/features.h"

namespace surfvol {
namespace {

// The distinct edges of a triangle list in compressed rows: for vertex a,
// the neighbours b > a in edge_to[edge_begin[a] .. edge_begin[a + 1]); the
// edge id is the position in edge_to.
struct Edges {
  std::vector<uint32_t> edge_begin;
  std::vector<int32_t> edge_to;

  explicit Edges(MeshView mesh) : edge_begin(mesh.num_vertices() + 1, 0) {
    const detail::VertexCorners vc(mesh);
    const auto& T = mesh.triangles;
    const std::size_t n = mesh.num_vertices();
    edge_to.reserve(mesh.triangles.size() / 2 + n);
    for (std::size_t a = 0; a < n; ++a) {
      const std::size_t first = edge_to.size();
      for (uint32_t i = vc.offsets[a]; i < vc.offsets[a + 1]; ++i) {
        const uint32_t c = vc.corners[i];
        const std::size_t t = c / 3, k = c % 3;
        for (const int32_t b : {T[3 * t + (k + 1) % 3], T[3 * t + (k + 2) % 3]}) {
          if (std::size_t(b) <= a) continue;
          if (std::find(edge_to.begin() + std::ptrdiff_t(first), edge_to.end(), b) == edge_to.end())
            edge_to.push_back(b);
        }
      }
      edge_begin[a + 1] = uint32_t(edge_to.size());
    }
  }

  std::size_t size() const { return edge_to.size(); }

  uint32_t id(int32_t a, int32_t b) const {
    if (a > b) std::swap(a, b);
    const auto begin = edge_to.begin() + edge_begin[std::size_t(a)];
    const auto end = edge_to.begin() + edge_begin[std::size_t(a) + 1];
    return uint32_t(std::find(begin, end, b) - edge_to.begin());
  }
};

void check_triangles(MeshView mesh) {
  validate_mesh(mesh);
  const auto& T = mesh.triangles;
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t)
    if (T[3 * t] == T[3 * t + 1] || T[3 * t + 1] == T[3 * t + 2] || T[3 * t] == T[3 * t + 2])
      throw InvalidInput("triangle " + std::to_string(t) + " repeats a vertex; it has no edge midpoints");
}

void check_levels(int levels) {
  // Barycentric coordinates are kept as integers in units of 2^-levels.
  if (levels < 0 || levels > 15) throw InvalidInput("refinement levels must be in 0..15, got " + std::to_string(levels));
}

}  // namespace

std::size_t midpoint_refinement_vertices(std::size_t vertices, std::size_t edges, std::size_t triangles, int levels) {
  check_levels(levels);
  // Per round: every edge gets a midpoint (V += E), splits in two and each
  // triangle adds three inner edges (E = 2E + 3F), and F = 4F.
  double v = double(vertices), e = double(edges), f = double(triangles);
  for (int l = 0; l < levels; ++l) {
    v += e;
    e = 2 * e + 3 * f;
    f *= 4;
  }
  return v > 1e18 ? std::size_t(-1) : std::size_t(v);
}

std::size_t midpoint_refinement_vertices(MeshView mesh, int levels) {
  check_triangles(mesh);
  return midpoint_refinement_vertices(mesh.num_vertices(), Edges(mesh).size(), mesh.num_triangles(), levels);
}

RefinedMesh midpoint_refinement(MeshView mesh, int levels) {
  check_triangles(mesh);
  check_levels(levels);
  RefinedMesh r;
  r.levels = levels;
  r.mesh.positions.assign(mesh.positions.begin(), mesh.positions.end());
  r.mesh.triangles.assign(mesh.triangles.begin(), mesh.triangles.end());
  const std::size_t m0 = mesh.num_triangles();
  r.input_triangle.resize(m0);
  // Barycentric coordinates of each triangle's corners in its input
  // triangle, as integers in units of 2^-level.
  std::vector<std::array<uint16_t, 9>> bary(m0, {1, 0, 0, 0, 1, 0, 0, 0, 1});
  for (std::size_t t = 0; t < m0; ++t) r.input_triangle[t] = int32_t(t);

  for (int level = 0; level < levels; ++level) {
    const MeshView current = r.mesh.view();
    const Edges edges(current);
    const std::size_t n = current.num_vertices(), m = current.num_triangles();
    if (n + edges.size() > std::size_t(INT32_MAX))
      throw InvalidInput("midpoint refinement to level " + std::to_string(level + 1) + " would exceed 2^31 vertices");
    std::vector<double> P(3 * (n + edges.size()));
    std::copy(current.positions.begin(), current.positions.end(), P.begin());
    for (std::size_t a = 0; a < n; ++a)
      for (uint32_t e = edges.edge_begin[a]; e < edges.edge_begin[a + 1]; ++e) {
        const auto b = std::size_t(edges.edge_to[e]);
        for (int k = 0; k < 3; ++k) P[3 * (n + e) + std::size_t(k)] = 0.5 * (P[3 * a + std::size_t(k)] + P[3 * b + std::size_t(k)]);
      }
    std::vector<int32_t> T(12 * m);
    std::vector<int32_t> parent(4 * m);
    std::vector<std::array<uint16_t, 9>> B(4 * m);
    const auto& T0 = current.triangles;
    for (std::size_t t = 0; t < m; ++t) {
      const int32_t a = T0[3 * t], b = T0[3 * t + 1], c = T0[3 * t + 2];
      const auto ab = int32_t(n + edges.id(a, b)), bc = int32_t(n + edges.id(b, c)), ca = int32_t(n + edges.id(c, a));
      // Same orientation as the parent: three corner triangles and the middle one.
      const int32_t children[4][3] = {{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}};
      // Coordinates in the finer unit: corners double, a midpoint is the sum of its two ends.
      std::array<std::array<uint16_t, 3>, 6> q{};
      for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j) q[std::size_t(k)][std::size_t(j)] = uint16_t(2 * bary[t][std::size_t(3 * k + j)]);
      for (int j = 0; j < 3; ++j) {
        q[3][std::size_t(j)] = uint16_t((q[0][std::size_t(j)] + q[1][std::size_t(j)]) / 2);  // ab
        q[4][std::size_t(j)] = uint16_t((q[1][std::size_t(j)] + q[2][std::size_t(j)]) / 2);  // bc
        q[5][std::size_t(j)] = uint16_t((q[2][std::size_t(j)] + q[0][std::size_t(j)]) / 2);  // ca
      }
      const int slots[4][3] = {{0, 3, 5}, {3, 1, 4}, {5, 4, 2}, {3, 4, 5}};
      for (int c4 = 0; c4 < 4; ++c4) {
        const std::size_t child = 4 * t + std::size_t(c4);
        for (int k = 0; k < 3; ++k) {
          T[3 * child + std::size_t(k)] = children[c4][k];
          for (int j = 0; j < 3; ++j)
            B[child][std::size_t(3 * k + j)] = q[std::size_t(slots[c4][k])][std::size_t(j)];
        }
        parent[child] = r.input_triangle[t];
      }
    }
    r.mesh.positions = std::move(P);
    r.mesh.triangles = std::move(T);
    r.input_triangle = std::move(parent);
    bary = std::move(B);
  }

  // Dominant corner: a vertex on an input edge has non-zero coordinates only
  // for that edge's ends, whichever of its two input triangles is asked, so
  // every refined triangle around a vertex gives the same answer.
  const std::size_t n = r.mesh.view().num_vertices();
  r.input_vertex.assign(n, -1);
  const auto& T = r.mesh.triangles;
  for (std::size_t t = 0; t < r.mesh.view().num_triangles(); ++t)
    for (int k = 0; k < 3; ++k) {
      const auto v = std::size_t(T[3 * t + std::size_t(k)]);
      if (r.input_vertex[v] >= 0) continue;
      const std::size_t p = std::size_t(r.input_triangle[t]);
      int32_t best = -1;
      int best_weight = -1;
      for (int j = 0; j < 3; ++j) {
        const int w = bary[t][std::size_t(3 * k + j)];
        const int32_t corner = mesh.triangles[3 * p + std::size_t(j)];
        if (w > best_weight || (w == best_weight && corner < best)) {
          best = corner;
          best_weight = w;
        }
      }
      r.input_vertex[v] = best;
    }
  // Input vertices without triangles map to themselves.
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v)
    if (r.input_vertex[v] < 0) r.input_vertex[v] = int32_t(v);
  return r;
}

}  // namespace surfvol
