// Tree-first transmission with offsets into the legal strip lengths (thesis
// 4.3.4, Table 4.3), as the stream coder TreeFirst (postorder only): every
// node sends its two child bits, then the offset of its length in the set
// Theorem 4.2 leaves legal given its subtrees, in truncated unary, all
// through the F&AC range coder and its history contexts.
//
// In postorder a node's subtrees come before it, so encoder and decoder keep
// the same stack of subtree sizes (n, t, splits) and find the same set. The
// decoder checks everything it relies on (a subtree for every child bit, a
// non-empty set, the length within the triangles left) and names the node
// otherwise; the postorder decoder then checks the rest as for any coder.
#include <algorithm>

#include "connectivity/legal_sets.h"
#include "connectivity/node_coders.h"
#include "connectivity/range_coder.h"
#include "connectivity/strip_decoders.h"
#include "connectivity/strip_traversal.h"
#include "surfvol/connectivity_streams.h"
#include "surfvol/errors.h"

namespace surfvol {
namespace detail {
namespace {

class TreeFirstNodeReader final : public StripNodeReader {
 public:
  TreeFirstNodeReader(std::span<const uint8_t> payload, const StripStreamLayout& layout, bool no_valence_three)
      : rc_(payload), layout_(layout.components, layout.splits), no_valence_three_(no_valence_three) {}

  StripNodeSymbol next(std::size_t index, std::size_t max_length) override {
    constexpr StripTraversal order = StripTraversal::Postorder;
    if (layout_.starts_component(index)) subtrees_.new_component();
    const bool left = bit(), right = bit();
    const auto c = uint8_t((left ? strip_children::left_bit : 0) | (right ? strip_children::right_bit : 0));
    LegalSet set;
    if (!subtrees_.open(c, right && layout_.is_split(index), layout_.closed_root(index), set))
      fail_node(order, index, "a child bit names a submesh that was not decoded");
    set.no_valence_three = no_valence_three_;
    const uint32_t count = set.count();
    if (count == 0) fail_node(order, index, "no strip length is legal here (Theorem 4.2 (i))");
    uint32_t offset = 0;
    while (offset + 1 < count && bit()) {
      ++offset;
      if (rc_.exhausted()) break;  // a run of ones past the input: bounded by the payload
    }
    const uint32_t length = set.length(offset);
    if (rc_.exhausted()) fail_node(order, index, "the tree-first payload ends inside this node");
    if (length > max_length)
      fail_node(order, index, "strip length " + std::to_string(length) + " above " + std::to_string(max_length) +
                                  " (triangles left)");
    subtrees_.close(length);
    return {length, c};
  }

 private:
  RangeDecoder rc_;
  HistoryModel m_;
  PostorderLayout layout_;
  SubtreeStack subtrees_;
  bool no_valence_three_;

