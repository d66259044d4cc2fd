// Quadratic super splines (thesis 8.3, 8.4): Theorem 8.3 (reproduction of
// polynomials), Theorem 8.1 (C1 on cube faces), C0 everywhere, boundary
// modes, and the evaluation paths against each other.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <random>

#include "surfvol/errors.h"
#include "surfvol/super_spline.h"
#include "surfvol/super_spline_nodal.h"

#include "sampled_volume.h"

using namespace surfvol;

namespace {

using test::Fn;
using test::sample;

Volume random_volume(std::array<std::size_t, 3> dims, Vec3 spacing, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0, 1);
  Volume v;
  v.dims = dims;
  v.spacing = spacing;
  v.origin = {0.25, -1.0, 2.0};
  v.values.resize(v.num_samples());
  for (float& x : v.values) x = u(rng);
  return v;
}

Vec3 random_point(const SuperSpline& s, std::mt19937& rng) {
  Vec3 p;
  for (int a = 0; a < 3; ++a) p[a] = std::uniform_real_distribution<double>(s.domain_min()[a], s.domain_max()[a])(rng);
  return p;
}

// Every (cube, tetrahedron, local point) whose closed tetrahedron contains the
// world point p: the pieces that meet there.
struct Piece {
  std::array<int, 3> cube;
  int tet;
  Vec3 local;
};
std::vector<Piece> pieces_at(const SuperSpline& s, const Vec3& p, double tolerance = 1e-12) {
  std::vector<Piece> out;
  Vec3 t;
  for (int a = 0; a < 3; ++a) t[a] = (p[a] - s.cube_centre(0, 0, 0)[a]) / s.spacing()[a];
  std::array<int, 3> lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(0, int(std::floor(t[a] + 0.5 - 1e-9)));
    hi[a] = std::min(s.num_cubes()[a] - 1, int(std::floor(t[a] + 0.5 + 1e-9)));
  }
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) {
        const Vec3 local{t[0] - i, t[1] - j, t[2] - k};
        for (int tet = 0; tet < type6::kTetrahedraPerCube; ++tet) {
          const auto l = type6::barycentric_in_cube(tet, local[0], local[1], local[2]);
          if (std::all_of(l.begin(), l.end(), [&](double x) { return x >= -tolerance; }))
            out.push_back({{i, j, k}, tet, local});
        }
      }
  return out;
}

double norm_diff(const Vec3& a, const Vec3& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

const Vec3 kSpacing{0.125, 0.25, 0.0625};
const Vec3 kOrigin{-0.5, 0.25, -0.125};

}  // namespace

TEST(SuperSpline, Theorem83ReproducesBilinearPolynomials) {
  // (i): s_p = p for p in span{1, x, y, xy, xz, yz} (and z by symmetry).
  const std::vector<std::pair<const char*, Fn>> polys = {
      {"1", [](double, double, double) { return 1.0; }},
      {"x", [](double x, double, double) { return x; }},
      {"y", [](double, double y, double) { return y; }},
      {"z", [](double, double, double z) { return z; }},
      {"xy", [](double x, double y, double) { return x * y; }},
      {"xz", [](double x, double, double z) { return x * z; }},
      {"yz", [](double, double y, double z) { return y * z; }},
      {"mix",
       [](double x, double y, double z) { return 0.5 - x + 2 * y + 0.75 * z + 3 * x * y - x * z + 0.5 * y * z; }},
  };
  std::mt19937 rng(1);
  for (auto boundary : {VolumeBoundary::Interior, VolumeBoundary::Linear}) {
    for (const auto& [name, f] : polys) {
      const Volume v = sample({7, 6, 8}, kSpacing, kOrigin, f);
      const SuperSpline s(v, {boundary});
      double worst = 0, worst_grad = 0;
      for (int n = 0; n < 2000; ++n) {
        const Vec3 p = random_point(s, rng);
        const bb::ValueGradient r = s.evaluate(p);
        worst = std::max(worst, std::abs(r.value - f(p[0], p[1], p[2])));
        // ∇p by central differences of p itself (exact for quadratics up to rounding).
        const double e = 1e-4;
        for (int a = 0; a < 3; ++a) {
          Vec3 u = p, d = p;
          u[a] += e;
          d[a] -= e;
          const double g = (f(u[0], u[1], u[2]) - f(d[0], d[1], d[2])) / (2 * e);
          worst_grad = std::max(worst_grad, std::abs(r.gradient[a] - g));
        }
      }
      EXPECT_LT(worst, 1e-14) << name;
      EXPECT_LT(worst_grad, 1e-9) << name;
    }
  }
}

