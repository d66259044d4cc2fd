// The comparison models of thesis 8.6.3 (trilinear, triquadratic B-spline,
// quadratic C0 on the Freudenthal partition), and Figure 8.6's gradient test:
// the angular error of each model's gradient on the sphere |x| = 0.4 from
// 8^3 and 16^3 samples of f = |x|.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "surfvol/errors.h"
#include "surfvol/freudenthal_quadratic.h"
#include "surfvol/linear_type6.h"
#include "surfvol/super_spline.h"
#include "surfvol/trilinear.h"
#include "surfvol/triquadratic_bspline.h"

#include "sampled_volume.h"

using namespace surfvol;

namespace {

using test::Fn;
using test::sample;

}  // namespace

TEST(Trilinear, ReproducesTrilinearFunctionsAndInterpolates) {
  const Fn f = [](double x, double y, double z) { return 1 - x + 2 * y * z + 0.5 * x * y * z; };
  const Volume v = sample({5, 4, 6}, {0.5, 0.25, 1.0}, {-1, 0.5, -2}, f);
  const Trilinear t(v, TrilinearGradient::Analytic);
  std::mt19937 rng(1);
  for (int n = 0; n < 1000; ++n) {
    Vec3 p;
    for (int a = 0; a < 3; ++a)
      p[a] = std::uniform_real_distribution<double>(t.domain_min()[a], t.domain_max()[a])(rng);
    const bb::ValueGradient r = t.evaluate(p);
    EXPECT_NEAR(r.value, f(p[0], p[1], p[2]), 1e-12);
    EXPECT_NEAR(r.gradient[0], -1 + 0.5 * p[1] * p[2], 1e-11);
    EXPECT_NEAR(r.gradient[1], 2 * p[2] + 0.5 * p[0] * p[2], 1e-11);
    EXPECT_NEAR(r.gradient[2], 2 * p[1] + 0.5 * p[0] * p[1], 1e-11);
  }
  // Interpolation at the samples, the upper corner included; NaN outside.
  for (std::size_t i : {std::size_t(0), std::size_t(4)})
    EXPECT_EQ(t.evaluate(v.position(double(i), 3, 5)).value, double(v.at(i, 3, 5)));
  EXPECT_TRUE(std::isnan(t.evaluate({-1.01, 1, 0}).value));
}

TEST(Trilinear, CentralDifferenceGradients) {
  // Central differences are exact for quadratics at inner samples, and their
  // trilinear interpolation reproduces linear gradients.
  const Volume v =
      sample({6, 6, 6}, {0.5, 0.5, 0.5}, {0, 0, 0}, [](double x, double y, double z) { return x * x + y - z; });
  const Trilinear t(v, TrilinearGradient::CentralDifferences);
  EXPECT_EQ(t.gradient_mode(), TrilinearGradient::CentralDifferences);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> inner(0.5, 2.0);  // cells whose corners are all inner samples
  for (int n = 0; n < 500; ++n) {
    const Vec3 p{inner(rng), inner(rng), inner(rng)};
    const bb::ValueGradient r = t.evaluate(p);
    EXPECT_NEAR(r.gradient[0], 2 * p[0], 1e-6);  // float samples
    EXPECT_NEAR(r.gradient[1], 1, 1e-6);
    EXPECT_NEAR(r.gradient[2], -1, 1e-6);
  }
  // One-sided at the border: d/dx of x^2 between the samples at 0 and 0.5.
  EXPECT_NEAR(t.evaluate({0, 1, 1}).gradient[0], 0.5, 1e-6);
  // The value-only path is evaluate's value, bit for bit (iso-surfaces of
  // the model use it), in both gradient modes, and NaN outside.
  const Trilinear analytic(v, TrilinearGradient::Analytic);
  std::uniform_real_distribution<double> around(-0.3, 2.8);  // the domain is [0, 2.5]^3
  for (int n = 0; n < 2000; ++n) {
    const Vec3 p{around(rng), around(rng), around(rng)};
    for (const Trilinear* model : {&t, &analytic}) {
      const double value = model->value(p), evaluated = model->evaluate(p).value;
      if (std::isnan(evaluated))
        EXPECT_TRUE(std::isnan(value));
      else
        EXPECT_EQ(value, evaluated);
    }
  }
  Volume thin = v;
  thin.dims = {1, 6, 36};
  EXPECT_THROW(Trilinear{thin}, InvalidInput);
}

