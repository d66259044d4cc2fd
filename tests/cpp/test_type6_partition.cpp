// The type-6 partition Δ (thesis 7.2, 7.4): counts (7.8) and dim S^0_q from
// the explicit mesh, point location by plane signs, the L-table barycentric
// coordinates, and the per-cube quadratic coefficient tables.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "surfvol/bernstein_bezier.h"
#include "surfvol/errors.h"
#include "surfvol/type6_partition.h"

using namespace surfvol;
using namespace surfvol::type6;

namespace {

using Key = std::array<int64_t, 3>;

// A point as integer coordinates in units of 1/(2q): exact keys for domain points.
Key key_of(const Vec3& p, int scale) {
  return {int64_t(std::llround(p[0] * scale)), int64_t(std::llround(p[1] * scale)),
          int64_t(std::llround(p[2] * scale))};
}

Vec3 vertex(const TetrahedralMesh& m, int32_t v) {
  return {m.positions[3 * std::size_t(v)], m.positions[3 * std::size_t(v) + 1], m.positions[3 * std::size_t(v) + 2]};
}

double signed_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]},
               w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
          u[2] * (v[0] * w[1] - v[1] * w[0])) /
         6;
}

struct Counted {
  int64_t tetrahedra, faces, edges, vertices, boundary_faces;
  int max_face_use;
};

Counted count(const TetrahedralMesh& m) {
  std::set<std::array<int32_t, 2>> edges;
  std::map<std::array<int32_t, 3>, int> faces;
  for (std::size_t t = 0; t < m.tetrahedra.size() / 4; ++t) {
    std::array<int32_t, 4> v;
    for (int c = 0; c < 4; ++c) v[c] = m.tetrahedra[4 * t + c];
    std::sort(v.begin(), v.end());
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) edges.insert({v[a], v[b]});
    for (int skip = 0; skip < 4; ++skip) {
      std::array<int32_t, 3> f;
      int n = 0;
      for (int c = 0; c < 4; ++c)
        if (c != skip) f[n++] = v[c];
      ++faces[f];
    }
  }
  Counted c{int64_t(m.tetrahedra.size() / 4), int64_t(faces.size()), int64_t(edges.size()),
            int64_t(m.positions.size() / 3), 0, 0};
  for (const auto& [f, uses] : faces) {
    c.boundary_faces += uses == 1;
    c.max_face_use = std::max(c.max_face_use, uses);
  }
  return c;
}

}  // namespace

TEST(Type6Partition, CountsMatchFormula78) {
  for (int n = 1; n <= 4; ++n) {
    const TetrahedralMesh m = partition_mesh(n, n, n);
    const Counted c = count(m);
    const PartitionCounts f = partition_counts(n);
    EXPECT_EQ(c.tetrahedra, f.tetrahedra) << "n = " << n;
    EXPECT_EQ(c.faces, f.faces) << "n = " << n;
    EXPECT_EQ(c.edges, f.edges) << "n = " << n;
    EXPECT_EQ(c.vertices, f.vertices) << "n = " << n;
    // A partition: each inner triangle is shared by two tetrahedra, the
    // boundary has 4 triangles per cube face, and χ = V - E + F - T = 1.
    EXPECT_EQ(c.max_face_use, 2);
    EXPECT_EQ(c.boundary_faces, 6 * 4 * n * n);
    EXPECT_EQ(c.vertices - c.edges + c.faces - c.tetrahedra, 1);
  }
  // Boxes that are not cubes: still a ball with the right volume, 1/24 per tetrahedron.
  const TetrahedralMesh m = partition_mesh(3, 1, 2);
  const Counted c = count(m);
  EXPECT_EQ(c.vertices - c.edges + c.faces - c.tetrahedra, 1);
  EXPECT_EQ(c.boundary_faces, 4 * 2 * (3 * 1 + 1 * 2 + 3 * 2));
  for (std::size_t t = 0; t < m.tetrahedra.size() / 4; ++t)
    EXPECT_NEAR(signed_volume(vertex(m, m.tetrahedra[4 * t]), vertex(m, m.tetrahedra[4 * t + 1]),
                              vertex(m, m.tetrahedra[4 * t + 2]), vertex(m, m.tetrahedra[4 * t + 3])),
                1.0 / 24, 1e-15);
  EXPECT_THROW(partition_mesh(0, 1, 1), InvalidInput);
}

