#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "surfvol/errors.h"
#include "surfvol/features.h"

using namespace surfvol;

namespace {

// A w x h vertex grid in the plane, two triangles per cell (valence 6 inside).
struct Grid {
  int w, h;
  Mesh mesh;
  Grid(int w_, int h_) : w(w_), h(h_) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) mesh.positions.insert(mesh.positions.end(), {double(x), double(y), 0.0});
    for (int y = 0; y + 1 < h; ++y)
      for (int x = 0; x + 1 < w; ++x) {
        const int a = id(x, y), b = id(x + 1, y), c = id(x, y + 1), d = id(x + 1, y + 1);
        mesh.triangles.insert(mesh.triangles.end(), {a, b, d, a, d, c});
      }
  }
  int id(int x, int y) const { return y * w + x; }
  FeatureSet none() const { return FeatureSet(std::size_t(w * h), 0); }
};

std::size_t count(const FeatureSet& f) { return std::size_t(std::count(f.begin(), f.end(), 1)); }

// Connected components of the vertices with f == value (1-ring adjacency).
int components(const VertexRings& rings, const FeatureSet& f, uint8_t value) {
  std::vector<uint8_t> seen(f.size(), 0);
  int n = 0;
  for (std::size_t s = 0; s < f.size(); ++s) {
    if (f[s] != value || seen[s]) continue;
    ++n;
    std::vector<std::size_t> stack{s};
    seen[s] = 1;
    while (!stack.empty()) {
      const std::size_t v = stack.back();
      stack.pop_back();
      for (int32_t w : rings.ring(v))
        if (f[std::size_t(w)] == value && !seen[std::size_t(w)]) {
          seen[std::size_t(w)] = 1;
          stack.push_back(std::size_t(w));
        }
    }
  }
  return n;
}

// Triangles with three feature vertices one of which is not complex: a
// kink or a thick spot that pre-pruning must have removed. (Triangles whose
// corners are all complex are where lines meet.)
int full_triangles_with_simple_corner(const Mesh& mesh, const VertexRings& r, const FeatureSet& f) {
  int n = 0;
  for (std::size_t t = 0; t < mesh.triangles.size() / 3; ++t) {
    bool all = true, simple = false;
    for (int k = 0; k < 3; ++k) {
      const auto v = std::size_t(mesh.triangles[3 * t + k]);
      all &= f[v] == 1;
      simple |= f[v] && !is_complex(r, f, v, false);
    }
    n += all && simple;
  }
  return n;
}

int full_triangles_outside_nodes(const Mesh& mesh, const FeatureSet& f, const FeatureGraph& g) {
  int n = 0;
  for (std::size_t t = 0; t < mesh.triangles.size() / 3; ++t) {
    bool all = true, in_node = true;
    for (int k = 0; k < 3; ++k) {
      const auto v = std::size_t(mesh.triangles[3 * t + k]);
      all &= f[v] == 1;
      in_node &= g.vertex_node[v] >= 0;
    }
    n += all && !in_node;
  }
  return n;
}

}  // namespace

TEST(VertexRings, OrderedFansAndBoundary) {
  Grid g(5, 4);
  const VertexRings r = vertex_rings(g.mesh.view());
  const auto inner = r.ring(std::size_t(g.id(2, 1)));
  EXPECT_EQ(inner.size(), 6u);
  EXPECT_FALSE(r.boundary[std::size_t(g.id(2, 1))]);
  EXPECT_TRUE(r.boundary[std::size_t(g.id(0, 0))]);
  // Consecutive ring neighbours are adjacent to each other (they share a triangle).
  auto adjacent = [&](int32_t a, int32_t b) {
    for (int32_t x : r.ring(std::size_t(a)))
      if (x == b) return true;
    return false;
  };
  for (std::size_t k = 0; k < inner.size(); ++k) EXPECT_TRUE(adjacent(inner[k], inner[(k + 1) % inner.size()]));
  const auto corner = r.ring(std::size_t(g.id(4, 0)));
  EXPECT_EQ(corner.size(), 2u);  // one triangle at this corner of the grid
}

