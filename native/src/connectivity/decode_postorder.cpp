// Postorder reverse decoding: thesis Algorithm 4.3 (Section 4.2.6).
//
//   decode-postorder := while (length, c) = input_length_and_LRSE():
//     (gate, left, right) = create-strip(length)
//     case c = L: glue-meshes(left, pop());  case c = R: glue-meshes(right, pop())
//     case c = S: for d in {left, right}: glue-meshes(d, pop())
//     push(gate)
//
// One pass, in the spirit of Spirale Reversi: when a node is read both its
// submeshes are complete and sit on the stack of gates, so the strip is
// created and glued at once and touched only then. Because the subtrees'
// sizes are known before the strip exists, Theorem 4.2 is checked before
// anything is allocated for it (4.3.4: the legal lengths follow from the
// children). A split (4.2.5) stands in for the right subtree: the right
// leading edge is glued to the named edge of the left subtree instead of a
// popped gate.
//
// The triangles are created in postorder; at the end the trees are walked
// in preorder (the children are recorded on the way) so that the output
// order is the encoder's, the same as the preorder decoder's.
#include <algorithm>

#include "connectivity/strip_assembler.h"
#include "connectivity/strip_decoders.h"

namespace surfvol::detail {
namespace {

constexpr uint32_t kNone = UINT32_MAX;

// Per decoded node: what split checks and the output walk need (one record,
// not four arrays: one append per node).
struct NodeRecord {
  uint32_t length, left, right;  // children: postorder index or kNone
  uint8_t children;
};

struct GateEntry {
  uint32_t node;  // root of the subtree (postorder index)
  SubtreeCounts counts;
};

}  // namespace

DecodedConnectivity decode_postorder(const StripStreamLayout& layout, StripNodeReader& nodes,
                                     const ProgressCallback& progress, bool finish) {
  const StripTraversal order = StripTraversal::Postorder;
  StripAssembler mesh(layout.num_triangles);
  const std::size_t n = layout.num_nodes;
  std::vector<uint32_t> node_first;  // first triangle per node (watched by the reader)
  std::vector<NodeRecord> nodes_done;
  node_first.reserve(n);
  nodes_done.reserve(n);
  std::vector<uint32_t> roots, removed;  // per component: root node, removed triangle (closed) or kNone
  std::vector<GateEntry> stack;
  std::size_t next_split = 0;
  nodes.watch(mesh, node_first);

  std::size_t node = 0;
  for (std::size_t ci = 0; ci < layout.components.size(); ++ci) {
    const StripTree::Component& component = layout.components[ci];
    const std::size_t end_node = node + component.nodes;
    const std::size_t boundary_before = mesh.boundary_halfedges();
    for (; node < end_node; ++node) {
      if (mesh.num_triangles() >= layout.num_triangles)
        fail_node(order, node, "more triangles than the header's " + std::to_string(layout.num_triangles));
      const StripNodeSymbol s = nodes.next(node, layout.num_triangles - mesh.num_triangles());
      if (s.children > strip_children::S) fail_node(order, node, "children code " + std::to_string(s.children));
      const StripTree::Split* split = nullptr;
      if (next_split < layout.splits.size() && layout.splits[next_split].node < node)
        throw ParseError("invalid connectivity code: split for node " + std::to_string(layout.splits[next_split].node) +
                         " (postorder), which has no right submesh");
      if (next_split < layout.splits.size() && layout.splits[next_split].node == node) {
        split = &layout.splits[next_split++];
        if (s.children != strip_children::S) fail_node(order, node, "split at a node without both submeshes");
      }
      // The submeshes' gates: the right one was pushed last.
      const std::size_t needed = (s.children & strip_children::left_bit ? 1 : 0) +
                                 (s.children & strip_children::right_bit && !split ? 1 : 0);
      if (stack.size() < needed)
        fail_node(order, node, "needs " + std::to_string(needed) + " submesh(es), only " +
                                   std::to_string(stack.size()) + " decoded");
      GateEntry right{kNone, {}}, left{kNone, {}};
      if ((s.children & strip_children::right_bit) && !split) {
        right = stack.back();
        stack.pop_back();
      }
      if (s.children & strip_children::left_bit) {
        left = stack.back();
        stack.pop_back();
      }
      if (!node_is_valid(s.length, s.children, left.counts, right.counts, split != nullptr))
        fail_node(order, node, node_problem(s.length, s.children, left.counts, right.counts, split != nullptr));
      const uint32_t first = mesh.create_strip(s.length);
      node_first.push_back(first);
      nodes_done.push_back({s.length, left.node, right.node, s.children});
      if (left.node != kNone && !mesh.glue(strip_left_leading(first, s.length), strip_gate(node_first[left.node])))
        fail_node(order, node, "cannot glue the left submesh");
      if (split) {
        // The left subtree is the left.counts.nodes nodes right before this one.
        if (split->target >= node || split->target < node - left.counts.nodes)
          fail_node(order, node, "split names node " + std::to_string(split->target) + ", outside the left subtree");
        if (split->side > 1 ||
            (nodes_done[split->target].children & (split->side == 0 ? strip_children::left_bit : strip_children::right_bit)))
          fail_node(order, node, "split names a leading edge of node " + std::to_string(split->target) +
                                     " that has a submesh");
        const uint32_t tf = node_first[split->target], tl = nodes_done[split->target].length;
        const int32_t edge = split->side == 0 ? strip_left_leading(tf, tl) : strip_right_leading(tf, tl);
        if (!mesh.glue(strip_right_leading(first, s.length), edge))
          fail_node(order, node,
                    "split names an edge of node " + std::to_string(split->target) + " that is already glued");
      } else if (right.node != kNone &&
                 !mesh.glue(strip_right_leading(first, s.length), strip_gate(node_first[right.node]))) {
        fail_node(order, node, "cannot glue the right submesh");
      }
      if (!mesh.zip_strip(first, s.length)) fail_node(order, node, "the strip's boundary does not zip up");
      stack.push_back({uint32_t(node),
                       {1 + left.counts.nodes + right.counts.nodes, s.length + left.counts.triangles + right.counts.triangles,
                        left.counts.splits + right.counts.splits + (split ? 1 : 0)}});
      if (progress && (node & 0xffff) == 0xffff && !progress(double(node) / double(n))) throw Cancelled();
    }
    if (stack.size() != 1)
      fail_node(order, end_node == 0 ? 0 : end_node - 1,
                "component " + std::to_string(ci) + " leaves " + std::to_string(stack.size()) +
                    " trees instead of one");
    const GateEntry root = stack.back();
    stack.pop_back();
    roots.push_back(root.node);
    uint32_t t0 = kNone;
    if (component.closed) {
      if (mesh.num_triangles() >= layout.num_triangles)
        fail_node(order, root.node, "more triangles than the header's " + std::to_string(layout.num_triangles));
      t0 = mesh.reserve_triangle();
      // A closed component must leave exactly the removed triangle's loop.
      if (mesh.boundary_halfedges() != boundary_before + 3 || !mesh.close_with_triangle(t0, strip_gate(node_first[root.node])))
        fail_node(order, root.node,
                  "closed component " + std::to_string(ci) + " does not end in a single 3-edge boundary");
    }
    removed.push_back(t0);
  }
  if (next_split != layout.splits.size())
    throw ParseError("invalid connectivity code: split for node " + std::to_string(layout.splits[next_split].node) +
                     " (postorder), which has no right submesh");
  if (mesh.num_triangles() != layout.num_triangles)
    throw ParseError("invalid connectivity code: " + std::to_string(mesh.num_triangles()) +
                     " triangles decoded, the header says " + std::to_string(layout.num_triangles));
  if (!finish) return {};

  // Output order: per component the removed triangle, then the strips in
  // preorder (left before right). Every node has one parent, so the walks
  // visit each node once.
  std::vector<TriangleRun> output;
  output.reserve(n + roots.size());
  std::vector<uint32_t> walk;
  for (std::size_t ci = 0; ci < roots.size(); ++ci) {
    if (removed[ci] != kNone) output.push_back({removed[ci], 1});
    walk.assign(1, roots[ci]);
    while (!walk.empty()) {
      const uint32_t v = walk.back();
      walk.pop_back();
      const NodeRecord& r = nodes_done[v];
      output.push_back({node_first[v], r.length});
      if (r.right != kNone) walk.push_back(r.right);
      if (r.left != kNone) walk.push_back(r.left);
    }
  }
  if (output.size() != n + roots.size() - std::size_t(std::count(removed.begin(), removed.end(), kNone)))
    throw Error("decode_postorder: a node outside the trees");
  return finish_decoding(layout, mesh, output, node_first);
}

}  // namespace surfvol::detail
