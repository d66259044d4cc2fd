// Separate tree and strip-length streams (thesis 4.3.1, 4.3.3, Table 4.2):
// the tree's shape from its child bits or its Zaks sequence, the four
// traversals, each stream coded on its own, and the Separate coder that
// sends one tree stream and one length stream and reads them back.
#include <algorithm>
#include <string>
#include <utility>

#include "connectivity/bit_io.h"
#include "connectivity/node_coders.h"
#include "connectivity/range_coder.h"
#include "connectivity/strip_traversal.h"
#include "connectivity/tree_shape.h"
#include "surfvol/connectivity_streams.h"
#include "surfvol/errors.h"

namespace surfvol {
namespace {

using detail::kNoChild;
using detail::node_order;
using detail::shape_of;
using detail::TreeNodes;
using detail::TreeShape;

using detail::HistoryBitReader;
using detail::HistoryBitWriter;

// The lengths in `order` (node numbers of the sequence), each in unary: s - 1 ones and a zero.
std::vector<uint8_t> unary_lengths(std::span<const uint32_t> lengths, const std::vector<uint32_t>& order) {
  HistoryBitWriter coder;
  for (uint32_t v : order)
    for (uint32_t k = 0; k < lengths[v]; ++k) coder.put(k + 1 < lengths[v]);
  return coder.finish();
}

std::vector<uint8_t> child_letters(std::span<const uint8_t> children) {
  HistoryBitWriter coder;
  for (uint8_t c : children) {
    coder.put(c & strip_children::left_bit);
    coder.put(c & strip_children::right_bit);
  }
  return coder.finish();
}

// Zaks: preorder of the completed tree, 1 for a node, 0 for each missing
// child (also a split's right child). `raw` counts the symbols.
std::vector<uint8_t> zaks_sequence(const TreeShape& shape, std::size_t* raw = nullptr) {
  HistoryBitWriter coder;
  std::vector<int32_t> stack;
  std::size_t symbols = 0;
  for (uint32_t root : shape.roots) {
    stack.push_back(int32_t(root));
    while (!stack.empty()) {
      const int32_t v = stack.back();
      stack.pop_back();
      ++symbols;
      coder.put(v != kNoChild);
      if (v == kNoChild) continue;
      stack.push_back(shape.right[v]);  // visited after the whole left subtree
      stack.push_back(shape.left[v]);
    }
  }
  if (raw) *raw = symbols;
  return coder.finish();
}

// The Separate coder's payload:
//   byte    tree code (StripTreeCode) << 4 | length order (StripNodeOrder)
//   varint  tree stream bytes, the tree stream, then the length stream (to the end)
struct SeparateStreams {
  std::vector<uint8_t> tree, lengths;
};

SeparateStreams separate_streams(const detail::StripSequence& s, const std::vector<StripTree::Component>& components,
                                 StripTraversal traversal, StripTreeCode tree_code, StripNodeOrder length_order) {
  const TreeNodes nodes = detail::tree_nodes(s.children, s.splits, components, traversal);
  const TreeShape shape = shape_of(nodes);
  SeparateStreams out;
  out.tree = tree_code == StripTreeCode::Zaks ? zaks_sequence(shape) : child_letters(s.children);
  out.lengths = unary_lengths(s.lengths, node_order(shape, length_order));
  return out;
}

// Reads both streams whole when it is made (the lengths' order needs the
// whole tree), then hands the nodes to the decoder in stream order.
class SeparateNodeReader final : public detail::StripNodeReader {
 public:
  SeparateNodeReader(std::span<const uint8_t> payload, const detail::StripStreamLayout& layout)
      : traversal_(layout.traversal) {
    detail::ByteReader r(payload);
    const uint8_t codes = r.byte("separate streams' codes");
    if ((codes >> 4) > uint8_t(StripTreeCode::Zaks) || (codes & 15) > uint8_t(StripNodeOrder::LevelOrder))
      r.fail("separate streams' codes", "unknown tree code or length order " + std::to_string(codes));
    const auto tree_code = StripTreeCode(codes >> 4);
    if (tree_code == StripTreeCode::Zaks && traversal_ != StripTraversal::Preorder)
      r.fail("separate streams' codes", "a Zaks sequence is in preorder, the stream is in postorder");
    const uint64_t tree_size = r.varint("tree stream size");
    if (tree_size > r.remaining()) r.fail("tree stream size", std::to_string(tree_size) + " bytes, " +
                                                                   std::to_string(r.remaining()) + " follow");
    const std::span<const uint8_t> tree_bytes = r.bytes(std::size_t(tree_size), "tree stream");
    const std::span<const uint8_t> length_bytes = r.bytes(r.remaining(), "length stream");
    // Each node takes 2 decisions of the tree stream and the triangles one
    // each of the length stream: check before allocating.
    const std::size_t n = layout.num_nodes;
    std::size_t closed = 0;
    for (const StripTree::Component& c : layout.components) closed += c.closed;
    const std::size_t strip_triangles = layout.num_triangles - closed;
    if (2 * uint64_t(n) > detail::max_decisions(tree_size) ||
        uint64_t(strip_triangles) > detail::max_decisions(length_bytes.size()))
      r.fail("tree stream size", std::to_string(n) + " nodes and " + std::to_string(strip_triangles) +
                                     " triangles cannot fit streams of " + std::to_string(tree_size) + " and " +
                                     std::to_string(length_bytes.size()) + " bytes");

    children_.assign(n, strip_children::E);
    const TreeNodes nodes = detail::tree_nodes(children_, layout.splits, layout.components, traversal_);
    HistoryBitReader tree(tree_bytes);
    const TreeShape shape = tree_code == StripTreeCode::Zaks ? read_zaks(tree, nodes) : read_letters(tree, nodes);
    if (tree.exhausted()) detail::fail_node(traversal_, n - 1, "the tree stream ends inside the tree");
    read_lengths(length_bytes, node_order(shape, StripNodeOrder(codes & 15)), strip_triangles);
  }

