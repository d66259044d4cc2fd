// Internal: what the two decoders (Algorithms 4.2 and 4.3) read, and the
// checks of Theorem 4.2 they share with validate_strip_tree.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "connectivity/strip_assembler.h"
#include "surfvol/connectivity.h"
#include "surfvol/errors.h"

namespace surfvol::detail {

struct StripNodeSymbol {
  uint32_t length = 0;
  uint8_t children = 0;
};

// The node symbols of a stream in stream order, as an entropy decoder (or an
// in-memory tree) delivers them.
class StripNodeReader {
 public:
  virtual ~StripNodeReader() = default;
  // Node `index` (stream order). Throws ParseError if the input is exhausted
  // or the length is not in [1, max_length].
  virtual StripNodeSymbol next(std::size_t index, std::size_t max_length) = 0;
  // The postorder decoder shows its partly assembled mesh and the first
  // triangle of every node decoded so far (both outlive the reader's use),
  // for coders whose contexts come from the mesh (context_code.cpp).
  virtual void watch(const StripAssembler& mesh, const std::vector<uint32_t>& node_first) {
    (void)mesh;
    (void)node_first;
  }
};

// Everything but the node symbols, with node indices (splits' node and
// target) in stream order.
struct StripStreamLayout {
  StripTraversal traversal = StripTraversal::Preorder;
  std::vector<StripTree::Component> components;
  std::vector<StripTree::Split> splits;  // sorted by node
  std::size_t num_nodes = 0;
  std::size_t num_triangles = 0;
  uint32_t num_vertices = 0;
  uint32_t isolated_vertices = 0;
};

DecodedConnectivity decode_preorder(const StripStreamLayout& layout, StripNodeReader& nodes,
                                    const ProgressCallback& progress);
// `finish` false: only assemble (the context coder's encoder, which needs
// the decoder's mesh, not its output); returns an empty result.
DecodedConnectivity decode_postorder(const StripStreamLayout& layout, StripNodeReader& nodes,
                                     const ProgressCallback& progress, bool finish = true);

// Sizes of a subtree: nodes n, triangles t (sum of its lengths), splits.
struct SubtreeCounts {
  uint64_t nodes = 0, triangles = 0, splits = 0;
  // Boundary half-edges of the decoded subtree, 2n - t + 2 - 2 * splits
  // (Theorem 4.2's b; an empty subtree is a 2-gon: its edge is glued to the
  // strip's or to the boundary).
  int64_t boundary() const { return 2 * int64_t(nodes) - int64_t(triangles) + 2 - 2 * int64_t(splits); }
};

// Theorem 4.2 at one node, with the sizes of its subtrees: (ii) the parity of
// nodes with one child, and (i) that the subtree keeps at least 3 boundary
// edges: b = b_left + b_right - length >= 3. A split glues the right leading
// edge to an edge of the left subtree, which takes the 2 boundary edges a
// right subtree's gate would have taken and brings none: b_right = 0.
inline int64_t boundary_after(uint32_t length, const SubtreeCounts& left, const SubtreeCounts& right, bool right_is_split) {
  return left.boundary() + (right_is_split ? 0 : right.boundary()) - int64_t(length);
}

inline bool node_is_valid(uint32_t length, uint8_t children, const SubtreeCounts& left, const SubtreeCounts& right,
                          bool right_is_split) {
  const bool parity = children == strip_children::L   ? length % 2 == 1
                      : children == strip_children::R ? length == 1 || length % 2 == 0
                                                      : true;
  return length > 0 && parity && boundary_after(length, left, right, right_is_split) >= 3;
}

// What node_is_valid found wrong.
inline std::string node_problem(uint32_t length, uint8_t children, const SubtreeCounts& left,
                                const SubtreeCounts& right, bool right_is_split) {
  if (length == 0) return "strip length 0";
  if (children == strip_children::L && length % 2 == 0)
    return "only a left submesh, but even strip length " + std::to_string(length) +
           " (Theorem 4.2 (ii): it would need a valence-2 vertex)";
  if (children == strip_children::R && length != 1 && length % 2 == 1)
    return "only a right submesh, but odd strip length " + std::to_string(length) +
           " (Theorem 4.2 (ii): it would need a valence-2 vertex)";
  return "strip length " + std::to_string(length) + " too long for its subtrees (Theorem 4.2 (i): " +
         std::to_string(boundary_after(length, left, right, right_is_split)) +
         " boundary edges would be left, at least 3 are needed)";
}

// The end of both decoders: numbers the vertices along `order` (the strips
// and removed triangles in output order), checks that the result is simplicial and has the
// header's vertex count. node_first: first triangle of each node (stream
// order, increasing), to name the node of an offending triangle.
DecodedConnectivity finish_decoding(const StripStreamLayout& layout, StripAssembler& mesh,
                                    std::span<const TriangleRun> order, std::span<const uint32_t> node_first);

[[noreturn]] inline void fail_node(StripTraversal traversal, std::size_t node, const std::string& what) {
  throw ParseError("invalid connectivity code at node " + std::to_string(node) + " (" + strip_traversal_name(traversal) +
                   "): " + what);
}

}  // namespace surfvol::detail