TEST(SuperSpline, Theorem83SquaresGainQuarterHSquared) {
  // (ii): s_p = p + h^2/4 for p in {x^2, y^2, z^2}, with h the spacing of that axis;
  // (iii): any quadratic p gives p + c with c = Σ_i p_ii h_i^2 / 4 (p_ii: coefficient
  // of the square), and all derivatives of order 1 and 2 are exact.
  std::mt19937 rng(2);
  struct Case {
    const char* name;
    Fn f;
    double shift;
    std::array<double, 6> hessian;  // xx yy zz xy xz yz
  };
  const double hx = kSpacing[0], hy = kSpacing[1], hz = kSpacing[2];
  const std::vector<Case> cases = {
      {"x^2", [](double x, double, double) { return x * x; }, hx * hx / 4, {2, 0, 0, 0, 0, 0}},
      {"y^2", [](double, double y, double) { return y * y; }, hy * hy / 4, {0, 2, 0, 0, 0, 0}},
      {"z^2", [](double, double, double z) { return z * z; }, hz * hz / 4, {0, 0, 2, 0, 0, 0}},
      {"quadratic",
       [](double x, double y, double z) { return 1 - x + 0.5 * y * y - 2 * z * z + 3 * x * x + x * y - 0.25 * y * z; },
       (3 * hx * hx + 0.5 * hy * hy - 2 * hz * hz) / 4,
       {6, 1, -4, 1, 0, -0.25}},
  };
  for (const Case& c : cases) {
    const Volume v = sample({6, 7, 9}, kSpacing, kOrigin, c.f);
    const SuperSpline s(v, {VolumeBoundary::Interior});
    double worst = 0, worst_grad = 0, worst_hessian = 0;
    for (int n = 0; n < 2000; ++n) {
      const Vec3 p = random_point(s, rng);
      const bb::ValueGradient r = s.evaluate(p);
      worst = std::max(worst, std::abs(r.value - (c.f(p[0], p[1], p[2]) + c.shift)));
      const double e = 1e-4;
      for (int a = 0; a < 3; ++a) {
        Vec3 u = p, d = p;
        u[a] += e;
        d[a] -= e;
        worst_grad =
            std::max(worst_grad, std::abs(r.gradient[a] - (c.f(u[0], u[1], u[2]) - c.f(d[0], d[1], d[2])) / (2 * e)));
      }
      const auto H = s.hessian(p);
      for (int m = 0; m < 6; ++m) worst_hessian = std::max(worst_hessian, std::abs(H[m] - c.hessian[m]));
    }
    EXPECT_LT(worst, 1e-13) << c.name;
    EXPECT_LT(worst_grad, 1e-8) << c.name;
    EXPECT_LT(worst_hessian, 1e-9) << c.name;
  }
  // Without the h^2/4 the error is exactly that constant: the test tells them apart.
  const Volume v =
      sample({6, 6, 6}, {0.5, 0.5, 0.5}, {-1.25, -1.25, -1.25}, [](double x, double, double) { return x * x; });
  const SuperSpline s(v, {VolumeBoundary::Interior});
  EXPECT_NEAR(s.evaluate({0.1, 0.2, 0.3}).value - 0.01, 0.0625, 1e-14);
}

