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
#include <optional>
#include <string>

#include "connectivity/legal_sets.h"
#include "connectivity/node_coders.h"
#include "connectivity/range_coder.h"
#include "connectivity/strip_decoders.h"
#include "connectivity/strip_traversal.h"
#include "connectivity/tree_shape.h"
#include "surfvol/connectivity_streams.h"
#include "surfvol/errors.h"

namespace surfvol {
namespace detail {
namespace {

// An offset among `count` legal lengths in truncated unary: no end mark
// after the last one.
void put_offset(HistoryBitWriter& bits, uint32_t offset, uint32_t count) {
  for (uint32_t k = 0; k < offset; ++k) bits.put(true);
  if (offset + 1 < count) bits.put(false);
}

// A node's length from its offset in `set` (as put_offset writes it);
// names the node if the set is empty (`rule` says why), the payload ends or
// the length is above the triangles left.
uint32_t read_length(const LegalSet& set, HistoryBitReader& bits, StripTraversal order, std::size_t index,
                     std::size_t max_length, const char* rule) {
  const uint32_t count = set.count();
  if (count == 0) fail_node(order, index, std::string("no strip length is legal here (") + rule + ")");
  uint32_t offset = 0;
  while (offset + 1 < count && bits.get()) {
    ++offset;
    if (bits.exhausted()) break;  // a run of ones past the input: bounded by the payload
  }
  const uint32_t length = set.length(offset);
  if (bits.exhausted()) fail_node(order, index, "the tree-first payload ends inside this node");
  if (length > max_length)
    fail_node(order, index, "strip length " + std::to_string(length) + " above " + std::to_string(max_length) +
                                " (triangles left)");
  return length;
}

class TreeFirstNodeReader final : public StripNodeReader {
 public:
  TreeFirstNodeReader(std::span<const uint8_t> payload, const StripStreamLayout& layout, bool no_valence_three)
      : bits_(payload), layout_(layout.components, layout.splits), no_valence_three_(no_valence_three) {}

  StripNodeSymbol next(std::size_t index, std::size_t max_length) override {
    constexpr StripTraversal order = StripTraversal::Postorder;
    if (layout_.starts_component(index)) subtrees_.new_component();
    const bool left = bits_.get(), right = bits_.get();
    const auto c = uint8_t((left ? strip_children::left_bit : 0) | (right ? strip_children::right_bit : 0));
    LegalSet set;
    if (!subtrees_.open(c, right && layout_.is_split(index), layout_.closed_root(index), set))
      fail_node(order, index, "a child bit names a submesh that was not decoded");
    set.no_valence_three = no_valence_three_;
    const uint32_t length = read_length(set, bits_, order, index, max_length, "Theorem 4.2 (i)");
    subtrees_.close(length);
    return {length, c};
  }

 private:
  HistoryBitReader bits_;
  PostorderLayout layout_;
  SubtreeStack subtrees_;
  bool no_valence_three_;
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

// Tree first in preorder (the "pre" of tree_first_sizes and the TreeFirst
// coder in preorder streams): the child bits of every node in preorder,
// then the offsets in preorder within the sets known top-down
// (connectivity_streams.h), all through one coder and history. Every
// node's bound is min over its ancestors y (and itself) of the slack
// n_y - 1 - 2 splits_y - sum over the lengths sent in y's subtree of
// (s - 1), plus 1. Each length sent lowers the slack of the whole ancestor
// path by the same amount, so the path is a stack with a running total D
// and prefix minima: O(1) per node.
class TopDownSets {
 public:
  // Node and split counts of every subtree from the preorder shape.
  TopDownSets(const TreeShape& shape, const std::vector<bool>& split)
      : size_(shape.left.size(), 1), splits_(shape.left.size(), 0) {
    for (std::size_t x = size_.size(); x-- > 0;) {  // children come after their parent
      splits_[x] = split[x];
      for (const int32_t c : {shape.left[x], shape.right[x]})
        if (c != kNoChild) {
          size_[x] += size_[std::size_t(c)];
          splits_[x] += splits_[std::size_t(c)];
        }
    }
  }

  // The set of node x (preorder), after every node before it was sent.
  LegalSet at(std::size_t x, uint8_t children) {
    while (!path_.empty() && path_.back().end <= x) path_.pop_back();
    own_ = int64_t(size_[x]) - 1 - 2 * int64_t(splits_[x]);
    const int64_t slack = std::min(own_, path_.empty() ? own_ : path_.back().min - sent_);
    return {children, 1 + slack, false};
  }
  void sent(std::size_t x, uint32_t length) {
    const int64_t stored = own_ + sent_;
    path_.push_back({x + size_[x], stored, path_.empty() ? stored : std::min(stored, path_.back().min)});
    sent_ += int64_t(length) - 1;
  }