TEST(TriquadraticBSpline, ReproductionAndSmoothness) {
  // Σ i B(t - i) = t, Σ i² B(t - i) = t² + 1/4 (B has variance 1/4): multilinear
  // functions exactly, squares shifted by h²/4 as with the super spline.
  const Vec3 h{0.125, 0.25, 0.0625};
  const Fn multilinear = [](double x, double y, double z) { return 1 - x + 2 * y * z + 0.5 * x * y * z; };
  const Fn square = [](double x, double, double) { return x * x; };
  const Volume v1 = sample({9, 8, 10}, h, {-0.5, -1, 0.25}, multilinear),
               v2 = sample({9, 8, 10}, h, {-0.5, -1, 0.25}, square);
  const TriquadraticBSpline s1(v1, VolumeBoundary::Interior), s2(v2, VolumeBoundary::Interior);
  std::mt19937 rng(3);
  for (int n = 0; n < 1000; ++n) {
    Vec3 p;
    for (int a = 0; a < 3; ++a)
      p[a] = std::uniform_real_distribution<double>(s1.domain_min()[a], s1.domain_max()[a])(rng);
    const bb::ValueGradient r = s1.evaluate(p);
    EXPECT_NEAR(r.value, multilinear(p[0], p[1], p[2]), 1e-13);
    EXPECT_NEAR(r.gradient[1], 2 * p[2] + 0.5 * p[0] * p[2], 1e-11);
    const bb::ValueGradient q = s2.evaluate(p);
    EXPECT_NEAR(q.value, p[0] * p[0] + h[0] * h[0] / 4, 1e-13);
    EXPECT_NEAR(q.gradient[0], 2 * p[0], 1e-11);
  }
  // C1 across cube faces (random data): gradients from both sides of x = face agree.
  Volume noise = v1;
  for (float& x : noise.values) x = std::uniform_real_distribution<float>(0, 1)(rng);
  const TriquadraticBSpline s(noise, VolumeBoundary::Clamp);
  for (int n = 0; n < 200; ++n) {
    const double face = noise.origin[0] + (2 + n % 5 + 0.5) * h[0],
                 y = std::uniform_real_distribution<double>(-0.9, 0.7)(rng),
                 z = std::uniform_real_distribution<double>(0.3, 0.8)(rng), e = 1e-9;
    const bb::ValueGradient lo = s.evaluate({face - e, y, z}), hi = s.evaluate({face + e, y, z});
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(lo.gradient[a], hi.gradient[a], 1e-5);
  }
  EXPECT_TRUE(std::isnan(s.evaluate({100, 0, 0}).value));
}

TEST(FreudenthalQuadratic, ReproducesQuadraticsAndInterpolates) {
  const Fn quadratic = [](double x, double y, double z) {
    return 0.5 - x + 2 * y + x * x - 3 * y * z + 0.25 * z * z + x * y - 2 * x * z;
  };
  const Volume v = sample({9, 7, 10}, {0.125, 0.25, 0.0625}, {-0.5, -1, 0.25}, quadratic);
  const FreudenthalQuadratic f(v);
  EXPECT_EQ(f.domain_max()[0], -0.5 + 8 * 0.125);
  EXPECT_EQ(f.domain_max()[2], 0.25 + 8 * 0.0625);  // 10 samples: the last layer is not used
  std::mt19937 rng(4);
  for (int n = 0; n < 2000; ++n) {
    Vec3 p;
    for (int a = 0; a < 3; ++a)
      p[a] = std::uniform_real_distribution<double>(f.domain_min()[a], f.domain_max()[a])(rng);
    const bb::ValueGradient r = f.evaluate(p);
    EXPECT_NEAR(r.value, quadratic(p[0], p[1], p[2]), 1e-12);
    EXPECT_NEAR(r.gradient[0], -1 + 2 * p[0] + p[1] - 2 * p[2], 1e-10);
    EXPECT_NEAR(r.gradient[1], 2 - 3 * p[2] + p[0], 1e-10);
    EXPECT_NEAR(r.gradient[2], -3 * p[1] + 0.5 * p[2] - 2 * p[0], 1e-10);
  }
  // Interpolation of arbitrary data at every sample it uses; C0 (nearby points agree).
  Volume noise = v;
  for (float& x : noise.values) x = std::uniform_real_distribution<float>(0, 1)(rng);
  const FreudenthalQuadratic g(noise);
  for (std::size_t k = 0; k < 9; ++k)
    for (std::size_t j = 0; j < 7; ++j)
      for (std::size_t i = 0; i < 9; ++i)
        EXPECT_NEAR(g.evaluate(noise.position(double(i), double(j), double(k))).value, double(noise.at(i, j, k)),
                    1e-12);
  for (int n = 0; n < 2000; ++n) {
    Vec3 p;
    for (int a = 0; a < 3; ++a)
      p[a] = std::uniform_real_distribution<double>(g.domain_min()[a], g.domain_max()[a] - 1e-6)(rng);
    // Onto a diagonal plane u_x = u_y of its cube (a tetrahedron face), then both sides.
    const double cube = 2 * noise.spacing[0], cy = 2 * noise.spacing[1];
    const double ux = std::fmod(p[0] - noise.origin[0], cube) / cube;
    p[1] = noise.origin[1] + std::floor((p[1] - noise.origin[1]) / cy) * cy + ux * cy;
    const double e = 1e-9;
    EXPECT_NEAR(g.evaluate({p[0], p[1] - e, p[2]}).value, g.evaluate({p[0], p[1] + e, p[2]}).value, 1e-7);
  }
  Volume small = v;
  small.dims = {2, 7, 45};
  EXPECT_THROW(FreudenthalQuadratic{small}, InvalidInput);
}

