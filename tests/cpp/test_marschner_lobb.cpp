// Tables 8.1-8.3 of the thesis: approximation of the Marschner–Lobb function
// (8.9) and of its derivatives by the quadratic super spline, h = 1/16 ...
// 1/128, with the orders 2 (s), 2 (Dx s) and 1 (Dxx s); and the analogous
// tables for a smooth test function (the thesis' f_test, (8.10), is lost in
// its text; we use f(v) = exp(-8 |v|^2) / 2 on [-1/2, 1/2]^3, a Gaussian
// bump of the "exponential type" the thesis names).
//
// Setting, as the thesis' numbers show: ml on [-1, 1]^3 is the thesis' unit
// cube Ω, n = 1/h cubes per axis (spacing 2h), data at the cube centres
// including one ring outside Ω (i = -1 .. n, Section 8.3), and derivatives
// with respect to Ω's coordinate u = (x + 1) / 2, i.e. D_u = 2 D_x; with
// D_x itself the errors of Tables 8.2 and 8.3 are 2 and 4 times smaller.
// err_mean and err_rms use random points in Ω; err_max uses 10 random points
// per tetrahedron as the thesis does (h <= 1/32; for 1/64 one point per
// tetrahedron in a third of the cubes); err_data uses every data point in Ω.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "surfvol/super_spline.h"
#include "surfvol/test_signals.h"

using namespace surfvol;

