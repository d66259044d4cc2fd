// The evaluation protocol (curvature_evaluation.h): error measures, the
// exact geometry of the test surfaces (checked against finite differences),
// the triangulations, the noise and the evaluation runner.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "surfvol/curvature_estimators.h"
#include "surfvol/curvature_evaluation.h"
#include "surfvol/errors.h"

using namespace surfvol;

namespace {

Vec3 add(const Vec3& a, const Vec3& b, double s = 1) { return {a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]}; }
Vec3 scale(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 rotate_about(const Vec3& v, const Vec3& axis, double angle) {  // Rodrigues, axis unit and orthogonal to v
  return add(scale(v, std::cos(angle)), cross(axis, v), std::sin(angle));
}

constexpr TestSurface kSurfaces[] = {TestSurface::Torus, TestSurface::Ellipsoid, TestSurface::Cubic,
                                     TestSurface::Sphere};
constexpr TestTriangulation kTriangulations[] = {TestTriangulation::RandomDiagonals,
                                                 TestTriangulation::PerturbedDelaunay};

TestMesh mesh_of(TestSurface s, TestTriangulation t, std::size_t triangles = 0, uint64_t seed = 1) {
  TestMeshOptions o;
  o.surface = s;
  o.triangulation = t;
  o.triangles = triangles;
  o.seed = seed;
  return make_test_mesh(o);
}

// An estimate holding given per-vertex values (the error measures only read these).
CurvatureResult result_with(const std::vector<double>& K, const std::vector<double>& H, const std::vector<double>& d1,
                            const std::vector<double>& d2) {
  CurvatureResult r;
  r.gauss = K;
  r.mean = H;
  r.k1 = r.k2 = H;
  r.dir1 = d1;
  r.dir2 = d2;
  r.valid.assign(K.size(), 1);
  return r;
}

}  // namespace

TEST(CurvatureErrorMeasures, DistPIsZeroForIdenticalDirectionsAndSymmetric) {
  const Vec3 t1{0.6, 0.8, 0}, t2{-0.8, 0.6, 0}, n{0, 0, 1};
  EXPECT_EQ(principal_direction_distance(t1, t2, t1, t2), 0.0);
  EXPECT_EQ(principal_direction_distance(t1, t2, t2, t1), 0.0);                      // which one is t1
  EXPECT_NEAR(principal_direction_distance(t1, t2, scale(t1, -1), scale(t2, -3)), 0.0, 1e-15);  // signs, lengths
  for (double angle : {0.05, 0.3, 0.7, 1.0, 1.4}) {
    const Vec3 s1 = rotate_about(t1, n, angle), s2 = rotate_about(t2, n, angle);
    // Turning both directions by `angle` deviates each by min(angle, pi/2 - angle)
    // against the better pairing.
    const double expected = std::min(angle, M_PI / 2 - angle);
    EXPECT_NEAR(principal_direction_distance(t1, t2, s1, s2), expected, 1e-12) << angle;
    EXPECT_NEAR(principal_direction_distance(t2, t1, s1, s2), expected, 1e-12) << angle;  // swapping t1 and t2
    EXPECT_NEAR(principal_direction_distance(s1, s2, t1, t2), expected, 1e-12) << angle;  // swapping the sides
  }
  // Non-perpendicular pairs: each line's own angle counts.
  EXPECT_NEAR(principal_direction_distance({1, 0, 0}, {0, 1, 0}, {1, 0, 0}, rotate_about({0, 1, 0}, n, 0.2)), 0.1,
              1e-12);
}

