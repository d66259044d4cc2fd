// The type-6 tetrahedral partition Δ (thesis Sections 7.2 and 7.4): counts
// (7.8), the explicit tetrahedral mesh of a box of cubes, and the local
// tables of the header checked at compile time.
#include "surfvol/type6_partition.h"

#include <string>

#include "surfvol/errors.h"

namespace surfvol::type6 {
namespace {

constexpr bool every_tet_is_positive() {
  for (const auto& t : detail::kTets)
    if (detail::dot(t.v[1], detail::cross(t.v[2], t.v[3])) <= 0) return false;
  return true;
}
static_assert(every_tet_is_positive(), "tetrahedra must be positively oriented");

constexpr bool l_table_complete() {
  for (const auto& e : detail::kLTable)
    if (e.l1[0] < 0 || e.l1[1] < 0 || e.l2[0] < 0 || e.l2[1] < 0) return false;
  return true;
}
static_assert(l_table_complete(), "every λ1, λ2 must be a sum of two entries of L (Section 7.4)");

constexpr int located_cells() {
  int n = 0;
  for (int8_t t : detail::kLocationTable) n += t >= 0;
  return n;
}
static_assert(located_cells() == kTetrahedraPerCube, "the six planes must give 24 distinct sign codes");

constexpr bool coefficient_map_complete() {
  for (const auto& t : q2::kTetrahedronCoefficients)
    for (uint8_t c : t)
      if (c >= q2::kCoefficientsPerCube) return false;
  return true;
}
constexpr bool gradients_are_exact_integers() {
  for (int t = 0; t < kTetrahedraPerCube; ++t) {
    const auto& T = detail::kTets[t];
    const int det = detail::dot(T.v[1], detail::cross(T.v[2], T.v[3]));
    for (int nu = 1; nu < 4; ++nu)
      for (int c : detail::doubled_gradient_numerator(T, nu))
        if ((2 * c) % det != 0) return false;
  }
  return true;
}
static_assert(gradients_are_exact_integers(), "∇λ must be integer vectors in local coordinates");

static_assert(coefficient_map_complete(), "every domain point of a tetrahedron must be one of the cube's 65");

}  // namespace

PartitionCounts partition_counts(int64_t n) {
  if (n < 1) throw InvalidInput("partition_counts: n must be >= 1, got " + std::to_string(n));
  return {24 * n * n * n, 48 * n * n * n + 12 * n * n, 29 * n * n * n + 18 * n * n + 3 * n,
          5 * n * n * n + 6 * n * n + 3 * n + 1};
}

int64_t continuous_spline_dimension(int q, int64_t n) {
  if (q < 1 || n < 1) throw InvalidInput("continuous_spline_dimension: q and n must be >= 1");
  const int64_t Q = q;
  return (4 * Q * Q + 1) * Q * n * n * n + 6 * Q * Q * n * n + 3 * Q * n + 1;
}

TetrahedralMesh partition_mesh(int nx, int ny, int nz) {
  if (nx < 1 || ny < 1 || nz < 1)
    throw InvalidInput("partition_mesh: the box needs at least one cube per axis, got " + std::to_string(nx) + " x " +
                       std::to_string(ny) + " x " + std::to_string(nz));
  // Vertices on the doubled lattice (cube corners even, centres odd), numbered on first use.
  const int64_t X = 2 * int64_t(nx) + 1, Y = 2 * int64_t(ny) + 1, Z = 2 * int64_t(nz) + 1;
  if (X * Y * Z > (int64_t(1) << 31))
    throw InvalidInput("partition_mesh: the box is too large for int32 vertex indices");
  std::vector<int32_t> id(std::size_t(X * Y * Z), -1);
  TetrahedralMesh mesh;
  mesh.tetrahedra.reserve(std::size_t(96) * std::size_t(nx) * std::size_t(ny) * std::size_t(nz));
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& tet : detail::kTets)
          for (const auto& v : tet.v) {
            const int64_t gx = 2 * i + 1 + v[0], gy = 2 * j + 1 + v[1], gz = 2 * k + 1 + v[2];
            int32_t& slot = id[std::size_t(gx + X * (gy + Y * gz))];
            if (slot < 0) {
              slot = int32_t(mesh.positions.size() / 3);
              mesh.positions.insert(mesh.positions.end(), {0.5 * double(gx), 0.5 * double(gy), 0.5 * double(gz)});
            }
            mesh.tetrahedra.push_back(slot);
          }
  return mesh;
}

std::array<Vec3, 4> tetrahedron_vertices(int t) {
  if (t < 0 || t >= kTetrahedraPerCube)
    throw InvalidInput("tetrahedron index " + std::to_string(t) + " is outside 0..23");
  std::array<Vec3, 4> out;
  for (int v = 0; v < 4; ++v)
    for (int d = 0; d < 3; ++d) out[v][d] = 0.5 * detail::kTets[t].v[v][d];
  return out;
}

std::array<Vec3, 4> barycentric_gradients(int t) {
  if (t < 0 || t >= kTetrahedraPerCube)
    throw InvalidInput("tetrahedron index " + std::to_string(t) + " is outside 0..23");
  std::array<Vec3, 4> g{};
  for (int nu = 0; nu < 4; ++nu)
    for (int d = 0; d < 3; ++d) g[nu][d] = detail::kBarycentricGradients[t][nu][d];
  return g;
}

std::array<Vec3, q2::kCoefficientsPerCube> cube_domain_points_q2() {
  std::array<Vec3, q2::kCoefficientsPerCube> out;
  for (int c = 0; c < q2::kCoefficientsPerCube; ++c)
    for (int d = 0; d < 3; ++d) out[c][d] = 0.25 * q2::kDomainPoints[c][d];
  return out;
}

}  // namespace surfvol::type6