 private:
  struct Ancestor {
    std::size_t end;  // one past the subtree (preorder)
    int64_t stored;   // slack + D at the push
    int64_t min;      // minimum of stored down to here
  };
  std::vector<uint32_t> size_, splits_;
  std::vector<Ancestor> path_;
  int64_t sent_ = 0;  // D: sum of (s - 1) over the lengths sent
  int64_t own_ = 0;
};

class TreeFirstPreorderReader final : public StripNodeReader {
 public:
  // Reads the whole tree: the sets need every subtree's size.
  TreeFirstPreorderReader(std::span<const uint8_t> payload, const StripStreamLayout& layout)
      : bits_(payload), children_(layout.num_nodes) {
    for (uint8_t& c : children_) {
      const bool left = bits_.get(), right = bits_.get();
      c = uint8_t((left ? strip_children::left_bit : 0) | (right ? strip_children::right_bit : 0));
    }
    if (bits_.exhausted()) fail_node(kOrder, layout.num_nodes - 1, "the tree-first payload ends inside the tree");
    const TreeNodes nodes = tree_nodes(children_, layout.splits, layout.components, kOrder);
    sets_.emplace(shape_of(nodes), nodes.split);
  }

  StripNodeSymbol next(std::size_t index, std::size_t max_length) override {
    const uint32_t length = read_length(sets_->at(index, children_[index]), bits_, kOrder, index, max_length,
                                        "Theorem 4.2 (i) at an ancestor");
    sets_->sent(index, length);
    return {length, children_[index]};
  }

 private:
  static constexpr StripTraversal kOrder = StripTraversal::Preorder;
  HistoryBitReader bits_;
  std::vector<uint8_t> children_;
  std::optional<TopDownSets> sets_;
};

}  // namespace

CodedNodes encode_nodes_tree_first(const StripSequence& post, const std::vector<StripTree::Component>& components,
                                   bool no_valence_three) {
  HistoryBitWriter bits;
  for_each_legal_set(post, components, [&](std::size_t i, LegalSet set) {
    set.no_valence_three = no_valence_three;
    bits.put(set.children & strip_children::left_bit);
    bits.put(set.children & strip_children::right_bit);
    const uint32_t offset = set.offset(post.lengths[i]), count = set.count();
    if (offset >= count)
      throw InvalidInput("strip tree node " + std::to_string(i) + " (postorder) has length " +
                         std::to_string(post.lengths[i]) + ", which needs a valence-3 vertex");
    put_offset(bits, offset, count);
  });
  return payload_only(bits.finish());
}

CodedNodes encode_nodes_tree_first_preorder(const StripSequence& pre, const std::vector<StripTree::Component>& components,
                                            std::size_t* one_choice) {
  HistoryBitWriter bits;
  for (const uint8_t c : pre.children) {
    bits.put(c & strip_children::left_bit);
    bits.put(c & strip_children::right_bit);
  }
  const TreeNodes nodes = tree_nodes(pre.children, pre.splits, components, StripTraversal::Preorder);
  TopDownSets sets(shape_of(nodes), nodes.split);
  std::size_t free = 0;
  for (std::size_t x = 0; x < pre.lengths.size(); ++x) {
    const LegalSet set = sets.at(x, pre.children[x]);
    const uint32_t count = set.count(), length = pre.lengths[x];
    const uint32_t offset = set.offset(length);
    if (count == 0 || offset >= count || set.length(offset) != length)
      throw InvalidInput("strip tree node " + std::to_string(x) + " (preorder): length " + std::to_string(length) +
                         " outside the set known top-down");
    free += count == 1;
    put_offset(bits, offset, count);
    sets.sent(x, length);
  }
  if (one_choice) *one_choice = free;
  return payload_only(bits.finish());
}

std::unique_ptr<StripNodeReader> tree_first_preorder_node_reader(std::span<const uint8_t> payload,
                                                                 const StripStreamLayout& layout) {
  return std::make_unique<TreeFirstPreorderReader>(payload, layout);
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
  sizes.preorder_arithmetic = detail::encode_nodes_tree_first_preorder(
      detail::strip_sequence(tree, StripTraversal::Preorder), tree.components, &sizes.preorder_one_choice).payload_bits;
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
