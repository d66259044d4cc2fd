// A strip tree's shape from its child bits, and its traversals (tree_shape.h).
#include "connectivity/tree_shape.h"

#include <string>
#include <utility>

#include "connectivity/strip_decoders.h"

namespace surfvol::detail {
namespace {

bool has_left(const TreeNodes& t, std::size_t v) { return t.children[v] & strip_children::left_bit; }
// A right subtree follows in the stream (a split's right submesh is its left one).
bool has_right(const TreeNodes& t, std::size_t v) { return (t.children[v] & strip_children::right_bit) && !t.split[v]; }

// The shape from the child bits in preorder: a node's successor is its left
// child if it has one, else its right child, else the right child of the
// nearest ancestor still waiting for one.
TreeShape preorder_shape(const TreeNodes& t) {
  const std::size_t n = t.children.size();
  TreeShape shape{std::vector<int32_t>(n, kNoChild), std::vector<int32_t>(n, kNoChild), {}};
  std::vector<uint32_t> waiting;  // nodes whose right child comes after their left subtree
  std::size_t start = 0;
  for (const StripTree::Component& c : *t.components) {
    shape.roots.push_back(uint32_t(start));
    for (std::size_t i = start; i < start + c.nodes; ++i) {
      if (i > start) {
        const std::size_t p = i - 1;
        if (has_left(t, p)) {
          shape.left[p] = int32_t(i);
        } else if (has_right(t, p)) {
          shape.right[p] = int32_t(i);
        } else {
          if (waiting.empty()) fail_node(t.traversal, i, "the component's tree is complete before this node");
          shape.right[waiting.back()] = int32_t(i);
          waiting.pop_back();
        }
      }
      if (has_left(t, i) && has_right(t, i)) waiting.push_back(uint32_t(i));
    }
    const std::size_t last = start + c.nodes - 1;
    if (has_left(t, last) || has_right(t, last) || !waiting.empty())
      fail_node(t.traversal, waiting.empty() ? last : waiting.back(),
                        "a subtree of this node is missing at the end of its component");
    start += c.nodes;
  }
  return shape;
}

// The shape from the child bits in postorder: every node takes the subtrees
// finished last, the right one on top.
TreeShape postorder_shape(const TreeNodes& t) {
  const std::size_t n = t.children.size();
  TreeShape shape{std::vector<int32_t>(n, kNoChild), std::vector<int32_t>(n, kNoChild), {}};
  std::vector<uint32_t> finished;  // roots of the subtrees not yet taken by a parent
  std::size_t start = 0;
  for (const StripTree::Component& c : *t.components) {
    for (std::size_t i = start; i < start + c.nodes; ++i) {
      const std::size_t needed = std::size_t(has_left(t, i)) + std::size_t(has_right(t, i));
      if (finished.size() < needed) fail_node(t.traversal, i, "a subtree of this node is missing");
      if (has_right(t, i)) {
        shape.right[i] = int32_t(finished.back());
        finished.pop_back();
      }
      if (has_left(t, i)) {
        shape.left[i] = int32_t(finished.back());
        finished.pop_back();
      }
      finished.push_back(uint32_t(i));
    }
    if (finished.size() != 1)
      fail_node(t.traversal, start + c.nodes - 1, "the component's nodes form " +
                                                              std::to_string(finished.size()) + " trees, not one");
    shape.roots.push_back(finished.back());
    finished.clear();
    start += c.nodes;
  }
  return shape;
}

// Depth-first orders with an explicit stack (trees can be deep chains).
std::vector<uint32_t> depth_first(const TreeShape& shape, StripNodeOrder order) {
  std::vector<uint32_t> out;
  out.reserve(shape.left.size());
  std::vector<std::pair<uint32_t, uint8_t>> stack;  // node, children done (0, 1, 2)
  for (uint32_t root : shape.roots) {
    stack.push_back({root, 0});
    while (!stack.empty()) {
      auto& [v, state] = stack.back();
      if (state == 0) {
        if (order == StripNodeOrder::Preorder) out.push_back(v);
        state = 1;
        if (shape.left[v] != kNoChild) {
          stack.push_back({uint32_t(shape.left[v]), 0});
          continue;
        }
      }
      if (state == 1) {
        if (order == StripNodeOrder::Inorder) out.push_back(v);
        state = 2;
        if (shape.right[v] != kNoChild) {
          stack.push_back({uint32_t(shape.right[v]), 0});
          continue;
        }
      }
      if (order == StripNodeOrder::Postorder) out.push_back(v);
      stack.pop_back();
    }
  }
  return out;
}

std::vector<uint32_t> level_order(const TreeShape& shape) {
  std::vector<uint32_t> out;
  out.reserve(shape.left.size());
  for (uint32_t root : shape.roots) {
    std::size_t head = out.size();
    out.push_back(root);
    for (; head < out.size(); ++head) {
      const uint32_t v = out[head];
      if (shape.left[v] != kNoChild) out.push_back(uint32_t(shape.left[v]));
      if (shape.right[v] != kNoChild) out.push_back(uint32_t(shape.right[v]));
    }
  }
  return out;
}

}  // namespace

TreeNodes tree_nodes(std::span<const uint8_t> children, const std::vector<StripTree::Split>& splits,
                     const std::vector<StripTree::Component>& components, StripTraversal traversal) {
  TreeNodes t{children, std::vector<bool>(children.size(), false), &components, traversal};
  for (const StripTree::Split& s : splits) t.split[s.node] = true;
  return t;
}

void check_splits(const TreeNodes& t) {
  // A split glues its right leading edge into its left subtree: only an S-node has both.
  for (std::size_t v = 0; v < t.children.size(); ++v)
    if (t.split[v] && t.children[v] != strip_children::S)
      fail_node(t.traversal, v, "a split at a node without both submeshes");
}

TreeShape shape_of(const TreeNodes& t) {
  check_splits(t);
  return t.traversal == StripTraversal::Preorder ? preorder_shape(t) : postorder_shape(t);
}

std::vector<uint32_t> node_order(const TreeShape& shape, StripNodeOrder order) {
  return order == StripNodeOrder::LevelOrder ? level_order(shape) : depth_first(shape, order);
}

}  // namespace surfvol::detail