TEST(Type6Partition, DomainPointsCountIsDimensionOfContinuousSplines) {
  // Section 7.3.3: D_{q,Δ} is a minimal determining set of S^0_q(Δ), so the
  // number of distinct domain points is (4q^2+1) q n^3 + 6 q^2 n^2 + 3 q n + 1 (Table 7.1).
  for (int n = 1; n <= 3; ++n) {
    const TetrahedralMesh m = partition_mesh(n, n, n);
    for (int q = 1; q <= 3; ++q) {
      std::set<Key> points;
      for (std::size_t t = 0; t < m.tetrahedra.size() / 4; ++t) {
        const bb::Tetrahedron T({vertex(m, m.tetrahedra[4 * t]), vertex(m, m.tetrahedra[4 * t + 1]),
                                 vertex(m, m.tetrahedra[4 * t + 2]), vertex(m, m.tetrahedra[4 * t + 3])});
        for (int p = 0; p < bb::num_coefficients(q); ++p)
          points.insert(key_of(T.domain_point(bb::multi_index(q, p)), 2 * q));
      }
      EXPECT_EQ(int64_t(points.size()), continuous_spline_dimension(q, n)) << "q = " << q << ", n = " << n;
    }
    // q = 2: vertices plus edge midpoints.
    const PartitionCounts f = partition_counts(n);
    EXPECT_EQ(continuous_spline_dimension(2, n), f.vertices + f.edges);
  }
  EXPECT_EQ(continuous_spline_dimension(2, 1), 65);  // the 65 coefficients of one cube (Section 8.3)
}

TEST(Type6Partition, LocationAndLTableBarycentrics) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<bb::Tetrahedron> tets;
  for (int t = 0; t < kTetrahedraPerCube; ++t) tets.emplace_back(tetrahedron_vertices(t));
  std::vector<int> hits(kTetrahedraPerCube, 0);
  auto check_point = [&](double x, double y, double z) {
    const int t = locate_tetrahedron(x, y, z);
    ASSERT_GE(t, 0) << x << " " << y << " " << z;
    const auto fast = barycentric_in_cube(t, x, y, z);
    const auto exact = tets[std::size_t(t)].barycentric({x, y, z});
    for (int nu = 0; nu < 4; ++nu) {
      EXPECT_NEAR(fast[nu], exact[nu], 1e-15);
      EXPECT_GE(fast[nu], -1e-15) << "point (" << x << ", " << y << ", " << z << ") outside tetrahedron " << t;
    }
    ++hits[std::size_t(t)];
  };
  for (int s = 0; s < 20000; ++s) check_point(u(rng), u(rng), u(rng));
  EXPECT_TRUE(
      std::all_of(hits.begin(), hits.end(), [](int h) { return h > 500; }));  // every cell is reached (1/24 each)
  // Points on the planes, edges, corners and faces of Q0: every sign pattern with zeros.
  const double grid[] = {-0.5, -0.25, 0.0, 0.25, 0.5};
  for (double x : grid)
    for (double y : grid)
      for (double z : grid) check_point(x, y, z);
  for (int s = 0; s < 2000; ++s) {  // on the diagonal planes x = ±y, x = ±z, y = ±z
    const double a = u(rng), b = u(rng);
    check_point(a, a, b);
    check_point(a, -a, b);
    check_point(a, b, a);
    check_point(b, a, -a);
  }
}

