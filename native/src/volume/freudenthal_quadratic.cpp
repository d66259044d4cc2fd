// Quadratic C0 interpolation on the Freudenthal partition (thesis 8.6.3).
#include "surfvol/freudenthal_quadratic.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "surfvol/errors.h"

namespace surfvol {

FreudenthalQuadratic::FreudenthalQuadratic(const Volume& volume)
    : dims_(volume.dims), spacing_(volume.spacing), origin_(volume.origin), values_(volume.values) {
  validate_volume(volume, true);
  for (int a = 0; a < 3; ++a) {
    if (dims_[a] < 3)
      throw InvalidInput("the Freudenthal quadratic model needs at least 3 samples per axis, axis " +
                         std::to_string(a) + " has " + std::to_string(dims_[a]));
    cubes_[a] = int((dims_[a] - 1) / 2);
  }
}

Vec3 FreudenthalQuadratic::domain_max() const {
  return {origin_[0] + 2.0 * cubes_[0] * spacing_[0], origin_[1] + 2.0 * cubes_[1] * spacing_[1],
          origin_[2] + 2.0 * cubes_[2] * spacing_[2]};
}

std::array<int, 3> FreudenthalQuadratic::tetrahedron_order(const std::array<double, 3>& u) {
  auto before = [&](int a, int b) {
    const double ua = u[std::size_t(a)], ub = u[std::size_t(b)];
    return ua > ub || (ua == ub && a < b);
  };
  std::array<int, 3> order{0, 1, 2};
  std::sort(order.begin(), order.end(), before);
  return order;
}

std::array<double, 4> FreudenthalQuadratic::barycentric(const std::array<int, 3>& order,
                                                        const std::array<double, 3>& u) {
  const double u0 = u[std::size_t(order[0])], u1 = u[std::size_t(order[1])], u2 = u[std::size_t(order[2])];
  return {1 - u0, u0 - u1, u1 - u2, u2};
}

std::array<double, 10> FreudenthalQuadratic::tetrahedron_coefficients(int i, int j, int k,
                                                                      const std::array<int, 3>& order) const {
  int V[4][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {1, 1, 1}};
  V[1][order[0]] = 1;
  V[2][order[0]] = V[2][order[1]] = 1;
  const std::size_t base[3] = {2 * std::size_t(i), 2 * std::size_t(j), 2 * std::size_t(k)};
  // Samples at doubled local coordinates D in {0, 1, 2}^3.
  auto sample = [&](int dx, int dy, int dz) {
    return double(values_[(base[0] + std::size_t(dx)) +
                          dims_[0] * ((base[1] + std::size_t(dy)) + dims_[1] * (base[2] + std::size_t(dz)))]);
  };
  double f_vertex[4];
  for (int v = 0; v < 4; ++v) f_vertex[v] = sample(2 * V[v][0], 2 * V[v][1], 2 * V[v][2]);
  // Quadratic interpolation at the domain points: a_vertex = f, a_edge = 2 f(mid) - (f(a) + f(b)) / 2.
  constexpr int pairs[10][2] = {{0, 0}, {0, 1}, {0, 2}, {0, 3}, {1, 1}, {1, 2}, {1, 3}, {2, 2}, {2, 3}, {3, 3}};
  std::array<double, 10> a;
  for (int q = 0; q < 10; ++q) {
    const int u = pairs[q][0], w = pairs[q][1];
    a[std::size_t(q)] = u == w ? f_vertex[u]
                               : 2 * sample(V[u][0] + V[w][0], V[u][1] + V[w][1], V[u][2] + V[w][2]) -
                                     0.5 * (f_vertex[u] + f_vertex[w]);
  }
  return a;
}

bb::ValueGradient FreudenthalQuadratic::evaluate(const Vec3& p) const {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  int cube[3];
  std::array<double, 3> u;
  for (int a = 0; a < 3; ++a) {
    const double t = (p[a] - origin_[a]) / (2 * spacing_[a]);  // in cube units
    if (!(t >= 0 && t <= cubes_[a])) return {kNaN, {kNaN, kNaN, kNaN}};
    cube[a] = std::min(int(t), cubes_[a] - 1);
    u[std::size_t(a)] = t - cube[a];
  }
  const std::array<int, 3> s = tetrahedron_order(u);
  const std::array<double, 4> lambda = barycentric(s, u);
  const std::array<double, 10> a = tetrahedron_coefficients(cube[0], cube[1], cube[2], s);
  const bb::ValueAndEdgeDerivatives r = bb::de_casteljau_value_and_derivatives<2>(a.data(), lambda.data());
  // ∇λ1 = e_s0 - e_s1, ∇λ2 = e_s1 - e_s2, ∇λ3 = e_s2 in cube units (7.5); cubes are 2 spacings wide.
  double g[3] = {0, 0, 0};
  g[s[0]] += r.edge_derivatives[0];
  g[s[1]] += r.edge_derivatives[1] - r.edge_derivatives[0];
  g[s[2]] += r.edge_derivatives[2] - r.edge_derivatives[1];
  return {r.value, {g[0] / (2 * spacing_[0]), g[1] / (2 * spacing_[1]), g[2] / (2 * spacing_[2])}};
}

}  // namespace surfvol
