// The estimators of curvature_estimators.h (and the normal-based one, for
// comparison): exactness on the sphere, convergence on the torus, the
// comparison claims of thesis 3.3 that hold without noise, robustness of
// the least-squares fits, conventions, threads, errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "surfaces.h"
#include "surfvol/curvature.h"
#include "surfvol/curvature_estimators.h"
#include "surfvol/curvature_evaluation.h"
#include "surfvol/errors.h"

using namespace surfvol;

namespace {

using Estimate = std::function<CurvatureResult(MeshView, std::span<const double>)>;

struct Named {
  const char* name;
  Estimate estimate;
};

JetFitOptions jet_options(int degree, int rings) {
  JetFitOptions o;
  o.degree = degree;
  o.rings = rings;
  return o;
}

// Every estimator with default options; `normals` empty means estimated.
std::vector<Named> all_estimators() {
  return {
      {"NB", [](MeshView m, std::span<const double> n) { return vertex_curvature(m, n); }},
      {"CF", [](MeshView m, std::span<const double> n) { return cubic_fit_curvature(m, n); }},
      {"QF", [](MeshView m, std::span<const double> n) { return quadratic_fit_curvature(m, n); }},
      {"QT", [](MeshView m, std::span<const double> n) { return quadratic_taylor_curvature(m, n); }},
      {"RU", [](MeshView m, std::span<const double> n) { return rusinkiewicz_curvature(m, n); }},
      {"JET2-1", [](MeshView m, std::span<const double> n) { return jet_fit_curvature(m, n, jet_options(2, 1)); }},
      {"JET2-2", [](MeshView m, std::span<const double> n) { return jet_fit_curvature(m, n, jet_options(2, 2)); }},
      {"JET3-2", [](MeshView m, std::span<const double> n) { return jet_fit_curvature(m, n, jet_options(3, 2)); }},
  };
}

// Estimators that use positions only (the normals orient the result at
// most). QT also fits its own tangent plane, but falls back to the given
// normal where its 1-ring cannot determine it (see quadratic_taylor.cpp).
bool uses_positions_only(const std::string& name) { return name.rfind("JET", 0) == 0; }

TestMesh sphere_mesh(TestTriangulation t, std::size_t triangles) {
  TestMeshOptions o;
  o.surface = TestSurface::Sphere;
  o.triangulation = t;
  o.triangles = triangles;
  return make_test_mesh(o);
}

// Largest |K - 1| and |H - 1| over the evaluated vertices of the unit sphere.
double worst_sphere_error(const CurvatureResult& r, const TestMesh& m) {
  double worst = 0;
  for (std::size_t v = 0; v < r.gauss.size(); ++v)
    if (m.evaluated[v]) worst = std::max({worst, std::abs(r.gauss[v] - 1), std::abs(r.mean[v] - 1)});
  return worst;
}

double mean_abs(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += std::abs(a[i] - b[i]);
  return s / double(a.size());
}

Vec3 v3(std::span<const double> a, std::size_t i) { return {a[3 * i], a[3 * i + 1], a[3 * i + 2]}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

bool all_finite(const CurvatureResult& r) {
  for (const auto* a : {&r.k1, &r.k2, &r.mean, &r.gauss, &r.dir1, &r.dir2, &r.normals})
    for (double x : *a)
      if (!std::isfinite(x)) return false;
  return true;
}

}  // namespace

TEST(CurvatureEstimators, SphereIsExactWithTheSpheresNormals) {
  // With the sphere's own (radial) normals, the normal field is linear in
  // the position: the normal-based and Rusinkiewicz's estimators are exact,
  // and so is QT (in exponential-map coordinates the sphere is exactly
  // z = -(u^2 + v^2) / 2r). The polynomial fits have their truncation error:
  // O(h^2), so quadrupling the triangle count divides it by about 4.
  for (auto t : {TestTriangulation::RandomDiagonals, TestTriangulation::PerturbedDelaunay}) {
    const TestMesh coarse = sphere_mesh(t, 1000), fine = sphere_mesh(t, 4000);
    for (const auto& e : all_estimators()) {
      const double err_coarse = worst_sphere_error(e.estimate(coarse.mesh.view(), coarse.exact.normals), coarse);
      const double err_fine = worst_sphere_error(e.estimate(fine.mesh.view(), fine.exact.normals), fine);
      const std::string name = e.name;
      if (name == "NB" || name == "RU" || name == "QT") {
        EXPECT_LT(err_fine, 1e-9) << name << " " << to_string(t);
      } else {
        EXPECT_LT(err_fine, 1e-2) << name << " " << to_string(t);
        EXPECT_LT(err_fine, 0.42 * err_coarse) << name << " " << to_string(t);
      }
    }
  }
}

TEST(CurvatureEstimators, PositionOnlyEstimatorsAreAccurateOnTheSphereWithEstimatedNormals) {
  // Area-weighted normals have an O(h) error on irregular meshes, which the
  // estimators that differentiate or trust them inherit as an O(1) error;
  // the jets fit their own tangent plane.
  for (auto t : {TestTriangulation::RandomDiagonals, TestTriangulation::PerturbedDelaunay}) {
    const TestMesh m = sphere_mesh(t, 4000);
    for (const auto& e : all_estimators())
      if (uses_positions_only(e.name)) EXPECT_LT(worst_sphere_error(e.estimate(m.mesh.view(), {}), m), 1e-2) << e.name;
  }
}

TEST(CurvatureEstimators, ConvergeOnRegularTorusWithEstimatedNormals) {
  // One diagonal direction everywhere: symmetric rings, O(h^2) for all.
  for (const auto& e : all_estimators()) {
    double previous_K = INFINITY, previous_H = INFINITY;
    for (int n : {20, 40, 80}) {
      const auto s = test::torus(1.0, 0.4, 2 * n, n);
      const auto r = e.estimate(s.mesh.view(), {});
      const double eK = mean_abs(r.gauss, s.gauss), eH = mean_abs(r.mean, s.mean);
      EXPECT_LT(eK, 0.35 * previous_K) << e.name << " n = " << n;
      EXPECT_LT(eH, 0.35 * previous_H) << e.name << " n = " << n;
      previous_K = eK, previous_H = eH;
    }
  }
}

TEST(CurvatureEstimators, ConvergeOnIrregularTorus) {
  // Random diagonals (valence 4-8): with the surface's normals every
  // estimator converges (at least O(h)); without them only those that do
  // not depend on the normals' accuracy.
  for (const auto& e : all_estimators())
    for (bool exact_normals : {true, false}) {
      if (!exact_normals && !uses_positions_only(e.name)) continue;
      double previous_K = INFINITY, previous_H = INFINITY;
      for (int n : {20, 40, 80}) {
        const auto s = test::torus(1.0, 0.4, 2 * n, n, /*seed=*/7);
        const auto r = e.estimate(s.mesh.view(), exact_normals ? std::span<const double>(s.normals) : std::span<const double>());
        const double eK = mean_abs(r.gauss, s.gauss), eH = mean_abs(r.mean, s.mean);
        EXPECT_LT(eK, 0.7 * previous_K) << e.name << " exact normals " << exact_normals << " n = " << n;
        EXPECT_LT(eH, 0.7 * previous_H) << e.name << " exact normals " << exact_normals << " n = " << n;
        previous_K = eK, previous_H = eH;
      }
    }
}

TEST(CurvatureEstimators, NormalBasedWithExactNormalsBeatsQuadraticFitsOnNoiseFreeTorus) {
  // Thesis 3.3 (Figures 3.5, 3.6 at s = 0): NP has a smaller error than QF
  // and QT, on both triangulations. Measured exception (docs/
  // curvature-evaluation.md): on the random-diagonal torus QT's distK is
  // half of NP's (7e-4 against 1.4e-3), because QT's 2-ring fallback at the
  // valence-4 vertices is accurate there; NP still wins in H and directions.
  for (auto t : {TestTriangulation::RandomDiagonals, TestTriangulation::PerturbedDelaunay}) {
    TestMeshOptions o;
    o.triangulation = t;
    const TestMesh m = make_test_mesh(o);
    const CurvatureErrors np = curvature_errors(vertex_curvature(m.mesh.view(), m.exact.normals), m);
    const CurvatureErrors qf = curvature_errors(quadratic_fit_curvature(m.mesh.view(), {}), m);
    const CurvatureErrors qt = curvature_errors(quadratic_taylor_curvature(m.mesh.view(), {}), m);
    for (const CurvatureErrors& other : {qf, qt}) {
      EXPECT_LT(np.dist_H, other.dist_H) << to_string(t);
      EXPECT_LT(np.dist_P, other.dist_P) << to_string(t);
    }
    EXPECT_LT(np.dist_K, qf.dist_K) << to_string(t);
    if (t == TestTriangulation::PerturbedDelaunay)
      EXPECT_LT(np.dist_K, qt.dist_K);
    else
      EXPECT_LT(qt.dist_K, np.dist_K);
  }
}

TEST(CurvatureEstimators, PrincipalDirectionsFollowTheTorusParameterLines) {
  TestMeshOptions o;
  o.triangles = 8000;
  const TestMesh m = make_test_mesh(o);
  for (const auto& e : all_estimators()) EXPECT_LT(curvature_errors(e.estimate(m.mesh.view(), {}), m).dist_P, 0.06) << e.name;
}

TEST(CurvatureEstimators, ConventionsOfVertexCurvature) {
  // Convex positive with outward normals, negative with inward ones; k1 >= k2;
  // (dir1, dir2, normal) orthonormal and right-handed.
  TestMesh m = sphere_mesh(TestTriangulation::PerturbedDelaunay, 2000);
  TestMesh inward = m;
  for (std::size_t t = 0; t < inward.mesh.triangles.size(); t += 3)
    std::swap(inward.mesh.triangles[t + 1], inward.mesh.triangles[t + 2]);
  for (const auto& e : all_estimators())
    for (const TestMesh* mesh : {&m, &inward}) {
      const auto r = e.estimate(mesh->mesh.view(), {});
      const double sign = mesh == &m ? 1 : -1;
      for (std::size_t v = 0; v < r.k1.size(); ++v) {
        if (!m.evaluated[v]) continue;
        ASSERT_TRUE(r.valid[v]);
        EXPECT_GE(r.k1[v], r.k2[v]);
        EXPECT_GT(sign * r.mean[v], 0.25) << e.name << " vertex " << v;  // H = 1 +- 0.75 even with poor normals
        const Vec3 d1 = v3(r.dir1, v), d2 = v3(r.dir2, v), n = v3(r.normals, v);
        EXPECT_NEAR(dot(n, n), 1, 1e-9) << e.name;
        EXPECT_NEAR(dot(d1, d1), 1, 1e-9) << e.name;
        EXPECT_NEAR(dot(d1, d2), 0, 1e-9) << e.name;
        EXPECT_NEAR(dot(d1, n), 0, 1e-9) << e.name;
        const Vec3 c = cross(n, d1);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[std::size_t(k)], d2[std::size_t(k)], 1e-9) << e.name;
        // The normal-based K is det of a non-symmetric tensor (Theorem 3.1 (iii)),
        // the fits' tensors are symmetric.
        if (std::string(e.name) != "NB") EXPECT_NEAR(r.gauss[v], r.k1[v] * r.k2[v], 1e-9 * (1 + std::abs(r.gauss[v])));
      }
    }
}