TEST(SuperSpline, ContinuousEverywhere) {
  // C0: at points on the faces between tetrahedra (inside cubes and on cube
  // faces) every piece that touches the point has the same value.
  const Volume v = random_volume({6, 5, 7}, {1.0, 0.5, 2.0}, 3);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (auto boundary : {VolumeBoundary::Clamp, VolumeBoundary::Interior}) {
    const SuperSpline s(v, {boundary});
    double worst = 0;
    std::size_t checked = 0;
    for (int n = 0; n < 3000; ++n) {
      const std::array<int, 3> cube{int(rng() % unsigned(s.num_cubes()[0])), int(rng() % unsigned(s.num_cubes()[1])),
                                    int(rng() % unsigned(s.num_cubes()[2]))};
      double a = u(rng), b = u(rng), c = u(rng);
      switch (n % 5) {  // on a diagonal plane, a cube face, a face diagonal, an edge, a corner
        case 0: b = (n % 2 ? a : -a); break;
        case 1: a = 0.5 * (n % 2 ? 1 : -1); break;
        case 2: a = 0.5; b = c; break;
        case 3: a = 0.5; b = -0.5; break;
        case 4: a = 0.5; b = 0.5; c = -0.5; break;
      }
      const Vec3 centre = s.cube_centre(cube[0], cube[1], cube[2]);
      const Vec3 p{centre[0] + a * s.spacing()[0], centre[1] + b * s.spacing()[1], centre[2] + c * s.spacing()[2]};
      const auto pieces = pieces_at(s, p);
      if (pieces.size() < 2) continue;  // inside a face triangle on the domain border
      const double v0 = s.evaluate_piece(pieces[0].cube, pieces[0].tet, pieces[0].local).value;
      for (const Piece& q : pieces) {
        worst = std::max(worst, std::abs(s.evaluate_piece(q.cube, q.tet, q.local).value - v0));
        ++checked;
      }
    }
    EXPECT_LT(worst, 1e-14);
    EXPECT_GT(checked, 10000u);
  }
}

TEST(SuperSpline, SharedFaceCoefficientsAreBitIdentical) {
  // The 13 coefficients on a common cube face, computed by each cube, are the
  // same doubles (canonical summation order, see super_spline_kernel.h).
  const Volume v = random_volume({5, 5, 5}, {1.0, 1.0, 1.0}, 5);
  const SuperSpline s(v, {VolumeBoundary::Clamp});
  const auto points = type6::cube_domain_points_q2();
  for (int axis = 0; axis < 3; ++axis)
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
          std::array<int, 3> other{i, j, k};
          ++other[axis];
          double a[65], b[65];
          s.cube_coefficients(i, j, k, a);
          s.cube_coefficients(other[0], other[1], other[2], b);
          int shared = 0;
          for (int c = 0; c < 65; ++c) {
            if (points[c][axis] != 0.5) continue;
            // The same domain point seen from the other cube has coordinate -1/2 on `axis`.
            for (int d = 0; d < 65; ++d) {
              Vec3 q = points[c];
              q[axis] = -0.5;
              if (points[d] != q) continue;
              EXPECT_EQ(std::memcmp(&a[c], &b[d], sizeof(double)), 0) << "axis " << axis << " point " << c;
              ++shared;
            }
          }
          EXPECT_EQ(shared, 13);
        }
}