TEST(VertexRings, NonManifoldIsAnErrorNamingTheVertex) {
  Mesh bowtie;  // two triangles touching at vertex 0 only
  bowtie.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0};
  bowtie.triangles = {0, 1, 2, 0, 3, 4};
  try {
    vertex_rings(bowtie.view());
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("more than one fan"), std::string::npos) << e.what();
  }
  Mesh fin;  // edge (0, 1) with three triangles
  fin.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1};
  fin.triangles = {0, 1, 2, 1, 0, 3, 0, 1, 4};
  EXPECT_THROW(vertex_rings(fin.view()), InvalidInput);
}

TEST(Morphology, DilateErodeOnAPoint) {
  Grid g(7, 7);
  const VertexRings r = vertex_rings(g.mesh.view());
  FeatureSet f = g.none();
  f[std::size_t(g.id(3, 3))] = 1;
  const FeatureSet d = dilate(r, f);
  EXPECT_EQ(count(d), 7u);  // the vertex and its six neighbours
  EXPECT_EQ(erode(r, d), f);
  EXPECT_EQ(closing(r, f), f);
  EXPECT_EQ(count(opening(r, f)), 0u);  // a speck disappears
  EXPECT_EQ(count(dilate(r, f, 2)), 19u);
}

TEST(Morphology, ClosingFillsHolesAndOpeningAndClosingAreIdempotent) {
  Grid g(20, 20);
  const VertexRings r = vertex_rings(g.mesh.view());
  std::mt19937 rng(1);
  FeatureSet f = g.none();
  for (auto& x : f) x = rng() % 3 == 0;
  const FeatureSet c = closing(r, f), o = opening(r, f);
  EXPECT_EQ(closing(r, c), c);
  EXPECT_EQ(opening(r, o), o);
  for (std::size_t i = 0; i < f.size(); ++i) {
    EXPECT_LE(o[i], f[i]);  // opening is anti-extensive
    EXPECT_GE(c[i], f[i]);  // closing is extensive
  }
  // A band with a one-vertex hole: closing fills it.
  FeatureSet band = g.none();
  for (int y = 8; y <= 12; ++y)
    for (int x = 0; x < 20; ++x) band[std::size_t(g.id(x, y))] = 1;
  band[std::size_t(g.id(10, 10))] = 0;
  EXPECT_EQ(closing(r, band)[std::size_t(g.id(10, 10))], 1);
}

TEST(Morphology, Complexity) {
  Grid g(7, 7);
  const VertexRings r = vertex_rings(g.mesh.view());
  FeatureSet f = g.none();
  for (int x = 0; x < 7; ++x) f[std::size_t(g.id(x, 3))] = 1;  // a horizontal line
  EXPECT_EQ(complexity(r, f, std::size_t(g.id(3, 3))), 4);
  EXPECT_TRUE(is_complex(r, f, std::size_t(g.id(3, 3)), false));
  // Where the line meets the boundary, the outside counts as unmarked.
  EXPECT_EQ(complexity(r, f, std::size_t(g.id(0, 3))), 2);
  EXPECT_FALSE(is_complex(r, f, std::size_t(g.id(0, 3)), false));
  EXPECT_TRUE(is_complex(r, f, std::size_t(g.id(0, 3)), true));
  // On this triangulation the ring of (3, 3) runs +x, +x+y, +y, -x, -x-y, -y;
  // arms along +x, +y and -x-y alternate with unmarked vertices: c = 6.
  FeatureSet y_junction = g.none();
  for (int32_t v : {g.id(3, 3), g.id(4, 3), g.id(3, 4), g.id(2, 2)}) y_junction[std::size_t(v)] = 1;
  EXPECT_EQ(complexity(r, y_junction, std::size_t(g.id(3, 3))), 6);
  // A T whose arm meets the line next to a line vertex in the ring is an arc vertex (c = 4).
  f[std::size_t(g.id(3, 4))] = f[std::size_t(g.id(3, 5))] = 1;
  EXPECT_EQ(complexity(r, f, std::size_t(g.id(3, 3))), 4);
  EXPECT_FALSE(is_center(r, f, std::size_t(g.id(3, 3))));
  EXPECT_TRUE(is_center(r, dilate(r, f), std::size_t(g.id(3, 3))));
}

