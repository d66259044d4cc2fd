// Connectivity coding with zig-zag strips (thesis Chapter 4): the encoder
// (Algorithm 4.1), both decoders (4.2, 4.3), Theorems 4.1 and 4.2, topology.
#include <gtest/gtest.h>

#include "connectivity_support.h"
#include "surfaces.h"
#include "surfvol/connectivity.h"
#include "surfvol/errors.h"

using namespace surfvol;
using test::same_connectivity;

namespace {

constexpr StripTraversal kBothDecoders[] = {StripTraversal::Preorder, StripTraversal::Postorder};

std::vector<uint32_t> lengths_of(const StripTree& t) { return t.lengths; }

// Splits per component expected from the topology: a component of genus g
// with h boundary loops is cut into a disk by 2g + h - 1 non-separating
// strips, a closed one (after removing a triangle: h = 1) by 2g.
std::size_t expected_splits(int64_t euler, std::size_t loops) {
  const std::size_t h = std::max<std::size_t>(loops, 1);
  const int64_t genus = (2 - euler - int64_t(loops)) / 2;
  return std::size_t(2 * genus) + h - 1;
}

}  // namespace

TEST(StripEncoder, SingleTriangleIsOneLeaf) {
  const Mesh m = test::mesh_of({0, 1, 2});
  const StripTreeEncoding e = encode_strip_tree(m.view());
  EXPECT_EQ(lengths_of(e.tree), std::vector<uint32_t>{1});
  EXPECT_EQ(e.tree.children, std::vector<uint8_t>{strip_children::E});
  ASSERT_EQ(e.tree.components.size(), 1u);
  EXPECT_FALSE(e.tree.components[0].closed);
}

TEST(StripEncoder, ValenceThreeVertexByHand) {
  // Triangle (0,1,2) split at vertex 3. Worked by hand with Algorithm 4.1:
  // the gate is half-edge 0 -> 1; the strip conquers 3, turns left into
  // (1,2,3) whose apex 2 is on the boundary: length 2, its left leading edge
  // (1,2) is boundary, the right one (2,3) leads into (2,0,3): R. That strip
  // has length 1 and both leading edges face conquered triangles: E.
  const Mesh m = test::mesh_of({0, 1, 3, 1, 2, 3, 2, 0, 3});
  const StripTreeEncoding e = encode_strip_tree(m.view());
  EXPECT_EQ(lengths_of(e.tree), (std::vector<uint32_t>{2, 1}));
  EXPECT_EQ(e.tree.children, (std::vector<uint8_t>{strip_children::R, strip_children::E}));
  EXPECT_EQ(e.face_order, (std::vector<int32_t>{0, 1, 2}));
}

TEST(StripEncoder, TetrahedronIsClosedWithOneTriangleRemoved) {
  // The same tree as the split triangle: removing triangle 0 leaves exactly it.
  const Mesh m = test::mesh_of({0, 1, 2, 0, 3, 1, 1, 3, 2, 0, 2, 3});
  const StripTreeEncoding e = encode_strip_tree(m.view());
  EXPECT_EQ(lengths_of(e.tree), (std::vector<uint32_t>{2, 1}));
  EXPECT_EQ(e.tree.children, (std::vector<uint8_t>{strip_children::R, strip_children::E}));
  ASSERT_EQ(e.tree.components.size(), 1u);
  EXPECT_TRUE(e.tree.components[0].closed);
  EXPECT_EQ(e.face_order[0], 0);  // the removed triangle leads
  for (StripTraversal order : kBothDecoders)
    EXPECT_TRUE(same_connectivity(m.view(), e, decode_strip_tree(e.tree, order)));
}

TEST(StripCodec, Figure43TreeDecodesAndReencodesToTheThesisOutput) {
  // Figure 4.3 / 4.7: the tree 2S(1L(1E), 1E); the thesis gives the preorder
  // output 2,1,1,0,0,0,1,0,0 and the postorder input 1E,1L,1E,2S.
  StripTree t;
  t.lengths = {2, 1, 1, 1};
  t.children = {strip_children::S, strip_children::L, strip_children::E, strip_children::E};
  t.components = {{4, false}};
  t.num_vertices = 6;
  validate_strip_tree(t);
  for (StripTraversal order : kBothDecoders) {
    const DecodedConnectivity d = decode_strip_tree(t, order);
    EXPECT_EQ(d.num_vertices, 6u);  // Theorem 4.1: 4 nodes, 6 vertices
    EXPECT_EQ(d.triangles.size(), 15u);
    const test::Topology top = test::topology(d.triangles, d.num_vertices);
    EXPECT_TRUE(top.manifold);
    EXPECT_EQ(top.boundary_loops, 1u);
    EXPECT_EQ(top.component_euler[0], 1);  // a disk
    const StripTreeEncoding again = encode_strip_tree(test::mesh_of(d.triangles, int32_t(d.num_vertices)).view());
    EXPECT_EQ(test::preorder_with_zeros(again.tree), (std::vector<uint32_t>{2, 1, 1, 0, 0, 0, 1, 0, 0}));
  }
}