TEST(SuperSpline, CornerValuesAreTheVertexCoefficientsOfEveryCube) {
  // corner_value(i, j, k) is the a_v of each of the up to 8 cubes at that
  // corner, bit for bit, for every boundary mode and an anisotropic grid.
  for (const VolumeBoundary boundary : {VolumeBoundary::Clamp, VolumeBoundary::Interior, VolumeBoundary::Linear}) {
    const SuperSpline s(random_volume({6, 5, 7}, {0.5, 1.0, 0.25}, 9), {boundary});
    const auto n = s.num_cubes();
    for (int k = 0; k <= n[2]; ++k)
      for (int j = 0; j <= n[1]; ++j)
        for (int i = 0; i <= n[0]; ++i) {
          const double value = s.corner_value(i, j, k);
          int cubes = 0;
          for (int c = 0; c < 8; ++c) {  // the cube on the far side of the corner along the bits of c
            const int ci = i - 1 + (c & 1), cj = j - 1 + (c >> 1 & 1), ck = k - 1 + (c >> 2);
            if (ci < 0 || cj < 0 || ck < 0 || ci >= n[0] || cj >= n[1] || ck >= n[2]) continue;
            double a[65];
            s.cube_coefficients(ci, cj, ck, a);
            // Seen from that cube the corner has the opposite bits.
            EXPECT_EQ(std::memcmp(&value, &a[type6::q2::vertex(7 - c)], sizeof(double)), 0)
                << "corner " << i << ", " << j << ", " << k << ", cube bits " << c;
            ++cubes;
          }
          EXPECT_GE(cubes, 1);
        }
  }
}

TEST(SuperSpline, Theorem81SmoothAcrossCubeFaces) {
  // C1 on the planes through cube faces: all pieces meeting at a point of a
  // cube face (in both cubes; 2 to 8 pieces on face diagonals, edges and
  // corners) have the same gradient, for arbitrary data.
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (const Vec3 spacing : {Vec3{1, 1, 1}, Vec3{0.5, 2.0, 0.25}}) {
    const Volume v = random_volume({6, 6, 6}, spacing, 7);
    const SuperSpline s(v, {VolumeBoundary::Clamp});
    double worst = 0, scale = 0;
    for (int n = 0; n < 4000; ++n) {
      const int axis = n % 3;
      std::array<int, 3> cube{1 + int(rng() % 4), 1 + int(rng() % 4), 1 + int(rng() % 4)};
      Vec3 local{u(rng), u(rng), u(rng)};
      local[axis] = 0.5;
      if (n % 7 == 0) local[(axis + 1) % 3] = local[(axis + 2) % 3];   // face diagonal
      if (n % 11 == 0) local[(axis + 1) % 3] = -0.5;                  // cube edge
      if (n % 13 == 0) local = {0.5, -0.5, 0.5};                       // corner
      const Vec3 c = s.cube_centre(cube[0], cube[1], cube[2]);
      const Vec3 p{c[0] + local[0] * spacing[0], c[1] + local[1] * spacing[1], c[2] + local[2] * spacing[2]};
      const auto pieces = pieces_at(s, p);
      ASSERT_GE(pieces.size(), 2u);
      const Vec3 g0 = s.evaluate_piece(pieces[0].cube, pieces[0].tet, pieces[0].local).gradient;
      scale = std::max(scale, std::hypot(g0[0], g0[1], g0[2]));
      for (const Piece& q : pieces)
        worst = std::max(worst, norm_diff(s.evaluate_piece(q.cube, q.tet, q.local).gradient, g0));
    }
    EXPECT_LT(worst, 1e-10);
    EXPECT_GT(scale, 0.1);  // the data is not flat: gradients are O(1)
  }
}

TEST(SuperSpline, NotSmoothInsideCubes) {
  // The spline is C0 only inside the cubes (Section 8.4 relaxes those C1
  // conditions), so the C1 check above is not vacuous: on the plane x = y
  // inside a cube the gradients of the two sides differ for random data.
  const Volume v = random_volume({5, 5, 5}, {1, 1, 1}, 8);
  const SuperSpline s(v, {VolumeBoundary::Clamp});
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0.05, 0.45);
  double largest_jump = 0;
  for (int n = 0; n < 200; ++n) {
    const double a = u(rng), z = 0.5 * u(rng) - 0.1;
    const Vec3 c = s.cube_centre(2, 2, 2);
    const auto pieces = pieces_at(s, {c[0] + a, c[1] + a, c[2] + z});
    ASSERT_EQ(pieces.size(), 2u);
    largest_jump =
        std::max(largest_jump, norm_diff(s.evaluate_piece(pieces[0].cube, pieces[0].tet, pieces[0].local).gradient,
                                         s.evaluate_piece(pieces[1].cube, pieces[1].tet, pieces[1].local).gradient));
  }
  EXPECT_GT(largest_jump, 1e-3);
}

