// Trivariate polynomials in Bernstein–Bézier form on a tetrahedron (thesis
// Section 7.1): barycentric coordinates (7.1), the de Casteljau algorithm
// (Algorithm 7.1) with value and directional derivatives (7.3)-(7.4), the
// gradient (7.5)-(7.6), and degree raising (7.7).
//
// Coefficients of degree q are stored in one flat array ordered by i
// descending, then j descending, then k descending, so for q = 2:
//   a2000 a1100 a1010 a1001 a0200 a0110 a0101 a0020 a0011 a0002.
// The position of a_{i,j,k,l} is coefficient_index(j, k, l) and does not
// depend on q. That makes the de Casteljau algorithm work in place: the
// level-(m-1) coefficient with indices (j, k, l) overwrites the level-m one
// with the same indices, and it only reads entries further back in the array.
#pragma once
#include <array>
#include <span>
#include <vector>

namespace surfvol {
using Vec3 = std::array<double, 3>;
}

namespace surfvol::bb {

// Highest degree the runtime functions accept (the thesis needs 1..3;
// degree raising of cubics by up to 3 stays in range).
constexpr int kMaxDegree = 6;

// dim P_q = (q+3 choose 3): 4, 10, 20, 35, ...
constexpr int num_coefficients(int q) { return (q + 1) * (q + 2) * (q + 3) / 6; }

// Position of a_{i,j,k,l} (i = q - j - k - l) in the flat coefficient array.
constexpr int coefficient_index(int j, int k, int l) {
  const int m = j + k + l, n = k + l;
  return m * (m + 1) * (m + 2) / 6 + n * (n + 1) / 2 + l;
}

struct MultiIndex {
  int i = 0, j = 0, k = 0, l = 0;
  friend bool operator==(const MultiIndex&, const MultiIndex&) = default;
};

// The multi-index of position `index` for degree q (inverse of coefficient_index).
MultiIndex multi_index(int q, int index);

// One de Casteljau step (Algorithm 7.1) in place: the coefficients of level
// q - from_degree become those of level q - from_degree + 1, i.e. the first
// num_coefficients(from_degree - 1) entries of `a` are replaced.
template <int FromDegree>
inline void de_casteljau_step(double* a, const double* lambda) {
  for (int m = 0; m < FromDegree; ++m)
    for (int n = 0; n <= m; ++n)
      for (int l = 0; l <= n; ++l) {
        const int k = n - l, j = m - n;
        const int p = coefficient_index(j, k, l);
        a[p] = lambda[0] * a[p] + lambda[1] * a[coefficient_index(j + 1, k, l)] +
               lambda[2] * a[coefficient_index(j, k + 1, l)] + lambda[3] * a[coefficient_index(j, k, l + 1)];
      }
}

// Runs the de Casteljau algorithm down to level q - 1 in place; afterwards
// a[0..3] hold a^{[q-1]}_{1,0,0,0}, a^{[q-1]}_{0,1,0,0}, a^{[q-1]}_{0,0,1,0},
// a^{[q-1]}_{0,0,0,1}.
template <int Q>
inline void de_casteljau_to_linear(double* a, const double* lambda) {
  if constexpr (Q > 1) {
    de_casteljau_step<Q>(a, lambda);
    de_casteljau_to_linear<Q - 1>(a, lambda);
  }
}

// Value p(u) and the derivatives along the edges of T, (7.4):
// edge_derivatives[nu] = dp/dς_nu with ς_nu = v_{nu+1} - v_0.
struct ValueAndEdgeDerivatives {
  double value = 0;
  std::array<double, 3> edge_derivatives{};
};

// The edge derivatives from the four coefficients a^{[q-1]} that
// de_casteljau_to_linear leaves at a point: dp/dς_nu = q (a_{nu+1} - a_0).
template <int Q>
inline std::array<double, 3> edge_derivatives_from_linear(const double* a) {
  return {Q * (a[1] - a[0]), Q * (a[2] - a[0]), Q * (a[3] - a[0])};
}

template <int Q>
inline ValueAndEdgeDerivatives de_casteljau_value_and_derivatives(const double* coefficients, const double* lambda) {
  double a[num_coefficients(Q)];
  for (int i = 0; i < num_coefficients(Q); ++i) a[i] = coefficients[i];
  de_casteljau_to_linear<Q>(a, lambda);
  return {lambda[0] * a[0] + lambda[1] * a[1] + lambda[2] * a[2] + lambda[3] * a[3], edge_derivatives_from_linear<Q>(a)};
}

// Runtime-degree versions (q in 1..kMaxDegree, coefficients of size
// num_coefficients(q); InvalidInput otherwise). lambda need not sum to 1:
// the algorithm then evaluates the homogeneous form.
double de_casteljau(int q, std::span<const double> coefficients, const std::array<double, 4>& lambda);
ValueAndEdgeDerivatives de_casteljau_with_derivatives(int q, std::span<const double> coefficients,
                                                      const std::array<double, 4>& lambda);

// A non-degenerate tetrahedron with the precomputed solution of (7.1):
// barycentric coordinates of any point, and the numbers α of (7.5) that turn
// edge derivatives into the gradient.
class Tetrahedron {
 public:
  // Throws InvalidInput when the vertices are not finite or the
  // tetrahedron is degenerate (|det| <= 1e-12 * (longest edge)^3).
  explicit Tetrahedron(const std::array<Vec3, 4>& vertices);

  const std::array<Vec3, 4>& vertices() const { return v_; }
  std::array<double, 4> barycentric(const Vec3& u) const;
  // ∇p from the edge derivatives of (7.4), by (7.5): ∇p = Σ_ν dp/dς_ν ∇λ_{ν+1}.
  Vec3 gradient(const std::array<double, 3>& edge_derivatives) const;
  // ∇λ_ν (constant vectors, Σ_ν ∇λ_ν = 0).
  const std::array<Vec3, 4>& barycentric_gradients() const { return grad_; }
  // ξ_{i,j,k,l} = (i v0 + j v1 + k v2 + l v3) / q.
  Vec3 domain_point(const MultiIndex& index) const;

 private:
  std::array<Vec3, 4> v_;
  std::array<Vec3, 4> grad_;  // ∇λ_ν; rows 1..3 are the inverse of [v1-v0 v2-v0 v3-v0]
};

struct ValueGradient {
  double value = 0;
  Vec3 gradient{};
};

// p(u) and ∇p(u) (7.6) for the polynomial of degree q with these coefficients on T.
ValueGradient evaluate(const Tetrahedron& T, int q, std::span<const double> coefficients, const Vec3& u);

// The coefficients (degree q - 1) of dp/dς_ν, (7.3), for ν = 0, 1, 2.
std::vector<double> derivative_coefficients(int q, std::span<const double> coefficients, int nu);

// The coefficients of p as a polynomial of degree q + nu, (7.7).
// q + nu must not exceed kMaxDegree.
std::vector<double> raise_degree(int q, std::span<const double> coefficients, int nu);

}  // namespace surfvol::bb
