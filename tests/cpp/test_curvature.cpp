#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "surfaces.h"
#include "surfvol/curvature.h"
#include "surfvol/errors.h"

using namespace surfvol;

namespace {

double max_rel_error(const std::vector<double>& est, const std::vector<double>& exact) {
  double worst = 0;
  for (std::size_t i = 0; i < est.size(); ++i)
    worst = std::max(worst, std::abs(est[i] - exact[i]) / std::max(std::abs(exact[i]), 1e-300));
  return worst;
}

double mean_abs_error(const std::vector<double>& est, const std::vector<double>& exact) {
  double sum = 0;
  for (std::size_t i = 0; i < est.size(); ++i) sum += std::abs(est[i] - exact[i]);
  return sum / double(est.size());
}

Vec3 v3(std::span<const double> a, std::size_t i) { return {a[3 * i], a[3 * i + 1], a[3 * i + 2]}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

}  // namespace

TEST(NormalBasedCurvature, SphereWithExactNormalsIsExact) {
  for (double r : {0.01, 1.0, 37.0}) {
    const auto s = test::sphere(r, 48, 24);
    for (auto weighting : {VertexWeighting::Uniform, VertexWeighting::Area}) {
      CurvatureOptions options;
      options.vertex_weighting = weighting;
      const auto c = vertex_curvature(s.mesh.view(), s.normals, options);
      EXPECT_EQ(c.invalid_vertices, 0u);
      EXPECT_LT(max_rel_error(c.gauss, s.gauss), 1e-9) << "r = " << r;
      EXPECT_LT(max_rel_error(c.mean, s.mean), 1e-9) << "r = " << r;
      EXPECT_LT(max_rel_error(c.k1, s.k1), 1e-7) << "r = " << r;  // sqrt of a cancellation near umbilics
      EXPECT_LT(max_rel_error(c.k2, s.k2), 1e-7) << "r = " << r;
    }
  }
}

TEST(NormalBasedCurvature, CylinderWithExactNormals) {
  const double r = 2.5;
  const auto s = test::cylinder(r, 3.0, 40, 12);
  const auto c = vertex_curvature(s.mesh.view(), s.normals);
  for (std::size_t v = 0; v < c.gauss.size(); ++v) {  // includes both boundary rings
    EXPECT_NEAR(c.gauss[v], 0.0, 1e-12);
    EXPECT_NEAR(c.mean[v], 0.5 / r, 1e-12);
    EXPECT_NEAR(c.k1[v], 1 / r, 1e-9);
    EXPECT_NEAR(c.k2[v], 0.0, 1e-9);
    // Principal direction of k2 is the axis.
    EXPECT_NEAR(std::abs(v3(c.dir2, v)[2]), 1.0, 1e-9);
  }
}

TEST(NormalBasedCurvature, TorusErrorDecreasesUnderRefinement) {
  // Theorem 3.1 (i): with the surface's normals the per-vertex error goes to
  // zero as the mesh is refined, for any triangulation (here a random
  // diagonal per grid cell). With estimated normals this only holds on
  // regular meshes (next test): normal estimates on irregular meshes have an
  // O(h) error whose difference quotient does not vanish.
  double previous_K = INFINITY, previous_H = INFINITY;
  for (int n : {16, 32, 64, 128}) {
    const auto s = test::torus(1.0, 0.4, 2 * n, n, /*seed=*/7);
    const auto c = vertex_curvature(s.mesh.view(), s.normals);
    const double eK = mean_abs_error(c.gauss, s.gauss), eH = mean_abs_error(c.mean, s.mean);
    EXPECT_LT(eK, 0.6 * previous_K) << "n = " << n;
    EXPECT_LT(eH, 0.6 * previous_H) << "n = " << n;
    previous_K = eK;
    previous_H = eH;
  }
  EXPECT_LT(previous_K, 0.02);
  EXPECT_LT(previous_H, 0.01);
}

TEST(NormalBasedCurvature, TorusWithEstimatedNormalsConvergesOnRegularMesh) {
  double previous_K = INFINITY, previous_H = INFINITY;
  for (int n : {16, 32, 64, 128}) {
    const auto s = test::torus(1.0, 0.4, 2 * n, n);
    for (auto weighting : {NormalWeighting::Area, NormalWeighting::Angle}) {
      CurvatureOptions options;
      options.normal_weighting = weighting;
      const auto c = vertex_curvature(s.mesh.view(), {}, options);
      const double eK = mean_abs_error(c.gauss, s.gauss), eH = mean_abs_error(c.mean, s.mean);
      EXPECT_LT(eK, 0.6 * previous_K) << "n = " << n;
      EXPECT_LT(eH, 0.6 * previous_H) << "n = " << n;
      if (weighting == NormalWeighting::Angle) {
        previous_K = eK;
        previous_H = eH;
      }
    }
  }
}

TEST(NormalBasedCurvature, ClosedFormsAgreeWithWeingartenMatrix) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  int checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::array<Vec3, 3> x, n;
    for (int k = 0; k < 3; ++k) {
      x[k] = {u(rng), u(rng), 0.3 * u(rng)};
      n[k] = {0.4 * u(rng), 0.4 * u(rng), 1 + 0.3 * u(rng)};  // not unit: Theorem 3.1 (ii)
    }
    std::uniform_real_distribution<double> l(0, 1);
    double a = l(rng), b = l(rng) * (1 - a);
    const auto c = triangle_curvature(x, n, {a, b, 1 - a - b});
    if (!c.valid) continue;
    ++checked;
    const auto& W = c.weingarten;
    const double det = W[0] * W[3] - W[1] * W[2], half_trace = 0.5 * (W[0] + W[3]);
    const double scale = std::abs(det) + std::abs(half_trace) + 1;
    EXPECT_NEAR(c.gauss, det, 1e-9 * scale * scale);
    EXPECT_NEAR(c.mean, half_trace, 1e-9 * scale);
    if (c.real_eigenvalues) {
      // k1, k2 are the eigenvalues of W̃: they satisfy its characteristic polynomial.
      for (double k : {c.k1, c.k2}) EXPECT_NEAR(k * k - 2 * half_trace * k + det, 0.0, 1e-7 * scale * scale);
      EXPECT_GE(c.k1, c.k2);
    } else {
      EXPECT_EQ(c.k1, c.k2);
    }
    // Directions are unit and tangent.
    for (const auto& d : {c.dir1, c.dir2}) {
      EXPECT_NEAR(dot(d, d), 1.0, 1e-12);
      EXPECT_NEAR(dot(d, c.normal), 0.0, 1e-12);
    }
  }
  EXPECT_GT(checked, 1900);
}

