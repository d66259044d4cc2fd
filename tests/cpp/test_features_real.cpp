// Invariants of the feature-line operators on real meshes (issue 4, "Must
// show"): topology preservation of skeletonization and pre-pruning, no thick
// spots after pre-pruning, prune^m keeps lines longer than m, idempotence,
// and the layer-based skeletonize equals iterating Algorithm 3.1's step.
//
// Regions are the thesis' wide regions: max |κ| above its 85th percentile,
// closed once, on meshes with and without boundary and of genus 0 to 11.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "surfvol/curvature.h"
#include "surfvol/features.h"

using namespace surfvol;

namespace {

struct Case {
  std::string name;
  Mesh mesh;
  VertexRings rings;
  FeatureSet region;
};

const Case& load(const std::string& name) {
  static std::vector<std::unique_ptr<Case>> cache;
  for (const auto& c : cache)
    if (c->name == name) return *c;
  auto c = std::make_unique<Case>();
  c->name = name;
  c->mesh = read_mesh(std::string(SURFVOL_SHARED_DATA) + "/meshes/" + name + ".off");
  c->rings = vertex_rings(c->mesh.view());
  const CurvatureResult k = vertex_curvature(c->mesh.view(), {});
  std::vector<double> v(k.k1.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::max(std::abs(k.k1[i]), std::abs(k.k2[i]));
  FeatureOptions o;  // percentile 85, closing 1
  c->region = feature_lines(c->mesh.view(), v, o).region;
  cache.push_back(std::move(c));
  return *cache.back();
}

const char* kMeshes[] = {"fandisk", "turbine", "mech-holes-shark", "lion-head", "blade", "elk"};

// Connected components (1-ring adjacency) of the vertices with f == value.
// For the unmarked vertices a virtual vertex beyond the mesh boundary joins
// all boundary vertices, as the complexity c_i assumes.
int components(const VertexRings& rings, const FeatureSet& f, uint8_t value) {
  const std::size_t n = f.size(), outside = n;
  std::vector<std::size_t> boundary;
  for (std::size_t v = 0; v < n; ++v)
    if (rings.boundary[v]) boundary.push_back(v);
  const bool has_outside = value == 0 && !boundary.empty();
  auto member = [&](std::size_t v) { return v == outside ? has_outside : f[v] == value; };
  std::vector<uint8_t> seen(n + 1, 0);
  std::vector<std::size_t> stack;
  int count = 0;
  for (std::size_t s = 0; s <= n; ++s) {
    if (!member(s) || seen[s]) continue;
    ++count;
    stack.assign(1, s);
    seen[s] = 1;
    auto visit = [&](std::size_t w) {
      if (member(w) && !seen[w]) {
        seen[w] = 1;
        stack.push_back(w);
      }
    };
    while (!stack.empty()) {
      const std::size_t v = stack.back();
      stack.pop_back();
      if (v == outside) {
        for (std::size_t b : boundary) visit(b);
        continue;
      }
      for (int32_t w : rings.ring(v)) visit(std::size_t(w));
      if (rings.boundary[v]) visit(outside);
    }
  }
  return count;
}

std::size_t count(const FeatureSet& f) { return std::size_t(std::count(f.begin(), f.end(), 1)); }

}  // namespace

TEST(FeaturesOnRealMeshes, RegionsAreWideAndNotTrivial) {
  for (const char* name : kMeshes) {
    const Case& c = load(name);
    const std::size_t n = c.region.size();
    EXPECT_GT(count(c.region), n / 10) << name;
    EXPECT_LT(count(c.region), n / 2) << name;
  }
}

TEST(FeaturesOnRealMeshes, SkeletonizeEqualsIteratedSteps) {
  for (const char* name : kMeshes)
    for (bool bc : {false, true}) {
      const Case& c = load(name);
      FeatureSet iterated = c.region;
      int steps = 0;
      for (;;) {
        FeatureSet next = skeletonize_step(c.rings, iterated, bc);
        if (next == iterated) break;
        iterated.swap(next);
        ++steps;
      }
      int fast_steps = -1;
      EXPECT_EQ(skeletonize(c.rings, c.region, bc, &fast_steps), iterated) << name << " boundary_complex " << bc;
      EXPECT_EQ(fast_steps, steps) << name;
      EXPECT_GT(steps, 0) << name;
    }
}

TEST(FeaturesOnRealMeshes, SkeletonizeAndPrepruneKeepComponentsAndHoles) {
  int several_parts = 0, several_holes = 0;
  for (const char* name : kMeshes) {
    const Case& c = load(name);
    const int parts = components(c.rings, c.region, 1), holes = components(c.rings, c.region, 0);
    several_parts += parts > 1;
    several_holes += holes > 1;
    const FeatureSet s = skeletonize(c.rings, c.region, false);
    EXPECT_LT(count(s), count(c.region)) << name;
    EXPECT_EQ(components(c.rings, s, 1), parts) << name;
    EXPECT_EQ(components(c.rings, s, 0), holes) << name;
    const FeatureSet p = preprune(c.rings, s, false);
    EXPECT_EQ(components(c.rings, p, 1), parts) << name;
    EXPECT_EQ(components(c.rings, p, 0), holes) << name;
    // With the boundary complex, fewer vertices can go; the topology still stays.
    const FeatureSet sb = skeletonize(c.rings, c.region, true);
    EXPECT_EQ(components(c.rings, sb, 1), parts) << name;
    EXPECT_EQ(components(c.rings, sb, 0), holes) << name;
  }
  EXPECT_GE(several_parts, 4);  // the invariant is not tested on trivial regions
  EXPECT_GE(several_holes, 3);
}

TEST(FeaturesOnRealMeshes, AfterPrepruneFullTrianglesHaveOnlyComplexCorners) {
  for (const char* name : kMeshes) {
    const Case& c = load(name);
    const FeatureSet s = skeletonize(c.rings, c.region, false);
    const FeatureSet p = preprune(c.rings, s, false);
    const auto& T = c.mesh.triangles;
    int full_before = 0, full_after = 0, simple_corner = 0;
    for (std::size_t t = 0; t < T.size() / 3; ++t) {
      const auto a = std::size_t(T[3 * t]), b = std::size_t(T[3 * t + 1]), d = std::size_t(T[3 * t + 2]);
      full_before += s[a] && s[b] && s[d];
      if (!(p[a] && p[b] && p[d])) continue;
      ++full_after;
      for (std::size_t v : {a, b, d}) simple_corner += !is_complex(c.rings, p, v, false);
    }
    EXPECT_GT(full_before, 0) << name;  // pre-pruning had work to do
    EXPECT_EQ(simple_corner, 0) << name << ": " << full_after << " full triangles after pre-pruning";
    // The graph makes the corners of the remaining full triangles node vertices.
    const FeatureGraph g = feature_graph(c.mesh.view(), c.rings, p);
    for (std::size_t t = 0; t < T.size() / 3; ++t) {
      const auto a = std::size_t(T[3 * t]), b = std::size_t(T[3 * t + 1]), d = std::size_t(T[3 * t + 2]);
      if (p[a] && p[b] && p[d]) {
        EXPECT_GE(g.vertex_node[a], 0) << name;
        EXPECT_EQ(g.vertex_node[a], g.vertex_node[b]) << name;
        EXPECT_EQ(g.vertex_node[a], g.vertex_node[d]) << name;
      }
    }
  }
}

// prune^m on the pre-pruned lines: an open line (branch or isolated line)
// longer than m keeps every vertex; afterwards no open line of at most m
// vertices is left. A branch of at most m vertices in the input can survive
// as part of a longer line: once the other short branches at its node are
// gone the node is a line vertex, and the back-tracking (which follows the
// history, as the thesis specifies) restores the whole line through it. Arcs
// between nodes that dissolve that way can go, too.
TEST(FeaturesOnRealMeshes, PruneKeepsLinesLongerThanMAndLeavesNoShortOpenLine) {
  int fewer_branches = 0;
  for (const char* name : kMeshes)
    for (int m : {2, 4, 8}) {
      const Case& c = load(name);
      const FeatureSet p = preprune(c.rings, skeletonize(c.rings, c.region, false), false);
      const FeatureGraph g = feature_graph(c.mesh.view(), c.rings, p);
      const FeatureSet q = prune(c.rings, p, m, false);
      for (std::size_t v = 0; v < q.size(); ++v) ASSERT_LE(q[v], p[v]) << name;  // prune only removes
      int long_lines = 0;
      for (const auto& line : g.isolated_lines) {
        if (line.size() <= std::size_t(m)) continue;
        ++long_lines;
        for (int32_t v : line) EXPECT_EQ(q[std::size_t(v)], 1) << name << " m " << m << ": isolated line shortened";
      }
      for (const auto& b : g.branches) {
        // b[0] is the node vertex; the branch proper has b.size() - 1 vertices.
        if (b.size() - 1 <= std::size_t(m)) continue;
        ++long_lines;
        for (int32_t v : b) EXPECT_EQ(q[std::size_t(v)], 1) << name << " m " << m << ": branch of " << b.size() - 1 << " shortened";
      }
      EXPECT_GT(long_lines, 0) << name << " m " << m;
      const FeatureGraph h = feature_graph(c.mesh.view(), c.rings, q);
      for (const auto& b : h.branches) EXPECT_GT(b.size() - 1, std::size_t(m)) << name << " m " << m;
      for (const auto& line : h.isolated_lines) EXPECT_GT(line.size(), std::size_t(m)) << name << " m " << m;
      EXPECT_LE(h.branches.size(), g.branches.size()) << name << " m " << m;
      fewer_branches += h.branches.size() < g.branches.size();
    }
  EXPECT_GE(fewer_branches, 12);  // of 18 cases: pruning had short branches to remove
}

TEST(FeaturesOnRealMeshes, IdempotentOperators) {
  for (const char* name : kMeshes) {
    const Case& c = load(name);
    const FeatureSet& f = c.region;
    for (int k : {1, 2}) {
      const FeatureSet cl = closing(c.rings, f, k), op = opening(c.rings, f, k);
      EXPECT_EQ(closing(c.rings, cl, k), cl) << name;
      EXPECT_EQ(opening(c.rings, op, k), op) << name;
    }
    for (auto kind : {Neighbourhood::Euclidean, Neighbourhood::Geodesic}) {
      const double r = 0.02;  // the meshes fit a box of about 1 to 2 (blade, elk: larger; fewer vertices per ball)
      const FeatureSet cl = closing(c.rings, c.mesh.positions, f, kind, r);
      const FeatureSet op = opening(c.rings, c.mesh.positions, f, kind, r);
      EXPECT_EQ(closing(c.rings, c.mesh.positions, cl, kind, r), cl) << name;
      EXPECT_EQ(opening(c.rings, c.mesh.positions, op, kind, r), op) << name;
      for (std::size_t i = 0; i < f.size(); ++i) {
        ASSERT_GE(cl[i], f[i]) << name;
        ASSERT_LE(op[i], f[i]) << name;
      }
    }
    const FeatureSet s = skeletonize(c.rings, f, false);
    EXPECT_EQ(skeletonize(c.rings, s, false), s) << name;
    EXPECT_EQ(skeletonize_step(c.rings, s, false), s) << name;  // a fixpoint of the step
    const FeatureSet p = preprune(c.rings, s, false);
    EXPECT_EQ(preprune(c.rings, p, false), p) << name;
    const FeatureSet q = prune(c.rings, p, 4, false);
    EXPECT_EQ(prune(c.rings, q, 4, false), q) << name;
  }
}

TEST(FeaturesOnRealMeshes, PatchesAreSeparatedByFeatureEdgesOnly) {
  for (const char* name : kMeshes) {
    const Case& c = load(name);
    const FeatureResult r = feature_lines_from_region(c.mesh.view(), c.region);
    const FeatureGraph& g = r.graph;
    ASSERT_EQ(g.face_patch.size(), c.mesh.triangles.size() / 3);
    // Two triangles across a non-feature edge are in the same patch (or one is inside a node).
    std::set<std::pair<int32_t, int32_t>> feature;
    for (std::size_t e = 0; e < g.edges.size(); e += 2) feature.insert({g.edges[e], g.edges[e + 1]});
    std::map<std::pair<int32_t, int32_t>, std::vector<std::size_t>> faces;
    const auto& T = c.mesh.triangles;
    for (std::size_t t = 0; t < T.size() / 3; ++t)
      for (int k = 0; k < 3; ++k) {
        int32_t a = T[3 * t + std::size_t(k)], b = T[3 * t + std::size_t(k + 1) % 3];
        faces[{std::min(a, b), std::max(a, b)}].push_back(t);
      }
    int separating = 0;
    for (const auto& [e, fs] : faces) {
      if (fs.size() != 2) continue;
      const int32_t p0 = g.face_patch[fs[0]], p1 = g.face_patch[fs[1]];
      if (p0 < 0 || p1 < 0) continue;
      if (!feature.count(e)) EXPECT_EQ(p0, p1) << name << " edge " << e.first << "-" << e.second;
      separating += p0 != p1;
    }
    if (std::string(name) != "elk") EXPECT_GT(separating, 0) << name;  // elk's region has no closed line
    // Every patch id is used, and ids follow the first triangle of each patch.
    int32_t next = 0;
    for (int32_t p : g.face_patch)
      if (p >= 0) {
        EXPECT_LE(p, next) << name;
        if (p == next) ++next;
      }
    EXPECT_EQ(next, g.num_patches) << name;
  }
}