TEST(Skeleton, BandThinsToOneLineInTheMiddle) {
  Grid g(30, 15);
  const VertexRings r = vertex_rings(g.mesh.view());
  FeatureSet band = g.none();
  for (int y = 5; y <= 9; ++y)
    for (int x = 0; x < 30; ++x) band[std::size_t(g.id(x, y))] = 1;
  int steps = 0;
  const FeatureSet s = skeletonize(r, band, /*boundary_complex=*/false, &steps);
  EXPECT_EQ(steps, 2);  // two layers peeled from each side
  EXPECT_EQ(skeletonize(r, s, false), s);  // fixpoint
  const FeatureSet p = preprune(r, s, false);
  // One line along y = 7; at the two ends, where the band meets the mesh
  // boundary, the line bends to a corner vertex that no center touches (the
  // thesis' "vertices at the end of feature-line-branches").
  EXPECT_EQ(components(r, p, 1), 1);
  EXPECT_LE(count(p), 34u);
  for (int x = 2; x < 28; ++x)
    for (int y = 0; y < 15; ++y) EXPECT_EQ(p[std::size_t(g.id(x, y))], y == 7 ? 1 : 0) << x << ", " << y;
  // With the boundary complex, the band's ends on the mesh boundary stay.
  const FeatureSet kept = skeletonize(r, band, true);
  for (int y = 5; y <= 9; ++y) EXPECT_EQ(kept[std::size_t(g.id(0, y))], 1);
}

TEST(Skeleton, AnnulusBecomesOneLoopAndKeepsItsHole) {
  Grid g(31, 31);
  const VertexRings r = vertex_rings(g.mesh.view());
  FeatureSet ring = g.none();
  for (int y = 0; y < 31; ++y)
    for (int x = 0; x < 31; ++x) {
      const double d = std::hypot(x - 15.0, y - 15.0);
      ring[std::size_t(g.id(x, y))] = d >= 7 && d <= 11;
    }
  const FeatureResult res = feature_lines_from_region(g.mesh.view(), ring);
  EXPECT_EQ(components(r, res.lines, 1), 1);
  EXPECT_EQ(components(r, res.lines, 0), 2);  // inside and outside stay apart
  EXPECT_EQ(res.graph.loops.size(), 1u);
  EXPECT_EQ(res.graph.nodes.size(), 0u);
  EXPECT_EQ(res.graph.num_patches, 2);
  EXPECT_GT(res.graph.loops[0].size(), 40u);
}

TEST(Skeleton, PreservesTopologyOfRandomRegions) {
  Grid g(40, 40);
  const VertexRings r = vertex_rings(g.mesh.view());
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    // Random blobs with holes, kept away from the mesh boundary (which the
    // operators treat as unmarked surface beyond it).
    FeatureSet f = g.none();
    for (auto& x : f) x = rng() % 5 < 2;
    f = opening(r, closing(r, f, 1), 1);
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 40; ++x)
        if (x < 3 || y < 3 || x > 36 || y > 36) f[std::size_t(g.id(x, y))] = 0;
    ASSERT_GT(count(f), 200u);
    ASSERT_GT(components(r, f, 0), 1);  // there are holes
    const FeatureSet s = skeletonize(r, f, false);
    EXPECT_EQ(components(r, s, 1), components(r, f, 1)) << "trial " << trial;
    EXPECT_EQ(components(r, s, 0), components(r, f, 0)) << "trial " << trial;
    const FeatureSet p = preprune(r, s, false);
    EXPECT_EQ(components(r, p, 1), components(r, f, 1)) << "trial " << trial;
    EXPECT_EQ(components(r, p, 0), components(r, f, 0)) << "trial " << trial;
    EXPECT_EQ(full_triangles_with_simple_corner(g.mesh, r, p), 0) << "trial " << trial;
    EXPECT_GT(full_triangles_with_simple_corner(g.mesh, r, s), 0) << "trial " << trial;  // pre-pruning had work to do
    const FeatureGraph graph = feature_graph(g.mesh.view(), r, p);
    EXPECT_EQ(full_triangles_outside_nodes(g.mesh, p, graph), 0) << "trial " << trial;
  }
}