  bool bit() {
    const bool b = rc_.decode(m_.model());
    m_.push(b);
    return b;
  }
};

// Visits the nodes of a valid postorder sequence with their legal sets.
template <class Visit>
void for_each_legal_set(const StripSequence& post, const std::vector<StripTree::Component>& components, Visit visit) {
  PostorderLayout layout(components, post.splits);
  SubtreeStack subtrees;
  for (std::size_t i = 0; i < post.lengths.size(); ++i) {
    if (layout.starts_component(i)) subtrees.new_component();
    const uint8_t c = post.children[i];
    LegalSet set;
    subtrees.open(c, (c & strip_children::right_bit) && layout.is_split(i), layout.closed_root(i), set);  // valid tree
    visit(i, set);
    subtrees.close(post.lengths[i]);
  }
}

// "pre" of tree_first_sizes: the child bits in preorder, then the offsets
// in preorder within the sets known top-down (connectivity_streams.h).
// Every node's bound is min over its ancestors y (and itself) of the slack
// n_y - 1 - 2 splits_y - sum over the lengths sent in y's subtree of
// (s - 1), plus 1. Each length sent lowers the slack of the whole ancestor
// path by the same amount, so the path is a stack with a running total D
// and prefix minima: O(1) per node.
struct PreorderTreeFirst {
  std::size_t bits = 0, one_choice = 0;
};

PreorderTreeFirst preorder_tree_first(const StripTree& tree) {
  const std::size_t n = tree.num_nodes();
  // Subtree sizes and splits from the postorder (children before parents).
  const std::vector<uint32_t> post = strip_node_order(tree, StripNodeOrder::Postorder);
  std::vector<uint8_t> is_split(n, 0);
  for (const StripTree::Split& sp : tree.splits) is_split[sp.node] = 1;
  std::vector<uint32_t> size(n, 1), splits(n, 0);
  for (const uint32_t x : post) {
    splits[x] = is_split[x];
    uint32_t next = x + 1;
    if (tree.children[x] & strip_children::left_bit) {
      size[x] += size[next];
      splits[x] += splits[next];
      next += size[next];
    }
    if ((tree.children[x] & strip_children::right_bit) && !is_split[x]) {
      size[x] += size[next];
      splits[x] += splits[next];
    }
  }
  RangeEncoder rc;
  HistoryModel m;
  auto put = [&](bool bit) {
    rc.encode(m.model(), bit);
    m.push(bit);
  };
  for (std::size_t x = 0; x < n; ++x) {
    put(tree.children[x] & strip_children::left_bit);
    put(tree.children[x] & strip_children::right_bit);
  }
  struct Ancestor {
    std::size_t end;  // one past the subtree (preorder)
    int64_t stored;   // slack + D at the push
    int64_t min;      // minimum of stored down to here
  };
  std::vector<Ancestor> path;
  int64_t sent = 0;  // D: sum of (s - 1) over the lengths sent
  PreorderTreeFirst out;
  for (std::size_t x = 0; x < n; ++x) {
    while (!path.empty() && path.back().end <= x) path.pop_back();
    const int64_t own = int64_t(size[x]) - 1 - 2 * int64_t(splits[x]);
    const int64_t slack = std::min(own, path.empty() ? own : path.back().min - sent);
    LegalSet set{tree.children[x], 1 + slack, false};
    const uint32_t count = set.count(), length = tree.lengths[x];
    const uint32_t offset = set.offset(length);
    if (count == 0 || offset >= count || set.length(offset) != length)
      throw InvalidInput("strip tree node " + std::to_string(x) + " (preorder): length " + std::to_string(length) +
                         " outside the set known top-down");
    out.one_choice += count == 1;
    for (uint32_t k = 0; k < offset; ++k) put(true);
    if (offset + 1 < count) put(false);
    const int64_t stored = own + sent;
    path.push_back({x + size[x], stored, path.empty() ? stored : std::min(stored, path.back().min)});
    sent += int64_t(length) - 1;
  }
  out.bits = 8 * rc.finish().size();
  return out;
}

}  // namespace

CodedNodes encode_nodes_tree_first(const StripSequence& post, const std::vector<StripTree::Component>& components,
                                   bool no_valence_three) {
  RangeEncoder rc;
  HistoryModel m;
  auto put = [&](bool bit) {
    rc.encode(m.model(), bit);
    m.push(bit);
  };
  for_each_legal_set(post, components, [&](std::size_t i, LegalSet set) {
    set.no_valence_three = no_valence_three;
    put(set.children & strip_children::left_bit);
    put(set.children & strip_children::right_bit);
    const uint32_t offset = set.offset(post.lengths[i]), count = set.count();
    if (offset >= count)
      throw InvalidInput("strip tree node " + std::to_string(i) + " (postorder) has length " +
                         std::to_string(post.lengths[i]) + ", which needs a valence-3 vertex");
    for (uint32_t k = 0; k < offset; ++k) put(true);
    if (offset + 1 < count) put(false);  // truncated unary: no end mark after the last legal value
  });
  return payload_only(rc.finish());
}

std::unique_ptr<StripNodeReader> tree_first_node_reader(std::span<const uint8_t> payload, const StripStreamLayout& layout,
                                                        bool no_valence_three) {
  return std::make_unique<TreeFirstNodeReader>(payload, layout, no_valence_three);
}

}  // namespace detail

LegalLengths legal_lengths(const StripTree& tree) {
  validate_strip_tree(tree);
  const detail::StripSequence post = detail::strip_sequence(tree, StripTraversal::Postorder);
  const std::vector<uint32_t> preorder_index = strip_node_order(tree, StripNodeOrder::Postorder);
  LegalLengths out{std::vector<uint32_t>(tree.num_nodes()), std::vector<uint32_t>(tree.num_nodes())};
  detail::for_each_legal_set(post, tree.components, [&](std::size_t i, const detail::LegalSet& set) {
    out.count[preorder_index[i]] = set.count();
    out.offset[preorder_index[i]] = set.offset(post.lengths[i]);
  });
  return out;
}

TreeFirstSizes tree_first_sizes(const StripTree& tree) {
  validate_strip_tree(tree);
  const detail::StripSequence post = detail::strip_sequence(tree, StripTraversal::Postorder);
  TreeFirstSizes sizes;
  std::vector<uint32_t> symbols(post.lengths.size());  // offset + 1 as the "length" of an HC symbol
  detail::for_each_legal_set(post, tree.components, [&](std::size_t i, const detail::LegalSet& set) {
    const uint32_t count = set.count();
    sizes.one_choice += count == 1;
    sizes.two_choices += count == 2;
    symbols[i] = set.offset(post.lengths[i]) + 1;
  });
  sizes.arithmetic = detail::encode_nodes_tree_first(post, tree.components, false).payload_bits;
  const detail::PreorderTreeFirst pre = detail::preorder_tree_first(tree);
  sizes.preorder_arithmetic = pre.bits;
  sizes.preorder_one_choice = pre.one_choice;
  const detail::CodedNodes huffman = detail::encode_nodes_huffman(symbols, post.children);
  sizes.huffman = huffman.payload_bits;
  sizes.huffman_table = huffman.table_bits;
  return sizes;
}

std::size_t tree_first_bits_without_valence_three(const StripTree& tree) {
  validate_strip_tree(tree);
  const detail::StripSequence post = detail::strip_sequence(tree, StripTraversal::Postorder);
  return detail::encode_nodes_tree_first(post, tree.components, true).payload_bits;
}

}  // namespace surfvol
