// Tree-first transmission with offsets into the legal strip lengths (thesis
// 4.3.4, Table 4.3): the legal set of every node from its subtrees' sizes, in
// one postorder pass, and the two codes of the (children, offset) pairs.
#include "connectivity/node_coders.h"
#include "connectivity/range_coder.h"
#include "connectivity/strip_decoders.h"
#include "connectivity/strip_traversal.h"
#include "surfvol/connectivity_streams.h"

namespace surfvol {
LegalLengths legal_lengths(const StripTree& tree) {
  const std::vector<uint32_t> post = strip_node_order(tree, StripNodeOrder::Postorder);  // validates
  LegalLengths out{std::vector<uint32_t>(tree.num_nodes()), std::vector<uint32_t>(tree.num_nodes())};
  // Postorder evaluation: a node's finished subtrees are on top of the stack, right above left.
  std::vector<detail::SubtreeCounts> stack;
  std::vector<bool> root_of_closed(tree.num_nodes(), false);
  std::size_t start = 0;
  for (const StripTree::Component& c : tree.components) {
    root_of_closed[start] = c.closed;
    start += c.nodes;
  }
  for (uint32_t v : post) {
    const uint8_t c = tree.children[v];
    const bool split = (c & strip_children::right_bit) && detail::find_split(tree, v) != nullptr;
    detail::SubtreeCounts left, right;
    if ((c & strip_children::right_bit) && !split) {
      right = stack.back();
      stack.pop_back();
    }
    if (c & strip_children::left_bit) {
      left = stack.back();
      stack.pop_back();
    }
    // Largest s with boundary_after(s) >= 3 (Theorem 4.2 (i)).
    const int64_t max = detail::boundary_after(0, left, right, split) - 3;
    const uint32_t s = tree.lengths[v];
    if (root_of_closed[v]) {  // must leave exactly the removed triangle's 3 edges: s = max
      out.count[v] = 1;
      out.offset[v] = 0;
    } else if (c == strip_children::L) {  // odd
      out.count[v] = uint32_t((max + 1) / 2);
      out.offset[v] = (s - 1) / 2;
    } else if (c == strip_children::R) {  // 1 or even
      out.count[v] = uint32_t(1 + max / 2);
      out.offset[v] = s == 1 ? 0 : s / 2;
    } else {
      out.count[v] = uint32_t(max);
      out.offset[v] = s - 1;
    }
    stack.push_back({1 + left.nodes + right.nodes, s + left.triangles + right.triangles,
                     left.splits + right.splits + (split ? 1 : 0)});
  }
  return out;
}

TreeFirstSizes tree_first_sizes(const StripTree& tree) {
  const LegalLengths legal = legal_lengths(tree);
  const std::vector<uint32_t> post = strip_node_order(tree, StripNodeOrder::Postorder);
  TreeFirstSizes sizes;
  detail::RangeEncoder rc;
  detail::HistoryModel m;
  auto put = [&](bool bit) {
    rc.encode(m.model(), bit);
    m.push(bit);
  };
  std::vector<uint32_t> symbols(post.size());  // offset + 1 as the "length" of an HC symbol
  std::vector<uint8_t> children(post.size());
  for (std::size_t i = 0; i < post.size(); ++i) {
    const uint32_t v = post[i], count = legal.count[v], offset = legal.offset[v];
    const uint8_t c = tree.children[v];
    put(c & strip_children::left_bit);
    put(c & strip_children::right_bit);
    // Truncated unary: offset ones, then a zero unless it is the last legal value.
    for (uint32_t k = 0; k < offset; ++k) put(true);
    if (offset + 1 < count) put(false);
    sizes.one_choice += count == 1;
    sizes.two_choices += count == 2;
    symbols[i] = offset + 1;
    children[i] = c;
  }
  sizes.arithmetic = 8 * rc.finish().size();
  const detail::CodedNodes huffman = detail::encode_nodes_huffman(symbols, children);
  sizes.huffman = huffman.payload_bits;
  sizes.huffman_table = huffman.table_bits;
  return sizes;
}

}  // namespace surfvol
