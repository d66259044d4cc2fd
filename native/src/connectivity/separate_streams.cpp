// Separate tree and strip-length streams (thesis 4.3.1, 4.3.3, Table 4.2):
// the tree's shape from the preorder children codes, the four traversals,
// and each stream coded on its own.
#include <algorithm>
#include <deque>
#include <utility>

#include "connectivity/node_coders.h"
#include "connectivity/range_coder.h"
#include "connectivity/strip_traversal.h"
#include "surfvol/connectivity_streams.h"
#include "surfvol/errors.h"

namespace surfvol {
namespace {

constexpr int32_t kNone = -1;

// Children of every node (preorder indices; kNone where there is none) and
// the component roots. In preorder a node's successor is its left child if
// it has one, else its right child, else the right child of the nearest
// ancestor still waiting for one. A split's right subtree is not in the tree.
struct TreeShape {
  std::vector<int32_t> left, right;
  std::vector<uint32_t> roots;
};

TreeShape tree_shape(const StripTree& tree) {
  validate_strip_tree(tree);  // one tree per component: the walk below cannot fail
  const std::size_t n = tree.num_nodes();
  TreeShape shape{std::vector<int32_t>(n, kNone), std::vector<int32_t>(n, kNone), {}};
  std::vector<uint32_t> waiting;  // nodes whose right child comes after their left subtree
  std::size_t start = 0;
  for (const StripTree::Component& c : tree.components) {
    shape.roots.push_back(uint32_t(start));
    for (std::size_t i = start; i < start + c.nodes; ++i) {
      if (i > start) {
        const std::size_t p = i - 1;
        const bool p_left = tree.children[p] & strip_children::left_bit;
        const bool p_right = (tree.children[p] & strip_children::right_bit) && !detail::find_split(tree, p);
        if (p_left) {
          shape.left[p] = int32_t(i);
        } else if (p_right) {
          shape.right[p] = int32_t(i);
        } else {
          shape.right[waiting.back()] = int32_t(i);
          waiting.pop_back();
        }
      }
      if ((tree.children[i] & strip_children::left_bit) && (tree.children[i] & strip_children::right_bit) &&
          !detail::find_split(tree, i))
        waiting.push_back(uint32_t(i));
    }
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
        if (shape.left[v] != kNone) {
          stack.push_back({uint32_t(shape.left[v]), 0});
          continue;
        }
      }
      if (state == 1) {
        if (order == StripNodeOrder::Inorder) out.push_back(v);
        state = 2;
        if (shape.right[v] != kNone) {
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
      if (shape.left[v] != kNone) out.push_back(uint32_t(shape.left[v]));
      if (shape.right[v] != kNone) out.push_back(uint32_t(shape.right[v]));
    }
  }
  return out;
}

std::vector<uint32_t> node_order(const TreeShape& shape, StripNodeOrder order) {
  return order == StripNodeOrder::LevelOrder ? level_order(shape) : depth_first(shape, order);
}

// A bit stream through the range coder with F&AC's history contexts; its size in bits.
class ArithmeticBits {
 public:
  void put(bool bit) {
    rc_.encode(m_.model(), bit);
    m_.push(bit);
  }
  std::size_t finish_bits() { return 8 * rc_.finish().size(); }

 private:
  detail::RangeEncoder rc_;
  detail::HistoryModel m_;
};

std::size_t unary_lengths_bits(const StripTree& tree, const std::vector<uint32_t>& order) {
  ArithmeticBits coder;
  for (uint32_t v : order)
    for (uint32_t k = 0; k < tree.lengths[v]; ++k) coder.put(k + 1 < tree.lengths[v]);
  return coder.finish_bits();
}

std::size_t letters_bits(const StripTree& tree, const std::vector<uint32_t>& order) {
  ArithmeticBits coder;
  for (uint32_t v : order) {
    coder.put(tree.children[v] & strip_children::left_bit);
    coder.put(tree.children[v] & strip_children::right_bit);
  }
  return coder.finish_bits();
}

// Zaks: preorder of the completed tree, 1 for a node, 0 for each missing child.
std::size_t zaks_bits(const TreeShape& shape, std::size_t* raw) {
  ArithmeticBits coder;
  std::vector<int32_t> stack;
  *raw = 0;
  for (uint32_t root : shape.roots) {
    stack.push_back(int32_t(root));
    while (!stack.empty()) {
      const int32_t v = stack.back();
      stack.pop_back();
      ++*raw;
      coder.put(v != kNone);
      if (v == kNone) continue;
      stack.push_back(shape.right[v]);  // visited after the whole left subtree
      stack.push_back(shape.left[v]);
    }
  }
  return coder.finish_bits();
}

}  // namespace

std::vector<uint32_t> strip_node_order(const StripTree& tree, StripNodeOrder order) {
  return node_order(tree_shape(tree), order);
}

SeparateStreamSizes separate_stream_sizes(const StripTree& tree) {
  const TreeShape shape = tree_shape(tree);
  const std::vector<uint32_t> pre = node_order(shape, StripNodeOrder::Preorder);
  const std::vector<uint32_t> post = node_order(shape, StripNodeOrder::Postorder);
  SeparateStreamSizes s;
  s.tree_zaks_preorder = zaks_bits(shape, &s.raw_zaks);
  s.tree_letters_preorder = letters_bits(tree, pre);
  s.tree_letters_postorder = letters_bits(tree, post);
  s.raw_letters = 2 * tree.num_nodes();
  // Huffman of the lengths alone: the HC coder's symbols 4 s + (b_l b_r) with
  // every child code 0 are the lengths, one to one.
  const detail::CodedNodes huffman =
      detail::encode_nodes_huffman(tree.lengths, std::vector<uint8_t>(tree.num_nodes(), strip_children::E));
  s.lengths_huffman_preorder = huffman.payload_bits;
  s.lengths_huffman_table = huffman.table_bits;
  s.lengths_preorder = unary_lengths_bits(tree, pre);
  s.lengths_inorder = unary_lengths_bits(tree, node_order(shape, StripNodeOrder::Inorder));
  s.lengths_postorder = unary_lengths_bits(tree, post);
  s.lengths_level_order = unary_lengths_bits(tree, node_order(shape, StripNodeOrder::LevelOrder));
  for (uint32_t length : tree.lengths) s.raw_unary_lengths += length;
  return s;
}

}  // namespace surfvol