TEST(LinearType6, ReproducesLinearFunctionsAndInterpolates) {
  const Fn linear = [](double x, double y, double z) { return 0.5 - x + 2 * y + 0.25 * z; };
  const Volume v = sample({5, 4, 6}, {0.5, 0.25, 1.0}, {-1, 0.5, -2}, linear);
  const LinearType6 m(v);
  std::mt19937 rng(5);
  for (int n = 0; n < 1000; ++n) {
    Vec3 p;
    for (int a = 0; a < 3; ++a)
      p[a] = std::uniform_real_distribution<double>(m.domain_min()[a], m.domain_max()[a])(rng);
    const bb::ValueGradient r = m.evaluate(p);
    EXPECT_NEAR(r.value, linear(p[0], p[1], p[2]), 1e-12);
    EXPECT_NEAR(r.gradient[0], -1, 1e-11);
    EXPECT_NEAR(r.gradient[1], 2, 1e-11);
    EXPECT_NEAR(r.gradient[2], 0.25, 1e-11);
  }
  // Random data: interpolation at the samples, continuity across a diagonal plane x = y of a cell.
  Volume noise = v;
  for (float& x : noise.values) x = std::uniform_real_distribution<float>(0, 1)(rng);
  const LinearType6 g(noise);
  for (std::size_t k = 0; k < 6; ++k)
    for (std::size_t i = 0; i < 5; ++i)
      EXPECT_NEAR(g.evaluate(noise.position(double(i), 2, double(k))).value, double(noise.at(i, 2, k)), 1e-12);
  for (int n = 0; n < 500; ++n) {
    const double u = std::uniform_real_distribution<double>(0.05, 0.95)(rng), e = 1e-9;
    const Vec3 p = noise.position(1 + u, 1 + u, 2.3);
    const double a = g.evaluate({p[0] + e * noise.spacing[0], p[1], p[2]}).value;
    const double b = g.evaluate({p[0], p[1] + e * noise.spacing[1], p[2]}).value;
    EXPECT_NEAR(a, b, 1e-7);
  }
  EXPECT_TRUE(std::isnan(g.evaluate({-5, 1, 0}).value));
}

