// The curvature-based feature pipeline on hand-made meshes with known
// answers: midpoint refinement, the strength max |κ| times the principal
// width (≈ half the crease angle), the ridge/valley criterion, geometric
// neighbourhoods, and feature_lines_from_curvature on a cube.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "surfvol/curvature.h"
#include "surfvol/errors.h"
#include "surfvol/features.h"

using namespace surfvol;

namespace {

// A w x h grid, two triangles per cell; `fold` maps (x, y) to a 3D point.
Mesh grid(int w, int h, const std::function<std::array<double, 3>(double, double)>& fold) {
  Mesh m;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const auto p = fold(double(x), double(y));
      m.positions.insert(m.positions.end(), p.begin(), p.end());
    }
  for (int y = 0; y + 1 < h; ++y)
    for (int x = 0; x + 1 < w; ++x) {
      const int a = y * w + x, b = a + 1, c = a + w, d = c + 1;
      m.triangles.insert(m.triangles.end(), {a, b, d, a, d, c});
    }
  return m;
}

Mesh plane(int w, int h) {
  return grid(w, h, [](double x, double y) { return std::array<double, 3>{x, y, 0.0}; });
}

// The plane folded along y = y0 by the dihedral angle theta (between the
// face normals): the part y > y0 is turned about the x axis.
Mesh folded(int w, int h, double y0, double theta) {
  return grid(w, h, [=](double x, double y) {
    if (y <= y0) return std::array<double, 3>{x, y, 0.0};
    return std::array<double, 3>{x, y0 + (y - y0) * std::cos(theta), (y - y0) * std::sin(theta)};
  });
}

// Axis-aligned box [0,a] x [0,b] x [0,c] with two triangles per side,
// outward orientation.
Mesh box(double a, double b, double c) {
  Mesh m;
  for (int i = 0; i < 8; ++i) m.positions.insert(m.positions.end(), {i & 1 ? a : 0.0, i & 2 ? b : 0.0, i & 4 ? c : 0.0});
  m.triangles = {0, 2, 3, 0, 3, 1,  4, 5, 7, 4, 7, 6,  0, 1, 5, 0, 5, 4,
                 2, 6, 7, 2, 7, 3,  0, 4, 6, 0, 6, 2,  1, 3, 7, 1, 7, 5};
  return m;
}

std::size_t count(const FeatureSet& f) { return std::size_t(std::count(f.begin(), f.end(), 1)); }

}  // namespace

TEST(MidpointRefinement, CountsPositionsAndInputVertices) {
  Mesh tri;
  tri.positions = {0, 0, 0, 4, 0, 0, 0, 4, 0};
  tri.triangles = {0, 1, 2};
  for (int levels : {0, 1, 2, 3}) {
    const RefinedMesh r = midpoint_refinement(tri.view(), levels);
    const std::size_t side = (1u << levels) + 1;  // vertices per edge
    EXPECT_EQ(r.mesh.view().num_vertices(), side * (side + 1) / 2);
    EXPECT_EQ(r.mesh.view().num_vertices(), midpoint_refinement_vertices(tri.view(), levels));
    EXPECT_EQ(r.mesh.view().num_triangles(), std::size_t(1) << (2 * levels));
    for (int k = 0; k < 9; ++k) EXPECT_EQ(r.mesh.positions[std::size_t(k)], tri.positions[std::size_t(k)]);
    for (std::size_t t = 0; t < r.mesh.view().num_triangles(); ++t) {
      EXPECT_EQ(r.input_triangle[t], 0);
      // Orientation is kept: every child's normal points along +z.
      const double* p = r.mesh.positions.data();
      const auto i = std::size_t(r.mesh.triangles[3 * t]), j = std::size_t(r.mesh.triangles[3 * t + 1]),
                 k = std::size_t(r.mesh.triangles[3 * t + 2]);
      const double cross_z = (p[3 * j] - p[3 * i]) * (p[3 * k + 1] - p[3 * i + 1]) -
                             (p[3 * j + 1] - p[3 * i + 1]) * (p[3 * k] - p[3 * i]);
      EXPECT_GT(cross_z, 0);
    }
    // The dominant corner: the nearest one in barycentric terms (ties: the
    // smaller index), i.e. the corner whose third of the triangle holds the point.
    for (std::size_t v = 0; v < r.mesh.view().num_vertices(); ++v) {
      const double x = r.mesh.positions[3 * v] / 4, y = r.mesh.positions[3 * v + 1] / 4;
      const double l[3] = {1 - x - y, x, y};
      int best = 0;
      for (int c = 1; c < 3; ++c)
        if (l[c] > l[best] + 1e-12) best = c;
      EXPECT_EQ(r.input_vertex[v], best) << "level " << levels << " vertex " << v;
    }
  }
  const RefinedMesh one = midpoint_refinement(tri.view(), 1);
  EXPECT_EQ(one.mesh.positions[9], 2.0);  // midpoint of the edge (0, 1), the first new vertex
  EXPECT_EQ(one.input_vertex[3], 0);       // a tie between 0 and 1
}