TEST(CurvatureErrorMeasures, DistancesAreMeanSquaredDifferencesOverTheMask) {
  const std::vector<double> d1 = {1, 0, 0, 1, 0, 0, 1, 0, 0}, d2 = {0, 1, 0, 0, 1, 0, 0, 1, 0};
  const auto a = result_with({1, 2, 3}, {0.5, 0.5, 0.5}, d1, d2);
  auto b = result_with({1, 2.5, 5}, {0.5, 0.0, 0.5}, d1, d2);
  const CurvatureErrors same = curvature_distance(a, a, {});
  EXPECT_EQ(same.dist_K, 0.0);
  EXPECT_EQ(same.dist_H, 0.0);
  EXPECT_EQ(same.dist_P, 0.0);
  EXPECT_EQ(same.vertices, 3u);
  const CurvatureErrors all = curvature_distance(a, b, {});
  EXPECT_DOUBLE_EQ(all.dist_K, (0.25 + 4.0) / 3);
  EXPECT_DOUBLE_EQ(all.dist_H, 0.25 / 3);
  const std::vector<uint8_t> mask = {1, 1, 0};
  const CurvatureErrors masked = curvature_distance(a, b, mask);
  EXPECT_DOUBLE_EQ(masked.dist_K, 0.25 / 2);
  EXPECT_EQ(masked.vertices, 2u);
  b.valid[0] = 0;
  b.gauss[1] = NAN;
  const CurvatureErrors with_invalid = curvature_distance(a, b, {});
  EXPECT_EQ(with_invalid.invalid, 2u);
  EXPECT_EQ(with_invalid.vertices, 1u);
  EXPECT_DOUBLE_EQ(with_invalid.dist_K, 4.0);
  EXPECT_THROW(curvature_distance(a, result_with({1}, {1}, {1, 0, 0}, {0, 1, 0}), {}), InvalidInput);
  EXPECT_THROW(curvature_distance(a, a, std::vector<uint8_t>{1}), InvalidInput);
}

TEST(TestSurfaces, ExactGeometryAgreesWithFiniteDifferences) {
  // Positions, unit normals orthogonal to the surface, and D_t n = k t along
  // the principal directions, all by central differences in (u, v).
  const double h = 1e-5;
  for (TestSurface s : kSurfaces) {
    const double span = s == TestSurface::Torus ? 6.0 : s == TestSurface::Cubic ? 1.8 : 0.5;
    for (int i = 0; i < 25; ++i) {
      const double u = span * (0.5 - std::fmod(0.37 * i, 1.0)) + (s == TestSurface::Torus ? 3 : 0);
      const double v = span * (0.5 - std::fmod(0.61 * i + 0.13, 1.0)) * (s == TestSurface::Ellipsoid ? 0.5 : 1);
      const SurfacePoint p = test_surface_point(s, u, v);
      const Vec3 pu = scale(add(test_surface_point(s, u + h, v).position, test_surface_point(s, u - h, v).position, -1), 0.5 / h);
      const Vec3 pv = scale(add(test_surface_point(s, u, v + h).position, test_surface_point(s, u, v - h).position, -1), 0.5 / h);
      EXPECT_NEAR(dot(p.normal, p.normal), 1, 1e-12);
      EXPECT_NEAR(dot(p.normal, pu), 0, 1e-8);
      EXPECT_NEAR(dot(p.normal, pv), 0, 1e-8);
      EXPECT_GT(dot(cross(pu, pv), p.normal), 0) << to_string(s) << ": normal on the side of p_u x p_v";
      EXPECT_GE(p.k1, p.k2);
      for (auto [k, d] : {std::pair{p.k1, p.dir1}, std::pair{p.k2, p.dir2}}) {
        // (a, b) with a p_u + b p_v = d, then n(u + a e, v + b e) differentiated.
        const double E = dot(pu, pu), F = dot(pu, pv), G = dot(pv, pv), du = dot(d, pu), dv = dot(d, pv);
        const double det = E * G - F * F, a = (G * du - F * dv) / det, b = (E * dv - F * du) / det;
        const Vec3 dn = scale(add(test_surface_point(s, u + a * h, v + b * h).normal,
                                  test_surface_point(s, u - a * h, v - b * h).normal, -1),
                              0.5 / h);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(dn[std::size_t(c)], k * d[std::size_t(c)], 1e-6) << to_string(s) << " u " << u << " v " << v;
      }
      EXPECT_NEAR(dot(p.dir1, p.dir2), 0, 1e-12);
      const Vec3 c = cross(p.normal, p.dir1);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[std::size_t(k)], p.dir2[std::size_t(k)], 1e-12);
    }
  }
}