TEST(StripCodec, ClosedComponentsMustEndInTheRemovedTriangle) {
  // Figure 4.3's tree leaves a 5-edge boundary: a disk, not a sphere minus
  // a triangle. Flagged closed, it is rejected; a tree leaving 3 edges is
  // accepted and closed up (the tetrahedron's tree).
  StripTree t;
  t.lengths = {2, 1, 1, 1};
  t.children = {strip_children::S, strip_children::L, strip_children::E, strip_children::E};
  t.components = {{4, true}};
  t.num_vertices = 6;
  EXPECT_THROW(validate_strip_tree(t), ParseError);
  for (StripTraversal order : kBothDecoders) {
    try {
      decode_strip_tree(t, order);
      ADD_FAILURE() << "decoded";
    } catch (const ParseError& e) {
      EXPECT_NE(std::string(e.what()).find("single 3-edge boundary"), std::string::npos) << e.what();
    }
  }
  StripTree tet;
  tet.lengths = {2, 1};
  tet.children = {strip_children::R, strip_children::E};
  tet.components = {{2, true}};
  tet.num_vertices = 4;
  validate_strip_tree(tet);
  const DecodedConnectivity d = decode_strip_tree(tet, StripTraversal::Postorder);
  const test::Topology top = test::topology(d.triangles, d.num_vertices);
  EXPECT_TRUE(top.manifold);
  EXPECT_EQ(top.boundary_loops, 0u);
  EXPECT_EQ(top.component_euler, std::vector<int64_t>{2});
}

TEST(StripCodec, RoundTripOnEverySharedMeshWithBothDecoders) {
  const auto paths = test::shared_mesh_paths();
  ASSERT_EQ(paths.size(), 17u) << "shared meshes missing: " << SURFVOL_SHARED_DATA;
  for (const std::string& path : paths) {
    const Mesh& m = test::mesh_at(path);
    const StripTreeEncoding e = encode_strip_tree(m.view());
    EXPECT_NO_THROW(validate_strip_tree(e.tree)) << path;
    EXPECT_EQ(e.tree.num_triangles(), m.view().num_triangles()) << path;
    for (StripTraversal order : kBothDecoders)
      EXPECT_TRUE(same_connectivity(m.view(), e, decode_strip_tree(e.tree, order))) << path;
  }
}

TEST(StripCodec, Theorem41AndSplitsMatchTheTopologyOfEverySharedMesh) {
  for (const std::string& path : test::shared_mesh_paths()) {
    const Mesh& m = test::mesh_at(path);
    const test::Topology top = test::topology(m.triangles, m.view().num_vertices());
    ASSERT_TRUE(top.manifold) << path;
    const StripTreeEncoding e = encode_strip_tree(m.view());
    ASSERT_EQ(e.tree.components.size(), top.components) << path;
    // Components are encoded in order of their lowest triangle; the
    // topology helper numbers them by lowest vertex. Compare as multisets
    // of (vertices, nodes + 2 - 2 splits) and (expected, actual splits).
    std::vector<std::pair<std::size_t, std::size_t>> expected, actual;
    for (std::size_t c = 0; c < top.components; ++c)
      expected.push_back({top.component_vertices[c], expected_splits(top.component_euler[c], top.component_loops[c])});
    std::size_t first = 0;
    for (const StripTree::Component& c : e.tree.components) {
      std::size_t splits = 0;
      for (const StripTree::Split& s : e.tree.splits) splits += s.node >= first && s.node < first + c.nodes;
      // Theorem 4.1 generalised: n = v - 2 + 2 splits (n = v - 2 in the planar case).
      actual.push_back({c.nodes + 2 - 2 * splits, splits});
      first += c.nodes;
    }
    std::sort(expected.begin(), expected.end());
    std::sort(actual.begin(), actual.end());
    EXPECT_EQ(actual, expected) << path;
    if (top.components == 1 && expected[0].second == 0) {  // planar: a disk, or a sphere minus a triangle
      EXPECT_EQ(e.tree.num_nodes(), m.view().num_vertices() - 2) << path;
      EXPECT_TRUE(e.tree.splits.empty()) << path;
    }
  }
}

