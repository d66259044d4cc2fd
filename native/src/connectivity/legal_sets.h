// Internal: the strip lengths Theorem 4.2 leaves legal at a node once its
// subtrees are known (thesis 4.3.4), and the postorder bookkeeping that finds
// them. Shared by the tree-first coder (tree_first_code.cpp) and the
// context-modelled coder (context_code.cpp): in postorder a node's subtrees
// come before it, so encoder and decoder keep the same stack and find the
// same set.
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

#include "connectivity/strip_decoders.h"

namespace surfvol::detail {

// The legal lengths at one node: how many there are, and the offset <-> length maps.
struct LegalSet {
  uint8_t children = 0;
  int64_t max = 0;  // largest length Theorem 4.2 (i) allows
  bool closed_root = false;
  bool no_valence_three = false;  // 4.3.6: L-nodes only 1, R-nodes only 1 or 2

  uint32_t count() const {
    if (max < 1) return 0;
    if (closed_root) return 1;  // must leave exactly the removed triangle's 3 edges: s = max
    if (children == strip_children::L) return no_valence_three ? 1 : uint32_t((max + 1) / 2);  // odd
    if (children == strip_children::R) return std::min<uint32_t>(no_valence_three ? 2 : UINT32_MAX, uint32_t(1 + max / 2));
    return uint32_t(max);
  }
  uint32_t offset(uint32_t s) const {
    if (closed_root) return 0;
    if (children == strip_children::L) return (s - 1) / 2;
    if (children == strip_children::R) return s == 1 ? 0 : s / 2;
    return s - 1;
  }
  uint32_t length(uint32_t offset) const {
    if (closed_root) return uint32_t(max);
    if (children == strip_children::L) return 2 * offset + 1;
    if (children == strip_children::R) return offset == 0 ? 1 : 2 * offset;
    return offset + 1;
  }
};

// A finished subtree: its sizes, and its root's length and children.
struct SubtreeEntry : SubtreeCounts {
  uint32_t root_length = 0;
  uint8_t root_children = 0;
  uint32_t root = 0;  // the root's node index, if close() was given it
};

// The sizes of the finished subtrees, in postorder: a node's right subtree
// is on top, its left one below. Components are separate trees.
class SubtreeStack {
 public:
  // The legal set of a node with children code `c`; false if a subtree is missing.
  bool open(uint8_t c, bool split, bool closed_root, LegalSet& set) {
    // Two stores, not right_ = left_: copying the entry just written reads it
    // back before the small stores can be forwarded, a stall per node.
    left_ = {};
    right_ = {};
    if ((c & strip_children::right_bit) && !split && !pop(right_)) return false;
    if ((c & strip_children::left_bit) && !pop(left_)) return false;
    split_ = split;
    children_ = c;
    set = {c, boundary_after(0, left_, right_, split) - 3, closed_root};
    return true;
  }
  void close(uint32_t length, uint32_t node = 0) {
    stack_.push_back({{1 + left_.nodes + right_.nodes, length + left_.triangles + right_.triangles,
                       left_.splits + right_.splits + (split_ ? 1 : 0)},
                      length, children_, node});
  }
  void new_component() { stack_.clear(); }
  // Finished subtrees waiting for their parent (in this component).
  std::size_t depth() const { return stack_.size(); }
  // After open(): the popped subtrees (nodes = 0 where there is none).
  const SubtreeEntry& left() const { return left_; }
  const SubtreeEntry& right() const { return right_; }
  // The k-th waiting subtree from the top (k < depth()).
  const SubtreeEntry& top(std::size_t k) const { return stack_[stack_.size() - 1 - k]; }

 private:
  std::vector<SubtreeEntry> stack_;
  SubtreeEntry left_, right_;
  bool split_ = false;
  uint8_t children_ = 0;

  bool pop(SubtreeEntry& out) {
    if (stack_.empty()) return false;
    out = stack_.back();
    stack_.pop_back();
    return true;
  }
};

// Where components start and end in stream order, and which nodes are splits.
class PostorderLayout {
 public:
  PostorderLayout(const std::vector<StripTree::Component>& components, const std::vector<StripTree::Split>& splits)
      : components_(components), splits_(splits) {}
  // Call for nodes 0, 1, 2, ...: true at the first node of a component.
  bool starts_component(std::size_t index) {
    if (index < end_) return false;
    end_ += components_[component_++].nodes;
    closed_ = components_[component_ - 1].closed;
    return true;
  }
  bool is_root(std::size_t index) const { return index + 1 == end_; }
  bool closed_root(std::size_t index) const { return closed_ && is_root(index); }
  bool is_split(std::size_t index) {
    while (next_split_ < splits_.size() && splits_[next_split_].node < index) ++next_split_;
    return next_split_ < splits_.size() && splits_[next_split_].node == index;
  }

 private:
  const std::vector<StripTree::Component>& components_;
  const std::vector<StripTree::Split>& splits_;
  std::size_t component_ = 0, end_ = 0, next_split_ = 0;
  bool closed_ = false;
};

}  // namespace surfvol::detail