TEST(TestSurfaces, CoverEllipticHyperbolicAndParabolicRegions) {
  for (TestTriangulation t : kTriangulations) {
    std::map<TestSurface, std::pair<double, double>> K_range;  // over the evaluated vertices
    double min_anisotropy = INFINITY;                           // (k1 - k2) / (|k1| + |k2|) on the ellipsoid
    for (TestSurface s : kSurfaces) {
      const TestMesh m = mesh_of(s, t, 4000);
      double lo = INFINITY, hi = -INFINITY;
      for (std::size_t v = 0; v < m.evaluated.size(); ++v) {
        if (!m.evaluated[v]) continue;
        lo = std::min(lo, m.exact.gauss[v]);
        hi = std::max(hi, m.exact.gauss[v]);
        if (s == TestSurface::Ellipsoid)
          min_anisotropy = std::min(min_anisotropy, (m.exact.k1[v] - m.exact.k2[v]) /
                                                        (std::abs(m.exact.k1[v]) + std::abs(m.exact.k2[v])));
      }
      K_range[s] = {lo, hi};
    }
    // Torus and cubic: both signs of K, hence parabolic points (K = 0) between.
    for (TestSurface s : {TestSurface::Torus, TestSurface::Cubic}) {
      EXPECT_LT(K_range[s].first, -0.1) << to_string(s);
      EXPECT_GT(K_range[s].second, 0.1) << to_string(s);
    }
    EXPECT_GT(K_range[TestSurface::Ellipsoid].first, 0.5);  // elliptic everywhere
    EXPECT_GT(min_anisotropy, 0.05);                        // and no umbilic: distP is well defined
  }
}

TEST(TestMeshes, SizesValencesAndTopologyFollowTheProtocol) {
  for (TestSurface s : {TestSurface::Torus, TestSurface::Ellipsoid, TestSurface::Cubic})
    for (TestTriangulation t : kTriangulations) {
      const TestMesh m = mesh_of(s, t);
      const double target = s == TestSurface::Torus ? 20000 : 10000;
      EXPECT_NEAR(double(m.mesh.view().num_triangles()), target, 0.03 * target) << to_string(s) << " " << to_string(t);
      // Directed edges: on a consistently oriented manifold each occurs once;
      // on the torus every one has its opposite (closed surface).
      std::map<std::pair<int32_t, int32_t>, int> directed;
      std::vector<int> valence(m.mesh.view().num_vertices(), 0);
      const auto& T = m.mesh.triangles;
      for (std::size_t f = 0; f < T.size(); f += 3)
        for (int k = 0; k < 3; ++k) ++directed[{T[f + std::size_t(k)], T[f + std::size_t(k + 1) % 3]}];
      std::size_t boundary_edges = 0;
      for (const auto& [edge, count] : directed) {
        EXPECT_EQ(count, 1);
        if (!directed.count({edge.second, edge.first})) ++boundary_edges;
        ++valence[std::size_t(edge.first)];  // interior vertices: out-degree = valence
      }
      EXPECT_EQ(boundary_edges == 0, s == TestSurface::Torus) << to_string(s) << " " << to_string(t);
      std::map<int, std::size_t> histogram;
      for (std::size_t v = 0; v < valence.size(); ++v)
        if (m.evaluated[v]) ++histogram[valence[v]];
      if (t == TestTriangulation::RandomDiagonals) {
        EXPECT_EQ(histogram.begin()->first, 4);
        EXPECT_EQ(histogram.rbegin()->first, 8);
      } else {
        std::size_t six = histogram[6], evaluated = 0;
        for (const auto& [k, count] : histogram) evaluated += count;
        EXPECT_GT(double(six), 0.35 * double(evaluated)) << "valence 6 is the most common";
        for (const auto& [k, count] : histogram) EXPECT_LE(count, six);
      }
      // Triangles face outwards: their normals agree with the exact normals.
      for (std::size_t f = 0; f < T.size(); f += 3) {
        Vec3 x[3];
        for (int k = 0; k < 3; ++k)
          for (int c = 0; c < 3; ++c) x[k][std::size_t(c)] = m.mesh.positions[3 * std::size_t(T[f + std::size_t(k)]) + std::size_t(c)];
        const Vec3 normal = cross(add(x[1], x[0], -1), add(x[2], x[0], -1));
        const std::size_t v0 = std::size_t(T[f]);
        ASSERT_GT(dot(normal, {m.exact.normals[3 * v0], m.exact.normals[3 * v0 + 1], m.exact.normals[3 * v0 + 2]}), 0);
      }
    }
}