TEST(CurvatureEstimators, IllConditionedNeighbourhoodsGiveFiniteResults) {
  // Valence-4 "cross" vertices (neighbours on two lines), a vertex whose
  // neighbours are collinear, a neighbour on top of its vertex, boundary
  // corners with two neighbours: every fit stays finite and counts the
  // fallback.
  Mesh m;
  // A 5 x 5 grid of a paraboloid; all cells split the same way except that
  // the centre vertex 12 keeps only its four axis neighbours.
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) {
      const double x = 0.1 * (i - 2), y = 0.1 * (j - 2);
      m.positions.insert(m.positions.end(), {x, y, 0.5 * x * x + 0.8 * y * y});
    }
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const int a = 5 * j + i, b = a + 1, c = a + 5, d = a + 6;
      const bool split_bc = (i < 2) == (j < 2);  // diagonals b-c or a-d, never through vertex 12
      if (split_bc)
        m.triangles.insert(m.triangles.end(), {a, b, c, b, d, c});
      else
        m.triangles.insert(m.triangles.end(), {a, b, d, a, d, c});
    }
  // Vertex 25 sits on vertex 0 (joined by a zero-area triangle) and has a
  // proper triangle of its own; 26..29 form a fan in which vertex 27 has two
  // neighbours on a line through it, in a component too small for a jet.
  m.positions.insert(m.positions.end(), {-0.2, -0.2, 0.5 * 0.04 + 0.8 * 0.04});
  m.positions.insert(m.positions.end(), {1, 0, 0, 2, 0, 0, 3, 0, 0.001, 1.5, 1, 0});
  m.triangles.insert(m.triangles.end(), {0, 6, 25, 25, 1, 5, 26, 27, 29, 27, 28, 29});
  for (const auto& e : all_estimators()) {
    const auto r = e.estimate(m.view(), {});
    const std::string name = e.name;
    for (std::size_t v = 0; v < r.k1.size(); ++v) {
      const bool enough = !name.starts_with("JET") || v < 26;  // jets need 6 points in the component
      EXPECT_EQ(bool(r.valid[v]), enough) << name << " vertex " << v;
      if (enough) EXPECT_TRUE(std::isfinite(r.mean[v]) && std::isfinite(r.gauss[v])) << name << " vertex " << v;
    }
    if (name == "QF" || name == "QT" || name == "CF") EXPECT_GT(r.reduced_fits, 0u) << name;
  }
  const auto qf = quadratic_fit_curvature(m.view(), {});
  // The cross vertex: its 1-ring leaves the twist open, the 2-ring samples
  // fix it, and on this exact quadric with a symmetric normal QF is exact.
  EXPECT_NEAR(qf.gauss[12], 1.0 * 1.6, 1e-9);
}