TEST(MidpointRefinement, ClosedMeshCountsAndErrors) {
  const Mesh b = box(1, 2, 3);
  for (int levels : {1, 2, 3}) {
    const RefinedMesh r = midpoint_refinement(b.view(), levels);
    // Closed genus 0: V - E + F = 2 at every level, E = 3F/2.
    const auto v = double(r.mesh.view().num_vertices()), f = double(r.mesh.view().num_triangles());
    EXPECT_EQ(v - 1.5 * f + f, 2.0);
    EXPECT_EQ(r.mesh.view().num_vertices(), midpoint_refinement_vertices(b.view(), levels));
    EXPECT_NO_THROW(vertex_rings(r.mesh.view()));  // still manifold
  }
  EXPECT_THROW(midpoint_refinement(b.view(), -1), InvalidInput);
  EXPECT_THROW(midpoint_refinement(b.view(), 16), InvalidInput);
  Mesh bad = b;
  bad.triangles[4] = bad.triangles[3];  // triangle 1 repeats a vertex
  try {
    midpoint_refinement(bad.view(), 1);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("triangle 1"), std::string::npos) << e.what();
  }
}

// At a crease of dihedral angle θ between flat faces, max |κ| times the
// principal width is sin(θ/2), whatever the sampling and the scale; max |κ|
// alone is tan(θ/2) / h, h the edge length across the crease.
TEST(FeatureStrength, PrincipalWidthIsSinOfHalfTheCreaseAngle) {
  for (double degrees : {10.0, 30.0, 60.0, 90.0, 150.0}) {
    const double theta = degrees * std::numbers::pi / 180;
    for (double scale : {0.01, 1.0, 50.0})
      for (int levels : {0, 1, 2}) {
        Mesh m = folded(12, 12, 5.0, theta);
        for (double& x : m.positions) x *= scale;
        const RefinedMesh r = midpoint_refinement(m.view(), levels);
        const VertexRings rings = vertex_rings(r.mesh.view());
        const CurvatureResult c = vertex_curvature(r.mesh.view(), {});
        const auto s = feature_strength(r.mesh.view(), rings, c, StrengthScale::PrincipalWidth);
        const auto k = feature_strength(r.mesh.view(), rings, c, StrengthScale::None);
        const std::size_t crease = 5 * 12 + 6, flat = 2 * 12 + 6;  // input vertices (6, 5) and (6, 2)
        EXPECT_NEAR(s[crease], std::sin(theta / 2), 1e-9) << degrees << " deg, scale " << scale << ", levels " << levels;
        EXPECT_NEAR(s[flat], 0.0, 1e-9);
        const double h = scale / double(1 << levels);
        EXPECT_NEAR(k[crease] * h, std::tan(theta / 2), 1e-9 * std::tan(theta / 2));
      }
  }
}