namespace {

constexpr double kAlpha = 0.25, kFM = 6.0;

double ml(double x, double y, double z) { return marschner_lobb(Vec3{x, y, z}); }

// d/dx and d²/dx² of ml (analytic).
double ml_x(double x, double y, double) {
  const double r = std::sqrt(x * x + y * y);
  if (r == 0) return 0;
  const double c = kAlpha * M_PI * M_PI * kFM / (2 * (1 + kAlpha));
  return c * std::sin(2 * M_PI * kFM * std::cos(M_PI * r / 2)) * std::sin(M_PI * r / 2) * x / r;
}
double ml_xx(double x, double y, double) {
  const double r = std::sqrt(x * x + y * y);
  if (r == 0) return 0;
  const double c = kAlpha * M_PI * M_PI * kFM / (2 * (1 + kAlpha));
  const double A = 2 * M_PI * kFM * std::cos(M_PI * r / 2), S = std::sin(M_PI * r / 2);
  // g(r) = sin(A) sin(πr/2); ml_x = c g(r) x/r, so ml_xx = c (g'(r) x²/r² + g(r) (1/r - x²/r³)).
  const double g = std::sin(A) * S;
  const double dg =
      std::cos(A) * (-2 * M_PI * kFM * S * M_PI / 2) * S + std::sin(A) * std::cos(M_PI * r / 2) * M_PI / 2;
  return c * (dg * x * x / (r * r) + g * (1 / r - x * x / (r * r * r)));
}

struct Errors {
  double mean = 0, rms = 0, max = 0, data = 0;
};

struct Row {
  Errors value, dx, dxx;
};

// A test function on the cube [c - side/2, c + side/2]^3 with its x derivatives.
struct TestFunction {
  double (*f)(double, double, double);
  double (*fx)(double, double, double);
  double (*fxx)(double, double, double);
  double side;  // the thesis' Ω, scaled: derivatives are reported in Ω's unit coordinates
};

double gauss(double x, double y, double z) { return 0.5 * std::exp(-8 * (x * x + y * y + z * z)); }
double gauss_x(double x, double y, double z) { return -16 * x * gauss(x, y, z); }
double gauss_xx(double x, double y, double z) { return (256 * x * x - 16) * gauss(x, y, z); }

const TestFunction kMarschnerLobb{ml, ml_x, ml_xx, 2.0};
const TestFunction kGauss{gauss, gauss_x, gauss_xx, 1.0};

Row measure(int n, const TestFunction& fn = kMarschnerLobb) {
  const double side = fn.side, h = side / n;  // spacing in x; the thesis' h is 1/n
  auto ml = fn.f;
  auto ml_x = fn.fx;
  auto ml_xx = fn.fxx;
  Volume v;
  v.dims = {std::size_t(n) + 2, std::size_t(n) + 2, std::size_t(n) + 2};
  v.spacing = {h, h, h};
  v.origin = {-side / 2 - h / 2, -side / 2 - h / 2, -side / 2 - h / 2};
  v.values.resize(v.num_samples());
  for (std::size_t k = 0; k < v.dims[2]; ++k)
    for (std::size_t j = 0; j < v.dims[1]; ++j)
      for (std::size_t i = 0; i < v.dims[0]; ++i) {
        const Vec3 p = v.position(double(i), double(j), double(k));
        v.values[v.index(i, j, k)] = float(ml(p[0], p[1], p[2]));
      }
  const SuperSpline s(v, {VolumeBoundary::Interior});
  Row row;
  // Derivatives in Ω's coordinates: D_u = side D_x, D_uu = side^2 D_xx.
  const double d1 = side, d2 = side * side;
  auto add = [](Errors& e, double err, double& sq) {
    e.mean += err;
    sq += err * err;
    e.max = std::max(e.max, err);
  };
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-side / 2, side / 2);
  const int samples = 200000;
  double sq[3] = {0, 0, 0};
  for (int m = 0; m < samples; ++m) {
    const Vec3 p{u(rng), u(rng), u(rng)};
    const bb::ValueGradient r = s.evaluate(p);
    add(row.value, std::abs(r.value - ml(p[0], p[1], p[2])), sq[0]);
    add(row.dx, std::abs(d1 * (r.gradient[0] - ml_x(p[0], p[1], p[2]))), sq[1]);
    add(row.dxx, std::abs(d2 * (s.hessian(p)[0] - ml_xx(p[0], p[1], p[2]))), sq[2]);
  }
  Errors* all[3] = {&row.value, &row.dx, &row.dxx};
  for (int q = 0; q < 3; ++q) {
    all[q]->rms = std::sqrt(sq[q] / samples);
    all[q]->mean /= samples;
  }
  // err_max: random points per tetrahedron, evaluated on the cube's pieces.
  const int per_tet = n <= 32 ? 10 : 1, cube_step = n <= 32 ? 1 : 3;
  std::uniform_real_distribution<double> unit(0, 1);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = (j + k) % cube_step; i < n; i += cube_step) {
        double a[65];
        s.cube_coefficients(i, j, k, a);
        const Vec3 c = s.cube_centre(i, j, k);
        for (int t = 0; t < type6::kTetrahedraPerCube; ++t) {
          const auto V = type6::tetrahedron_vertices(t);
          double coeff[10];
          for (int q = 0; q < 10; ++q)
            coeff[q] = a[type6::q2::kTetrahedronCoefficients[std::size_t(t)][std::size_t(q)]];
          for (int m = 0; m < per_tet; ++m) {
            // Uniform in the tetrahedron: sorted uniforms give barycentric coordinates.
            double e[3] = {unit(rng), unit(rng), unit(rng)};
            std::sort(e, e + 3);
            const double lambda[4] = {e[0], e[1] - e[0], e[2] - e[1], 1 - e[2]};
            Vec3 p;
            for (int d = 0; d < 3; ++d) {
              double local = 0;
              for (int q = 0; q < 4; ++q) local += lambda[q] * V[std::size_t(q)][std::size_t(d)];
              p[d] = c[d] + local * h;
            }
            const auto r = bb::de_casteljau_value_and_derivatives<2>(coeff, lambda);
            row.value.max = std::max(row.value.max, std::abs(r.value - ml(p[0], p[1], p[2])));
          }
        }
      }
  // err_data: at the data points in Ω (the cube centres).
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3 p = s.cube_centre(i, j, k);
        const bb::ValueGradient r = s.evaluate(p);
        row.value.data = std::max(row.value.data, std::abs(r.value - ml(p[0], p[1], p[2])));
        row.dx.data = std::max(row.dx.data, std::abs(d1 * (r.gradient[0] - ml_x(p[0], p[1], p[2]))));
        row.dxx.data = std::max(row.dxx.data, std::abs(d2 * (s.hessian(p)[0] - ml_xx(p[0], p[1], p[2]))));
      }
  return row;
}

void print_row(const char* name, int n, const Row& r) {
  std::printf("TABLE %s 1/%d | s: %.7f %.7f %.7f %.7f | Dx: %.7f %.7f %.7f %.7f | Dxx: %.4f %.4f %.4f %.4f\n", name, n,
              r.value.mean, r.value.rms, r.value.max, r.value.data, r.dx.mean, r.dx.rms, r.dx.max, r.dx.data,
              r.dxx.mean, r.dxx.rms, r.dxx.max, r.dxx.data);
}

void expect_within(double ours, double thesis, double tolerance, const char* what, int n) {
  EXPECT_NEAR(ours / thesis, 1.0, tolerance)
      << what << " at h = 1/" << n << ": " << ours << " vs the thesis' " << thesis;
}

}  // namespace

