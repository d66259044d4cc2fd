// Divide-and-conquer encoding with zig-zag strips: thesis Algorithm 4.1
// (Section 4.2.2), with closed meshes, several components and arbitrary
// topology (Section 4.2.5).
//
// Vertices are conquered. At the start every boundary vertex is conquered;
// a component without boundary has its lowest-numbered triangle removed
// (conquered, with its three vertices) and is flagged closed. From a gate
// (a half-edge whose triangle is not conquered) a zig-zag strip conquers the
// opposite vertex of each new triangle and leaves it alternately across the
// edge after and before the entry edge, until the opposite vertex is already
// conquered: that is the leading vertex. Of the leading triangle, the edge
// after the entry edge is the left leading edge, the one before it the right
// leading edge (the thesis' (v_n, v_n+1) and (v_n+1, v_n-1) for odd n). A
// submesh is non-empty if the triangle across its leading edge is not yet
// conquered; the left one is encoded first (preorder), with an explicit
// stack instead of recursion.
//
// Valence-3 vertices (Figure 4.6) need nothing special here: if the strip
// wraps around one, the triangle across the leading edge is the strip's own
// and the submesh counts as empty; the decoder glues the two edges (see
// strip_assembler.cpp).
//
// Handles and holes (4.2.5): a strip that reaches another boundary loop, or
// cuts along a handle, leaves left and right in one connected submesh. The
// thesis finds this with level tags on triangles; here it shows when the
// right gate is popped: the left subtree, which conquers everything
// connected to its gate, has already conquered the triangle across it. The
// right subtree is then replaced by a split that names the edge to glue
// instead: that edge is an empty leading edge of some node of the left
// subtree (a strip's side edges always face unconquered triangles, so a
// triangle conquered after this strip can touch it only with a leading
// edge), identified by the node and the side instead of the thesis'
// triangle serial number and edge index.
//
// Output order: components with boundary first, from the lowest boundary
// half-edge, then closed ones, from the lowest triangle; within each the
// triangles in preorder of the nodes and in strip order (a closed
// component's removed triangle first), each starting at its entry edge;
// vertices in order of first appearance in that list, unused ones last.
// Both decoders produce exactly this order.
#include <algorithm>
#include <cassert>
#include <string>

#include "connectivity/halfedge_table.h"
#include "surfvol/connectivity.h"
#include "surfvol/errors.h"

namespace surfvol {
using detail::next_halfedge;
using detail::prev_halfedge;

std::size_t StripTree::num_triangles() const {
  std::size_t t = 0;
  for (uint32_t s : lengths) t += s;
  for (const Component& c : components) t += c.closed ? 1 : 0;
  return t;
}

namespace {

struct PendingGate {
  int32_t gate;      // half-edge into the submesh
  uint32_t parent;   // node whose leading edge this is
  bool right;        // the parent's right submesh
};

class StripEncoder {
 public:
  StripEncoder(MeshView mesh, const ProgressCallback& progress)
      : T_(mesh.triangles), he_(mesh), progress_(progress) {
    const std::size_t m = mesh.num_triangles();
    face_conquered_.assign(m, 0);
    face_node_.assign(m, 0);
    vertex_conquered_.assign(mesh.num_vertices(), 0);
    label_.assign(mesh.num_vertices(), -1);
    out_.vertex_order.reserve(mesh.num_vertices());
    for (std::size_t h = 0; h < T_.size(); ++h)
      if (he_.twin[h] < 0) vertex_conquered_[std::size_t(T_[h])] = 1;  // boundary vertex
    out_.face_order.reserve(m);
    out_.face_rotation.reserve(m);
    out_.tree.num_vertices = uint32_t(mesh.num_vertices());
  }

  StripTreeEncoding run() {
    // Components with boundary first, each from its lowest boundary
    // half-edge (the first one met whose triangle is not yet conquered);
    // then closed ones, each from its lowest triangle.
    for (std::size_t h = 0; h < T_.size(); ++h)
      if (he_.twin[h] < 0 && !face_conquered_[h / 3]) encode_component(int32_t(h), false);
    for (std::size_t f = 0; f < face_conquered_.size(); ++f)
      if (!face_conquered_[f]) encode_component(int32_t(3 * f), true);
    for (std::size_t v = 0; v < label_.size(); ++v)
      if (label_[v] < 0) {
        out_.vertex_order.push_back(int32_t(v));
        ++out_.tree.isolated_vertices;
      }
    std::sort(out_.tree.splits.begin(), out_.tree.splits.end(),
              [](const StripTree::Split& a, const StripTree::Split& b) { return a.node < b.node; });
    return std::move(out_);
  }

 private:
  std::span<const int32_t> T_;
  detail::HalfedgeTable he_;
  const ProgressCallback& progress_;
  std::vector<uint8_t> face_conquered_, vertex_conquered_;
  std::vector<int32_t> label_;           // output number of each vertex, -1 until it appears
  std::vector<uint32_t> face_node_;      // node that conquered the triangle
  std::vector<int32_t> leading_entry_;   // per node: entry half-edge of its leading triangle
  std::vector<PendingGate> stack_;
  StripTreeEncoding out_;

