// The type-6 tetrahedral partition Δ of a box of cubes (thesis Section 7.2):
// every cube is split into 24 congruent tetrahedra by the six planes through
// its opposite edges (equivalently: six pyramids from the centre to the
// faces, each cut in four by the face diagonals). Section 7.4's point
// location (six plane signs and a lookup table) and barycentric coordinates
// (the L-table: additions only) work in cube-local coordinates.
//
// Local coordinates: the cube Q0 = [-1/2, 1/2]^3 of edge length 1 centred at
// the origin. Tetrahedron t = 4 f + e (f = 0..5, e = 0..3) lies in the
// pyramid over face f = 2 a + s (axis a, side s: 0 at -1/2, 1 at +1/2) and
// touches the face's edge e (e = 0, 1: the edges along the face's first
// other axis o1 at o2 = -1/2, +1/2; e = 2, 3: along o2 at o1 = -1/2, +1/2,
// with o1 < o2 the two axes other than a). Vertices as in Section 7.4:
// v0 = the centre, v1 and v2 the two corners of that edge, v3 the face
// centre. Unlike the example of Section 7.4, v1 and v2 are ordered so that
// every tetrahedron is positively oriented (det[v1-v0, v2-v0, v3-v0] > 0).
//
// Corner b = bx + 2 by + 4 bz has the coordinates (b_d ? +1/2 : -1/2).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace surfvol {
using Vec3 = std::array<double, 3>;
}

