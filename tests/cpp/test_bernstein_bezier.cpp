// Bernstein–Bézier polynomials on a tetrahedron (thesis 7.1): partition of
// unity, the explicit Bernstein form, reproduction of polynomials through
// blossoms, gradients against finite differences, (7.3), and degree raising.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <random>

#include "surfvol/bernstein_bezier.h"
#include "surfvol/errors.h"

using namespace surfvol;
using namespace surfvol::bb;

namespace {

std::mt19937 rng(12345);

double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

Tetrahedron random_tetrahedron() {
  while (true) {
    std::array<Vec3, 4> v;
    for (auto& p : v) p = {uniform(-2, 2), uniform(-2, 2), uniform(-2, 2)};
    const double a[3] = {v[1][0] - v[0][0], v[1][1] - v[0][1], v[1][2] - v[0][2]};
    const double b[3] = {v[2][0] - v[0][0], v[2][1] - v[0][1], v[2][2] - v[0][2]};
    const double c[3] = {v[3][0] - v[0][0], v[3][1] - v[0][1], v[3][2] - v[0][2]};
    const double det = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                       a[2] * (b[0] * c[1] - b[1] * c[0]);
    if (std::abs(det) > 0.5) return Tetrahedron(v);  // well-shaped enough for tight tolerances
  }
}

Vec3 random_point_near(const Tetrahedron& T) {
  // Barycentric coordinates in [-0.2, 1.2]: inside and a bit outside.
  double l[4], s = 0;
  do {
    for (double& x : l) x = uniform(-0.2, 1.2);
    s = l[0] + l[1] + l[2] + l[3];
  } while (s < 0.8);  // keeps every normalised coordinate within [-0.25, 1.5]
  Vec3 u{};
  for (int v = 0; v < 4; ++v)
    for (int d = 0; d < 3; ++d) u[d] += l[v] / s * T.vertices()[v][d];
  return u;
}

std::vector<double> random_coefficients(int q) {
  std::vector<double> a(std::size_t(num_coefficients(q)));
  for (double& x : a) x = uniform(-1, 1);
  return a;
}

double factorial(int n) { return n <= 1 ? 1.0 : n * factorial(n - 1); }

// Σ a_β B^q_β(λ) with B^q_β = q!/(i!j!k!l!) λ0^i λ1^j λ2^k λ3^l, (7.2).
double explicit_bernstein_sum(int q, const std::vector<double>& a, const std::array<double, 4>& lambda) {
  double sum = 0;
  for (int p = 0; p < num_coefficients(q); ++p) {
    const MultiIndex m = multi_index(q, p);
    sum += a[std::size_t(p)] * factorial(q) / (factorial(m.i) * factorial(m.j) * factorial(m.k) * factorial(m.l)) *
           std::pow(lambda[0], m.i) * std::pow(lambda[1], m.j) * std::pow(lambda[2], m.k) * std::pow(lambda[3], m.l);
  }
  return sum;
}

// An affine function ℓ(u) = c0 + c·u.
struct Affine {
  double c0;
  Vec3 c;
  double operator()(const Vec3& u) const { return c0 + c[0] * u[0] + c[1] * u[1] + c[2] * u[2]; }
};

Affine random_affine() { return {uniform(-1, 1), {uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)}}; }

// BB coefficients of p = ℓ_1 ... ℓ_q: a_{i,j,k,l} is the blossom of p at
// (v0 i times, v1 j times, v2 k times, v3 l times); the blossom of a product
// of affine functions is the average over all assignments of the arguments.
std::vector<double> product_coefficients(const Tetrahedron& T, const std::vector<Affine>& factors) {
  const int q = int(factors.size());
  std::vector<double> a(std::size_t(num_coefficients(q)));
  for (int p = 0; p < num_coefficients(q); ++p) {
    const MultiIndex m = multi_index(q, p);
    std::vector<int> args;
    for (int v = 0; v < 4; ++v)
      for (int r = 0; r < (v == 0 ? m.i : v == 1 ? m.j : v == 2 ? m.k : m.l); ++r) args.push_back(v);
    std::sort(args.begin(), args.end());
    double sum = 0;
    int count = 0;
    do {
      double prod = 1;
      for (int f = 0; f < q; ++f) prod *= factors[std::size_t(f)](T.vertices()[std::size_t(args[std::size_t(f)])]);
      sum += prod;
      ++count;
    } while (std::next_permutation(args.begin(), args.end()));
    a[std::size_t(p)] = sum / count;
  }
  return a;
}

}  // namespace