TEST(SuperSpline, GradientIsTheDerivativeOfTheValue) {
  const Volume v = random_volume({5, 6, 4}, {0.5, 2.0, 0.25}, 10);
  const SuperSpline s(v, {VolumeBoundary::Clamp});
  std::mt19937 rng(11);
  for (int n = 0; n < 500; ++n) {
    const Vec3 p = random_point(s, rng);
    const bb::ValueGradient r = s.evaluate(p);
    for (int a = 0; a < 3; ++a) {
      const double e = 1e-7 * s.spacing()[a];
      Vec3 up = p, down = p;
      up[a] += e;
      down[a] -= e;
      const auto pu = s.evaluate(up), pd = s.evaluate(down);
      if (std::isnan(pu.value) || std::isnan(pd.value)) continue;
      // One-sided pieces may differ at a tetrahedron face (C0 only); compare with both one-sided differences.
      const double forward = (pu.value - r.value) / e, backward = (r.value - pd.value) / e;
      const double tol = 1e-5 * (1 + std::abs(r.gradient[a]));
      EXPECT_TRUE(std::abs(forward - r.gradient[a]) < tol || std::abs(backward - r.gradient[a]) < tol)
          << "axis " << a << ": " << r.gradient[a] << " vs " << forward << " / " << backward;
    }
  }
}

TEST(SuperSpline, RowCoefficientsEqualCubeCoefficients) {
  const Volume v = random_volume({7, 3, 4}, {1, 1, 1}, 12);
  for (auto boundary : {VolumeBoundary::Clamp, VolumeBoundary::Linear, VolumeBoundary::Interior}) {
    const SuperSpline s(v, {boundary});
    const std::size_t stride = std::size_t(s.num_cubes()[0]) + 3;
    std::vector<double> row(65 * stride);
    for (int k = 0; k < s.num_cubes()[2]; ++k)
      for (int j = 0; j < s.num_cubes()[1]; ++j) {
        s.row_coefficients(j, k, row.data(), stride);
        for (int i = 0; i < s.num_cubes()[0]; ++i) {
          double a[65];
          s.cube_coefficients(i, j, k, a);
          for (int c = 0; c < 65; ++c) EXPECT_EQ(row[std::size_t(c) * stride + std::size_t(i)], a[c]);
        }
      }
  }
  // And the free function on a stencil equals the spline's own cube.
  const SuperSpline s(v, {VolumeBoundary::Interior});
  std::array<double, 27> stencil;
  for (int z = -1; z <= 1; ++z)
    for (int y = -1; y <= 1; ++y)
      for (int x = -1; x <= 1; ++x)
        stencil[std::size_t((x + 1) + 3 * (y + 1) + 9 * (z + 1))] =
            v.at(std::size_t(3 + x), std::size_t(1 + y), std::size_t(2 + z));
  std::array<double, 65> direct, own;
  super_spline_cube_coefficients(stencil, direct);
  s.cube_coefficients(2, 0, 1, own);
  EXPECT_EQ(direct, own);
}