TEST(NormalBasedCurvature, TriangleDirectionsAreEigenvectorsAndMayBeSkew) {
  // Theorem 3.1 (iii): W̃ is not symmetric, so per-triangle directions need
  // not be perpendicular. Every returned direction is an eigenvector: the
  // normal curvature t·D_t n along it, computed by finite differences of the
  // interpolated normal, equals its principal curvature.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  int skew = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::array<Vec3, 3> x{{{0, 0, 0}, {1, 0.2 * u(rng), 0.1 * u(rng)}, {0.2 * u(rng), 1, 0.1 * u(rng)}}};
    std::array<Vec3, 3> n;
    for (auto& ni : n) ni = {0.3 * u(rng), 0.3 * u(rng), 1.0};
    const Vec3 lambda{0.3, 0.3, 0.4};
    const auto c = triangle_curvature(x, n, lambda);
    if (!c.valid || !c.real_eigenvalues || c.k1 - c.k2 < 1e-3) continue;
    if (std::abs(dot(c.dir1, c.dir2)) > 1e-2) ++skew;
    // Move along t within the triangle plane (oblique projection of t along n
    // onto the plane), then measure D_t n = k t on the normalised normal.
    const double h = 1e-6;
    for (auto [k, d] : {std::pair{c.k1, c.dir1}, std::pair{c.k2, c.dir2}}) {
      // Solve lambda-increments (a, b) for x1 - x0, x2 - x0 with a e1 + b e2 = d + s n.
      Vec3 e1, e2;
      for (int i = 0; i < 3; ++i) e1[i] = x[1][i] - x[0][i], e2[i] = x[2][i] - x[0][i];
      auto cross = [](const Vec3& a, const Vec3& b) {
        return Vec3{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
      };
      const double D = dot(cross(e1, e2), c.normal);
      const double a = dot(cross(d, e2), c.normal) / D, b = dot(cross(e1, d), c.normal) / D;
      auto normal_at = [&](double s) {
        const Vec3 l{lambda[0] - s * (a + b), lambda[1] + s * a, lambda[2] + s * b};
        Vec3 m{0, 0, 0};
        for (int j = 0; j < 3; ++j)
          for (int i = 0; i < 3; ++i) m[i] += l[j] * n[j][i];
        const double len = std::sqrt(dot(m, m));
        return Vec3{m[0] / len, m[1] / len, m[2] / len};
      };
      const Vec3 plus = normal_at(h), minus = normal_at(-h);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR((plus[i] - minus[i]) / (2 * h), k * d[i], 1e-5);
    }
  }
  EXPECT_GT(skew, 10);
}