  detail::StripNodeSymbol next(std::size_t index, std::size_t max_length) override {
    if (lengths_[index] > max_length)
      detail::fail_node(traversal_, index, "strip length " + std::to_string(lengths_[index]) + " above " +
                                               std::to_string(max_length) + " (triangles left)");
    return {lengths_[index], children_[index]};
  }

 private:
  StripTraversal traversal_;
  std::vector<uint8_t> children_;
  std::vector<uint32_t> lengths_;

  TreeShape read_letters(HistoryBitReader& bits, const TreeNodes& nodes) {
    for (uint8_t& c : children_) {
      const bool left = bits.get();
      const bool right = bits.get();
      c = uint8_t((left ? strip_children::left_bit : 0) | (right ? strip_children::right_bit : 0));
    }
    return shape_of(nodes);
  }

  // Preorder numbers the nodes as the 1s come; a split's right child is a 0.
  TreeShape read_zaks(HistoryBitReader& bits, const TreeNodes& nodes) {
    const std::size_t n = children_.size();
    TreeShape shape{std::vector<int32_t>(n, kNoChild), std::vector<int32_t>(n, kNoChild), {}};
    struct Slot {
      int32_t parent;  // kNoChild for the root
      bool right;
    };
    std::vector<Slot> stack;
    std::size_t next = 0;
    for (const StripTree::Component& c : *nodes.components) {
      const std::size_t end = next + c.nodes;
      shape.roots.push_back(uint32_t(next));
      stack.push_back({kNoChild, false});
      while (!stack.empty()) {
        const Slot slot = stack.back();
        stack.pop_back();
        const bool node = bits.get();
        if (slot.parent == kNoChild && !node) detail::fail_node(traversal_, next, "an empty component tree");
        if (!node) continue;
        if (next == end || bits.exhausted())
          detail::fail_node(traversal_, end - 1, "the component's tree has more than its " +
                                                     std::to_string(c.nodes) + " nodes");
        const auto v = int32_t(next++);
        if (slot.parent != kNoChild) {
          (slot.right ? shape.right : shape.left)[std::size_t(slot.parent)] = v;
          children_[std::size_t(slot.parent)] |= slot.right ? strip_children::right_bit : strip_children::left_bit;
        }
        if (nodes.split[std::size_t(v)]) children_[std::size_t(v)] |= strip_children::right_bit;
        stack.push_back({v, true});  // after the whole left subtree
        stack.push_back({v, false});
      }
      if (next != end)
        detail::fail_node(traversal_, next - 1, "the component's tree has " + std::to_string(next + c.nodes - end) +
                                                    " nodes, not " + std::to_string(c.nodes));
    }
    for (std::size_t v = 0; v < n; ++v)
      if (nodes.split[v] && shape.right[v] != kNoChild) detail::fail_node(traversal_, v, "a split with a right subtree");
    detail::check_splits(nodes);
    return shape;
  }

