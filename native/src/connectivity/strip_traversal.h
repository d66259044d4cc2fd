// Internal: a strip tree's nodes in the order a stream carries them.
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

#include "surfvol/connectivity.h"

namespace surfvol::detail {

// The split at node `v` (tree.splits is sorted by node), or nullptr.
inline const StripTree::Split* find_split(const StripTree& tree, std::size_t v) {
  const auto it = std::lower_bound(tree.splits.begin(), tree.splits.end(), v,
                                   [](const StripTree::Split& s, std::size_t x) { return s.node < x; });
  return it != tree.splits.end() && it->node == v ? &*it : nullptr;
}

struct StripSequence {
  std::vector<uint32_t> lengths;
  std::vector<uint8_t> children;
  // node and target in stream order, sorted by node. The target is always
  // in the node's left subtree: after it in preorder, before it in postorder.
  std::vector<StripTree::Split> splits;
};

// The nodes of `tree` (preorder) in `order`. Throws ParseError if a
// component's nodes do not form exactly one binary tree or a split does not
// sit at a node with a right submesh.
StripSequence strip_sequence(const StripTree& tree, StripTraversal order);

// What a stream header would give a decoder for `tree` in `order` (its
// sequence `s`, for the splits in stream order).
struct StripStreamLayout;
StripStreamLayout stream_layout(const StripTree& tree, const StripSequence& s, StripTraversal order);

}  // namespace surfvol::detail