TEST(NormalBasedCurvature, VertexOfSingleTriangleEqualsTriangleCorner) {
  Mesh m;
  m.positions = {0, 0, 0, 1, 0, 0.1, 0.2, 1, -0.1};
  m.triangles = {0, 1, 2};
  const std::vector<double> normals = {0.1, -0.2, 1, 0.5, 0.1, 0.9, -0.3, 0.6, 1.1};
  const auto c = vertex_curvature(m.view(), normals);
  for (int k = 0; k < 3; ++k) {
    Vec3 lambda{0, 0, 0};
    lambda[k] = 1;
    const auto t = triangle_curvature({{{0, 0, 0}, {1, 0, 0.1}, {0.2, 1, -0.1}}},
                                      {{{0.1, -0.2, 1}, {0.5, 0.1, 0.9}, {-0.3, 0.6, 1.1}}}, lambda);
    EXPECT_NEAR(c.gauss[k], t.gauss, 1e-12);
    EXPECT_NEAR(c.mean[k], t.mean, 1e-12);
  }
}

TEST(NormalBasedCurvature, PrincipalDirectionsOrthonormalPerVertex) {
  const auto s = test::torus(1.0, 0.4, 60, 30, 3);
  const auto c = vertex_curvature(s.mesh.view(), {});
  for (std::size_t v = 0; v < c.k1.size(); ++v) {
    const Vec3 d1 = v3(c.dir1, v), d2 = v3(c.dir2, v), n = v3(c.normals, v);
    EXPECT_NEAR(dot(d1, d1), 1, 1e-12);
    EXPECT_NEAR(dot(d2, d2), 1, 1e-12);
    EXPECT_NEAR(dot(d1, d2), 0, 1e-12);
    EXPECT_NEAR(dot(d1, n), 0, 1e-12);
    EXPECT_GE(c.k1[v], c.k2[v]);
  }
}

TEST(NormalBasedCurvature, TorusPrincipalDirectionsFollowTheParameterLines) {
  const auto s = test::torus(1.0, 0.4, 200, 100);
  const auto c = vertex_curvature(s.mesh.view(), s.normals);
  double worst = 0;
  for (std::size_t v = 0; v < c.k1.size(); ++v) {
    // k1 = 1/r belongs to the tube circle, whose tangent has no component
    // along the parallel direction (-sin u, cos u, 0).
    const Vec3 p = v3(s.mesh.positions, v);
    const double len = std::hypot(p[0], p[1]);
    const Vec3 parallel{-p[1] / len, p[0] / len, 0};
    worst = std::max(worst, std::abs(dot(v3(c.dir1, v), parallel)));
  }
  EXPECT_LT(worst, 0.02);
}

TEST(NormalBasedCurvature, DegenerateInputsGiveDefinedResults) {
  // Vertex 3 is isolated; triangle 1 has zero area; triangle 2 is a third
  // face on edge (0, 1): non-manifold.
  Mesh m;
  m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5, 2, 0, 0, 0.5, -1, 0.2};
  m.triangles = {0, 1, 2, 0, 1, 4, 1, 0, 5};
  const auto c = vertex_curvature(m.view(), {});
  EXPECT_EQ(c.valid[3], 0);
  EXPECT_TRUE(std::isnan(c.mean[3]));
  EXPECT_EQ(c.invalid_vertices, 2u);  // isolated 3, and 4 which has only the zero-area triangle
  EXPECT_EQ(c.degenerate_corners, 3u);
  for (int v : {0, 1, 2, 5}) {
    EXPECT_EQ(c.valid[v], 1);
    EXPECT_TRUE(std::isfinite(c.mean[v]) && std::isfinite(c.gauss[v]));
  }
}

