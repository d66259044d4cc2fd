// Accuracy on the CAD meshes of issue 4: feature lines from the normal-based
// curvature (feature_lines_from_curvature with crease_options(), one
// parameter set for all six meshes, no dihedral angle in the detection)
// against the creases of dihedral angle above 30°, within one ring.
//
// The measured values are in docs/features.md (bench/bench_features.cpp
// prints them); the bounds below are the measured values minus a margin.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "surfvol/curvature.h"
#include "surfvol/features.h"
#include "test_features_eval.h"

using namespace surfvol;

namespace {

struct Expected {
  const char* name;
  double min_precision, min_recall;            // vertices, within one ring (the measure)
  double min_edge_precision, min_edge_recall;  // feature edges = reference edges, exactly
};

// Measured (docs/features.md): within one ring 1.000 / 1.000 on every mesh;
// edges exactly 1.000 / 1.000 except turbine 0.945 / 1.000 (86 detected
// edges are creases of 25-30°) and mech-holes-shark 0.939 / 0.886 (33
// detected, 35 reference edges: one edge is 3 %). The margins are a few
// vertices or edges (mech-holes-shark has 41 reference vertices: one is 2.4 %).
constexpr Expected kCad[] = {
    {"fandisk", 0.97, 0.97, 0.97, 0.97},          {"blade", 0.97, 0.97, 0.97, 0.97},
    {"turbine", 0.97, 0.97, 0.92, 0.97},          {"anchor", 0.97, 0.97, 0.97, 0.97},
    {"rotor", 0.97, 0.97, 0.97, 0.97},            {"mech-holes-shark", 0.95, 0.95, 0.87, 0.82},
};

}  // namespace

TEST(FeatureAccuracyCad, OneParameterSetReachesPrecisionAndRecallWithinOneRing) {
  for (const Expected& e : kCad) {
    const Mesh mesh = read_mesh(std::string(SURFVOL_SHARED_DATA) + "/meshes/" + e.name + ".off");
    const VertexRings rings = vertex_rings(mesh.view());
    const auto reference = test::dihedral_reference(mesh.view(), 30.0);
    const FeatureResult r = feature_lines_from_curvature(mesh.view(), crease_options());
    const auto pr = test::within_one_ring(rings, r.lines, reference);
    std::printf("  %-17s precision %.3f recall %.3f (%zu detected, %zu reference vertices)\n", e.name, pr.precision,
                pr.recall, pr.detected, pr.reference);
    EXPECT_GE(pr.precision, e.min_precision) << e.name << ": " << pr.detected << " detected";
    EXPECT_GE(pr.recall, e.min_recall) << e.name << ": " << pr.reference << " reference vertices";
    const auto pe = test::edges_exact(r.graph.edges, test::dihedral_reference_edges(mesh.view(), 30.0));
    std::printf("  %-17s edges: precision %.3f recall %.3f (%zu detected, %zu reference edges)\n", e.name, pe.precision,
                pe.recall, pe.detected, pe.reference);
    EXPECT_GE(pe.precision, e.min_edge_precision) << e.name;
    EXPECT_GE(pe.recall, e.min_edge_recall) << e.name;
    EXPECT_EQ(r.refinement_levels, 3) << e.name;
    EXPECT_GT(pr.reference, 40u) << e.name;
  }
}

// The lines on the input mesh are made of its edges, and the patches are
// separated by them: what the add-on writes as feature_edge / feature_patch.
TEST(FeatureAccuracyCad, MappedLinesAreInputEdgePaths) {
  for (const char* name : {"fandisk", "anchor"}) {
    const Mesh mesh = read_mesh(std::string(SURFVOL_SHARED_DATA) + "/meshes/" + name + ".off");
    const VertexRings rings = vertex_rings(mesh.view());
    const FeatureResult r = feature_lines_from_curvature(mesh.view());
    auto adjacent = [&](int32_t a, int32_t b) {
      for (int32_t w : rings.ring(std::size_t(a)))
        if (w == b) return true;
      return false;
    };
    const FeatureGraph& g = r.graph;
    for (const auto* paths : {&g.arcs, &g.branches, &g.isolated_lines, &g.loops})
      for (const auto& p : *paths) {
        ASSERT_GE(p.size(), 2u) << name;
        for (std::size_t k = 0; k + 1 < p.size(); ++k) EXPECT_TRUE(adjacent(p[k], p[k + 1])) << name;
      }
    ASSERT_FALSE(g.edges.empty()) << name;
    for (std::size_t e = 0; e < g.edges.size(); e += 2) {
      EXPECT_LT(g.edges[e], g.edges[e + 1]) << name;
      EXPECT_TRUE(adjacent(g.edges[e], g.edges[e + 1])) << name;
      EXPECT_TRUE(r.lines[std::size_t(g.edges[e])] && r.lines[std::size_t(g.edges[e + 1])]) << name;
    }
    ASSERT_EQ(g.face_patch.size(), mesh.triangles.size() / 3);
    ASSERT_EQ(g.vertex_class.size(), mesh.positions.size() / 3);
    EXPECT_GT(g.num_patches, 5) << name;  // fandisk: its faces; anchor: plate faces, walls, holes
    for (std::size_t i = 0; i < r.lines.size(); ++i)
      EXPECT_EQ(r.lines[i] != 0, g.vertex_class[i] != int32_t(FeatureClass::None)) << name << " vertex " << i;
    // The refined results are kept and map onto these.
    EXPECT_EQ(r.refined.mesh.input_vertex.size(), r.refined.lines.size());
    for (std::size_t v = 0; v < r.refined.lines.size(); ++v)
      if (r.refined.lines[v]) EXPECT_TRUE(r.lines[std::size_t(r.refined.mesh.input_vertex[v])]) << name;
    EXPECT_EQ(r.strength.size(), r.lines.size());
  }
}

// The measure is not trivially satisfied: marking everything or nothing fails it.
TEST(FeatureAccuracyCad, TheMeasureSeparatesGoodFromBadDetections) {
  const Mesh mesh = read_mesh(std::string(SURFVOL_SHARED_DATA) + "/meshes/fandisk.off");
  const VertexRings rings = vertex_rings(mesh.view());
  const auto reference = test::dihedral_reference(mesh.view(), 30.0);
  const std::vector<uint8_t> all(reference.size(), 1), none(reference.size(), 0);
  EXPECT_LT(test::within_one_ring(rings, all, reference).precision, 0.4);
  EXPECT_EQ(test::within_one_ring(rings, none, reference).recall, 0.0);
  // Plain max |κ| above its 85th percentile on the unrefined mesh (the
  // thesis' recipe taken literally) misses the target on the coarse meshes.
  for (const char* name : {"turbine", "anchor", "rotor"}) {
    const Mesh m = read_mesh(std::string(SURFVOL_SHARED_DATA) + "/meshes/" + name + ".off");
    const VertexRings r = vertex_rings(m.view());
    const CurvatureResult c = vertex_curvature(m.view(), {});
    std::vector<double> maxk(c.k1.size());
    for (std::size_t i = 0; i < maxk.size(); ++i) maxk[i] = std::max(std::abs(c.k1[i]), std::abs(c.k2[i]));
    const auto pr = test::within_one_ring(r, feature_lines(m.view(), maxk).lines, test::dihedral_reference(m.view(), 30.0));
    EXPECT_LT(std::min(pr.precision, pr.recall), 0.9) << name;
  }
}