TEST(BernsteinBezier, IndexingIsABijection) {
  for (int q = 0; q <= kMaxDegree; ++q) {
    std::vector<int> seen(std::size_t(num_coefficients(q)), 0);
    for (int j = 0; j <= q; ++j)
      for (int k = 0; j + k <= q; ++k)
        for (int l = 0; j + k + l <= q; ++l) {
          const int p = coefficient_index(j, k, l);
          ASSERT_GE(p, 0);
          ASSERT_LT(p, num_coefficients(q));
          ++seen[std::size_t(p)];
          EXPECT_EQ(multi_index(q, p), (MultiIndex{q - j - k - l, j, k, l}));
        }
    EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int s) { return s == 1; })) << "q = " << q;
  }
  // The documented order for q = 2.
  EXPECT_EQ(multi_index(2, 5), (MultiIndex{0, 1, 1, 0}));
  EXPECT_EQ(multi_index(2, 9), (MultiIndex{0, 0, 0, 2}));
}

TEST(BernsteinBezier, BarycentricCoordinates) {
  for (int t = 0; t < 20; ++t) {
    const Tetrahedron T = random_tetrahedron();
    for (int v = 0; v < 4; ++v) {
      const auto l = T.barycentric(T.vertices()[std::size_t(v)]);
      for (int w = 0; w < 4; ++w) EXPECT_NEAR(l[std::size_t(w)], v == w ? 1.0 : 0.0, 1e-12);
    }
    const Vec3 u = random_point_near(T);
    const auto l = T.barycentric(u);
    EXPECT_NEAR(l[0] + l[1] + l[2] + l[3], 1.0, 1e-14);
    for (int d = 0; d < 3; ++d) {
      double x = 0;
      for (int v = 0; v < 4; ++v) x += l[std::size_t(v)] * T.vertices()[std::size_t(v)][std::size_t(d)];
      EXPECT_NEAR(x, u[std::size_t(d)], 1e-12);  // (7.1)
    }
  }
}

TEST(BernsteinBezier, PartitionOfUnity) {
  for (int q = 1; q <= 3; ++q)
    for (int t = 0; t < 10; ++t) {
      const Tetrahedron T = random_tetrahedron();
      const std::vector<double> ones(std::size_t(num_coefficients(q)), 1.0);
      const ValueGradient r = evaluate(T, q, ones, random_point_near(T));
      EXPECT_NEAR(r.value, 1.0, 1e-13) << "q = " << q;
      for (double g : r.gradient) EXPECT_NEAR(g, 0.0, 1e-12);
    }
}

TEST(BernsteinBezier, DeCasteljauEqualsExplicitBernsteinForm) {
  for (int q = 1; q <= kMaxDegree; ++q)
    for (int t = 0; t < 20; ++t) {
      const auto a = random_coefficients(q);
      const std::array<double, 4> lambda = {uniform(-0.3, 1), uniform(-0.3, 1), uniform(-0.3, 1), uniform(-0.3, 1)};
      EXPECT_NEAR(de_casteljau(q, a, lambda), explicit_bernstein_sum(q, a, lambda), 1e-12) << "q = " << q;
    }
}

TEST(BernsteinBezier, ReproducesPolynomials) {
  // Linear precision: the coefficients of an affine function are its values
  // at the domain points, for every degree.
  for (int q = 1; q <= 3; ++q) {
    const Tetrahedron T = random_tetrahedron();
    const Affine f = random_affine();
    std::vector<double> a(std::size_t(num_coefficients(q)));
    for (int p = 0; p < num_coefficients(q); ++p) a[std::size_t(p)] = f(T.domain_point(multi_index(q, p)));
    for (int s = 0; s < 20; ++s) {
      const Vec3 u = random_point_near(T);
      const ValueGradient r = evaluate(T, q, a, u);
      EXPECT_NEAR(r.value, f(u), 1e-12);
      for (int d = 0; d < 3; ++d) EXPECT_NEAR(r.gradient[std::size_t(d)], f.c[std::size_t(d)], 1e-11);
    }
  }
  // Products of q affine functions (e.g. x^2, xy, xyz-like cubics) from their blossoms.
  for (int q = 1; q <= 3; ++q)
    for (int t = 0; t < 10; ++t) {
      const Tetrahedron T = random_tetrahedron();
      std::vector<Affine> factors;
      for (int f = 0; f < q; ++f) factors.push_back(random_affine());
      const auto a = product_coefficients(T, factors);
      for (int s = 0; s < 10; ++s) {
        const Vec3 u = random_point_near(T);
        double p = 1;
        Vec3 grad{};
        for (int f = 0; f < q; ++f) {
          double others = 1;
          for (int g = 0; g < q; ++g)
            if (g != f) others *= factors[std::size_t(g)](u);
          p *= factors[std::size_t(f)](u);
          for (int d = 0; d < 3; ++d) grad[std::size_t(d)] += others * factors[std::size_t(f)].c[std::size_t(d)];
        }
        const ValueGradient r = evaluate(T, q, a, u);
        EXPECT_NEAR(r.value, p, 1e-12) << "q = " << q;
        for (int d = 0; d < 3; ++d) EXPECT_NEAR(r.gradient[std::size_t(d)], grad[std::size_t(d)], 1e-11) << "q = " << q;
      }
    }
}