TEST(NormalBasedCurvature, NormalInTrianglePlaneIsDegenerate) {
  Mesh m;
  m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  m.triangles = {0, 1, 2};
  const std::vector<double> normals = {1, 0, 0, 1, 0, 0, 1, 0, 0};  // ñ·m̃ = 0
  const auto c = vertex_curvature(m.view(), normals);
  EXPECT_EQ(c.invalid_vertices, 3u);
  const auto t = triangle_curvature({{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}, {{{1, 0, 0}, {1, 0, 0}, {1, 0, 0}}}, {1, 0, 0});
  EXPECT_FALSE(t.valid);
}

TEST(NormalBasedCurvature, PlaneHasZeroCurvature) {
  Mesh plane;
  const int w = 9, h = 5;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) plane.positions.insert(plane.positions.end(), {i + 0.3 * (j % 2), 0.9 * j, 0.0});
  for (int j = 0; j + 1 < h; ++j)
    for (int i = 0; i + 1 < w; ++i) {
      const int a = j * w + i;
      plane.triangles.insert(plane.triangles.end(), {a, a + 1, a + w + 1, a, a + w + 1, a + w});
    }
  const auto c = vertex_curvature(plane.view(), {});
  EXPECT_EQ(c.invalid_vertices, 0u);
  for (std::size_t v = 0; v < c.mean.size(); ++v) {
    EXPECT_EQ(c.mean[v], 0.0);
    EXPECT_EQ(c.gauss[v], 0.0);
  }
}

TEST(NormalBasedCurvature, BadInputIsRejectedWithLocation) {
  Mesh m;
  m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  m.triangles = {0, 1, 3};
  try {
    vertex_curvature(m.view(), {});
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("triangle 0 corner 2 references vertex 3"), std::string::npos) << e.what();
  }
  m.triangles = {0, 1, 2};
  m.positions[4] = NAN;
  try {
    vertex_curvature(m.view(), {});
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 1"), std::string::npos) << e.what();
  }
  m.positions[4] = 0;
  EXPECT_THROW(vertex_curvature(m.view(), std::vector<double>{0, 0, 1}), InvalidInput);
  EXPECT_THROW(vertex_curvature(m.view(), std::vector<double>{0, 0, 1, 0, 0, 1, 0, 0, NAN}), InvalidInput);
  EXPECT_THROW(vertex_curvature(MeshView{}, {}), InvalidInput);
  m.triangles = {0, 1};
  EXPECT_THROW(vertex_curvature(m.view(), {}), InvalidInput);
}

TEST(NormalBasedCurvature, ThreadCountDoesNotChangeResults) {
  const auto s = test::torus(1.0, 0.3, 120, 60, 11);
  CurvatureOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const auto a = vertex_curvature(s.mesh.view(), {}, one), b = vertex_curvature(s.mesh.view(), {}, two);
  EXPECT_EQ(a.mean, b.mean);
  EXPECT_EQ(a.gauss, b.gauss);
  EXPECT_EQ(a.dir1, b.dir1);
}

TEST(NormalBasedCurvature, ProgressIsReportedAndCancels) {
  const auto s = test::torus(1.0, 0.3, 60, 30);
  CurvatureOptions options;
  std::vector<double> seen;
  options.progress = [&](double f) {
    seen.push_back(f);
    return true;
  };
  vertex_curvature(s.mesh.view(), {}, options);
  ASSERT_GE(seen.size(), 5u);
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  options.progress = [](double f) { return f < 0.5; };
  EXPECT_THROW(vertex_curvature(s.mesh.view(), {}, options), Cancelled);
}

TEST(NormalBasedCurvature, SampledTriangleCurvatureMatchesSingleTriangle) {
  const auto s = test::torus(1.0, 0.4, 20, 10);
  const std::vector<int32_t> ids = {0, 5, 17};
  const std::vector<double> bary = {1, 0, 0, 0.2, 0.3, 0.5, 1.0 / 3, 1.0 / 3, 1.0 / 3};
  const auto out = sample_triangle_curvature(s.mesh.view(), s.normals, ids, bary);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    std::array<Vec3, 3> x, n;
    for (int k = 0; k < 3; ++k) {
      const auto v = std::size_t(s.mesh.triangles[3 * std::size_t(ids[i]) + k]);
      x[k] = v3(s.mesh.positions, v);
      n[k] = v3(s.normals, v);
    }
    const auto t = triangle_curvature(x, n, {bary[3 * i], bary[3 * i + 1], bary[3 * i + 2]});
    EXPECT_DOUBLE_EQ(out.mean[i], t.mean);
    EXPECT_DOUBLE_EQ(out.gauss[i], t.gauss);
  }
  EXPECT_THROW(sample_triangle_curvature(s.mesh.view(), s.normals, std::vector<int32_t>{99999}, std::vector<double>{1, 0, 0}),
               InvalidInput);
}