TEST(CurvatureEstimators, StrongNoiseNeverGivesNaN) {
  TestMeshOptions o;
  o.surface = TestSurface::Cubic;
  o.triangulation = TestTriangulation::PerturbedDelaunay;
  o.triangles = 3000;
  TestMesh m = make_test_mesh(o);
  add_normal_noise(m, 3 * m.bbox_diagonal / 100, 1);
  for (const auto& e : all_estimators()) {
    const auto r = e.estimate(m.mesh.view(), {});
    EXPECT_EQ(r.invalid_vertices, 0u) << e.name;
    EXPECT_TRUE(all_finite(r)) << e.name;
  }
}

TEST(CurvatureEstimators, IsolatedVertexIsInvalid) {
  Mesh m;
  m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5};
  m.triangles = {0, 1, 2};
  for (const auto& e : all_estimators()) {
    const auto r = e.estimate(m.view(), {});
    EXPECT_EQ(r.valid[3], 0) << e.name;
    EXPECT_TRUE(std::isnan(r.mean[3])) << e.name;
  }
}

TEST(CurvatureEstimators, ThreadCountDoesNotChangeResults) {
  const auto s = test::torus(1.0, 0.4, 60, 30, 3);
  for (int which = 0; which < 5; ++which) {
    auto run = [&](int threads) {
      FitOptions f;
      f.threads = threads;
      JetFitOptions j;
      j.threads = threads;
      switch (which) {
        case 0: return cubic_fit_curvature(s.mesh.view(), {}, f);
        case 1: return quadratic_fit_curvature(s.mesh.view(), {}, f);
        case 2: return quadratic_taylor_curvature(s.mesh.view(), {}, f);
        case 3: return rusinkiewicz_curvature(s.mesh.view(), {}, f);
        default: return jet_fit_curvature(s.mesh.view(), {}, j);
      }
    };
    const auto a = run(1), b = run(2);
    EXPECT_EQ(a.mean, b.mean) << which;
    EXPECT_EQ(a.gauss, b.gauss) << which;
    EXPECT_EQ(a.dir1, b.dir1) << which;
    EXPECT_EQ(a.reduced_fits, b.reduced_fits) << which;
  }
}