TEST(FeatureStrength, ScalesAndInvalidVertices) {
  const Mesh m = folded(10, 10, 4.0, 1.0);
  const VertexRings rings = vertex_rings(m.view());
  const CurvatureResult c = vertex_curvature(m.view(), {});
  const std::size_t v = 4 * 10 + 5;
  const auto none = feature_strength(m.view(), rings, c, StrengthScale::None);
  const auto mean = feature_strength(m.view(), rings, c, StrengthScale::MeanEdgeLength);
  const auto area = feature_strength(m.view(), rings, c, StrengthScale::SqrtArea);
  // Valence 6 on this grid: edges 1, 1, 1, 1, √2, √2; vertex area 1 (six half cells / 3).
  EXPECT_NEAR(mean[v] / none[v], (4 + 2 * std::sqrt(2.0)) / 6, 1e-12);
  EXPECT_NEAR(area[v] / none[v], 1.0, 1e-12);
  CurvatureResult broken = c;
  broken.valid[v] = 0;
  EXPECT_TRUE(std::isnan(feature_strength(m.view(), rings, broken, StrengthScale::PrincipalWidth)[v]));
  broken.k1.pop_back();
  EXPECT_THROW(feature_strength(m.view(), rings, broken, StrengthScale::None), InvalidInput);
}

TEST(RidgeValley, KeepsTheCrestAcrossThePrincipalDirection) {
  const Mesh m = plane(30, 21);
  const VertexRings rings = vertex_rings(m.view());
  // A synthetic curvature field: principal direction of max |κ| along y everywhere.
  CurvatureResult c;
  const std::size_t n = m.view().num_vertices();
  c.k1.assign(n, 1.0);
  c.k2.assign(n, 0.0);
  c.valid.assign(n, 1);
  for (std::size_t i = 0; i < n; ++i) {
    c.dir1.insert(c.dir1.end(), {0, 1, 0});
    c.dir2.insert(c.dir2.end(), {1, 0, 0});
  }
  std::vector<double> s(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = double(i % 30), y = double(i / 30);
    s[i] = std::exp(-0.3 * (y - 10) * (y - 10)) * (1 + 0.01 * x);  // rising along the line: still a crest
  }
  const FeatureSet crest = ridge_valley_vertices(m.view(), rings, c, s);
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(crest[i], i / 30 == 10 ? 1 : 0) << i % 30 << ", " << i / 30;
  s[10 * 30 + 7] = std::nan("");
  EXPECT_EQ(ridge_valley_vertices(m.view(), rings, c, s)[10 * 30 + 7], 0);
  EXPECT_THROW(ridge_valley_vertices(m.view(), rings, c, std::vector<double>(3)), InvalidInput);
}

TEST(GeometricNeighbourhoods, BallsOnAUnitGrid) {
  const Mesh m = plane(11, 11);
  const VertexRings rings = vertex_rings(m.view());
  FeatureSet point(121, 0);
  point[5 * 11 + 5] = 1;
  // Euclidean r = 1.5: the 3 x 3 block (the corners (1, -1), (-1, 1) are
  // not neighbours on this triangulation but are reached inside the ball).
  EXPECT_EQ(count(dilate(rings, m.positions, point, Neighbourhood::Euclidean, 1.5)), 9u);
  // Geodesic r = 1.5: edge paths up to 1.5, i.e. the 1-ring (edges 1 and √2).
  EXPECT_EQ(dilate(rings, m.positions, point, Neighbourhood::Geodesic, 1.5), dilate(rings, point));
  // Geodesic r = 2: also two unit edges in a row, and (1, -1) via (1, 0).
  EXPECT_EQ(count(dilate(rings, m.positions, point, Neighbourhood::Geodesic, 2.0)), 13u);
  // Ring ignores positions and radius.
  EXPECT_EQ(dilate(rings, m.positions, point, Neighbourhood::Ring, -1), dilate(rings, point));
  // Erosion of the 5 x 5 block by the Euclidean ball of radius 1.5: the 3 x 3 block.
  FeatureSet block(121, 0);
  for (int y = 3; y <= 7; ++y)
    for (int x = 3; x <= 7; ++x) block[std::size_t(y * 11 + x)] = 1;
  const FeatureSet e = erode(rings, m.positions, block, Neighbourhood::Euclidean, 1.5);
  EXPECT_EQ(count(e), 9u);
  EXPECT_EQ(e[5 * 11 + 5], 1);
  EXPECT_EQ(e[3 * 11 + 3], 0);
  EXPECT_THROW(dilate(rings, m.positions, point, Neighbourhood::Euclidean, 0.0), InvalidInput);
  EXPECT_THROW(dilate(rings, m.positions, point, Neighbourhood::Geodesic, std::nan("")), InvalidInput);
  EXPECT_THROW(dilate(rings, std::vector<double>(5), point, Neighbourhood::Geodesic, 1.0), InvalidInput);
  EXPECT_THROW(erode(rings, m.positions, point, Neighbourhood::Euclidean, 1.0, -1), InvalidInput);
}