TEST(StripCodec, SyntheticTopologies) {
  struct Case {
    const char* name;
    Mesh mesh;
    std::size_t splits;
    bool closed;
  };
  std::vector<Case> cases;
  cases.push_back({"grid disk", test::grid_disk(30, 40), 0, false});
  cases.push_back({"torus", test::torus(1.0, 0.4, 40, 20, 3).mesh, 2, true});
  cases.push_back({"cylinder", test::cylinder(1.0, 2.0, 24, 10).mesh, 1, false});
  cases.push_back({"sphere without caps", test::sphere(1.0, 30, 15).mesh, 1, false});
  for (const Case& c : cases) {
    const StripTreeEncoding e = encode_strip_tree(c.mesh.view());
    EXPECT_EQ(e.tree.splits.size(), c.splits) << c.name;
    ASSERT_EQ(e.tree.components.size(), 1u);
    EXPECT_EQ(e.tree.components[0].closed, c.closed) << c.name;
    EXPECT_EQ(e.tree.num_nodes(), c.mesh.view().num_vertices() - 2 + 2 * c.splits) << c.name;
    for (StripTraversal order : kBothDecoders)
      EXPECT_TRUE(same_connectivity(c.mesh.view(), e, decode_strip_tree(e.tree, order))) << c.name;
  }
}

TEST(StripCodec, SeveralComponentsAndIsolatedVertices) {
  // A torus, a disk and a tetrahedron in one mesh, with two unused vertices
  // between them. Components with boundary are encoded first, then the
  // closed ones in order of their lowest triangle.
  const Mesh torus = test::torus(1.0, 0.3, 12, 8).mesh, disk = test::grid_disk(3, 4);
  std::vector<int32_t> T = torus.triangles;
  const auto disk_base = int32_t(torus.view().num_vertices()) + 1;  // vertex disk_base - 1 is unused
  for (int32_t v : disk.triangles) T.push_back(v + disk_base);
  const int32_t tet = disk_base + int32_t(disk.view().num_vertices()) + 1;
  for (int32_t v : {0, 1, 2, 0, 3, 1, 1, 3, 2, 0, 2, 3}) T.push_back(v + tet);
  const Mesh m = test::mesh_of(T, tet + 4);
  const StripTreeEncoding e = encode_strip_tree(m.view());
  ASSERT_EQ(e.tree.components.size(), 3u);
  EXPECT_FALSE(e.tree.components[0].closed);
  EXPECT_TRUE(e.tree.components[1].closed);
  EXPECT_TRUE(e.tree.components[2].closed);
  EXPECT_EQ(e.face_order[0], int32_t(torus.view().num_triangles()));  // the disk's first triangle
  EXPECT_EQ(e.tree.isolated_vertices, 2u);
  // The unused vertices are numbered last, in input order.
  EXPECT_EQ(e.vertex_order[e.vertex_order.size() - 2], disk_base - 1);
  EXPECT_EQ(e.vertex_order.back(), tet - 1);
  for (StripTraversal order : kBothDecoders)
    EXPECT_TRUE(same_connectivity(m.view(), e, decode_strip_tree(e.tree, order)));
}

TEST(StripCodec, PermutationsCarryPositionsAlong) {
  // Positions reordered with vertex_order sit where the decoded triangles expect them.
  const Mesh& m = test::shared_mesh("cow");
  const StripTreeEncoding e = encode_strip_tree(m.view());
  const DecodedConnectivity d = decode_strip_tree(e.tree, StripTraversal::Postorder);
  std::vector<double> positions(m.positions.size());
  for (std::size_t i = 0; i < e.vertex_order.size(); ++i)
    for (int k = 0; k < 3; ++k) positions[3 * i + k] = m.positions[3 * std::size_t(e.vertex_order[i]) + k];
  for (std::size_t j = 0; j < d.triangles.size() / 3; ++j)
    for (int k = 0; k < 3; ++k) {
      const std::size_t decoded = std::size_t(d.triangles[3 * j + k]);
      const std::size_t original = std::size_t(m.triangles[3 * std::size_t(e.face_order[j]) + (k + e.face_rotation[j]) % 3]);
      for (int x = 0; x < 3; ++x) ASSERT_EQ(positions[3 * decoded + x], m.positions[3 * original + x]);
    }
}