TEST(Type6Partition, ThesisExampleTetrahedron) {
  // Section 7.4: v1 = (-1/2,-1/2,-1/2), v2 = (1/2,-1/2,-1/2), v3 = (0,0,-1/2) has
  // λ0 = 1 + 2z, λ1 = -x - y, λ2 = x - y, λ3 = 2 (y - z), E = [(2) | (3,4) | (0,4)].
  // Our tables order v1, v2 for positive orientation, so λ1 and λ2 may be swapped.
  int found = -1;
  for (int t = 0; t < kTetrahedraPerCube; ++t) {
    const auto v = tetrahedron_vertices(t);
    const bool corners = (v[1] == Vec3{-0.5, -0.5, -0.5} && v[2] == Vec3{0.5, -0.5, -0.5}) ||
                         (v[2] == Vec3{-0.5, -0.5, -0.5} && v[1] == Vec3{0.5, -0.5, -0.5});
    if (corners && v[3] == Vec3{0, 0, -0.5}) found = t;
  }
  ASSERT_GE(found, 0);
  const bool swapped = tetrahedron_vertices(found)[1][0] > 0;
  const double x = 0.1, y = -0.3, z = -0.35;
  const auto l = barycentric_in_cube(found, x, y, z);
  EXPECT_DOUBLE_EQ(l[0], 1 + 2 * z);
  EXPECT_DOUBLE_EQ(l[swapped ? 2 : 1], -x - y);
  EXPECT_DOUBLE_EQ(l[swapped ? 1 : 2], x - y);
  EXPECT_NEAR(l[3], 2 * (y - z), 1e-15);
  EXPECT_EQ(detail::kLTable[std::size_t(found)].l0, 2);
  const auto& first = swapped ? detail::kLTable[std::size_t(found)].l2 : detail::kLTable[std::size_t(found)].l1;
  const auto& second = swapped ? detail::kLTable[std::size_t(found)].l1 : detail::kLTable[std::size_t(found)].l2;
  EXPECT_EQ((std::set<int>{first[0], first[1]}), (std::set<int>{3, 4}));
  EXPECT_EQ((std::set<int>{second[0], second[1]}), (std::set<int>{0, 4}));
}

TEST(Type6Partition, BarycentricGradientsAreTheAlphaTable) {
  for (int t = 0; t < kTetrahedraPerCube; ++t) {
    const bb::Tetrahedron T(tetrahedron_vertices(t));
    const auto g = barycentric_gradients(t);
    for (int nu = 0; nu < 4; ++nu)
      for (int d = 0; d < 3; ++d) {
        EXPECT_NEAR(g[nu][d], T.barycentric_gradients()[nu][d], 1e-15);
        const double a = std::abs(g[nu][d]);
        EXPECT_TRUE(a == 0 || a == 1 || a == 2) << "tet " << t;
      }
  }
}

TEST(Type6Partition, QuadraticCubeCoefficientTables) {
  const auto points = cube_domain_points_q2();
  // 65 distinct points: 50 on the cube's surface, 14 in the middle layer, the centre (Figure 8.3).
  std::set<Key> distinct;
  int outer = 0, middle = 0, centre = 0;
  for (const Vec3& p : points) {
    distinct.insert(key_of(p, 4));
    const double r = std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
    outer += r == 0.5;
    middle += r == 0.25;
    centre += r == 0;
  }
  EXPECT_EQ(distinct.size(), 65u);
  EXPECT_EQ(outer, 50);
  EXPECT_EQ(middle, 14);
  EXPECT_EQ(centre, 1);
  // The named positions lie where their names say.
  EXPECT_EQ(points[q2::vertex(7)], (Vec3{0.5, 0.5, 0.5}));
  EXPECT_EQ(points[q2::edge(0, 1, 0)], (Vec3{0, 0.5, -0.5}));
  EXPECT_EQ(points[q2::face_point(5, 1, 0)], (Vec3{0.25, -0.25, 0.5}));
  EXPECT_EQ(points[q2::centre_face(2)], (Vec3{0, -0.25, 0}));
  // Each tetrahedron's 10 domain points are cube domain points; together they are all 65.
  std::vector<int> used(65, 0);
  for (int t = 0; t < kTetrahedraPerCube; ++t) {
    const bb::Tetrahedron T(tetrahedron_vertices(t));
    for (int p = 0; p < 10; ++p) {
      const int c = q2::kTetrahedronCoefficients[std::size_t(t)][std::size_t(p)];
      EXPECT_EQ(T.domain_point(bb::multi_index(2, p)), points[std::size_t(c)]) << "tet " << t << " point " << p;
      ++used[std::size_t(c)];
    }
  }
  EXPECT_TRUE(std::all_of(used.begin(), used.end(), [](int u) { return u > 0; }));
  EXPECT_EQ(used[q2::centre()], 24);  // the centre is a vertex of every tetrahedron
  EXPECT_EQ(used[q2::centre_face(0)], 4);
}