TEST(Prune, RemovesShortBranchesAndKeepsLongLinesWhole) {
  Grid g(40, 20);
  const VertexRings r = vertex_rings(g.mesh.view());
  FeatureSet f = g.none();
  for (int x = 2; x <= 37; ++x) f[std::size_t(g.id(x, 10))] = 1;  // a long line, open ends
  for (int y = 11; y <= 13; ++y) f[std::size_t(g.id(20, y))] = 1;  // a spur of 3
  for (int y = 1; y <= 8; ++y) f[std::size_t(g.id(10, y))] = 1;   // a long branch of 8, not touching
  const FeatureSet p = prune(r, f, 4, false);
  for (int y = 11; y <= 13; ++y) EXPECT_EQ(p[std::size_t(g.id(20, y))], 0) << y;
  for (int x = 2; x <= 37; ++x) EXPECT_EQ(p[std::size_t(g.id(x, 10))], 1) << x;
  for (int y = 1; y <= 8; ++y) EXPECT_EQ(p[std::size_t(g.id(10, y))], 1) << y;  // isolated line of 8 > m
  EXPECT_EQ(prune(r, p, 4, false), p);  // nothing left to prune
  // An isolated line of at most m vertices disappears.
  FeatureSet shortline = g.none();
  for (int x = 5; x <= 8; ++x) shortline[std::size_t(g.id(x, 15))] = 1;
  EXPECT_EQ(count(prune(r, shortline, 4, false)), 0u);
  EXPECT_EQ(count(prune(r, shortline, 3, false)), 4u);
  EXPECT_EQ(prune(r, f, 0, false), f);
}

TEST(FeatureGraph, YJunctionHasOneNodeAndThreeBranches) {
  // Three rays from (20, 20) along +x, +y and -x-y: 120 degrees apart on the
  // triangulation, so the center has c = 6.
  Grid g(41, 41);
  FeatureSet f = g.none();
  for (int k = 0; k <= 12; ++k) {
    f[std::size_t(g.id(20 + k, 20))] = 1;
    f[std::size_t(g.id(20, 20 + k))] = 1;
    f[std::size_t(g.id(20 - k, 20 - k))] = 1;
  }
  const VertexRings r = vertex_rings(g.mesh.view());
  const FeatureGraph graph = feature_graph(g.mesh.view(), r, f);
  ASSERT_EQ(graph.nodes.size(), 1u);
  EXPECT_EQ(graph.nodes[0], std::vector<int32_t>{g.id(20, 20)});
  EXPECT_EQ(graph.branches.size(), 3u);
  EXPECT_EQ(graph.arcs.size(), 0u);
  EXPECT_EQ(graph.isolated_lines.size(), 0u);
  for (const auto& b : graph.branches) {
    EXPECT_EQ(b.front(), g.id(20, 20));
    EXPECT_EQ(graph.vertex_class[std::size_t(b.back())], int32_t(FeatureClass::BranchEnd));
    EXPECT_EQ(b.size(), 13u);
  }
  EXPECT_EQ(graph.edges.size(), 2u * 36u);
  EXPECT_EQ(graph.num_patches, 1);  // branches do not separate the plane
}

TEST(FeatureGraph, ThetaShapeHasTwoNodesThreeArcsThreePatches) {
  // A triangle (sides along +x, +y and +x+y) split by a bar along +y:
  // T junctions, which on a regular mesh are small clusters after pruning.
  Grid g(45, 45);
  FeatureSet f = g.none();
  for (int k = 0; k <= 30; ++k) {
    f[std::size_t(g.id(5 + k, 5))] = 1;       // bottom, +x
    f[std::size_t(g.id(35, 5 + k))] = 1;      // right, +y
    f[std::size_t(g.id(5 + k, 5 + k))] = 1;   // diagonal, +x+y
  }
  for (int y = 5; y <= 20; ++y) f[std::size_t(g.id(20, y))] = 1;  // bar from the bottom up to the diagonal
  const FeatureResult res = feature_lines_from_region(g.mesh.view(), f);
  EXPECT_EQ(res.graph.num_patches, 3);  // outside and the two halves of the triangle
  EXPECT_EQ(res.graph.branches.size(), 0u);
  EXPECT_EQ(res.graph.loops.size(), 0u);
  EXPECT_GE(res.graph.nodes.size(), 2u);
  EXPECT_EQ(res.graph.arcs.size(), res.graph.nodes.size() + 1);  // Euler: V - E + F = 2 with F = 3 patches
  for (const auto& a : res.graph.arcs) {
    EXPECT_GE(res.graph.vertex_node[std::size_t(a.front())], 0);
    EXPECT_GE(res.graph.vertex_node[std::size_t(a.back())], 0);
  }
}