TEST(TestMeshes, OpenPatchesLeaveTheBoundaryOutOfTheEvaluation) {
  const TestMesh m = mesh_of(TestSurface::Cubic, TestTriangulation::PerturbedDelaunay, 2000);
  std::size_t evaluated = 0;
  for (std::size_t v = 0; v < m.evaluated.size(); ++v) {
    const double u = m.parameters[2 * v], w = m.parameters[2 * v + 1];
    if (std::abs(u) == 1 || std::abs(w) == 1) EXPECT_EQ(m.evaluated[v], 0) << "boundary vertex " << v;
    if (std::abs(u) < 0.8 && std::abs(w) < 0.8) EXPECT_EQ(m.evaluated[v], 1) << "interior vertex " << v;
    evaluated += m.evaluated[v];
  }
  EXPECT_GT(evaluated, m.evaluated.size() * 3 / 4);
  const TestMesh torus = mesh_of(TestSurface::Torus, TestTriangulation::PerturbedDelaunay, 2000);
  EXPECT_EQ(std::count(torus.evaluated.begin(), torus.evaluated.end(), 1), std::ptrdiff_t(torus.evaluated.size()));
}

TEST(TestMeshes, SeedsReproduceAndVary) {
  for (TestTriangulation t : kTriangulations) {
    const TestMesh a = mesh_of(TestSurface::Torus, t, 2000, 5), b = mesh_of(TestSurface::Torus, t, 2000, 5),
                   c = mesh_of(TestSurface::Torus, t, 2000, 6);
    EXPECT_EQ(a.mesh.positions, b.mesh.positions);
    EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
    EXPECT_NE(a.mesh.triangles, c.mesh.triangles);
  }
  EXPECT_THROW(mesh_of(TestSurface::Torus, TestTriangulation::RandomDiagonals, 10), InvalidInput);
  TestMeshOptions o;
  o.perturbation = 0.5;
  EXPECT_THROW(make_test_mesh(o), InvalidInput);
}

TEST(TestMeshes, NoiseMovesAlongTheNormalByUniformLengths) {
  const TestMesh clean = mesh_of(TestSurface::Ellipsoid, TestTriangulation::RandomDiagonals);
  const double max_length = 0.01;
  TestMesh noisy = clean;
  add_normal_noise(noisy, max_length, 3);
  double sum = 0, lo = INFINITY, hi = 0;
  const std::size_t n = clean.mesh.view().num_vertices();
  for (std::size_t v = 0; v < n; ++v) {
    Vec3 d, nrm;
    for (int k = 0; k < 3; ++k) {
      d[std::size_t(k)] = noisy.mesh.positions[3 * v + std::size_t(k)] - clean.mesh.positions[3 * v + std::size_t(k)];
      nrm[std::size_t(k)] = clean.exact.normals[3 * v + std::size_t(k)];
    }
    const double length = dot(d, nrm);
    EXPECT_NEAR(std::sqrt(dot(d, d)), length, 1e-15);  // along the normal, outwards
    sum += length;
    lo = std::min(lo, length);
    hi = std::max(hi, length);
  }
  EXPECT_GE(lo, 0);
  EXPECT_LE(hi, max_length);
  EXPECT_NEAR(sum / double(n), max_length / 2, 0.02 * max_length);  // mean of U[0, max]: 5000 samples, sd 0.004 max
  EXPECT_GT(hi, 0.99 * max_length);
  EXPECT_LT(lo, 0.01 * max_length);
  EXPECT_EQ(noisy.exact.gauss, clean.exact.gauss);
  TestMesh none = clean;
  add_normal_noise(none, 0, 3);
  EXPECT_EQ(none.mesh.positions, clean.mesh.positions);
  EXPECT_THROW(add_normal_noise(none, -1, 3), InvalidInput);
}