TEST(SuperSpline, BoundaryModesAndDomain) {
  const Volume v =
      sample({4, 5, 6}, {0.5, 1, 2}, {1, 2, 3}, [](double x, double y, double z) { return x - 2 * y + z; });
  const SuperSpline interior(v, {VolumeBoundary::Interior}), clamp(v, {VolumeBoundary::Clamp}),
      linear(v, {VolumeBoundary::Linear});
  EXPECT_EQ(interior.num_cubes(), (std::array<int, 3>{2, 3, 4}));
  EXPECT_EQ(clamp.num_cubes(), (std::array<int, 3>{4, 5, 6}));
  EXPECT_EQ(interior.domain_min(), (Vec3{1.25, 2.5, 4}));
  EXPECT_EQ(interior.domain_max(), (Vec3{2.25, 5.5, 12}));
  EXPECT_EQ(clamp.domain_min(), (Vec3{0.75, 1.5, 2}));
  EXPECT_EQ(clamp.domain_max(), (Vec3{2.75, 6.5, 14}));
  // Linear data: Linear reproduces it up to the domain border, Clamp only away from it.
  const Vec3 corner = clamp.domain_min();
  EXPECT_NEAR(linear.evaluate(corner).value, corner[0] - 2 * corner[1] + corner[2], 1e-13);
  EXPECT_GT(std::abs(clamp.evaluate(corner).value - (corner[0] - 2 * corner[1] + corner[2])), 0.1);
  const Vec3 middle{1.75, 4.0, 8.0};  // two samples away from every border
  EXPECT_NEAR(clamp.evaluate(middle).value, middle[0] - 2 * middle[1] + middle[2], 1e-13);
  // A constant volume stays constant everywhere with Clamp.
  const Volume c = sample({3, 3, 3}, {1, 1, 1}, {0, 0, 0}, [](double, double, double) { return 7.0; });
  const SuperSpline sc(c, {VolumeBoundary::Clamp});
  for (const Vec3& p : {Vec3{-0.5, -0.5, -0.5}, Vec3{2.5, 2.5, 2.5}, Vec3{0.3, 1.9, 2.2}}) {
    EXPECT_NEAR(sc.evaluate(p).value, 7.0, 1e-14);
    EXPECT_NEAR(sc.evaluate(p).gradient[1], 0.0, 1e-13);
  }
  // Outside: NaN; the upper faces belong to the domain.
  EXPECT_TRUE(std::isnan(interior.evaluate({1.2, 3, 5}).value));
  EXPECT_TRUE(std::isnan(interior.evaluate({NAN, 3, 5}).gradient[0]));
  EXPECT_FALSE(std::isnan(interior.evaluate(interior.domain_max()).value));
}

TEST(SuperSpline, BadInput) {
  Volume v = random_volume({3, 3, 3}, {1, 1, 1}, 13);
  EXPECT_NO_THROW(SuperSpline(v, {VolumeBoundary::Interior}));
  v.values[5] = NAN;
  EXPECT_THROW(SuperSpline(v, {}), InvalidInput);
  Volume thin = random_volume({2, 3, 3}, {1, 1, 1}, 14);
  EXPECT_THROW(SuperSpline(thin, {VolumeBoundary::Interior}), InvalidInput);
  Volume single = random_volume({1, 3, 3}, {1, 1, 1}, 15);
  EXPECT_THROW(SuperSpline(single, {VolumeBoundary::Linear}), InvalidInput);
  EXPECT_NO_THROW(SuperSpline(single, {VolumeBoundary::Clamp}));
  const SuperSpline s(thin, {VolumeBoundary::Clamp});
  double a[65];
  EXPECT_THROW(s.cube_coefficients(2, 0, 0, a), InvalidInput);
  EXPECT_THROW(s.evaluate_piece({0, 0, 0}, 24, {0, 0, 0}), InvalidInput);
  EXPECT_THROW(evaluate_super_spline(s, std::vector<double>{1, 2}), InvalidInput);
}