  void read_lengths(std::span<const uint8_t> bytes, const std::vector<uint32_t>& order, std::size_t triangles) {
    lengths_.assign(children_.size(), 0);
    HistoryBitReader bits(bytes);
    std::size_t left = triangles;  // for the nodes from here on, at least 1 each
    for (std::size_t k = 0; k < order.size(); ++k) {
      const std::size_t max_length = left - (order.size() - 1 - k);
      uint32_t length = 1;
      while (bits.get()) {
        if (++length > max_length || bits.exhausted())
          detail::fail_node(traversal_, order[k], "strip length above " + std::to_string(max_length) +
                                                      " (the header's triangles)");
      }
      lengths_[order[k]] = length;
      left -= length;
    }
    if (left != 0)
      detail::fail_node(traversal_, order.back(), "the lengths leave " + std::to_string(left) +
                                                      " of the header's triangles without a strip");
    if (bits.exhausted()) detail::fail_node(traversal_, order.back(), "the length stream ends inside this node");
  }
};

}  // namespace

namespace detail {

CodedNodes encode_nodes_separate(const StripSequence& s, const std::vector<StripTree::Component>& components,
                                 const ConnectivityStreamOptions& options) {
  if (options.tree_code == StripTreeCode::Zaks && options.traversal != StripTraversal::Preorder)
    throw InvalidInput("a Zaks tree code needs the preorder traversal (it is the preorder of the completed tree)");
  if (options.tree_code > StripTreeCode::Zaks || options.length_order > StripNodeOrder::LevelOrder)
    throw InvalidInput("unknown tree code or length order");
  const SeparateStreams streams = separate_streams(s, components, options.traversal, options.tree_code,
                                                   options.length_order);
  ByteWriter w;
  w.byte(uint8_t(uint8_t(options.tree_code) << 4 | uint8_t(options.length_order)));
  w.varint(streams.tree.size());
  w.append(streams.tree);
  w.append(streams.lengths);
  return payload_only(std::move(w.bytes));
}

std::unique_ptr<StripNodeReader> separate_node_reader(std::span<const uint8_t> payload, const StripStreamLayout& layout) {
  return std::make_unique<SeparateNodeReader>(payload, layout);
}

}  // namespace detail

std::vector<uint32_t> strip_node_order(const StripTree& tree, StripNodeOrder order) {
  validate_strip_tree(tree);
  const detail::StripSequence pre = detail::strip_sequence(tree, StripTraversal::Preorder);
  return node_order(shape_of(detail::tree_nodes(pre.children, pre.splits, tree.components, StripTraversal::Preorder)), order);
}

SeparateStreamSizes separate_stream_sizes(const StripTree& tree) {
  validate_strip_tree(tree);
  const detail::StripSequence pre = detail::strip_sequence(tree, StripTraversal::Preorder);
  const detail::StripSequence post = detail::strip_sequence(tree, StripTraversal::Postorder);
  const TreeShape shape = shape_of(detail::tree_nodes(pre.children, pre.splits, tree.components, StripTraversal::Preorder));
  SeparateStreamSizes s;
  s.tree_zaks_preorder = 8 * zaks_sequence(shape, &s.raw_zaks).size();
  s.tree_letters_preorder = 8 * child_letters(pre.children).size();
  s.tree_letters_postorder = 8 * child_letters(post.children).size();
  s.raw_letters = 2 * tree.num_nodes();
  // Huffman of the lengths alone: the HC coder's symbols 4 s + (b_l b_r) with
  // every child code 0 are the lengths, one to one.
  const detail::CodedNodes huffman =
      detail::encode_nodes_huffman(tree.lengths, std::vector<uint8_t>(tree.num_nodes(), strip_children::E));
  s.lengths_huffman_preorder = huffman.payload_bits;
  s.lengths_huffman_table = huffman.table_bits;
  const auto lengths_bits = [&](StripNodeOrder order) { return 8 * unary_lengths(pre.lengths, node_order(shape, order)).size(); };
  s.lengths_preorder = lengths_bits(StripNodeOrder::Preorder);
  s.lengths_inorder = lengths_bits(StripNodeOrder::Inorder);
  s.lengths_postorder = lengths_bits(StripNodeOrder::Postorder);
  s.lengths_level_order = lengths_bits(StripNodeOrder::LevelOrder);
  for (uint32_t length : tree.lengths) s.raw_unary_lengths += length;
  return s;
}

}  // namespace surfvol