TEST(GeometricNeighbourhoods, EuclideanBallDoesNotJumpAcrossAThinWall) {
  // Two sheets 0.5 apart, joined only along x = 0 (a U-shaped strip): the
  // vertex right above a point is inside the ball but not reachable in it.
  Mesh u = grid(9, 21, [](double x, double y) {
    if (y <= 10) return std::array<double, 3>{x, 10 - y, 0.0};  // lower sheet, y from 10 down to 0
    return std::array<double, 3>{x, y - 10.5, 0.5};             // upper sheet, from 0.5 up to 10.5
  });
  const VertexRings rings = vertex_rings(u.view());
  FeatureSet p(u.view().num_vertices(), 0);
  const std::size_t below = 2 * 9 + 4;  // lower sheet at y = 8
  p[below] = 1;
  const FeatureSet d = dilate(rings, u.positions, p, Neighbourhood::Euclidean, 1.2);
  const std::size_t above = std::size_t(18 + 1) * 9 + 4;  // upper sheet at y = 8.5, 0.71 away
  EXPECT_EQ(d[above], 0);
  EXPECT_EQ(d[below + 1], 1);
}

TEST(GeometricNeighbourhoods, OpeningAndClosingAreIdempotentAndOrdered) {
  const Mesh m = grid(25, 25, [](double x, double y) {
    return std::array<double, 3>{x + 0.3 * std::sin(y), y + 0.2 * std::cos(1.7 * x), 0.1 * x * y / 25};
  });
  const VertexRings rings = vertex_rings(m.view());
  std::mt19937 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    FeatureSet f(625);
    for (auto& x : f) x = rng() % 3 == 0;
    for (auto kind : {Neighbourhood::Euclidean, Neighbourhood::Geodesic})
      for (double r : {0.9, 1.6, 2.5}) {
        const FeatureSet c = closing(rings, m.positions, f, kind, r), o = opening(rings, m.positions, f, kind, r);
        EXPECT_EQ(closing(rings, m.positions, c, kind, r), c);
        EXPECT_EQ(opening(rings, m.positions, o, kind, r), o);
        for (std::size_t i = 0; i < f.size(); ++i) {
          EXPECT_GE(c[i], f[i]);
          EXPECT_LE(o[i], f[i]);
        }
      }
  }
}