TEST(StripCodec, DeepTreesNeedNoRecursion) {
  // A band two vertices wide: every vertex is on the boundary, every strip
  // has length 1, and the tree is a chain as deep as the mesh is long.
  const Mesh band = test::grid_disk(1, 200000, 5);
  const StripTreeEncoding e = encode_strip_tree(band.view());
  EXPECT_EQ(e.tree.num_nodes(), band.view().num_triangles());
  for (StripTraversal order : kBothDecoders)
    EXPECT_TRUE(same_connectivity(band.view(), e, decode_strip_tree(e.tree, order)));
}

TEST(StripCodec, Theorem42ValidTreesAreDisksThatReencodeToThemselves) {
  // The "if" of Theorem 4.2: random binary trees with legal lengths decode,
  // with both decoders, to the same disk (Theorem 4.1: v = n + 2), and the
  // encoder maps that disk back to the same tree -- unless the disk has two
  // edges between the same vertices, which the theorem does not exclude
  // (next test) and the decoders reject.
  std::mt19937 rng(2024);
  int decoded = 0, double_edges = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const uint32_t nodes = 1 + uint32_t(rng() % (trial < 300 ? 40 : 2000));
    const StripTree t = test::random_planar_tree(rng, nodes, trial % 2 == 0);
    ASSERT_NO_THROW(validate_strip_tree(t));
    DecodedConnectivity pre;
    try {
      pre = decode_strip_tree(t, StripTraversal::Preorder);
    } catch (const ParseError& e) {
      EXPECT_NE(std::string(e.what()).find("another edge already joins"), std::string::npos) << e.what();
      EXPECT_THROW(decode_strip_tree(t, StripTraversal::Postorder), ParseError);
      ++double_edges;
      continue;
    }
    ++decoded;
    const DecodedConnectivity post = decode_strip_tree(t, StripTraversal::Postorder);
    EXPECT_EQ(pre.triangles, post.triangles) << "trial " << trial;
    EXPECT_EQ(pre.num_vertices, nodes + 2u);
    const test::Topology top = test::topology(pre.triangles, pre.num_vertices);
    EXPECT_TRUE(top.manifold) << "trial " << trial;
    EXPECT_EQ(top.components, 1u);
    EXPECT_EQ(top.boundary_loops, 1u);
    EXPECT_EQ(top.component_euler[0], 1);
    const StripTreeEncoding again = encode_strip_tree(test::mesh_of(pre.triangles, int32_t(pre.num_vertices)).view());
    EXPECT_EQ(again.tree.lengths, t.lengths) << "trial " << trial;
    EXPECT_EQ(again.tree.children, t.children) << "trial " << trial;
  }
  EXPECT_GT(decoded, 100);
  EXPECT_GT(double_edges, 10);
}

TEST(StripCodec, Theorem42AdmitsADoubleEdge) {
  // 3L(1R(-, 1E), -) meets (i) and (ii), but the length-3 strip wraps
  // around its valence-3 vertex back to its gate vertex v0, and the left
  // submesh (a quad) is glued along (v1, v3, v0): its diagonal joins v0 and
  // v1 a second time, next to the gate edge. A disk, but not a simplicial
  // mesh: no mesh encodes to this tree, and the decoders say so.
  StripTree t;
  t.lengths = {3, 1, 1};
  t.children = {strip_children::L, strip_children::R, strip_children::E};
  t.components = {{3, false}};
  t.num_vertices = 5;
  EXPECT_NO_THROW(validate_strip_tree(t));
  for (StripTraversal order : kBothDecoders) {
    try {
      decode_strip_tree(t, order);
      ADD_FAILURE() << "decoded";
    } catch (const ParseError& e) {
      EXPECT_NE(std::string(e.what()).find("another edge already joins"), std::string::npos) << e.what();
    }
  }
}

