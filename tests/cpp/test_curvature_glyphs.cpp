// Focal surfaces and principal-direction segments (curvature_glyphs.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>

#include "surfvol/curvature_evaluation.h"
#include "surfvol/curvature_glyphs.h"
#include "surfvol/errors.h"

using namespace surfvol;

namespace {

TestMesh mesh_of(TestSurface s, TestTriangulation t, std::size_t triangles) {
  TestMeshOptions o;
  o.surface = s;
  o.triangulation = t;
  o.triangles = triangles;
  return make_test_mesh(o);
}

double norm_of_point(const Polylines& l, std::size_t p) {
  return std::sqrt(l.points[3 * p] * l.points[3 * p] + l.points[3 * p + 1] * l.points[3 * p + 1] +
                   l.points[3 * p + 2] * l.points[3 * p + 2]);
}

std::size_t edge_count(MeshView mesh) {
  std::vector<std::pair<int32_t, int32_t>> edges;
  for (std::size_t c = 0; c < mesh.triangles.size(); ++c) {
    const int32_t a = mesh.triangles[c], b = mesh.triangles[c - c % 3 + (c + 1) % 3];
    edges.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(edges.begin(), edges.end());
  return std::size_t(std::unique(edges.begin(), edges.end()) - edges.begin());
}

}  // namespace

TEST(CurvatureGlyphs, TrianglesOfTheSphereGiveClosedFocalCurvesAtTheRightHeight) {
  // With radial normals every triangle's tensor is exactly I/r (r = 1), the
  // interpolated normal at x̃ is x̃/|x̃|, so x_K = x̃ + s_K x̃/|x̃|: |x_K| = |x̃| + s_K.
  const TestMesh m = mesh_of(TestSurface::Sphere, TestTriangulation::PerturbedDelaunay, 600);
  GlyphOptions o;
  o.subdivisions = 5;
  o.direction_subdivisions = 5;
  o.scale_gauss = 0.1;
  o.scale_mean = 0.2;
  o.scale_directions = 0.01;
  const CurvatureGlyphs g = triangle_curvature_glyphs(m.mesh.view(), m.exact.normals, o);
  const std::size_t triangles = m.mesh.view().num_triangles();
  EXPECT_EQ(g.gauss_negative.size(), 0u);
  EXPECT_EQ(g.mean_negative.size(), 0u);
  ASSERT_EQ(g.gauss_positive.size(), triangles);  // one closed curve each
  ASSERT_EQ(g.mean_positive.size(), triangles);
  for (std::size_t i = 0; i < triangles; ++i) {
    const uint32_t first = g.gauss_positive.offsets[i], last = g.gauss_positive.offsets[i + 1] - 1;
    ASSERT_EQ(last - first, 3u * 5u);
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(g.gauss_positive.points[3 * first + std::size_t(k)], g.gauss_positive.points[3 * last + std::size_t(k)]);
  }
  // The chord points x̃ lie between the inscribed radius and 1; the lift is exact.
  for (std::size_t p = 0; p < g.gauss_positive.num_points(); ++p) {
    const double r = norm_of_point(g.gauss_positive, p);
    EXPECT_GT(r, 1.0 + 0.1 - 0.02);
    EXPECT_LE(r, 1.0 + 0.1 + 1e-12);
  }
  for (std::size_t p = 0; p < g.mean_positive.num_points(); ++p) EXPECT_LE(norm_of_point(g.mean_positive, p), 1.2 + 1e-12);
  // Directions: the interior points of the 5-grid (6 per triangle), 2 points per segment, length 2 s_L.
  ASSERT_EQ(g.dir1.size(), 6 * triangles);
  ASSERT_EQ(g.dir2.size(), 6 * triangles);
  for (std::size_t s = 0; s < g.dir1.size(); ++s) {
    double length2 = 0;
    for (int k = 0; k < 3; ++k) length2 += std::pow(g.dir1.points[6 * s + 3 + std::size_t(k)] - g.dir1.points[6 * s + std::size_t(k)], 2);
    EXPECT_NEAR(std::sqrt(length2), 0.02, 1e-12);
  }
  EXPECT_EQ(polyline_segments(g.gauss_positive).size(), 2 * (g.gauss_positive.num_points() - g.gauss_positive.size()));
}

TEST(CurvatureGlyphs, VertexValuesOnTheTorusSplitAtTheParabolicPoints) {
  // Exact values: the focal curve of each edge starts at x_v + s_K |K_v| n_v;
  // edges whose ends have K of opposite signs are split into one positive and
  // one negative curve, meeting on the edge (where the focal surface touches it).
  const TestMesh m = mesh_of(TestSurface::Torus, TestTriangulation::RandomDiagonals, 3000);
  GlyphOptions o;
  o.scale_gauss = 0.02;
  o.subdivisions = 3;
  o.mean = false;
  o.directions = false;
  const CurvatureGlyphs g = vertex_curvature_glyphs(m.mesh.view(), m.exact, o);
  std::size_t sign_changes = 0;
  const auto& T = m.mesh.triangles;
  std::vector<std::pair<int32_t, int32_t>> edges;
  for (std::size_t c = 0; c < T.size(); ++c) {
    const int32_t a = T[c], b = T[c - c % 3 + (c + 1) % 3];
    edges.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  for (auto [a, b] : edges)
    sign_changes += (m.exact.gauss[std::size_t(a)] >= 0) != (m.exact.gauss[std::size_t(b)] >= 0);
  EXPECT_GT(sign_changes, 50u);
  EXPECT_EQ(g.gauss_positive.size() + g.gauss_negative.size(), edges.size() + sign_changes);
  EXPECT_EQ(g.mean_positive.size(), 0u);
  EXPECT_EQ(g.dir1.size(), 0u);
}

TEST(CurvatureGlyphs, VertexValuesAreInterpolatedAlongEdgesAndSplitAtZero) {
  // One triangle in the plane z = 0 with normals +z and K = 1, -1, 2 at its
  // corners; s_K = 0.1, two pieces per edge.
  Mesh mesh;
  mesh.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  mesh.triangles = {0, 1, 2};
  CurvatureResult c;
  c.gauss = {1, -1, 2};
  c.mean = {1, 1, 1};
  c.normals = {0, 0, 1, 0, 0, 1, 0, 0, 1};
  c.dir1 = {1, 0, 0, 1, 0, 0, 1, 0, 0};
  c.dir2 = {0, 1, 0, 0, 1, 0, 0, 1, 0};
  c.valid = {1, 1, 1};
  GlyphOptions o;
  o.subdivisions = 2;
  o.scale_gauss = 0.1;
  o.scale_directions = 0.25;
  o.mean = false;
  const CurvatureGlyphs g = vertex_curvature_glyphs(mesh.view(), c, o);
  // Edges in order (0,1), (0,2), (1,2).
  // (0,1): K = 1, 0, -1 at mu = 0, 1/2, 1: positive run to the zero at mu = 1/2, negative run from it.
  // (0,2): K = 1, 1.5, 2: positive throughout.
  // (1,2): K = -1, 0.5, 2: zero at mu = 1/3.
  const std::vector<double> positive = {0, 0, 0.1,  0.5, 0, 0,  0.5, 0, 0,                        // (0,1)
                                        0, 0, 0.1,  0, 0.5, 0.15,  0, 1, 0.2,                     // (0,2)
                                        2.0 / 3, 1.0 / 3, 0,  0.5, 0.5, 0.05,  0, 1, 0.2};        // (1,2)
  const std::vector<double> negative = {0.5, 0, 0,  1, 0, 0.1,                                    // (0,1)
                                        1, 0, 0.1,  2.0 / 3, 1.0 / 3, 0};                         // (1,2)
  ASSERT_EQ(g.gauss_positive.points.size(), positive.size());
  ASSERT_EQ(g.gauss_negative.points.size(), negative.size());
  for (std::size_t i = 0; i < positive.size(); ++i) EXPECT_NEAR(g.gauss_positive.points[i], positive[i], 1e-15) << i;
  for (std::size_t i = 0; i < negative.size(); ++i) EXPECT_NEAR(g.gauss_negative.points[i], negative[i], 1e-15) << i;
  EXPECT_EQ(g.gauss_positive.offsets, (std::vector<uint32_t>{0, 3, 6, 9}));
  EXPECT_EQ(g.gauss_negative.offsets, (std::vector<uint32_t>{0, 2, 4}));
  // Directions at the vertices: x -+ s_L t.
  ASSERT_EQ(g.dir1.size(), 3u);
  EXPECT_EQ(g.dir1.points[0], -0.25);
  EXPECT_EQ(g.dir1.points[3], 0.25);
  EXPECT_EQ(g.dir2.points[6], 1.0);  // vertex 1: from (1, -0.25, 0) to (1, 0.25, 0)
  EXPECT_EQ(g.dir2.points[7], -0.25);
  EXPECT_EQ(g.dir2.points[10], 0.25);
}

TEST(CurvatureGlyphs, AutomaticScalesLiftByThreePercentOfTheDiagonal) {
  const TestMesh m = mesh_of(TestSurface::Sphere, TestTriangulation::RandomDiagonals, 800);
  const CurvatureGlyphs g = vertex_curvature_glyphs(m.mesh.view(), m.exact, {});
  EXPECT_NEAR(g.scale_gauss * 1.0, 0.03 * m.bbox_diagonal, 1e-12);  // K = 1 everywhere
  EXPECT_NEAR(g.scale_mean * 1.0, 0.03 * m.bbox_diagonal, 1e-12);
  EXPECT_GT(g.scale_directions, 0);
  GlyphOptions given;
  given.scale_gauss = 0.5;
  EXPECT_EQ(vertex_curvature_glyphs(m.mesh.view(), m.exact, given).scale_gauss, 0.5);
}

TEST(CurvatureGlyphs, EstimatedTrianglesHaveSkewDirectionsAndBothSigns) {
  // Estimated normals on a noisy torus: per-triangle tensors are not
  // symmetric, their eigenvectors not perpendicular (Theorem 3.1 (iii)).
  TestMesh m = mesh_of(TestSurface::Torus, TestTriangulation::PerturbedDelaunay, 2000);
  add_normal_noise(m, 0.005 * m.bbox_diagonal, 4);
  GlyphOptions o;
  o.subdivisions = 2;
  o.direction_subdivisions = 4;
  const CurvatureGlyphs g = triangle_curvature_glyphs(m.mesh.view(), {}, o);
  EXPECT_GT(g.gauss_positive.size(), 100u);
  EXPECT_EQ(g.dir1.size(), 3 * m.mesh.view().num_triangles());
  EXPECT_GT(g.gauss_negative.size(), 100u);
  ASSERT_EQ(g.dir1.size(), g.dir2.size());
  std::size_t skew = 0;
  for (std::size_t s = 0; s < g.dir1.size(); ++s) {
    double dot = 0;
    for (int k = 0; k < 3; ++k)
      dot += (g.dir1.points[6 * s + 3 + std::size_t(k)] - g.dir1.points[6 * s + std::size_t(k)]) *
             (g.dir2.points[6 * s + 3 + std::size_t(k)] - g.dir2.points[6 * s + std::size_t(k)]);
    skew += std::abs(dot) > 1e-3 * g.scale_directions * g.scale_directions;
  }
  EXPECT_GT(skew, g.dir1.size() / 10);
}

TEST(CurvatureGlyphs, ThreadCountDoesNotChangeTheGlyphs) {
  const TestMesh m = mesh_of(TestSurface::Cubic, TestTriangulation::PerturbedDelaunay, 3000);
  GlyphOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const auto a = triangle_curvature_glyphs(m.mesh.view(), {}, one), b = triangle_curvature_glyphs(m.mesh.view(), {}, two);
  EXPECT_EQ(a.gauss_negative.points, b.gauss_negative.points);
  EXPECT_EQ(a.mean_positive.offsets, b.mean_positive.offsets);
  EXPECT_EQ(a.dir2.points, b.dir2.points);
  const auto c = vertex_curvature_glyphs(m.mesh.view(), m.exact, one), d = vertex_curvature_glyphs(m.mesh.view(), m.exact, two);
  EXPECT_EQ(c.gauss_positive.points, d.gauss_positive.points);
  EXPECT_EQ(c.dir1.points, d.dir1.points);
}

TEST(CurvatureGlyphs, BadInputIsRejected) {
  const TestMesh m = mesh_of(TestSurface::Sphere, TestTriangulation::RandomDiagonals, 200);
  GlyphOptions o;
  o.subdivisions = 0;
  EXPECT_THROW(triangle_curvature_glyphs(m.mesh.view(), {}, o), InvalidInput);
  o.subdivisions = 65;
  EXPECT_THROW(vertex_curvature_glyphs(m.mesh.view(), m.exact, o), InvalidInput);
  o.subdivisions = 4;
  o.direction_subdivisions = 0;
  EXPECT_THROW(triangle_curvature_glyphs(m.mesh.view(), {}, o), InvalidInput);
  o.direction_subdivisions = 1;
  o.scale_mean = -1;
  EXPECT_THROW(triangle_curvature_glyphs(m.mesh.view(), {}, o), InvalidInput);
  CurvatureResult short_values = m.exact;
  short_values.dir2.pop_back();
  try {
    vertex_curvature_glyphs(m.mesh.view(), short_values, {});
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("dir2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(triangle_curvature_glyphs(m.mesh.view(), std::vector<double>{1, 2, 3}, {}), InvalidInput);
  // Invalid vertices are skipped, not drawn at NaN.
  CurvatureResult holes = m.exact;
  holes.valid[0] = 0;
  holes.gauss[0] = NAN;
  const auto g = vertex_curvature_glyphs(m.mesh.view(), holes, {});
  for (double x : g.gauss_positive.points) ASSERT_TRUE(std::isfinite(x));
  EXPECT_EQ(g.dir1.size(), m.exact.valid.size() - 1);
  EXPECT_GT(edge_count(m.mesh.view()), g.gauss_positive.size());
}

TEST(Polylines, ObjWriterNumbersPointsAcrossObjectsAndSkipsSinglePoints) {
  Polylines a, b;
  a.points = {0, 0, 0, 1, 0, 0, 1, 1, 0};  // one polyline of 3 points
  a.offsets = {0, 3};
  b.points = {5, 5, 5, 6, 6, 6, 7, 7, 7};  // a lone point, then a segment
  b.offsets = {0, 1, 3};
  const std::string path = ::testing::TempDir() + "/surfvol_polylines.obj";
  const NamedPolylines groups[] = {{"first", &a}, {"second", &b}};
  write_obj_polylines(path, groups);
  std::ifstream in(path);
  std::vector<std::string> elements;
  for (std::string line; std::getline(in, line);)
    if (line[0] == 'o' || line[0] == 'l') elements.push_back(line);
  EXPECT_EQ(elements, (std::vector<std::string>{"o first", "l 1 2 3", "o second", "l 5 6"}));

  b.offsets = {0, 2};  // does not cover the points
  EXPECT_THROW(write_obj_polylines(path, groups), InvalidInput);
  const NamedPolylines unnamed[] = {{"two words", &a}};
  EXPECT_THROW(write_obj_polylines(path, unnamed), InvalidInput);
  EXPECT_THROW(write_obj_polylines("/nonexistent/dir/x.obj", std::span(groups, 1)), Error);
}