TEST(FeatureLines, PipelineOnAScalarField) {
  // A ridge along y = 10 in a scalar field: the pipeline finds one line.
  Grid g(50, 21);
  std::vector<double> values(std::size_t(50 * 21));
  for (int y = 0; y < 21; ++y)
    for (int x = 0; x < 50; ++x) values[std::size_t(g.id(x, y))] = std::exp(-0.2 * (y - 10) * (y - 10));
  FeatureOptions o;
  o.threshold_mode = ThresholdMode::Absolute;
  o.threshold = 0.3;  // a band of 5 rows
  const FeatureResult res = feature_lines(g.mesh.view(), values, o);
  EXPECT_EQ(count(res.region), 5u * 50u);
  for (int x = 2; x < 48; ++x)
    for (int y = 0; y < 21; ++y) EXPECT_EQ(res.lines[std::size_t(g.id(x, y))], y == 10 ? 1 : 0) << x << ", " << y;
  EXPECT_EQ(res.graph.num_patches, 2);
  std::vector<double> bad(3, 0.0);
  EXPECT_THROW(feature_lines(g.mesh.view(), bad, o), InvalidInput);
  o.threshold_mode = ThresholdMode::Percentile;
  o.threshold = 101;
  EXPECT_THROW(feature_lines(g.mesh.view(), values, o), InvalidInput);
}

// Back-tracking keeps the restored vertices a line. A Y whose three arms
// (12 vertices each) are all at most m = 12 long: the node survives the
// rounds alone, and back-tracking from it restores two arms (the longest
// line, 25 vertices), not the third.
TEST(Prune, BackTrackingRestoresLinesNotForks) {
  Grid g(41, 41);
  const VertexRings r = vertex_rings(g.mesh.view());
  FeatureSet y = g.none();
  for (int k = 0; k <= 12; ++k) {
    y[std::size_t(g.id(20 + k, 20))] = 1;
    y[std::size_t(g.id(20, 20 + k))] = 1;
    y[std::size_t(g.id(20 - k, 20 - k))] = 1;
  }
  const FeatureSet p12 = prune(r, y, 12, false);
  EXPECT_EQ(count(p12), 25u);
  EXPECT_EQ(p12[std::size_t(g.id(20, 20))], 1);
  const FeatureGraph graph = feature_graph(g.mesh.view(), r, p12);
  EXPECT_EQ(graph.isolated_lines.size(), 1u);
  EXPECT_EQ(graph.nodes.size(), 0u);
  EXPECT_EQ(prune(r, y, 11, false), y);  // every arm longer than m: nothing to prune
  EXPECT_EQ(count(prune(r, y, 24, false)), 25u);  // eaten completely, the longest path (25) restored
  EXPECT_EQ(count(prune(r, y, 25, false)), 0u);
  // A long arm (20) and two spurs of 1 and 2 at a node, m = 4: the spur of
  // 1 goes; the line is eaten through the node into the spur of 2 (which
  // the history records as its end) and restored along it.
  FeatureSet t = g.none();
  for (int x = 0; x <= 20; ++x) t[std::size_t(g.id(x, 20))] = 1;  // the arm and the node (20, 20)
  t[std::size_t(g.id(20, 21))] = 1;                                // spur of 1 along +y
  t[std::size_t(g.id(21, 20))] = t[std::size_t(g.id(22, 20))] = 1; // spur of 2 along +x
  const FeatureSet pt = prune(r, t, 4, false);
  EXPECT_EQ(pt[std::size_t(g.id(20, 21))], 0);
  EXPECT_EQ(pt[std::size_t(g.id(22, 20))], 1);
  for (int x = 0; x <= 22; ++x) EXPECT_EQ(pt[std::size_t(g.id(x, 20))], 1) << x;
  EXPECT_EQ(count(pt), 23u);
}