TEST(ComparisonModels, Figure86GradientAngles) {
  // f = |x| on [-1/2, 1/2]^3 from n^3 data points at the cube centres plus
  // the thesis' outer ring (Section 8.3: i = -1 .. n), the same samples for
  // every model; angular error of the gradient against x/|x| at 20 000
  // points spread evenly on the sphere |x| = 0.4 (the iso-surface f = 0.4).
  struct Angles {
    double mean = 0, max = 0;
  };
  auto angles = [](auto&& gradient) {
    Angles a;
    const int count = 20000;
    for (int m = 0; m < count; ++m) {
      const double z = 1 - 2 * (m + 0.5) / count, r = std::sqrt(1 - z * z), phi = m * M_PI * (3 - std::sqrt(5.0));
      const Vec3 d{r * std::cos(phi), r * std::sin(phi), z};
      const Vec3 g = gradient(Vec3{0.4 * d[0], 0.4 * d[1], 0.4 * d[2]});
      const double c = (g[0] * d[0] + g[1] * d[1] + g[2] * d[2]) / std::hypot(g[0], g[1], g[2]);
      const double degrees = std::acos(std::min(1.0, c)) * 180 / M_PI;
      a.mean += degrees / count;
      a.max = std::max(a.max, degrees);
    }
    return a;
  };
  Angles spline[2], central[2], analytic[2], triquadratic[2], freudenthal[2], linear[2];
  for (int level = 0; level < 2; ++level) {
    const std::size_t n = level == 0 ? 8 : 16;
    const double h = 1.0 / double(n);
    const Volume v = sample({n + 2, n + 2, n + 2}, {h, h, h}, {-0.5 - h / 2, -0.5 - h / 2, -0.5 - h / 2},
                            [](double x, double y, double z) { return std::sqrt(x * x + y * y + z * z); });
    const SuperSpline s(v, {VolumeBoundary::Interior});
    const Trilinear tc(v, TrilinearGradient::CentralDifferences), ta(v, TrilinearGradient::Analytic);
    const TriquadraticBSpline tq(v, VolumeBoundary::Interior);
    const FreudenthalQuadratic fq(v);
    const LinearType6 lt(v);
    spline[level] = angles([&](const Vec3& p) { return s.evaluate(p).gradient; });
    central[level] = angles([&](const Vec3& p) { return tc.evaluate(p).gradient; });
    analytic[level] = angles([&](const Vec3& p) { return ta.evaluate(p).gradient; });
    triquadratic[level] = angles([&](const Vec3& p) { return tq.evaluate(p).gradient; });
    freudenthal[level] = angles([&](const Vec3& p) { return fq.evaluate(p).gradient; });
    linear[level] = angles([&](const Vec3& p) { return lt.evaluate(p).gradient; });
    std::printf("Figure 8.6, %zu^3 samples, mean / max angle (degrees): super spline %.3f / %.3f | trilinear, central "
                "differences %.3f / %.3f | trilinear, analytic %.3f / %.3f | triquadratic B-spline %.3f / %.3f | "
                "Freudenthal quadratic %.3f / %.3f | linear on type-6 %.3f / %.3f\n",
                n, spline[level].mean, spline[level].max, central[level].mean, central[level].max,
                analytic[level].mean, analytic[level].max, triquadratic[level].mean, triquadratic[level].max,
                freudenthal[level].mean, freudenthal[level].max, linear[level].mean, linear[level].max);
  }
  // The super spline's own gradient beats the trilinear model's and even the
  // central differences on both grids, and stays below 1° (the top of
  // Figure 8.6's colour scale).
  for (int level = 0; level < 2; ++level) {
    EXPECT_LT(spline[level].mean, central[level].mean);
    EXPECT_LT(spline[level].mean, analytic[level].mean / 5);
    EXPECT_LT(spline[level].max, 1.0);
  }
  // The C0 model on ∆F is the worst of the smooth-gradient models (its
  // gradient jumps across every tetrahedron face); the triquadratic
  // B-spline, of total degree 6, is on a par with the super spline.
  for (int level = 0; level < 2; ++level) {
    EXPECT_GT(freudenthal[level].mean, 3 * spline[level].mean);
    EXPECT_LT(triquadratic[level].mean, 1.5 * spline[level].mean);
    EXPECT_GT(triquadratic[level].mean, 0.5 * spline[level].mean);
  }
  // Gradient orders (Theorem 8.2 (ii)): 2 for the spline (and the other
  // quadratic models), 1 for the trilinear interpolant.
  EXPECT_NEAR(std::log2(spline[0].mean / spline[1].mean), 2.0, 0.3);
  EXPECT_NEAR(std::log2(triquadratic[0].mean / triquadratic[1].mean), 2.0, 0.3);
  EXPECT_NEAR(std::log2(freudenthal[0].mean / freudenthal[1].mean), 2.0, 0.3);
  EXPECT_NEAR(std::log2(analytic[0].mean / analytic[1].mean), 1.0, 0.2);
  EXPECT_NEAR(std::log2(linear[0].mean / linear[1].mean), 1.0, 0.2);
  EXPECT_GT(linear[1].mean, 5 * spline[1].mean);
}