TEST(StripCodec, Theorem42ViolationsAreRejectedAtTheirNode) {
  // The "only if": a length outside the legal set is reported by the
  // validator and by both decoders at the first node (in postorder) that
  // breaks the theorem: the changed node, or an ancestor whose subtree it
  // made too long.
  std::mt19937 rng(77);
  int parity = 0, too_long = 0;
  for (int trial = 0; trial < 400; ++trial) {
    StripTree t = test::random_planar_tree(rng, 2 + uint32_t(rng() % 60), trial % 2 == 0);
    const std::size_t v = rng() % t.num_nodes();
    const uint8_t c = t.children[v];
    const bool odd_one_child = c == strip_children::L || (c == strip_children::R && t.lengths[v] > 1);
    t.lengths[v] += odd_one_child ? 1 : 2 * (1 + uint32_t(rng() % 3));  // (ii) broken, or (i) perhaps
    const auto [pre, post] = test::first_theorem_42_violation(t);
    if (pre < 0) continue;  // still a legal length
    ++(odd_one_child ? parity : too_long);
    auto names = [](const std::string& what, int64_t node, const char* order) {
      return what.find("node " + std::to_string(node) + " (" + order + ")") != std::string::npos;
    };
    try {
      validate_strip_tree(t);
      ADD_FAILURE() << "accepted, trial " << trial;
    } catch (const ParseError& e) {
      EXPECT_TRUE(names(e.what(), pre, "preorder")) << e.what() << " expected node " << pre;
    }
    try {
      decode_strip_tree(t, StripTraversal::Preorder);
      ADD_FAILURE() << "preorder decoder accepted, trial " << trial;
    } catch (const ParseError& e) {
      EXPECT_TRUE(names(e.what(), pre, "preorder")) << e.what() << " expected node " << pre;
    }
    try {
      decode_strip_tree(t, StripTraversal::Postorder);
      ADD_FAILURE() << "postorder decoder accepted, trial " << trial;
    } catch (const ParseError& e) {
      EXPECT_TRUE(names(e.what(), post, "postorder")) << e.what() << " expected node " << post;
    }
  }
  EXPECT_GT(parity, 50);
  EXPECT_GT(too_long, 50);
}

TEST(StripEncoder, RejectsNonManifoldInput) {
  auto message = [](const Mesh& m) {
    try {
      encode_strip_tree(m.view());
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  // Three triangles on edge (0, 1).
  EXPECT_NE(message(test::mesh_of({0, 1, 2, 1, 0, 3, 0, 1, 4})).find("edge (0, 1)"), std::string::npos);
  // Two triangles with the same orientation on edge (0, 1).
  EXPECT_NE(message(test::mesh_of({0, 1, 2, 0, 1, 3})).find("inconsistently oriented"), std::string::npos);
  // Two triangles touching at vertex 0 only.
  EXPECT_NE(message(test::mesh_of({0, 1, 2, 0, 3, 4})).find("vertex 0 is non-manifold"), std::string::npos);
  // A repeated vertex.
  EXPECT_NE(message(test::mesh_of({0, 1, 2, 1, 1, 2})).find("triangle 1 uses vertex 1 twice"), std::string::npos);
  // Index out of range, via validate_mesh.
  Mesh bad = test::mesh_of({0, 1, 2});
  bad.triangles[2] = 7;
  EXPECT_NE(message(bad).find("references vertex 7"), std::string::npos);
}

TEST(ConnectivityTestSupport, TopologyCheckerSeesDefects) {
  // The checker the round-trip and fuzz tests rely on, on known cases.
  const Mesh torus = test::torus(1.0, 0.4, 12, 8).mesh;
  const test::Topology t = test::topology(torus.triangles, torus.view().num_vertices());
  EXPECT_TRUE(t.manifold);
  EXPECT_EQ(t.component_euler, std::vector<int64_t>{0});
  EXPECT_EQ(t.boundary_loops, 0u);
  const test::Topology disk = test::topology(test::grid_disk(3, 3).triangles, 16);
  EXPECT_TRUE(disk.manifold);
  EXPECT_EQ(disk.component_euler, std::vector<int64_t>{1});
  EXPECT_EQ(disk.boundary_loops, 1u);
  EXPECT_FALSE(test::topology({0, 1, 2, 0, 3, 4}, 5).manifold);           // two fans at vertex 0
  EXPECT_FALSE(test::topology({0, 1, 2, 0, 1, 3}, 4).manifold);           // edge 0 -> 1 twice
  EXPECT_FALSE(test::topology({0, 1, 1}, 2).manifold);                    // repeated vertex
  EXPECT_FALSE(test::topology({0, 1, 2, 1, 0, 3, 0, 1, 4}, 5).manifold);  // three triangles on an edge
}