TEST(CurvatureEvaluation, TableHasEveryCaseAndReproduces) {
  EvaluationOptions o;
  o.surfaces = {TestSurface::Torus, TestSurface::Cubic};
  o.noise_levels = {0, 1};
  o.estimators = {"NP", "NE", "QF"};
  o.trials = 2;
  o.triangles = 1500;
  const EvaluationTable table = evaluate_curvature_estimators(o);
  ASSERT_EQ(table.rows.size(), 2u * 2u * 2u * 3u);
  EXPECT_EQ(table.meshes.size(), 2u * 2u * 2u);
  for (const auto& row : table.rows) {
    ASSERT_EQ(row.trials.size(), 2u);
    EXPECT_DOUBLE_EQ(row.mean.dist_K, 0.5 * (row.trials[0].dist_K + row.trials[1].dist_K));
    EXPECT_EQ(row.mean.invalid, 0u);
    EXPECT_NE(row.trials[0].dist_K, row.trials[1].dist_K) << "trials use different triangulations";
  }
  // Order: surface, triangulation, noise, estimator.
  EXPECT_EQ(table.rows[0].estimator, "NP");
  EXPECT_EQ(table.rows[3].noise, 1.0);
  EXPECT_EQ(table.rows[6].triangulation, TestTriangulation::PerturbedDelaunay);
  EXPECT_EQ(table.rows[12].surface, TestSurface::Cubic);
  // Noise hurts estimated normals far more than exact ones.
  const auto& ne_clean = table.rows[1].mean, &ne_noisy = table.rows[4].mean;
  EXPECT_GT(ne_noisy.dist_H, 5 * ne_clean.dist_H);
  EXPECT_LT(table.rows[3].mean.dist_H, 0.1 * ne_noisy.dist_H);
  // A subset of estimators and noise levels reproduces the same numbers.
  EvaluationOptions subset = o;
  subset.estimators = {"QF"};
  subset.noise_levels = {1};
  const EvaluationTable small = evaluate_curvature_estimators(subset);
  ASSERT_EQ(small.rows.size(), 4u);
  EXPECT_EQ(small.rows[0].trials[0].dist_K, table.rows[5].trials[0].dist_K);
  EXPECT_EQ(small.rows[0].trials[1].dist_P, table.rows[5].trials[1].dist_P);
  subset.seed = 2;
  EXPECT_NE(evaluate_curvature_estimators(subset).rows[0].trials[0].dist_K, table.rows[5].trials[0].dist_K);
}

TEST(CurvatureEvaluation, EstimatorsAndOptionsAreChecked) {
  EXPECT_GE(evaluation_estimators().size(), 11u);
  const TestMesh m = mesh_of(TestSurface::Torus, TestTriangulation::RandomDiagonals, 500);
  for (const auto& e : evaluation_estimators()) {
    const auto r = run_evaluation_estimator(e.name, m, 1);
    EXPECT_EQ(r.invalid_vertices, 0u) << e.name;
  }
  try {
    run_evaluation_estimator("XX", m);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("unknown estimator 'XX'"), std::string::npos);
  }
  EvaluationOptions o;
  o.trials = 0;
  EXPECT_THROW(evaluate_curvature_estimators(o), InvalidInput);
  o.trials = 1;
  o.noise_levels = {-1};
  EXPECT_THROW(evaluate_curvature_estimators(o), InvalidInput);
  o.noise_levels = {0};
  o.estimators = {"NP", "nope"};
  EXPECT_THROW(evaluate_curvature_estimators(o), InvalidInput);
  EXPECT_EQ(parse_test_surface("ellipsoid"), TestSurface::Ellipsoid);
  EXPECT_EQ(parse_test_triangulation("delaunay"), TestTriangulation::PerturbedDelaunay);
  EXPECT_THROW(parse_test_surface("klein"), InvalidInput);
  EXPECT_THROW(parse_test_triangulation("quads"), InvalidInput);
}

TEST(CurvatureEvaluation, FitConditionReachesTheFits) {
  EvaluationOptions o;
  o.surfaces = {TestSurface::Torus};
  o.triangulations = {TestTriangulation::PerturbedDelaunay};
  o.noise_levels = {0};
  o.estimators = {"QF", "NE"};
  o.trials = 1;
  o.triangles = 3000;
  const auto standard = evaluate_curvature_estimators(o);
  o.min_reciprocal_condition = 0.01;
  const auto lax = evaluate_curvature_estimators(o);
  EXPECT_NE(standard.rows[0].mean.dist_K, lax.rows[0].mean.dist_K);  // QF
  EXPECT_EQ(standard.rows[1].mean.dist_K, lax.rows[1].mean.dist_K);  // NE has no fit
  o.min_reciprocal_condition = 1;
  EXPECT_THROW(evaluate_curvature_estimators(o), InvalidInput);
}

TEST(CurvatureEvaluation, ProgressCancels) {
  EvaluationOptions o;
  o.surfaces = {TestSurface::Cubic};
  o.triangulations = {TestTriangulation::RandomDiagonals};
  o.estimators = {"NE"};
  o.triangles = 500;
  o.trials = 1;
  int calls = 0;
  o.progress = [&](double) { return ++calls < 3; };
  EXPECT_THROW(evaluate_curvature_estimators(o), Cancelled);
  EXPECT_EQ(calls, 3);
}
