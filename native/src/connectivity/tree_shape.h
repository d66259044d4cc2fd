// Internal: a strip tree's shape rebuilt from its child bits in pre- or
// postorder, and its nodes in the four traversals (thesis 4.3.1, 4.3.3).
// Shared by the separate streams (separate_streams.cpp) and the preorder
// tree-first code (tree_first_code.cpp), whose decoders read the whole tree
// before any length. The shape builders check what they rely on and throw
// ParseError naming the node.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "surfvol/connectivity.h"

namespace surfvol::detail {

inline constexpr int32_t kNoChild = -1;

// Children of every node (kNoChild where there is none) and the component
// roots, with nodes numbered in the order of the sequence they come from
// (preorder or postorder). A split's right subtree is not in the tree.
struct TreeShape {
  std::vector<int32_t> left, right;
  std::vector<uint32_t> roots;
};

// Nodes in one traversal: child bits and which nodes are splits, both in
// that traversal's order, and the component sizes.
struct TreeNodes {
  std::span<const uint8_t> children;
  std::vector<bool> split;
  const std::vector<StripTree::Component>* components;
  StripTraversal traversal;
};

// `splits` with node indices in `traversal`'s order; the spans and the
// components must outlive the result.
TreeNodes tree_nodes(std::span<const uint8_t> children, const std::vector<StripTree::Split>& splits,
                     const std::vector<StripTree::Component>& components, StripTraversal traversal);

// Splits must sit at S-nodes; throws ParseError naming the node otherwise.
void check_splits(const TreeNodes& nodes);

// The shape from the child bits in nodes.traversal (check_splits first).
TreeShape shape_of(const TreeNodes& nodes);

// The nodes of `shape` in `order`, component after component.
std::vector<uint32_t> node_order(const TreeShape& shape, StripNodeOrder order);

}  // namespace surfvol::detail
