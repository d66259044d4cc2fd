// Preorder decoding: thesis Algorithm 4.2 (Section 4.2.2).
//
//   decode-preorder := length = input(); if length = 0 return empty-mesh;
//     (gate, left, right) = create-strip(length);
//     for d in {left, right}: gate_d = decode-preorder();
//     for d in {left, right}: glue-meshes(d, gate_d)
//
// Iterative: a stack of frames stands for the recursion, so the depth of the
// tree only costs memory. Strips are created top-down when their node is
// read (so the triangles come out in the encoder's order) and glued
// bottom-up when both subtrees are done: the two passes over every strip
// that Section 4.2.6 describes. Each node is checked against Theorem 4.2
// once its subtrees' sizes are known; a split (4.2.5) takes the place of a
// right subtree and glues the right leading edge to the named edge of the
// left subtree, which is complete by then.
#include <algorithm>

#include "connectivity/strip_assembler.h"
#include "connectivity/strip_decoders.h"

namespace surfvol::detail {
namespace {

struct Frame {
  uint32_t node = 0, first = 0, length = 0;
  uint8_t children = 0;
  uint8_t state = 0;  // 0: left subtree next, 1: right subtree next, 2: glue
  uint32_t left_first = 0, right_first = 0;
  SubtreeCounts left, right;
  const StripTree::Split* split = nullptr;
};

}  // namespace

DecodedConnectivity decode_preorder(const StripStreamLayout& layout, StripNodeReader& nodes,
                                    const ProgressCallback& progress) {
  const StripTraversal order = StripTraversal::Preorder;
  StripAssembler mesh(layout.num_triangles);
  // Per node, for split targets: first triangle, length, children.
  std::vector<uint32_t> node_first, node_length;
  std::vector<uint8_t> node_children;
  node_first.reserve(layout.num_nodes);
  node_length.reserve(layout.num_nodes);
  node_children.reserve(layout.num_nodes);
  // The output order is the creation order: removed triangles and strips as they are made.
  std::vector<TriangleRun> runs;
  runs.reserve(layout.num_nodes + layout.components.size());
  std::size_t splits_used = 0;
  std::vector<Frame> frames;

  std::size_t node = 0;
  for (std::size_t ci = 0; ci < layout.components.size(); ++ci) {
    const StripTree::Component& component = layout.components[ci];
    const std::size_t end_node = node + component.nodes;
    if (component.closed && mesh.num_triangles() >= layout.num_triangles)
      fail_node(order, node, "more triangles than the header's " + std::to_string(layout.num_triangles));
    const uint32_t removed = component.closed ? mesh.reserve_triangle() : 0;
    if (component.closed) runs.push_back({removed, 1});
    const std::size_t boundary_before = mesh.boundary_halfedges();
    // Reads the next node of this component and creates its strip.
    auto read_node = [&]() {
      if (node >= end_node)
        fail_node(order, node, "component " + std::to_string(ci) + " has " + std::to_string(component.nodes) +
                                   " nodes, but its tree needs more");
      // Strips may not outgrow the triangles the header announces.
      if (mesh.num_triangles() >= layout.num_triangles)
        fail_node(order, node, "more triangles than the header's " + std::to_string(layout.num_triangles));
      const StripNodeSymbol s = nodes.next(node, layout.num_triangles - mesh.num_triangles());
      if (s.children > strip_children::S) fail_node(order, node, "children code " + std::to_string(s.children));
      Frame f;
      f.node = uint32_t(node);
      f.first = mesh.create_strip(s.length);
      f.length = s.length;
      f.children = s.children;
      node_first.push_back(f.first);
      node_length.push_back(s.length);
      runs.push_back({f.first, s.length});
      node_children.push_back(s.children);
      if (progress && (node & 0xffff) == 0xffff && !progress(double(node) / double(layout.num_nodes)))
        throw Cancelled();
      ++node;
      return f;
    };
    frames.push_back(read_node());
    const uint32_t root_first = frames.back().first;
    while (!frames.empty()) {
      Frame& f = frames.back();
      if (f.state == 0) {
        f.state = 1;
        if (f.children & strip_children::left_bit) {
          Frame child = read_node();
          frames[frames.size() - 1].left_first = child.first;
          frames.push_back(child);
          continue;
        }
      }
      if (f.state == 1) {
        f.state = 2;
        if (f.children & strip_children::right_bit) {
          const auto it = std::lower_bound(layout.splits.begin(), layout.splits.end(), f.node,
                                           [](const StripTree::Split& s, uint32_t n) { return s.node < n; });
          if (it != layout.splits.end() && it->node == f.node) {
            f.split = &*it;
            ++splits_used;
          } else {
            Frame child = read_node();
            frames[frames.size() - 1].right_first = child.first;
            frames.push_back(child);
            continue;
          }
        }
      }
      // glue-meshes for both sides, then zip.
      if (!node_is_valid(f.length, f.children, f.left, f.right, f.split != nullptr))
        fail_node(order, f.node, node_problem(f.length, f.children, f.left, f.right, f.split != nullptr));
      if ((f.children & strip_children::left_bit) &&
          !mesh.glue(strip_left_leading(f.first, f.length), strip_gate(f.left_first)))
        fail_node(order, f.node, "cannot glue the left submesh");
      if (f.split) {
        const StripTree::Split& s = *f.split;
        if (f.children != strip_children::S) fail_node(order, f.node, "split at a node without a left submesh");
        if (s.target <= f.node || s.target > f.node + f.left.nodes)
          fail_node(order, f.node, "split names node " + std::to_string(s.target) + ", outside the left subtree");
        if (s.side > 1 || (node_children[s.target] & (s.side == 0 ? strip_children::left_bit : strip_children::right_bit)))
          fail_node(order, f.node, "split names a leading edge of node " + std::to_string(s.target) +
                                       " that has a submesh");
        const int32_t edge = s.side == 0 ? strip_left_leading(node_first[s.target], node_length[s.target])
                                         : strip_right_leading(node_first[s.target], node_length[s.target]);
        if (!mesh.glue(strip_right_leading(f.first, f.length), edge))
          fail_node(order, f.node, "split names an edge of node " + std::to_string(s.target) + " that is already glued");
      } else if ((f.children & strip_children::right_bit) &&
                 !mesh.glue(strip_right_leading(f.first, f.length), strip_gate(f.right_first))) {
        fail_node(order, f.node, "cannot glue the right submesh");
      }
      if (!mesh.zip_strip(f.first, f.length)) fail_node(order, f.node, "the strip's boundary does not zip up");
      const SubtreeCounts counts{1 + f.left.nodes + f.right.nodes, f.length + f.left.triangles + f.right.triangles,
                                 f.left.splits + f.right.splits + (f.split ? 1 : 0)};
      frames.pop_back();
      if (!frames.empty()) (frames.back().state == 1 ? frames.back().left : frames.back().right) = counts;
    }
    if (node != end_node)
      fail_node(order, node, "component " + std::to_string(ci) + "'s tree ends after " +
                                 std::to_string(node - (end_node - component.nodes)) + " nodes, but it has " +
                                 std::to_string(component.nodes));
    // A closed component must leave exactly the removed triangle's loop.
    if (component.closed && (mesh.boundary_halfedges() != boundary_before + 3 ||
                             !mesh.close_with_triangle(removed, strip_gate(root_first))))
      fail_node(order, end_node - component.nodes,
                "closed component " + std::to_string(ci) + " does not end in a single 3-edge boundary");
  }
  if (splits_used != layout.splits.size())
    throw ParseError("invalid connectivity code: " + std::to_string(layout.splits.size() - splits_used) +
                     " split(s) name nodes without a right submesh");
  if (mesh.num_triangles() != layout.num_triangles)
    throw ParseError("invalid connectivity code: " + std::to_string(mesh.num_triangles()) +
                     " triangles decoded, the header says " + std::to_string(layout.num_triangles));
  return finish_decoding(layout, mesh, runs, node_first);
}

}  // namespace surfvol::detail