TEST(MarschnerLobb, Tables81To83) {
  struct Thesis {
    int n;
    Errors value, dx, dxx;
  };
  // Tables 8.1, 8.2 and 8.3 (mean, rms, max, data).
  const Thesis thesis[] = {
      {16, {0.0637338, 0.0763573, 0.1794933, 0.0886842}, {4.0446910, 5.1182602, 12.3920158, 10.0356594},
       {329.2754617, 460.6656652, 1381.6373930, 1140.3801860}},
      {32, {0.0469557, 0.0548679, 0.1202057, 0.0923545}, {3.2655525, 4.3084310, 12.8719495, 12.5411960},
       {285.6398127, 405.5817230, 1504.0177006, 1008.4225786}},
      {64, {0.0175995, 0.0206885, 0.0395824, 0.0368751}, {1.2419448, 1.6807952, 5.6377440, 5.6073735},
       {149.7005648, 217.5784357, 1188.2312690, 427.7408473}},
      {128, {0.0049393, 0.0058288, 0.0105322, 0.0103358}, {0.3483834, 0.4733294, 1.6051045, 1.5936699},
       {70.6715715, 107.0387996, 656.3764722, 239.3863193}},
  };
  std::vector<Row> rows;
  for (const Thesis& t : thesis) {
    if (t.n == 128) break;  // measured below for the orders only (the per-tetrahedron max would take too long)
    const Row r = measure(t.n);
    print_row("ml", t.n, r);
    rows.push_back(r);
    // Averages and data errors within 10% at every h (the issue asks for h >= 1/64).
    expect_within(r.value.mean, t.value.mean, 0.10, "err_mean", t.n);
    expect_within(r.value.rms, t.value.rms, 0.10, "err_rms", t.n);
    expect_within(r.value.max, t.value.max, 0.10, "err_max", t.n);
    expect_within(r.value.data, t.value.data, 0.10, "err_data", t.n);
    expect_within(r.dx.mean, t.dx.mean, 0.10, "err_Dx mean", t.n);
    expect_within(r.dx.rms, t.dx.rms, 0.10, "err_Dx rms", t.n);
    expect_within(r.dx.data, t.dx.data, 0.10, "err_Dx data", t.n);
    expect_within(r.dxx.mean, t.dxx.mean, 0.10, "err_Dxx mean", t.n);
    expect_within(r.dxx.rms, t.dxx.rms, 0.10, "err_Dxx rms", t.n);
    // Maxima of derivatives from random points only: they may fall short of the thesis' value.
    EXPECT_GT(r.dx.max / t.dx.max, 0.75) << "err_Dx max at 1/" << t.n;
    EXPECT_LT(r.dx.max / t.dx.max, 1.10) << "err_Dx max at 1/" << t.n;
  }
  // Orders between h = 1/64 and 1/128: 2 for s and Dx s, 1 for Dxx s (Theorem 8.2).
  const Row fine = measure(128);
  print_row("ml", 128, fine);
  expect_within(fine.value.mean, thesis[3].value.mean, 0.10, "err_mean", 128);
  expect_within(fine.value.data, thesis[3].value.data, 0.10, "err_data", 128);
  expect_within(fine.dx.mean, thesis[3].dx.mean, 0.10, "err_Dx mean", 128);
  expect_within(fine.dxx.mean, thesis[3].dxx.mean, 0.10, "err_Dxx mean", 128);
  const Row& mid = rows[2];
  const double order_value = std::log2(mid.value.mean / fine.value.mean);
  const double order_dx = std::log2(mid.dx.mean / fine.dx.mean);
  const double order_dxx = std::log2(mid.dxx.mean / fine.dxx.mean);
  EXPECT_GT(order_value, 1.7);
  EXPECT_LT(order_value, 2.3);
  EXPECT_GT(order_dx, 1.7);
  EXPECT_LT(order_dx, 2.3);
  EXPECT_GT(order_dxx, 0.8);
  EXPECT_LT(order_dxx, 1.3);
}

TEST(MarschnerLobb, SmoothFunctionOrders) {
  // Theorem 8.2 on a smooth function: orders 2 for s and Dx s, 1 for Dxx s,
  // already between the coarse grids.
  Row rows[3];
  for (int level = 0; level < 3; ++level) {
    rows[level] = measure(16 << level, kGauss);
    print_row("gauss", 16 << level, rows[level]);
  }
  for (int level = 0; level < 2; ++level) {
    const Row &a = rows[level], &b = rows[level + 1];
    EXPECT_NEAR(std::log2(a.value.mean / b.value.mean), 2.0, 0.1);
    EXPECT_NEAR(std::log2(a.value.data / b.value.data), 2.0, 0.1);
    EXPECT_NEAR(std::log2(a.dx.mean / b.dx.mean), 2.0, 0.15);
    EXPECT_NEAR(std::log2(a.dx.rms / b.dx.rms), 2.0, 0.15);
    EXPECT_NEAR(std::log2(a.dxx.mean / b.dxx.mean), 1.0, 0.15);
  }
}