namespace surfvol::type6 {

constexpr int kTetrahedraPerCube = 24;

// Counts (7.8) of an n x n x n box of cubes.
struct PartitionCounts {
  int64_t tetrahedra = 0, faces = 0, edges = 0, vertices = 0;
};
PartitionCounts partition_counts(int64_t n);

// dim S^0_q(Δ) = (4q^2 + 1) q n^3 + 6 q^2 n^2 + 3 q n + 1 (Section 7.3.3):
// the number of distinct domain points of degree q.
int64_t continuous_spline_dimension(int q, int64_t n);

// Δ of the box [0, nx] x [0, ny] x [0, nz] of unit cubes as an explicit tetrahedral
// mesh: each shared vertex once (cube corners, face centres, cube centres),
// 4 vertex indices per tetrahedron, positively oriented, cube by cube
// (x fastest), 24 per cube in the local order above.
struct TetrahedralMesh {
  std::vector<double> positions;    // 3 per vertex
  std::vector<int32_t> tetrahedra;  // 4 per tetrahedron
};
TetrahedralMesh partition_mesh(int nx, int ny, int nz);

// The local geometry, as compile-time tables.
namespace detail {

// Doubled local coordinates (integers): corners (±1, ±1, ±1), face centres ±e_a, centre 0.
struct IntTet {
  std::array<std::array<int, 3>, 4> v;
};

constexpr std::array<int, 3> corner_doubled(int b) { return {(b & 1) ? 1 : -1, (b & 2) ? 1 : -1, (b & 4) ? 1 : -1}; }

constexpr std::array<int, 3> cross(const std::array<int, 3>& a, const std::array<int, 3>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
constexpr int dot(const std::array<int, 3>& a, const std::array<int, 3>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// The two corners (as corner indices) of edge e of face f, lower coordinate along the edge first.
constexpr std::array<int, 2> face_edge_corners(int f, int e) {
  const int a = f / 2, s = f % 2;
  const int o1 = a == 0 ? 1 : 0, o2 = a == 2 ? 1 : 2;
  const int along = e < 2 ? o1 : o2, across = e < 2 ? o2 : o1;
  const int base = (s << a) | ((e & 1) << across);
  return {base, base | (1 << along)};
}

constexpr std::array<IntTet, kTetrahedraPerCube> make_tets() {
  std::array<IntTet, kTetrahedraPerCube> tets{};
  for (int f = 0; f < 6; ++f)
    for (int e = 0; e < 4; ++e) {
      const int a = f / 2, s = f % 2;
      auto [c1, c2] = face_edge_corners(f, e);
      std::array<int, 3> d{0, 0, 0};
      d[a] = s ? 1 : -1;
      std::array<int, 3> v1 = corner_doubled(c1), v2 = corner_doubled(c2);
      if (dot(v1, cross(v2, d)) < 0) {
        const auto t = v1;
        v1 = v2;
        v2 = t;
      }
      tets[4 * f + e] = IntTet{{std::array<int, 3>{0, 0, 0}, v1, v2, d}};
    }
  return tets;
}
inline constexpr std::array<IntTet, kTetrahedraPerCube> kTets = make_tets();

// L-table (Section 7.4): with L = [x, y, z, -x, -y, -z],
// λ0 = 1 + (L[l0] + L[l0]), λ1 = L[l1[0]] + L[l1[1]], λ2 = L[l2[0]] + L[l2[1]],
// λ3 = 1 - λ0 - λ1 - λ2.
struct LEntry {
  int l0;
  std::array<int, 2> l1, l2;
};

// ∇λ_ν = 2 (V_a × V_b) / det[V1 V2 V3] in doubled coordinates (Cramer's rule, v0 = 0).
constexpr std::array<int, 3> doubled_gradient_numerator(const IntTet& t, int nu) {
  const auto& V = t.v;
  return nu == 1 ? cross(V[2], V[3]) : nu == 2 ? cross(V[3], V[1]) : cross(V[1], V[2]);
}

constexpr std::array<int, 2> l_pair(const std::array<int, 3>& numerator, int det) {
  std::array<int, 2> out{-1, -1};
  int found = 0;
  for (int d = 0; d < 3; ++d) {
    const int g = 2 * numerator[d];  // ∇λ * det
    if (g == 0) continue;
    if (found < 2) out[found] = d + (g * det < 0 ? 3 : 0);
    ++found;
  }
  return found == 2 ? out : std::array<int, 2>{-1, -1};  // -1: not of the L form (a test checks it never happens)
}

constexpr std::array<LEntry, kTetrahedraPerCube> make_l_table() {
  std::array<LEntry, kTetrahedraPerCube> table{};
  for (int t = 0; t < kTetrahedraPerCube; ++t) {
    const IntTet& T = kTets[t];
    const int det = dot(T.v[1], cross(T.v[2], T.v[3]));
    const int a = (t / 4) / 2, s = (t / 4) % 2;
    table[t].l0 = s ? a + 3 : a;  // λ0 = 1 - 2|u_a| on the pyramid over face (a, s)
    table[t].l1 = l_pair(doubled_gradient_numerator(T, 1), det);
    table[t].l2 = l_pair(doubled_gradient_numerator(T, 2), det);
  }
  return table;
}
inline constexpr std::array<LEntry, kTetrahedraPerCube> kLTable = make_l_table();

// The six planes (7.11): P0 = x+y, P1 = x-y, P2 = x+z, P3 = x-z, P4 = y+z, P5 = y-z.
constexpr int plane_code_doubled(const std::array<int, 3>& p) {
  const int P[6] = {p[0] + p[1], p[0] - p[1], p[0] + p[2], p[0] - p[2], p[1] + p[2], p[1] - p[2]};
  int code = 0;
  for (int nu = 0; nu < 6; ++nu) code |= (P[nu] >= 0 ? 1 : 0) << nu;
  return code;
}

constexpr std::array<int8_t, 64> make_location_table() {
  std::array<int8_t, 64> table{};
  for (auto& x : table) x = -1;
  for (int t = 0; t < kTetrahedraPerCube; ++t) {
    std::array<int, 3> centroid4{0, 0, 0};  // 4 x centroid in doubled coordinates: no plane passes through it
    for (int v = 0; v < 4; ++v)
      for (int d = 0; d < 3; ++d) centroid4[d] += kTets[t].v[v][d];
    table[plane_code_doubled(centroid4)] = int8_t(t);
  }
  return table;
}
// Plane-sign code -> tetrahedron; -1 for the 40 codes no cell of Q0 has.
inline constexpr std::array<int8_t, 64> kLocationTable = make_location_table();

// ∇λ_ν of each tetrahedron in local coordinates (entries 0, ±1, ±2).
constexpr std::array<std::array<std::array<int8_t, 3>, 4>, kTetrahedraPerCube> make_gradient_table() {
  std::array<std::array<std::array<int8_t, 3>, 4>, kTetrahedraPerCube> g{};
  for (int t = 0; t < kTetrahedraPerCube; ++t) {
    const IntTet& T = kTets[t];
    const int det = dot(T.v[1], cross(T.v[2], T.v[3]));
    for (int nu = 1; nu < 4; ++nu) {
      const auto num = doubled_gradient_numerator(T, nu);
      for (int d = 0; d < 3; ++d) g[t][nu][d] = int8_t(2 * num[d] / det);
    }
    for (int d = 0; d < 3; ++d) g[t][0][d] = int8_t(-(g[t][1][d] + g[t][2][d] + g[t][3][d]));
  }
  return g;
}
inline constexpr std::array<std::array<std::array<int8_t, 3>, 4>, kTetrahedraPerCube> kBarycentricGradients =
    make_gradient_table();

}  // namespace detail

// The tetrahedron of Q0 that contains the local point u: six additions, six
// sign checks, a table lookup. A sign counts as positive when P_ν(u) >= 0,
// i.e. a point on a plane goes to the cell containing u + ε (3, 2, 1), which
// always exists, so every point of Q0 gets a tetrahedron that contains it.
inline int locate_tetrahedron(double x, double y, double z) {
  const int code = int(x + y >= 0) | int(x - y >= 0) << 1 | int(x + z >= 0) << 2 | int(x - z >= 0) << 3 |
                   int(y + z >= 0) << 4 | int(y - z >= 0) << 5;
  return detail::kLocationTable[std::size_t(code)];
}

// Barycentric coordinates of the local point (x, y, z) w.r.t. tetrahedron t,
// from the L-table without multiplications (Section 7.4).
inline std::array<double, 4> barycentric_in_cube(int t, double x, double y, double z) {
  const double L[6] = {x, y, z, -x, -y, -z};
  const detail::LEntry& e = detail::kLTable[std::size_t(t)];
  const double l0 = 1 + (L[e.l0] + L[e.l0]);
  const double l1 = L[e.l1[0]] + L[e.l1[1]];
  const double l2 = L[e.l2[0]] + L[e.l2[1]];
  return {l0, l1, l2, 1 - l0 - l1 - l2};
}

// Vertices of tetrahedron t in local coordinates.
std::array<Vec3, 4> tetrahedron_vertices(int t);

// ∇λ_ν of tetrahedron t in local coordinates: the numbers α of (7.5)
// (∇p = Σ_ν dp/dς_ν ∇λ_{ν+1}). Entries are 0, ±1 or ±2.
std::array<Vec3, 4> barycentric_gradients(int t);

// Quadratic Bernstein–Bézier coefficients of a spline on Δ, per cube: 65
// domain points (Table 7.1, q = 2, n = 1), numbered in the order in which
// Section 8.3 determines them:
//   0..11  a_e   cube edge midpoints, edge 4 a + b_o1 + 2 b_o2 (axis a, corner bits of the other axes)
//   12..19 a_v   corners b
//   20..43 a_m   20 + 4 f + b_o1 + 2 b_o2: midpoint of corner (on face f) and face centre
//   44..49 a_d   face centres f
//   50..57 a_c   50 + b: midpoint of centre and corner b
//   58..63 a_g   58 + f: midpoint of centre and face centre f
//   64     a_vQ  the centre
namespace q2 {
constexpr int kCoefficientsPerCube = 65;
constexpr int edge(int axis, int bit_o1, int bit_o2) { return 4 * axis + bit_o1 + 2 * bit_o2; }
constexpr int vertex(int corner) { return 12 + corner; }
constexpr int face_point(int face, int bit_o1, int bit_o2) { return 20 + 4 * face + bit_o1 + 2 * bit_o2; }
constexpr int face_centre(int face) { return 44 + face; }
constexpr int centre_corner(int corner) { return 50 + corner; }
constexpr int centre_face(int face) { return 58 + face; }
constexpr int centre() { return 64; }
}  // namespace q2

namespace q2 {
// Quadrupled local coordinates (units of 1/4) of the 65 domain points.
constexpr std::array<std::array<int, 3>, kCoefficientsPerCube> make_domain_points() {
  std::array<std::array<int, 3>, kCoefficientsPerCube> p{};
  auto other_axes = [](int a) { return std::array<int, 2>{a == 0 ? 1 : 0, a == 2 ? 1 : 2}; };
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 4; ++b) {
      const auto o = other_axes(a);
      std::array<int, 3> e{0, 0, 0};
      e[o[0]] = (b & 1) ? 2 : -2;
      e[o[1]] = (b & 2) ? 2 : -2;
      p[edge(a, b & 1, b >> 1)] = e;
    }
  for (int c = 0; c < 8; ++c) {
    const auto d = detail::corner_doubled(c);
    p[vertex(c)] = {2 * d[0], 2 * d[1], 2 * d[2]};
    p[centre_corner(c)] = d;
  }
  for (int f = 0; f < 6; ++f) {
    const int a = f / 2, side = f % 2 ? 1 : -1;
    const auto o = other_axes(a);
    for (int b = 0; b < 4; ++b) {
      std::array<int, 3> m{0, 0, 0};
      m[a] = 2 * side;
      m[o[0]] = (b & 1) ? 1 : -1;
      m[o[1]] = (b & 2) ? 1 : -1;
      p[face_point(f, b & 1, b >> 1)] = m;
    }
    std::array<int, 3> d{0, 0, 0}, g{0, 0, 0};
    d[a] = 2 * side;
    g[a] = side;
    p[face_centre(f)] = d;
    p[centre_face(f)] = g;
  }
  p[centre()] = {0, 0, 0};
  return p;
}
inline constexpr std::array<std::array<int, 3>, kCoefficientsPerCube> kDomainPoints = make_domain_points();

// For tetrahedron t, the cube coefficient index of each of its 10 quadratic
// Bernstein–Bézier coefficients, in the order of surfvol/bernstein_bezier.h
// (a2000 a1100 a1010 a1001 a0200 a0110 a0101 a0020 a0011 a0002).
constexpr std::array<std::array<uint8_t, 10>, kTetrahedraPerCube> make_tetrahedron_coefficients() {
  std::array<std::array<uint8_t, 10>, kTetrahedraPerCube> map{};
  constexpr int pairs[10][2] = {{0, 0}, {0, 1}, {0, 2}, {0, 3}, {1, 1}, {1, 2}, {1, 3}, {2, 2}, {2, 3}, {3, 3}};
  for (int t = 0; t < kTetrahedraPerCube; ++t)
    for (int p = 0; p < 10; ++p) {
      const auto& A = detail::kTets[t].v[pairs[p][0]];
      const auto& B = detail::kTets[t].v[pairs[p][1]];
      const std::array<int, 3> point{A[0] + B[0], A[1] + B[1], A[2] + B[2]};  // (A + B) / 2 in quadrupled units
      map[t][p] = 255;
      for (int c = 0; c < kCoefficientsPerCube; ++c)
        if (kDomainPoints[c] == point) map[t][p] = uint8_t(c);
    }
  return map;
}
inline constexpr std::array<std::array<uint8_t, 10>, kTetrahedraPerCube> kTetrahedronCoefficients =
    make_tetrahedron_coefficients();
}  // namespace q2

// Local coordinates of the 65 domain points.
std::array<Vec3, q2::kCoefficientsPerCube> cube_domain_points_q2();

}  // namespace surfvol::type6