TEST(FeatureLinesFromCurvature, ACubeHasEightNodesTwelveArcsSixPatches) {
  for (const auto& [a, b, c] : {std::tuple{1.0, 1.0, 1.0}, {4.0, 1.0, 0.25}, {100.0, 300.0, 200.0}}) {
    const Mesh cube = box(a, b, c);
    const FeatureResult r = feature_lines_from_curvature(cube.view());
    EXPECT_EQ(r.refinement_levels, 3);
    EXPECT_EQ(r.graph.nodes.size(), 8u) << a << " " << b << " " << c;
    EXPECT_EQ(r.graph.arcs.size(), 12u);
    EXPECT_EQ(r.graph.branches.size() + r.graph.loops.size() + r.graph.isolated_lines.size(), 0u);
    EXPECT_EQ(r.graph.num_patches, 6);
    // Feature edges: exactly the 12 box edges (the face diagonals are not creases).
    std::set<std::pair<int32_t, int32_t>> edges;
    for (std::size_t e = 0; e < r.graph.edges.size(); e += 2) edges.insert({r.graph.edges[e], r.graph.edges[e + 1]});
    EXPECT_EQ(edges.size(), 12u);
    for (const auto& [u, v] : edges) EXPECT_EQ(std::popcount(unsigned(u ^ v)), 1) << u << "-" << v;
    // Every corner is its own node; every arc joins two of them.
    for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(r.graph.vertex_class[i], int32_t(FeatureClass::Node));
    for (const auto& arc : r.graph.arcs) EXPECT_EQ(arc.size(), 2u);
    EXPECT_EQ(count(r.lines), 8u);
    // The corners, where three creases of 90 degrees meet, are above the threshold.
    for (double s : r.strength) EXPECT_GT(s, std::sin(std::numbers::pi / 12));
    // On the refined mesh: twelve arcs along the chains of 2^3 edges.
    EXPECT_EQ(r.refined.graph.arcs.size(), 12u);
    EXPECT_EQ(r.refined.graph.num_patches, 6);
  }
}

TEST(FeatureLinesFromCurvature, FoldedPlaneWithAndWithoutRefinement) {
  const Mesh m = folded(20, 20, 9.0, 50 * std::numbers::pi / 180);
  for (int levels : {0, 1, 3}) {
    FeatureOptions o = crease_options();
    o.refine_levels = levels;
    const FeatureResult r = feature_lines_from_curvature(m.view(), o);
    EXPECT_EQ(r.refinement_levels, levels);
    // The crease row y = 9, from boundary to boundary (it may bend to a
    // boundary corner at its ends, as skeletonization does).
    for (int x = 2; x < 18; ++x)
      for (int y = 0; y < 20; ++y) EXPECT_EQ(r.lines[std::size_t(y * 20 + x)], y == 9 ? 1 : 0) << levels << ": " << x << ", " << y;
    EXPECT_EQ(r.graph.num_patches, 2) << levels;
  }
  // Below the threshold angle nothing is detected.
  FeatureOptions o = crease_options();
  o.threshold = 60;
  EXPECT_EQ(count(feature_lines_from_curvature(m.view(), o).lines), 0u);
  EXPECT_EQ(feature_lines_from_curvature(plane(10, 10).view()).graph.num_patches, 1);
}

TEST(FeatureLinesFromCurvature, BudgetProgressAndErrors) {
  const Mesh cube = box(1, 1, 1);
  FeatureOptions o = crease_options();
  o.refine_max_vertices = 100;  // 8 -> 26 -> 98 -> 386 vertices
  EXPECT_EQ(feature_lines_from_curvature(cube.view(), o).refinement_levels, 2);
  o.refine_max_vertices = 0;
  EXPECT_EQ(feature_lines_from_curvature(cube.view(), o).refinement_levels, 0);

  std::vector<double> seen;
  o = crease_options();
  o.progress = [&](double f) { return seen.push_back(f), true; };
  feature_lines_from_curvature(cube.view(), o);
  ASSERT_FALSE(seen.empty());
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  o.progress = [](double f) { return f < 0.5; };
  EXPECT_THROW(feature_lines_from_curvature(cube.view(), o), Cancelled);

  o = crease_options();
  o.refine_levels = -1;
  EXPECT_THROW(feature_lines_from_curvature(cube.view(), o), InvalidInput);
  o = crease_options();
  o.threshold = 0;
  EXPECT_THROW(feature_lines_from_curvature(cube.view(), o), InvalidInput);
  o.threshold = 200;
  EXPECT_THROW(feature_lines_from_curvature(cube.view(), o), InvalidInput);
  o = crease_options();
  o.neighbourhood = Neighbourhood::Geodesic;
  o.neighbourhood_radius = 0;
  EXPECT_THROW(feature_lines_from_curvature(cube.view(), o), InvalidInput);
  // A non-manifold vertex is reported by its input index.
  Mesh bowtie;
  bowtie.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0};
  bowtie.triangles = {0, 1, 2, 0, 3, 4};
  try {
    feature_lines_from_curvature(bowtie.view());
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 0"), std::string::npos) << e.what();
  }
  EXPECT_THROW(feature_lines_from_curvature(Mesh{}.view()), InvalidInput);
}

