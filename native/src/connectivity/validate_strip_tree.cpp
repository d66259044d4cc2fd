// Validity of a code: Theorem 4.2 and the test of Section 4.3.4.
//
// Each node gets the pair (n_j, w_j) of its subtree, nodes and sum of strip
// lengths, from its children's; then its length must be in the set of legal
// lengths: (i) w_j + 1 <= 2 n_j, i.e. s <= 2n_l + 2n_r - w_l - w_r + 1, and
// (ii) odd for a node with only a left child, 1 or even for one with only a
// right child. With handles and holes every split inside a subtree glues
// two more boundary edges, so (i) becomes w_j + 1 <= 2 n_j - 2 splits_j.
// Splits must sit at S-nodes and name an empty leading edge in the left
// subtree; a closed component's root leaves exactly 3 boundary edges (the
// removed triangle's). Finally the vertex count must be what the tree implies: a
// component's n nodes conquer t - n interior vertices and leave
// 2n - t + 2 - 2 splits boundary vertices, n + 2 - 2 splits in all
// (Theorem 4.1: n = v - 2 for a disk).
#include <algorithm>

#include "connectivity/strip_decoders.h"
#include "connectivity/strip_traversal.h"

namespace surfvol {

void validate_strip_tree(const StripTree& tree) {
  detail::strip_sequence(tree, StripTraversal::Preorder);  // one tree per component, splits at right children
  const StripTraversal order = StripTraversal::Preorder;
  struct Frame {
    std::size_t node;
    uint8_t state;
    detail::SubtreeCounts left, right;
    const StripTree::Split* split;
  };
  std::vector<Frame> stack;
  std::size_t next = 0;
  uint64_t vertices = tree.isolated_vertices;
  for (std::size_t ci = 0; ci < tree.components.size(); ++ci) {
    stack.push_back({next++, 0, {}, {}, nullptr});
    detail::SubtreeCounts root;
    while (!stack.empty()) {
      Frame& f = stack.back();
      const uint8_t c = tree.children[f.node];
      if (f.state == 0) {
        f.state = 1;
        if (c & strip_children::left_bit) {
          stack.push_back({next++, 0, {}, {}, nullptr});
          continue;
        }
      }
      if (f.state == 1) {
        f.state = 2;
        if (c & strip_children::right_bit) {
          f.split = detail::find_split(tree, f.node);
          if (!f.split) {
            stack.push_back({next++, 0, {}, {}, nullptr});
            continue;
          }
        }
      }
      const uint32_t length = tree.lengths[f.node];
      if (!detail::node_is_valid(length, c, f.left, f.right, f.split != nullptr))
        detail::fail_node(order, f.node, detail::node_problem(length, c, f.left, f.right, f.split != nullptr));
      if (f.split) {
        const StripTree::Split& s = *f.split;
        if (c != strip_children::S) detail::fail_node(order, f.node, "split at a node without a left submesh");
        if (s.target <= f.node || s.target > f.node + f.left.nodes)
          detail::fail_node(order, f.node, "split names node " + std::to_string(s.target) + ", outside the left subtree");
        if (s.side > 1 ||
            (tree.children[s.target] & (s.side == 0 ? strip_children::left_bit : strip_children::right_bit)))
          detail::fail_node(order, f.node,
                            "split names a leading edge of node " + std::to_string(s.target) + " that has a submesh");
      }
      const detail::SubtreeCounts counts{1 + f.left.nodes + f.right.nodes, length + f.left.triangles + f.right.triangles,
                                         f.left.splits + f.right.splits + (f.split ? 1 : 0)};
      stack.pop_back();
      if (stack.empty())
        root = counts;
      else
        (stack.back().state == 1 ? stack.back().left : stack.back().right) = counts;
    }
    // A closed component's root must leave exactly the removed triangle's edges.
    if (tree.components[ci].closed && root.boundary() != 3)
      detail::fail_node(order, next - root.nodes,
                        "closed component " + std::to_string(ci) + " leaves " + std::to_string(root.boundary()) +
                            " boundary edges, not the 3 of the removed triangle");
    vertices += root.nodes + 2 - 2 * root.splits;  // >= 3: the root keeps >= 3 boundary edges
  }
  if (vertices != tree.num_vertices)
    throw ParseError("invalid strip tree: it implies " + std::to_string(vertices) + " vertices, it says " +
                     std::to_string(tree.num_vertices));
}

}  // namespace surfvol
