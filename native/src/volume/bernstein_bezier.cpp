// Bernstein–Bézier tools on one tetrahedron (thesis Section 7.1; de Casteljau
// 1963, Farin 1986, Hoschek & Lasser 1993). The de Casteljau recursion itself
// is the header's template so that the reconstruction's inner loops inline it.
#include "surfvol/bernstein_bezier.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "surfvol/errors.h"

namespace surfvol::bb {
namespace {

void check_degree(int q, int lowest, const char* what) {
  if (q < lowest || q > kMaxDegree)
    throw InvalidInput(std::string(what) + ": degree " + std::to_string(q) + " is outside " + std::to_string(lowest) +
                       ".." + std::to_string(kMaxDegree));
}

void check_size(int q, std::span<const double> a, const char* what) {
  if (a.size() != std::size_t(num_coefficients(q)))
    throw InvalidInput(std::string(what) + ": degree " + std::to_string(q) + " needs " +
                       std::to_string(num_coefficients(q)) + " coefficients, got " + std::to_string(a.size()));
}

double binomial(int n, int k) {
  if (k < 0 || k > n) return 0;
  double r = 1;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

template <int Q>
ValueAndEdgeDerivatives dispatch_one(std::span<const double> a, const std::array<double, 4>& lambda) {
  return de_casteljau_value_and_derivatives<Q>(a.data(), lambda.data());
}

}  // namespace

MultiIndex multi_index(int q, int index) {
  check_degree(q, 0, "multi_index");
  if (index < 0 || index >= num_coefficients(q))
    throw InvalidInput("multi_index: position " + std::to_string(index) + " is outside 0.." +
                       std::to_string(num_coefficients(q) - 1) + " for degree " + std::to_string(q));
  for (int m = 0; m <= q; ++m)
    for (int n = 0; n <= m; ++n)
      for (int l = 0; l <= n; ++l)
        if (coefficient_index(m - n, n - l, l) == index) return {q - m, m - n, n - l, l};
  return {};  // not reached: the loops cover every position
}

ValueAndEdgeDerivatives de_casteljau_with_derivatives(int q, std::span<const double> a,
                                                      const std::array<double, 4>& lambda) {
  check_degree(q, 1, "de_casteljau");
  check_size(q, a, "de_casteljau");
  switch (q) {
    case 1: return dispatch_one<1>(a, lambda);
    case 2: return dispatch_one<2>(a, lambda);
    case 3: return dispatch_one<3>(a, lambda);
    case 4: return dispatch_one<4>(a, lambda);
    case 5: return dispatch_one<5>(a, lambda);
    default: return dispatch_one<6>(a, lambda);
  }
}

double de_casteljau(int q, std::span<const double> a, const std::array<double, 4>& lambda) {
  return de_casteljau_with_derivatives(q, a, lambda).value;
}

Tetrahedron::Tetrahedron(const std::array<Vec3, 4>& vertices) : v_(vertices) {
  Eigen::Matrix3d M;
  double longest = 0;
  for (int c = 0; c < 4; ++c)
    for (int d = 0; d < 3; ++d)
      if (!std::isfinite(v_[c][d])) throw InvalidInput("tetrahedron vertex " + std::to_string(c) + " is not finite");
  for (int c = 0; c < 3; ++c)
    for (int d = 0; d < 3; ++d) M(d, c) = v_[c + 1][d] - v_[0][d];
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) {
      const double e = std::hypot(v_[a][0] - v_[b][0], v_[a][1] - v_[b][1], v_[a][2] - v_[b][2]);
      longest = std::max(longest, e);
    }
  const double det = M.determinant();
  if (!(std::abs(det) > 1e-12 * longest * longest * longest))
    throw InvalidInput("degenerate tetrahedron: volume " + std::to_string(std::abs(det) / 6) +
                       " for a longest edge of " + std::to_string(longest));
  const Eigen::Matrix3d inv = M.inverse();
  for (int nu = 1; nu < 4; ++nu)
    for (int d = 0; d < 3; ++d) grad_[nu][d] = inv(nu - 1, d);
  for (int d = 0; d < 3; ++d) grad_[0][d] = -(grad_[1][d] + grad_[2][d] + grad_[3][d]);
}

std::array<double, 4> Tetrahedron::barycentric(const Vec3& u) const {
  const double r[3] = {u[0] - v_[0][0], u[1] - v_[0][1], u[2] - v_[0][2]};
  std::array<double, 4> lambda;
  for (int nu = 1; nu < 4; ++nu) lambda[nu] = grad_[nu][0] * r[0] + grad_[nu][1] * r[1] + grad_[nu][2] * r[2];
  lambda[0] = 1 - lambda[1] - lambda[2] - lambda[3];
  return lambda;
}

Vec3 Tetrahedron::gradient(const std::array<double, 3>& d) const {
  Vec3 g{};
  for (int c = 0; c < 3; ++c) g[c] = d[0] * grad_[1][c] + d[1] * grad_[2][c] + d[2] * grad_[3][c];
  return g;
}

Vec3 Tetrahedron::domain_point(const MultiIndex& m) const {
  const int q = m.i + m.j + m.k + m.l;
  if (q <= 0 || m.i < 0 || m.j < 0 || m.k < 0 || m.l < 0)
    throw InvalidInput("domain_point: the multi-index needs non-negative entries with a positive sum");
  Vec3 p{};
  for (int d = 0; d < 3; ++d) p[d] = (m.i * v_[0][d] + m.j * v_[1][d] + m.k * v_[2][d] + m.l * v_[3][d]) / q;
  return p;
}

ValueGradient evaluate(const Tetrahedron& T, int q, std::span<const double> coefficients, const Vec3& u) {
  const ValueAndEdgeDerivatives r = de_casteljau_with_derivatives(q, coefficients, T.barycentric(u));
  return {r.value, T.gradient(r.edge_derivatives)};
}

std::vector<double> derivative_coefficients(int q, std::span<const double> a, int nu) {
  check_degree(q, 1, "derivative_coefficients");
  check_size(q, a, "derivative_coefficients");
  if (nu < 0 || nu > 2) throw InvalidInput("derivative_coefficients: edge direction must be 0, 1 or 2");
  // (7.3): q (a_{i, j+j_ν, k+k_ν, l+l_ν} - a_{i+1, j, k, l}) over i+j+k+l = q-1.
  std::vector<double> d(std::size_t(num_coefficients(q - 1)));
  for (int p = 0; p < num_coefficients(q - 1); ++p) {
    const MultiIndex m = multi_index(q - 1, p);
    const int along = coefficient_index(m.j + (nu == 0), m.k + (nu == 1), m.l + (nu == 2));
    d[std::size_t(p)] = q * (a[std::size_t(along)] - a[std::size_t(coefficient_index(m.j, m.k, m.l))]);
  }
  return d;
}

std::vector<double> raise_degree(int q, std::span<const double> a, int nu) {
  check_degree(q, 0, "raise_degree");
  check_size(q, a, "raise_degree");
  if (nu < 0 || q + nu > kMaxDegree)
    throw InvalidInput("raise_degree: target degree " + std::to_string(q + nu) + " is outside " + std::to_string(q) +
                       ".." + std::to_string(kMaxDegree));
  const int r = q + nu;
  const double denominator = binomial(r, q);
  std::vector<double> out(std::size_t(num_coefficients(r)), 0.0);
  for (int P = 0; P < num_coefficients(r); ++P) {
    const MultiIndex M = multi_index(r, P);
    double sum = 0;
    for (int p = 0; p < num_coefficients(q); ++p) {
      const MultiIndex m = multi_index(q, p);
      const double w = binomial(M.i, m.i) * binomial(M.j, m.j) * binomial(M.k, m.k) * binomial(M.l, m.l);
      sum += w * a[std::size_t(p)];
    }
    out[std::size_t(P)] = sum / denominator;
  }
  return out;
}

}  // namespace surfvol::bb