TEST(CurvatureEstimators, ProgressIsReportedAndCancels) {
  const auto s = test::torus(1.0, 0.4, 60, 30);
  FitOptions o;
  std::vector<double> seen;
  o.progress = [&](double f) {
    seen.push_back(f);
    return true;
  };
  cubic_fit_curvature(s.mesh.view(), {}, o);
  ASSERT_GE(seen.size(), 5u);
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  o.progress = [](double f) { return f < 0.5; };
  EXPECT_THROW(cubic_fit_curvature(s.mesh.view(), {}, o), Cancelled);
  EXPECT_THROW(rusinkiewicz_curvature(s.mesh.view(), {}, o), Cancelled);
}

TEST(CurvatureEstimators, BadInputIsRejected) {
  const auto s = test::torus(1.0, 0.4, 12, 6);
  const MeshView mesh = s.mesh.view();
  EXPECT_THROW(cubic_fit_curvature(mesh, std::vector<double>{0, 0, 1}), InvalidInput);
  std::vector<double> nan_normals = s.normals;
  nan_normals[5] = NAN;
  EXPECT_THROW(quadratic_fit_curvature(mesh, nan_normals), InvalidInput);
  FitOptions bad;
  bad.min_reciprocal_condition = 1;
  EXPECT_THROW(quadratic_taylor_curvature(mesh, {}, bad), InvalidInput);
  bad.min_reciprocal_condition = 0.1;
  bad.threads = -1;
  EXPECT_THROW(rusinkiewicz_curvature(mesh, {}, bad), InvalidInput);
  for (auto [degree, rings] : {std::pair{1, 1}, std::pair{5, 1}, std::pair{2, 0}, std::pair{2, 9}})
    EXPECT_THROW(jet_fit_curvature(mesh, {}, jet_options(degree, rings)), InvalidInput) << degree << " " << rings;
  JetFitOptions j;
  j.max_condition_number = 0.5;
  EXPECT_THROW(jet_fit_curvature(mesh, {}, j), InvalidInput);
  try {
    Mesh broken = s.mesh;
    broken.triangles[7] = 99999;
    jet_fit_curvature(broken.view(), {});
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("triangle 2 corner 1"), std::string::npos) << e.what();
  }
}
