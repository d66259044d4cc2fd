// Tree traversals of Section 4.3 for the stream: the encoder's preorder as
// it is, or postorder for reverse decoding (Algorithm 4.3), and the
// in-memory decoding of a tree with either decoder.
#include "connectivity/strip_traversal.h"

#include <algorithm>

#include "connectivity/strip_decoders.h"
#include "surfvol/errors.h"

namespace surfvol {
namespace detail {
namespace {

// A node-symbol reader over arrays (the in-memory tree).
class SequenceReader final : public StripNodeReader {
 public:
  SequenceReader(const StripSequence& s, StripTraversal order) : s_(s), order_(order) {}
  StripNodeSymbol next(std::size_t index, std::size_t max_length) override {
    if (index >= s_.lengths.size()) throw ParseError("invalid strip tree: node " + std::to_string(index) + " missing");
    const uint32_t length = s_.lengths[index];
    if (length == 0 || length > max_length)
      fail_node(order_, index, "strip length " + std::to_string(length) + " outside [1, " + std::to_string(max_length) + "]");
    return {length, s_.children[index]};
  }

 private:
  const StripSequence& s_;
  StripTraversal order_;
};

}  // namespace

StripSequence strip_sequence(const StripTree& tree, StripTraversal order) {
  const std::size_t n = tree.lengths.size();
  if (tree.children.size() != n)
    throw ParseError("invalid strip tree: " + std::to_string(n) + " lengths but " +
                     std::to_string(tree.children.size()) + " children codes");
  // One walk checks the shape and numbers the nodes in postorder.
  StripSequence out;
  if (order == StripTraversal::Preorder) {
    out.lengths = tree.lengths;
    out.children = tree.children;
  } else {
    out.lengths.resize(n);
    out.children.resize(n);
  }
  out.splits = tree.splits;
  std::vector<uint32_t> position(n);  // preorder index -> postorder index
  auto is_split = [&](std::size_t v) { return find_split(tree, v) != nullptr; };
  struct Frame {
    std::size_t node;
    uint8_t state;
  };
  std::vector<Frame> stack;
  std::size_t next = 0, post = 0;
  for (std::size_t ci = 0; ci < tree.components.size(); ++ci) {
    const std::size_t end = next + tree.components[ci].nodes;
    if (end > n || end == next)
      throw ParseError("invalid strip tree: component " + std::to_string(ci) + " has " +
                       std::to_string(tree.components[ci].nodes) + " nodes, " + std::to_string(n - next) + " are left");
    auto take = [&]() {
      if (next >= end)
        fail_node(StripTraversal::Preorder, next, "component " + std::to_string(ci) + "'s tree needs more nodes");
      if (tree.children[next] > strip_children::S)
        fail_node(StripTraversal::Preorder, next, "children code " + std::to_string(tree.children[next]));
      stack.push_back({next++, 0});
    };
    take();
    while (!stack.empty()) {
      Frame& f = stack.back();
      const uint8_t c = tree.children[f.node];
      if (f.state == 0) {
        f.state = 1;
        if (c & strip_children::left_bit) {
          take();
          continue;
        }
      }
      if (f.state == 1) {
        f.state = 2;
        if ((c & strip_children::right_bit) && !is_split(f.node)) {
          take();
          continue;
        }
      }
      position[f.node] = uint32_t(post);
      if (order == StripTraversal::Postorder) {
        out.lengths[post] = tree.lengths[f.node];
        out.children[post] = c;
      }
      ++post;
      stack.pop_back();
    }
    if (next != end)
      fail_node(StripTraversal::Preorder, next, "component " + std::to_string(ci) + "'s tree ends before its " +
                                                    std::to_string(tree.components[ci].nodes) + " nodes");
  }
  if (next != n)
    throw ParseError("invalid strip tree: the components hold " + std::to_string(next) + " of " + std::to_string(n) +
                     " nodes");
  for (std::size_t i = 0; i < tree.splits.size(); ++i) {
    const StripTree::Split& s = tree.splits[i];
    if (i > 0 && s.node <= tree.splits[i - 1].node)
      throw ParseError("invalid strip tree: splits are not sorted by node (split " + std::to_string(i) + ")");
    if (s.node >= n || !(tree.children[s.node] & strip_children::right_bit))
      throw ParseError("invalid strip tree: split " + std::to_string(i) + " names node " + std::to_string(s.node) +
                       ", which has no right submesh");
    if (s.target >= n) throw ParseError("invalid strip tree: split " + std::to_string(i) + " targets a missing node");
  }
  if (order == StripTraversal::Postorder) {
    for (StripTree::Split& s : out.splits) {
      s.node = position[s.node];
      s.target = position[s.target];
    }
    std::sort(out.splits.begin(), out.splits.end(),
              [](const StripTree::Split& a, const StripTree::Split& b) { return a.node < b.node; });
  }
  return out;
}

StripStreamLayout stream_layout(const StripTree& tree, const StripSequence& s, StripTraversal order) {
  StripStreamLayout layout;
  layout.traversal = order;
  layout.components = tree.components;
  layout.splits = s.splits;
  layout.num_nodes = tree.num_nodes();
  layout.num_triangles = tree.num_triangles();
  layout.num_vertices = tree.num_vertices;
  layout.isolated_vertices = tree.isolated_vertices;
  return layout;
}

}  // namespace detail

DecodedConnectivity decode_strip_tree(const StripTree& tree, StripTraversal traversal) {
  const detail::StripSequence sequence = detail::strip_sequence(tree, traversal);
  const detail::StripStreamLayout layout = detail::stream_layout(tree, sequence, traversal);
  detail::SequenceReader reader(sequence, traversal);
  return traversal == StripTraversal::Preorder ? detail::decode_preorder(layout, reader, {})
                                               : detail::decode_postorder(layout, reader, {});
}

}  // namespace surfvol