TEST(BernsteinBezier, GradientMatchesFiniteDifferences) {
  const double step = 1e-5;
  for (int q = 1; q <= 3; ++q)
    for (int t = 0; t < 20; ++t) {
      const Tetrahedron T = random_tetrahedron();
      const auto a = random_coefficients(q);
      const Vec3 u = random_point_near(T);
      const ValueGradient r = evaluate(T, q, a, u);
      for (int d = 0; d < 3; ++d) {
        Vec3 up = u, down = u;
        up[std::size_t(d)] += step;
        down[std::size_t(d)] -= step;
        // Central differences are exact up to the cubic term: O(step^2 * |p'''|).
        const double fd = (evaluate(T, q, a, up).value - evaluate(T, q, a, down).value) / (2 * step);
        EXPECT_NEAR(r.gradient[std::size_t(d)], fd, 1e-7 * (1 + std::abs(fd))) << "q = " << q << " axis " << d;
      }
    }
}

TEST(BernsteinBezier, DerivativeCoefficientsMatchEdgeDerivatives) {
  // (7.3) as a polynomial of degree q-1 agrees with (7.4) and with the
  // directional derivative of the gradient along ς_ν = v_{ν+1} - v_0.
  for (int q = 1; q <= 3; ++q)
    for (int t = 0; t < 10; ++t) {
      const Tetrahedron T = random_tetrahedron();
      const auto a = random_coefficients(q);
      const Vec3 u = random_point_near(T);
      const auto lambda = T.barycentric(u);
      const ValueAndEdgeDerivatives e = de_casteljau_with_derivatives(q, a, lambda);
      const ValueGradient g = evaluate(T, q, a, u);
      for (int nu = 0; nu < 3; ++nu) {
        const auto d = derivative_coefficients(q, a, nu);
        const double from_73 = q == 1 ? d[0] : de_casteljau(q - 1, d, lambda);
        EXPECT_NEAR(from_73, e.edge_derivatives[std::size_t(nu)], 1e-12);
        double along = 0;
        for (int c = 0; c < 3; ++c)
          along += g.gradient[std::size_t(c)] *
                   (T.vertices()[std::size_t(nu + 1)][std::size_t(c)] - T.vertices()[0][std::size_t(c)]);
        EXPECT_NEAR(along, from_73, 1e-11);
      }
    }
}

TEST(BernsteinBezier, DegreeRaisingKeepsThePolynomial) {
  for (int q = 1; q <= 3; ++q)
    for (int nu = 1; nu <= 3; ++nu) {
      const Tetrahedron T = random_tetrahedron();
      const auto a = random_coefficients(q);
      const auto raised = raise_degree(q, a, nu);
      ASSERT_EQ(raised.size(), std::size_t(num_coefficients(q + nu)));
      for (int s = 0; s < 10; ++s) {
        const Vec3 u = random_point_near(T);
        const ValueGradient r = evaluate(T, q, a, u), R = evaluate(T, q + nu, raised, u);
        EXPECT_NEAR(R.value, r.value, 1e-13) << "q = " << q << " raised by " << nu;
        for (int d = 0; d < 3; ++d) EXPECT_NEAR(R.gradient[std::size_t(d)], r.gradient[std::size_t(d)], 1e-11);
      }
      // Raising in steps gives the same coefficients as raising at once.
      std::vector<double> stepwise = a;
      for (int r = 0; r < nu; ++r) stepwise = raise_degree(q + r, stepwise, 1);
      for (std::size_t p = 0; p < raised.size(); ++p) EXPECT_NEAR(stepwise[p], raised[p], 1e-14);
      // Raising keeps the vertex coefficients (the values at the vertices).
      EXPECT_DOUBLE_EQ(raised[0], a[0]);
      EXPECT_DOUBLE_EQ(raised[std::size_t(coefficient_index(0, 0, q + nu))],
                       a[std::size_t(coefficient_index(0, 0, q))]);
    }
  // Raising degree 0 gives constant coefficients.
  const auto c = raise_degree(0, std::vector<double>{2.5}, 2);
  EXPECT_TRUE(std::all_of(c.begin(), c.end(), [](double x) { return x == 2.5; }));
}

TEST(BernsteinBezier, BadArguments) {
  const auto a = random_coefficients(2);
  const std::array<double, 4> lambda{0.25, 0.25, 0.25, 0.25};
  EXPECT_THROW(de_casteljau(3, a, lambda), InvalidInput);
  EXPECT_THROW(de_casteljau(0, std::vector<double>{1.0}, lambda), InvalidInput);
  EXPECT_THROW(de_casteljau(kMaxDegree + 1, std::vector<double>(std::size_t(num_coefficients(kMaxDegree + 1))), lambda),
               InvalidInput);
  EXPECT_THROW(raise_degree(2, a, kMaxDegree), InvalidInput);
  EXPECT_THROW(derivative_coefficients(2, a, 3), InvalidInput);
  EXPECT_THROW(multi_index(2, 10), InvalidInput);
  EXPECT_THROW(Tetrahedron({Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{1, 1, 0}}), InvalidInput);
  EXPECT_THROW(Tetrahedron({Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, NAN}}), InvalidInput);
}