TEST(SuperSpline, BatchEvaluationMatchesSingle) {
  const Volume v = random_volume({6, 6, 6}, {1, 1, 1}, 16);
  const SuperSpline s(v, {});
  std::mt19937 rng(17);
  std::vector<double> pts;
  for (int n = 0; n < 3000; ++n) {
    const Vec3 p = random_point(s, rng);
    pts.insert(pts.end(), p.begin(), p.end());
  }
  pts.insert(pts.end(), {100, 0, 0});  // outside
  const SplineSamples r = evaluate_super_spline(s, pts, 2);
  for (std::size_t n = 0; n < 3000; ++n) {
    const bb::ValueGradient e = s.evaluate({pts[3 * n], pts[3 * n + 1], pts[3 * n + 2]});
    EXPECT_EQ(r.values[n], e.value);
    EXPECT_EQ(r.gradients[3 * n + 2], e.gradient[2]);
  }
  EXPECT_TRUE(std::isnan(r.values.back()));
}

TEST(SuperSpline, CoefficientRangesBoundTheSpline) {
  const Volume v = random_volume({13, 6, 5}, {1, 0.5, 1}, 18);
  const SuperSpline s(v, {VolumeBoundary::Clamp});
  const CubeRanges r = coefficient_ranges(s, 2);
  ASSERT_EQ(r.min.size(), 13u * 6u * 5u);
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 13; ++i) {
        double a[65];
        s.cube_coefficients(i, j, k, a);
        const double lo = *std::min_element(a, a + 65), hi = *std::max_element(a, a + 65);
        const std::size_t c = std::size_t(i + 13 * (j + 6 * k));
        EXPECT_LE(double(r.min[c]), lo);
        EXPECT_GE(double(r.max[c]), hi);
        EXPECT_NEAR(double(r.min[c]), lo, 1e-6);
        EXPECT_NEAR(double(r.max[c]), hi, 1e-6);
      }
  // Convex hull property: s stays within its cube's range.
  std::mt19937 rng(19);
  for (int n = 0; n < 2000; ++n) {
    const Vec3 p = random_point(s, rng);
    Vec3 t;
    for (int a = 0; a < 3; ++a) t[a] = (p[a] - s.cube_centre(0, 0, 0)[a]) / s.spacing()[a];
    const int i = std::min(12, int(std::floor(t[0] + 0.5))), j = std::min(5, int(std::floor(t[1] + 0.5))),
              k = std::min(4, int(std::floor(t[2] + 0.5)));
    const double value = s.evaluate(p).value;
    const std::size_t c = std::size_t(i + 13 * (j + 6 * k));
    EXPECT_GE(value, double(r.min[c]) - 1e-12);
    EXPECT_LE(value, double(r.max[c]) + 1e-12);
  }
  EXPECT_GE(row_buffer_stride(256), 256u);
  EXPECT_NE(row_buffer_stride(256) % 64, 0u);
}

// The bound iso-surface extraction skips cubes by before computing any
// coefficient: each coefficient is an affine combination of the 27 data
// values whose negative weights sum to kNegativeWeightSum (1/16, attained),
// so it lies in the data range widened by 1/16 of its width.
TEST(SuperSpline, SampleRangesWidenedByTheNegativeWeightsBoundTheCoefficients) {
  double worst = 0;
  for (int c = 0; c < 65; ++c) {
    double weight_sum = 0, negative = 0;
    for (int d = 0; d < 27; ++d) {
      std::array<double, 27> stencil{};
      stencil[std::size_t(d)] = 1;
      std::array<double, 65> a;
      super_spline_cube_coefficients(stencil, a);
      weight_sum += a[std::size_t(c)];
      negative += std::max(-a[std::size_t(c)], 0.0);
    }
    EXPECT_NEAR(weight_sum, 1.0, 1e-14) << "coefficient " << c;
    worst = std::max(worst, negative);
  }
  EXPECT_NEAR(worst, SuperSpline::kNegativeWeightSum, 1e-15);
  const Volume v = random_volume({9, 5, 6}, {1, 0.5, 2}, 20);
  for (auto boundary : {VolumeBoundary::Clamp, VolumeBoundary::Linear, VolumeBoundary::Interior}) {
    const SuperSpline s(v, {boundary});
    const auto n = s.num_cubes();
    std::vector<double> lo(static_cast<std::size_t>(n[0])), hi(static_cast<std::size_t>(n[0]));
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j) {
        s.row_sample_ranges(j, k, lo.data(), hi.data());
        for (int i = 0; i < n[0]; ++i) {
          double a[65];
          s.cube_coefficients(i, j, k, a);
          const double l = lo[std::size_t(i)], h = hi[std::size_t(i)], widen = SuperSpline::kNegativeWeightSum * (h - l);
          ASSERT_LE(l, h);
          for (double x : a) {
            EXPECT_GE(x, l - widen - 1e-12);
            EXPECT_LE(x, h + widen + 1e-12);
          }
        }
      }
  }
}

