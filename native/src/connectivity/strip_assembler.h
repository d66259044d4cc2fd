// Internal: create-strip and glue-meshes of the decoders (thesis 4.2.2,
// Algorithms 4.2 and 4.3), on a half-edge structure that only stores twins
// and the boundary loops.
//
// Triangle i of a strip created at triangle `first` is triangle first + i;
// its half-edge 0 is the entry edge, 1 the edge after it, 2 the one before
// (corner 0 is where the entry edge starts), exactly as the encoder emits
// them. Of the leading triangle, half-edge 1 is the left leading edge and 2
// the right one. Boundary half-edges are kept in doubly linked loops (in the
// triangles' orientation), so that gluing two of them and walking along a
// boundary are O(1).
#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace surfvol::detail {

inline int32_t strip_gate(uint32_t first) { return int32_t(3 * first); }
inline int32_t strip_left_leading(uint32_t first, uint32_t length) { return int32_t(3 * (first + length - 1) + 1); }
inline int32_t strip_right_leading(uint32_t first, uint32_t length) { return int32_t(3 * (first + length - 1) + 2); }

class StripAssembler {
 public:
  // Room for `capacity` triangles, allocated at once (the decoders know the
  // count from the stream header); creating more is a caller error.
  explicit StripAssembler(std::size_t capacity);
  std::size_t num_triangles() const { return size_ / 3; }

  // create-strip: `length` new triangles joined into a zig-zag strip, its
  // boundary one loop (gate, left side, right side). Returns its first triangle.
  uint32_t create_strip(uint32_t length);

  // A triangle outside every loop, for the triangle removed from a closed
  // component: close_with_triangle glues it in at the end.
  uint32_t reserve_triangle();

  bool is_boundary(int32_t h) const { return twin_[std::size_t(h)] < 0; }

  // Makes boundary half-edges a and b twins (a's end becomes b's start) and
  // splices the loops. False, with nothing changed, unless both are distinct
  // boundary half-edges.
  bool glue(int32_t a, int32_t b);

  // The zipping part of glue-meshes, after the leading edges are glued to
  // the submeshes' gates: every vertex the strip conquered (all but its two
  // gate vertices and its leading vertex) is closed by gluing the two
  // boundary half-edges that meet there, from the leading end back to the
  // gate on both sides. The loops carry the zipping across submeshes, around
  // a strip that closes on itself (its leading vertex is one of its own) and
  // around a valence-3 vertex (Figure 4.6: no submesh, the strip's own two
  // edges meet). False if the code is inconsistent: a zip would consume the
  // strip's own gate or an edge already glued.
  bool zip_strip(uint32_t first, uint32_t length);

  // Glues the reserved triangle t into the three-edge loop of `gate`, with
  // its half-edge 0 twin of the gate. False unless that loop has exactly 3 edges.
  bool close_with_triangle(uint32_t t, int32_t gate);

  // Along a boundary loop (h must be a boundary half-edge).
  int32_t next_boundary(int32_t h) const { return next_[std::size_t(h)]; }
  int32_t prev_boundary(int32_t h) const { return prev_[std::size_t(h)]; }
  // The link arrays themselves (next_boundary or prev_boundary for every
  // boundary half-edge), for walks that pick their direction once.
  const int32_t* loop_links(bool forward) const { return forward ? next_.get() : prev_.get(); }

  // Boundary half-edges left (all loops).
  std::size_t boundary_halfedges() const { return boundary_; }

  std::span<const int32_t> twins() const { return {twin_.data(), size_}; }
  // The loop storage, free once assembly is done: scratch for label_vertices.
  std::span<int32_t> scratch() { return {next_.get(), size_}; }

 private:
  std::vector<int32_t> twin_;
  // Boundary loops, valid while twin_ < 0; left uninitialised (written when
  // a triangle is created), which saves a pass over memory.
  std::unique_ptr<int32_t[]> next_, prev_;
  std::size_t size_ = 0;  // half-edges in use
  std::size_t boundary_ = 0;

  void link(int32_t a, int32_t b) {
    next_[std::size_t(a)] = b;
    prev_[std::size_t(b)] = a;
  }
};

// Numbers the vertices of an assembled mesh by first appearance along
// `order` (triangle ids in output order, corners 0, 1, 2 each) and writes
// the triangles in that order. A vertex is an orbit of corners around the
// twins, so every vertex has one fan by construction; what the twins alone
// cannot exclude is checked: no triangle with a repeated vertex and no two
// edges between the same two vertices. Theorem 4.2 does not exclude the
// latter (see docs/connectivity.md), so this check is part of validation.
struct VertexLabels {
  std::size_t vertices = 0;
  int64_t bad_triangle = -1;  // a triangle (id) that is not simplicial, or -1
  bool repeated_vertex = false;  // what is wrong with it: a repeated vertex, else a double edge
};
// `scratch`: twins.size() integers of working memory.
VertexLabels label_vertices(std::span<const int32_t> twins, std::span<const uint32_t> order,
                            std::vector<int32_t>& triangles, std::span<int32_t> scratch);

}  // namespace surfvol::detail