TEST(FeatureLines, AngleThresholdAndGeometricClosing) {
  const Mesh m = plane(40, 21);
  std::vector<double> v(m.view().num_vertices());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::abs(double(i / 40) - 10) <= 2 ? 0.3 : 0.1;
  FeatureOptions o;
  o.threshold_mode = ThresholdMode::Angle;
  o.threshold = 30;  // marks values >= sin(15°) = 0.2588
  FeatureResult r = feature_lines(m.view(), v, o);
  EXPECT_EQ(count(r.region), 5u * 40u);
  o.threshold = 40;  // >= 0.342
  EXPECT_EQ(count(feature_lines(m.view(), v, o).region), 0u);
  o.threshold = 181;
  EXPECT_THROW(feature_lines(m.view(), v, o), InvalidInput);
  // A gap of three rows in a band: ring closing (1 iteration) fills gaps
  // of up to two rows only; a Euclidean closing with radius 2 edge lengths
  // fills it.
  for (std::size_t i = 0; i < v.size(); ++i) {
    const int y = int(i / 40);
    v[i] = (y >= 5 && y <= 8) || (y >= 12 && y <= 15) ? 0.3 : 0.1;
  }
  o.threshold = 30;
  EXPECT_EQ(count(feature_lines(m.view(), v, o).region), 8u * 40u);
  o.neighbourhood = Neighbourhood::Euclidean;
  o.neighbourhood_radius = 2.0;  // mean edge length here is (4 + 2√2)/6 ≈ 1.14: radius ≈ 2.3
  r = feature_lines(m.view(), v, o);
  for (int y = 5; y <= 15; ++y) EXPECT_EQ(r.region[std::size_t(y * 40 + 20)], 1) << y;
}

// Defined results on awkward input: several components (one a lone
// triangle), an unreferenced vertex, an open boundary.
TEST(FeatureLinesFromCurvature, TinyComponentsAndUnreferencedVertices) {
  Mesh m = box(1, 1, 1);
  const auto base = int32_t(m.positions.size() / 3);
  m.positions.insert(m.positions.end(), {5, 5, 5, 6, 5, 5, 5, 6, 5});  // a lone triangle
  m.triangles.insert(m.triangles.end(), {base, base + 1, base + 2});
  m.positions.insert(m.positions.end(), {9, 9, 9});  // no triangle
  const FeatureResult r = feature_lines_from_curvature(m.view());
  ASSERT_EQ(r.lines.size(), 12u);
  EXPECT_EQ(r.graph.nodes.size(), 8u);
  EXPECT_EQ(r.graph.arcs.size(), 12u);
  EXPECT_EQ(r.graph.num_patches, 7);  // six box sides and the triangle
  for (std::size_t v = 8; v < 12; ++v) EXPECT_EQ(r.lines[v], 0) << v;
  EXPECT_TRUE(std::isnan(r.strength[11]));  // no curvature without a triangle
  EXPECT_EQ(r.graph.vertex_class[11], int32_t(FeatureClass::None));
  // An open box (one side missing): the rim is a mesh boundary, not a crease,
  // unless the boundary is complex.
  Mesh open = box(1, 1, 1);
  open.triangles.resize(open.triangles.size() - 6);
  const FeatureResult o = feature_lines_from_curvature(open.view());
  EXPECT_EQ(o.graph.num_patches, 5);
  // Creases: the square at x = 0 (four arcs between four nodes) and four
  // branches from it to the rim.
  EXPECT_EQ(o.graph.nodes.size(), 4u);
  EXPECT_EQ(o.graph.arcs.size(), 4u);
  EXPECT_EQ(o.graph.branches.size(), 4u);
}
