// Separate tree and strip-length streams (Table 4.2): the traversals against
// an independent recursive implementation, the raw sizes, and the coded
// sizes on the shared meshes.
#include <gtest/gtest.h>

#include <array>
#include <functional>
#include <set>
#include <numeric>
#include <random>

#include "connectivity_support.h"
#include "surfvol/connectivity_streams.h"
#include "surfvol/errors.h"

namespace surfvol {
namespace {

// Recursively, from the preorder: node i's left child is i + 1, its right
// child follows the left subtree (no right subtree at a split).
struct Recursive {
  const StripTree& t;
  std::vector<uint32_t> pre, in, post, depth_of;
  std::vector<std::vector<uint32_t>> levels;  // per component

  bool split(uint32_t v) const {
    for (const auto& s : t.splits)
      if (s.node == v) return true;
    return false;
  }
  // Returns the node after v's subtree.
  uint32_t walk(uint32_t v, uint32_t depth, std::vector<std::vector<uint32_t>>& by_depth) {
    if (by_depth.size() <= depth) by_depth.resize(depth + 1);
    by_depth[depth].push_back(v);
    pre.push_back(v);
    uint32_t next = v + 1;
    if (t.children[v] & strip_children::left_bit) next = walk(next, depth + 1, by_depth);
    in.push_back(v);
    if ((t.children[v] & strip_children::right_bit) && !split(v)) next = walk(next, depth + 1, by_depth);
    post.push_back(v);
    return next;
  }
  explicit Recursive(const StripTree& tree) : t(tree) {
    uint32_t start = 0;
    std::vector<uint32_t> level;
    for (const auto& c : t.components) {
      std::vector<std::vector<uint32_t>> by_depth;
      EXPECT_EQ(walk(start, 0, by_depth), start + c.nodes);
      // Breadth first with the left child first = by depth, then preorder within a depth.
      for (const auto& d : by_depth) level.insert(level.end(), d.begin(), d.end());
      start += c.nodes;
    }
    levels.push_back(level);
  }
};

void expect_orders(const StripTree& tree, const std::string& what) {
  const Recursive r(tree);
  EXPECT_EQ(strip_node_order(tree, StripNodeOrder::Preorder), r.pre) << what;
  EXPECT_EQ(strip_node_order(tree, StripNodeOrder::Inorder), r.in) << what;
  EXPECT_EQ(strip_node_order(tree, StripNodeOrder::Postorder), r.post) << what;
  EXPECT_EQ(strip_node_order(tree, StripNodeOrder::LevelOrder), r.levels[0]) << what;
  std::vector<uint32_t> identity(tree.num_nodes());
  std::iota(identity.begin(), identity.end(), 0u);
  EXPECT_EQ(r.pre, identity) << what;
}

TEST(SeparateStreams, TraversalsMatchARecursiveWalkOnRandomTrees) {
  std::mt19937 rng(7);
  for (int i = 0; i < 200; ++i) {
    const StripTree tree = test::random_planar_tree(rng, 1 + rng() % 60, i % 2 == 0);
    expect_orders(tree, "random tree " + std::to_string(i));
  }
}

TEST(SeparateStreams, TraversalsMatchARecursiveWalkOnMeshesWithSplits) {
  for (const char* name : {"eight", "turbine", "mech-holes-shark", "rotor"}) {  // genus 2, 11; holes
    const StripTree tree = encode_strip_tree(test::shared_mesh(name).view()).tree;
    ASSERT_FALSE(tree.splits.empty()) << name;
    expect_orders(tree, name);
  }
}

// S(1) with left L(1) -> E(1) leaf, and right R(2) -> E(1): preorder 0 1 2 3 4.
//        0
//      1   3
//     2      4
StripTree hand_worked_tree() {
  StripTree t;
  t.lengths = {1, 1, 1, 2, 1};
  t.children = {strip_children::S, strip_children::L, strip_children::E, strip_children::R, strip_children::E};
  t.components = {{5, false}};
  t.num_vertices = 7;
  return t;
}

TEST(SeparateStreams, HandWorkedTree) {
  const StripTree t = hand_worked_tree();
  ASSERT_NO_THROW(validate_strip_tree(t));
  EXPECT_EQ(strip_node_order(t, StripNodeOrder::Inorder), (std::vector<uint32_t>{2, 1, 0, 3, 4}));
  EXPECT_EQ(strip_node_order(t, StripNodeOrder::Postorder), (std::vector<uint32_t>{2, 1, 4, 3, 0}));
  EXPECT_EQ(strip_node_order(t, StripNodeOrder::LevelOrder), (std::vector<uint32_t>{0, 1, 3, 2, 4}));
  const SeparateStreamSizes s = separate_stream_sizes(t);
  EXPECT_EQ(s.raw_zaks, 11u);  // 1 1 1 0 0 0 1 0 1 0 0
  EXPECT_EQ(s.raw_letters, 10u);
  EXPECT_EQ(s.raw_unary_lengths, 6u);
}

TEST(SeparateStreams, InvalidTreesAreRefused) {
  StripTree t;
  t.lengths = {2};
  t.children = {strip_children::L};  // needs a left child
  t.components = {{1, false}};
  EXPECT_THROW(strip_node_order(t, StripNodeOrder::Inorder), ParseError);
  EXPECT_THROW(separate_stream_sizes(t), ParseError);
}

TEST(SeparateStreams, RawSizesAndCodedSizesOnEverySharedMesh) {
  const auto paths = test::shared_mesh_paths();
  ASSERT_EQ(paths.size(), 17u) << "shared meshes missing under " SURFVOL_SHARED_DATA;
  for (const std::string& path : paths) {
    const StripTree tree = encode_strip_tree(test::mesh_at(path).view()).tree;
    const SeparateStreamSizes s = separate_stream_sizes(tree);
    const std::size_t n = tree.num_nodes(), t = std::accumulate(tree.lengths.begin(), tree.lengths.end(), std::size_t(0));
    EXPECT_EQ(s.raw_zaks, 2 * n + tree.components.size()) << path;
    EXPECT_EQ(s.raw_letters, 2 * n) << path;
    EXPECT_EQ(s.raw_unary_lengths, t) << path;
    // Adaptive coding of these streams never costs more than the raw bits
    // plus the coder's start-up (8 models per context to learn) and flush.
    for (std::size_t bits : {s.tree_letters_preorder, s.tree_letters_postorder})
      EXPECT_LT(bits, s.raw_letters + 64) << path;
    EXPECT_LT(s.tree_zaks_preorder, s.raw_zaks + 64) << path;
    for (std::size_t bits : {s.lengths_preorder, s.lengths_inorder, s.lengths_postorder, s.lengths_level_order})
      EXPECT_LT(bits, t + 64) << path;
    // Huffman of the lengths: at least one bit per node, at most unary's t bits.
    EXPECT_GE(s.lengths_huffman_preorder, n) << path;
    EXPECT_LE(s.lengths_huffman_preorder, t) << path;
  }
}

// Tree first (4.3.4): the legal sets agree with the validator. Every
// length is inside its set, and the first length beyond it (same parity
// class) makes validate_strip_tree refuse the tree at that node.
void expect_legal_sets_match_the_validator(const StripTree& tree, const std::string& what, std::size_t probes) {
  const LegalLengths legal = legal_lengths(tree);
  std::vector<std::size_t> closed_roots;
  std::size_t start = 0;
  for (const auto& c : tree.components) {
    if (c.closed) closed_roots.push_back(start);
    start += c.nodes;
  }
  const std::size_t n = tree.num_nodes(), step = std::max<std::size_t>(1, n / probes);
  for (std::size_t v = 0; v < n; ++v) {
    ASSERT_GE(legal.count[v], 1u) << what << " node " << v;
    ASSERT_LT(legal.offset[v], legal.count[v]) << what << " node " << v;
    if (v % step != 0 || std::find(closed_roots.begin(), closed_roots.end(), v) != closed_roots.end()) continue;
    const uint8_t c = tree.children[v];
    // The largest legal length and the next one of the same class.
    const uint32_t count = legal.count[v];
    const uint32_t largest = c == strip_children::L ? 2 * count - 1 : c == strip_children::R ? (count == 1 ? 1 : 2 * (count - 1)) : count;
    const uint32_t beyond = c == strip_children::L ? largest + 2 : c == strip_children::R ? (largest == 1 ? 2 : largest + 2) : largest + 1;
    StripTree broken = tree;
    broken.lengths[v] = beyond;
    try {
      validate_strip_tree(broken);
      ADD_FAILURE() << what << ": node " << v << " accepts length " << beyond << " beyond its " << count << " legal lengths";
    } catch (const ParseError& e) {
      EXPECT_NE(std::string(e.what()).find("at node " + std::to_string(v) + " "), std::string::npos) << e.what();
    }
  }
}

TEST(TreeFirst, LegalSetsAgreeWithTheValidatorOnRandomTrees) {
  std::mt19937 rng(11);
  for (int i = 0; i < 100; ++i)
    expect_legal_sets_match_the_validator(test::random_planar_tree(rng, 1 + rng() % 80, i % 2 == 0),
                                          "random tree " + std::to_string(i), 1000);
}

TEST(TreeFirst, LegalSetsAgreeWithTheValidatorOnEverySharedMesh) {
  const auto paths = test::shared_mesh_paths();
  ASSERT_EQ(paths.size(), 17u) << "shared meshes missing under " SURFVOL_SHARED_DATA;
  for (const std::string& path : paths)
    expect_legal_sets_match_the_validator(encode_strip_tree(test::mesh_at(path).view()).tree, test::stem(path), 40);
}

TEST(TreeFirst, LeavesAndLNodesAboveLeavesAreFree) {
  // The hand-worked tree of HandWorkedTree: leaves 2 and 4 ({1}), L-node 1
  // above a leaf ({1}), R-node 3 above a leaf ({1, 2}), root S with
  // b_l = 4, b_r = 3: lengths 1..4.
  const StripTree t = hand_worked_tree();
  const LegalLengths legal = legal_lengths(t);
  EXPECT_EQ(legal.count, (std::vector<uint32_t>{4, 1, 1, 2, 1}));
  EXPECT_EQ(legal.offset, (std::vector<uint32_t>{0, 0, 0, 1, 0}));
  const TreeFirstSizes s = tree_first_sizes(t);
  EXPECT_EQ(s.one_choice, 3u);
  EXPECT_EQ(s.two_choices, 1u);
}

TEST(TreeFirst, ClosedRootsHaveOneLegalLength) {
  const StripTree tree = encode_strip_tree(test::shared_mesh("fandisk").view()).tree;
  ASSERT_TRUE(tree.components[0].closed);
  EXPECT_EQ(legal_lengths(tree).count[0], 1u);
}

TEST(TreeFirst, OffsetsCostLessThanLengthsOnEverySharedMesh) {
  // The same tree bits, the lengths replaced by offsets into smaller sets:
  // the arithmetic-coded pairs beat the separate streams' best tree plus
  // unary postorder lengths.
  for (const std::string& path : test::shared_mesh_paths()) {
    const StripTree tree = encode_strip_tree(test::mesh_at(path).view()).tree;
    const TreeFirstSizes first = tree_first_sizes(tree);
    const SeparateStreamSizes separate = separate_stream_sizes(tree);
    EXPECT_LT(first.arithmetic, separate.tree_letters_postorder + separate.lengths_postorder) << path;
    const auto leaves = std::count(tree.children.begin(), tree.children.end(), strip_children::E);
    EXPECT_GE(first.one_choice, std::size_t(leaves)) << path;  // leaves have the set {1}
  }
}

TEST(TreeFirst, PreorderSetsHoldEveryLength) {
  // tree_first_sizes throws if a length lies outside its top-down set.
  // (The sets are neither sub- nor supersets of the postorder ones: preorder
  // knows the ancestors' lengths, postorder the descendants'.)
  auto check = [](const StripTree& tree, const std::string& what) {
    TreeFirstSizes sizes;
    ASSERT_NO_THROW(sizes = tree_first_sizes(tree)) << what;
    const auto leaves = std::count(tree.children.begin(), tree.children.end(), strip_children::E);
    EXPECT_GE(sizes.preorder_one_choice, std::size_t(leaves)) << what;
    EXPECT_GT(sizes.preorder_arithmetic, 0u) << what;
  };
  for (const std::string& path : test::shared_mesh_paths()) check(encode_strip_tree(test::mesh_at(path).view()).tree, path);
  std::mt19937 rng(17);
  for (int i = 0; i < 200; ++i) check(test::random_planar_tree(rng, 1 + rng() % 60, i % 2 == 0), "random tree");
}

TEST(TreeFirst, PreorderSetsByHand) {
  // An S-node with two leaves: n = 3, no splits, so its subtree's lengths
  // add up to at most 2 * 3 - 1 = 5: the root may be 1, 2 or 3 (3 choices),
  // each leaf has 1. In postorder the set is the same (b_l + b_r - 3 = 3).
  StripTree t;
  t.lengths = {3, 1, 1};
  t.children = {strip_children::S, strip_children::E, strip_children::E};
  t.components = {{3, false}};
  t.num_vertices = 5;
  const TreeFirstSizes s = tree_first_sizes(t);
  EXPECT_EQ(s.preorder_one_choice, 2u);
  EXPECT_EQ(s.one_choice, 2u);
}

TEST(TreeFirstStream, RoundTripOnEverySharedMesh) {
  const auto paths = test::shared_mesh_paths();
  ASSERT_EQ(paths.size(), 17u) << "shared meshes missing under " SURFVOL_SHARED_DATA;
  for (const std::string& path : paths) {
    const Mesh& m = test::mesh_at(path);
    const StripTreeEncoding e = encode_strip_tree(m.view());
    const TreeFirstSizes measured = tree_first_sizes(e.tree);
    ConnectivityStreamSizes sizes;
    const std::vector<uint8_t> stream =
        write_connectivity_stream(e.tree, {ConnectivityCoder::TreeFirst, StripTraversal::Postorder}, &sizes);
    EXPECT_TRUE(test::same_connectivity(m.view(), e, decode_connectivity_stream(stream))) << path;
    EXPECT_EQ(sizes.payload_bits, measured.arithmetic) << path;
    // Smaller than F&AC on every shared mesh (docs/connectivity.md, Table 4.3).
    ConnectivityStreamSizes fac;
    write_connectivity_stream(e.tree, {ConnectivityCoder::Arithmetic, StripTraversal::Postorder}, &fac);
    EXPECT_LE(sizes.payload_bits, fac.payload_bits) << path;
    // Preorder: the shape first, then the offsets in the sets known top-down.
    ConnectivityStreamSizes pre;
    const std::vector<uint8_t> pre_stream =
        write_connectivity_stream(e.tree, {ConnectivityCoder::TreeFirst, StripTraversal::Preorder}, &pre);
    EXPECT_TRUE(test::same_connectivity(m.view(), e, decode_connectivity_stream(pre_stream))) << path << " preorder";
    EXPECT_EQ(pre.payload_bits, measured.preorder_arithmetic) << path;
  }
}

TEST(TreeFirstStream, RoundTripOnRandomTreesAndSmallMeshes) {
  test::expect_random_trees_round_trip(ConnectivityCoder::TreeFirst, 5);
  std::mt19937 rng(6);
  for (int i = 0; i < 200; ++i) {
    const StripTree tree = test::random_planar_tree(rng, 1 + rng() % 50, i % 2 == 0);
    const std::vector<uint8_t> stream = write_connectivity_stream(tree, {ConnectivityCoder::TreeFirst, StripTraversal::Preorder});
    try {
      const std::vector<int32_t> expected = decode_strip_tree(tree, StripTraversal::Preorder).triangles;
      EXPECT_EQ(decode_connectivity_stream(stream).triangles, expected) << "random tree " << i;
    } catch (const ParseError&) {
      EXPECT_THROW(decode_connectivity_stream(stream), ParseError) << "random tree " << i;  // a double edge
    }
  }
  const Mesh tetrahedron = test::mesh_of({0, 1, 2, 0, 3, 1, 1, 3, 2, 0, 2, 3});  // closed, valence 3 everywhere
  const StripTreeEncoding e = encode_strip_tree(tetrahedron.view());
  for (StripTraversal order : {StripTraversal::Postorder, StripTraversal::Preorder})
    EXPECT_TRUE(test::same_connectivity(tetrahedron.view(), e, decode_connectivity_stream(write_connectivity_stream(
                                                                     e.tree, {ConnectivityCoder::TreeFirst, order}))));
}

TEST(TreeFirstStream, DamagedPreorderStreamsAreRefusedAtANode) {
  // Every flipped bit of the payload: refused at a node, or a manifold.
  const StripTree tree = encode_strip_tree(test::shared_mesh("rotor").view()).tree;  // genus 2: splits
  ConnectivityStreamSizes sizes;
  const std::vector<uint8_t> good =
      write_connectivity_stream(tree, {ConnectivityCoder::TreeFirst, StripTraversal::Preorder}, &sizes);
  std::size_t refused = 0;
  test::expect_bit_flips_refused_or_manifold(good, good.size() - sizes.payload_bits / 8, [&](const std::string& e) {
    EXPECT_NE(e.find("(preorder)"), std::string::npos) << e;
    ++refused;
  });
  EXPECT_GT(refused, 0u);
}

// Valence-3 clearance (4.3.6).
TEST(ValenceThree, WithoutInteriorValenceThreeLNodesHaveLength1AndRNodesAtMost2) {
  // The thesis' observation, on every shared mesh that has no interior valence-3 vertex.
  std::size_t meshes = 0;
  for (const std::string& path : test::shared_mesh_paths()) {
    const ValenceThreeClearance c = clear_valence_three(test::mesh_at(path).view());
    if (c.removed != 0 || c.kept != 0) continue;
    ++meshes;
    const StripTree& tree = c.encoding.tree;
    for (std::size_t v = 0; v < tree.num_nodes(); ++v) {
      if (tree.children[v] == strip_children::L) EXPECT_EQ(tree.lengths[v], 1u) << path << " node " << v;
      if (tree.children[v] == strip_children::R) EXPECT_LE(tree.lengths[v], 2u) << path << " node " << v;
    }
    EXPECT_NO_THROW(tree_first_bits_without_valence_three(tree)) << path;
    EXPECT_EQ(c.reinsertion_bits, 8u) << path;  // just the count 0
  }
  EXPECT_EQ(meshes, 10u);  // the other 7 have 1-21 interior valence-3 vertices
}

TEST(ValenceThree, ClearanceUndoesInsertedVertices) {
  std::size_t inserted = 0;
  std::set<std::array<int32_t, 3>> expected;
  const Mesh m = test::grid_with_inserted_vertices(&inserted, &expected);
  const ValenceThreeClearance c = clear_valence_three(m.view());
  EXPECT_EQ(c.removed, inserted);
  EXPECT_EQ(c.kept, 0u);
  std::set<std::array<int32_t, 3>> got;
  for (std::size_t t = 0; t < c.triangles.size() / 3; ++t) {
    std::array<int32_t, 3> key{c.triangles[3 * t], c.triangles[3 * t + 1], c.triangles[3 * t + 2]};
    std::rotate(key.begin(), std::min_element(key.begin(), key.end()), key.end());
    got.insert(key);
  }
  EXPECT_EQ(got, expected);  // the grid again, orientation kept
  EXPECT_EQ(c.encoding.tree.isolated_vertices, inserted);
  EXPECT_NO_THROW(tree_first_bits_without_valence_three(c.encoding.tree));
  EXPECT_GT(c.reinsertion_bits, 8u);
}

TEST(ValenceThree, RestrictedSetsRefuseTreesThatNeedValenceThree) {
  // The tetrahedron: every vertex has valence 3, nothing can be removed
  // (its neighbours would drop to valence 2).
  const Mesh tetrahedron = test::mesh_of({0, 1, 2, 0, 3, 1, 1, 3, 2, 0, 2, 3});
  const ValenceThreeClearance c = clear_valence_three(tetrahedron.view());
  EXPECT_EQ(c.removed, 0u);
  EXPECT_EQ(c.kept, 4u);
  const StripTree tree = encode_strip_tree(tetrahedron.view()).tree;
  const bool long_l_or_r = [&] {
    for (std::size_t v = 0; v < tree.num_nodes(); ++v)
      if ((tree.children[v] == strip_children::L && tree.lengths[v] > 1) ||
          (tree.children[v] == strip_children::R && tree.lengths[v] > 2))
        return true;
    return false;
  }();
  if (long_l_or_r)
    EXPECT_THROW(tree_first_bits_without_valence_three(tree), InvalidInput);
  else
    EXPECT_NO_THROW(tree_first_bits_without_valence_three(tree));
  const Mesh bad = test::mesh_of({0, 1, 2, 0, 1, 3});  // edge 0-1 twice the same way
  EXPECT_THROW(clear_valence_three(bad.view()), InvalidInput);
}

}  // namespace
}  // namespace surfvol