  // Appends triangle h / 3 to the output, entered through half-edge h, and
  // numbers its vertices that appear for the first time.
  void emit_face(int32_t h) {
    const auto f = std::size_t(h / 3);
    face_conquered_[f] = 1;
    out_.face_order.push_back(int32_t(f));
    out_.face_rotation.push_back(uint8_t(h % 3));
    for (int32_t k = 0, c = h; k < 3; ++k, c = next_halfedge(c)) {
      const auto v = std::size_t(T_[std::size_t(c)]);
      if (label_[v] < 0) {
        label_[v] = int32_t(out_.vertex_order.size());
        out_.vertex_order.push_back(int32_t(v));
      }
    }
  }

  void conquer_face(int32_t h) {
    emit_face(h);
    face_node_[std::size_t(h / 3)] = uint32_t(out_.tree.lengths.size());
  }

  // From gate h (a boundary half-edge), or for a closed component from the
  // triangle of h, which is removed: it leads the component's output,
  // entered through h, and the gate is across h.
  void encode_component(int32_t h, bool closed) {
    StripTree::Component component;
    component.closed = closed;
    const auto first_node = uint32_t(out_.tree.lengths.size());
    int32_t gate = h;
    if (closed) {
      emit_face(h);
      for (int32_t k = 0, c = h; k < 3; ++k, c = next_halfedge(c)) vertex_conquered_[std::size_t(T_[std::size_t(c)])] = 1;
      gate = he_.twin[std::size_t(h)];
    }
    stack_.push_back({gate, 0, false});
    while (!stack_.empty()) {
      const PendingGate pending = stack_.back();
      stack_.pop_back();
      if (face_conquered_[std::size_t(pending.gate / 3)]) {
        record_split(pending);
        continue;
      }
      encode_strip(pending.gate);
      if ((out_.tree.lengths.size() & 0xffff) == 0 && progress_ &&
          !progress_(double(out_.face_order.size()) / double(face_conquered_.size())))
        throw Cancelled();
    }
    component.nodes = uint32_t(out_.tree.lengths.size()) - first_node;
    out_.tree.components.push_back(component);
  }

  // conquer-strip (gate) and the node it yields; pushes the submeshes' gates.
  void encode_strip(int32_t gate) {
    const auto node = uint32_t(out_.tree.lengths.size());
    int32_t h = gate;
    uint32_t length = 0;
    for (;;) {
      conquer_face(h);
      ++length;
      const auto apex = std::size_t(T_[std::size_t(prev_halfedge(h))]);  // vertex opposite the entry edge
      if (vertex_conquered_[apex]) break;
      vertex_conquered_[apex] = 1;
      // Zig-zag: triangle i (0-based) is left across the edge after its
      // entry edge for even i, before it for odd i. The apex was interior
      // and untouched, so the triangle across exists and is not conquered.
      const int32_t exit = length % 2 == 1 ? next_halfedge(h) : prev_halfedge(h);
      h = he_.twin[std::size_t(exit)];
      assert(h >= 0 && !face_conquered_[std::size_t(h / 3)]);
    }
    leading_entry_.push_back(h);
    const int32_t left = he_.twin[std::size_t(next_halfedge(h))];
    const int32_t right = he_.twin[std::size_t(prev_halfedge(h))];
    const bool has_left = left >= 0 && !face_conquered_[std::size_t(left / 3)];
    const bool has_right = right >= 0 && !face_conquered_[std::size_t(right / 3)];
    out_.tree.lengths.push_back(length);
    out_.tree.children.push_back(uint8_t((has_left ? strip_children::left_bit : 0) |
                                         (has_right ? strip_children::right_bit : 0)));
    if (has_right) stack_.push_back({right, node, true});
    if (has_left) stack_.push_back({left, node, false});
  }

  void record_split(const PendingGate& pending) {
    // Only a right gate can find its triangle conquered: a left gate is
    // popped right after its strip was built.
    assert(pending.right);
    const uint32_t target = face_node_[std::size_t(pending.gate / 3)];
    const int32_t entry = leading_entry_[target];
    assert(pending.gate == next_halfedge(entry) || pending.gate == prev_halfedge(entry));
    out_.tree.splits.push_back({pending.parent, target, uint8_t(pending.gate == next_halfedge(entry) ? 0 : 1)});
  }
};

}  // namespace

StripTreeEncoding encode_strip_tree(MeshView mesh, const ProgressCallback& progress) {
  validate_mesh(mesh);
  StripEncoder encoder(mesh, progress);
  StripTreeEncoding result = encoder.run();
  if (progress && !progress(1.0)) throw Cancelled();
  return result;
}

}  // namespace surfvol