TEST(NodalSuperSpline, StoresFourCoefficientsPerCubeAndEvaluatesAsTheFullSpline) {
  // The memory option of Section 8.3: only a_v and a_e, 4 n^3 coefficients.
  for (const VolumeBoundary boundary : {VolumeBoundary::Clamp, VolumeBoundary::Interior, VolumeBoundary::Linear}) {
    const Volume v = random_volume({9, 7, 8}, {0.5, 0.25, 1.0}, 11);
    const SuperSpline s(v, {boundary});
    const NodalSuperSpline nodal(s, 2);
    const auto c = s.num_cubes();
    ASSERT_EQ(nodal.num_cubes(), c);
    EXPECT_EQ(nodal.stored_coefficients(), std::size_t(c[0] + 1) * (c[1] + 1) * (c[2] + 1) +
                                               std::size_t(c[0]) * (c[1] + 1) * (c[2] + 1) +
                                               std::size_t(c[0] + 1) * c[1] * (c[2] + 1) +
                                               std::size_t(c[0] + 1) * (c[1] + 1) * c[2]);
    EXPECT_EQ(nodal.domain_min(), s.domain_min());
    EXPECT_EQ(nodal.domain_max(), s.domain_max());
    // Every cube's 65 coefficients are the full spline's, bit for bit.
    for (int k = 0; k < c[2]; ++k)
      for (int j = 0; j < c[1]; ++j)
        for (int i = 0; i < c[0]; ++i) {
          double full[65], kept[65];
          s.cube_coefficients(i, j, k, full);
          nodal.cube_coefficients(i, j, k, kept);
          ASSERT_EQ(std::memcmp(full, kept, sizeof full), 0) << i << " " << j << " " << k;
        }
    std::mt19937 rng(12);
    double worst = 0;
    for (int n = 0; n < 3000; ++n) {
      const Vec3 p = random_point(s, rng);
      const auto a = s.evaluate(p), b = nodal.evaluate(p);
      worst = std::max({worst, std::abs(a.value - b.value), std::abs(a.gradient[0] - b.gradient[0]),
                        std::abs(a.gradient[1] - b.gradient[1]), std::abs(a.gradient[2] - b.gradient[2])});
    }
    EXPECT_LE(worst, 1e-12);
    // The domain's corners (upper faces belong to the last cube) and outside.
    EXPECT_EQ(nodal.evaluate(s.domain_max()).value, s.evaluate(s.domain_max()).value);
    EXPECT_TRUE(std::isnan(nodal.evaluate({s.domain_max()[0] + 1, 0, 0}).value));
  }
  const Volume big = random_volume({40, 40, 40}, {1, 1, 1}, 13);
  const NodalSuperSpline nodal(SuperSpline(big, {}));
  EXPECT_LT(double(nodal.stored_coefficients()), 4.0 * 1.08 * 40 * 40 * 40);  // 4 n^3 + O(n^2)
  EXPECT_THROW(nodal.cube_coefficients(40, 0, 0, std::span<double, 65>(std::vector<double>(65).data(), 65)),
               InvalidInput);
}
