// Internal: create-strip and glue-meshes of the decoders (thesis 4.2.2,
// Algorithms 4.2 and 4.3), on a half-edge structure that only stores twins
// and the boundary loops.
//
// Triangle i of a strip created at triangle `first` is triangle first + i;
// its half-edge 0 is the entry edge, 1 the edge after it, 2 the one before
// (corner 0 is where the entry edge starts), exactly as the encoder emits
// them; half-edge k of triangle t has the id 3 t + k, as in
// halfedge_table.h (ids 4 t + k would save the remainders by 3, but only
// 1 % of the decoding instructions, for a third more memory). Of the
// leading triangle, half-edge 1 is the left leading edge and 2 the right
// one. Boundary half-edges are kept in doubly linked loops (in the
// triangles' orientation), so that gluing two of them and walking along a
// boundary are O(1).
#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "connectivity/halfedge_table.h"

namespace surfvol::detail {

inline int32_t halfedge_of(uint32_t triangle, int k) { return int32_t(3 * triangle) + k; }
inline uint32_t triangle_of(int32_t h) { return uint32_t(h) / 3; }

inline int32_t strip_gate(uint32_t first) { return halfedge_of(first, 0); }
inline int32_t strip_left_leading(uint32_t first, uint32_t length) { return halfedge_of(first + length - 1, 1); }
inline int32_t strip_right_leading(uint32_t first, uint32_t length) { return halfedge_of(first + length - 1, 2); }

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
  // boundary half-edges. (Inline: the decoders glue once or twice per node,
  // zip_strip once per conquered vertex.)
  bool glue(int32_t a, int32_t b) {
    if (a == b || !is_boundary(a) || !is_boundary(b)) return false;
    twin_[std::size_t(a)] = b;
    twin_[std::size_t(b)] = a;
    const int32_t an = next_[std::size_t(a)], ap = prev_[std::size_t(a)];
    const int32_t bn = next_[std::size_t(b)], bp = prev_[std::size_t(b)];
    // a runs x -> y and b y -> x. At y the boundary continues from b's
    // predecessor to a's successor, at x from a's predecessor to b's successor,
    // and the fans there join; where a and b were adjacent that vertex is
    // closed instead.
    const uint32_t fan_x = fan_[std::size_t(a)] + fan_[std::size_t(bn)];
    const uint32_t fan_y = fan_[std::size_t(b)] + fan_[std::size_t(an)];
    if (an == b) {
      if (ap != b) link(ap, bn, fan_x);  // else a and b were a whole loop
    } else if (bn == a) {
      link(bp, an, fan_y);
    } else {
      link(bp, an, fan_y);
      link(ap, bn, fan_x);
    }
    boundary_ -= 2;
    return true;
  }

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

  // The triangles at the start vertex of boundary half-edge h, between the
  // boundary edge before it and h: kept up to date by create_strip and glue
  // (a glue adds the two fans it joins), so the context coder reads it
  // instead of turning around the vertex.
  uint32_t fan_size(int32_t h) const { return fan_[std::size_t(h)]; }

  std::span<const int32_t> twins() const { return {twin_.data(), size_}; }
  // The loop storage, free once assembly is done: scratch for label_vertices.
  std::span<int32_t> scratch() { return {next_.get(), size_}; }

 private:
  std::vector<int32_t> twin_;
  // Boundary loops, valid while twin_ < 0; left uninitialised (written when
  // a triangle is created), which saves a pass over memory.
  std::unique_ptr<int32_t[]> next_, prev_;
  std::unique_ptr<uint32_t[]> fan_;  // fan_size, valid while twin_ < 0, uninitialised like the loops
  std::size_t size_ = 0;  // half-edges in use
  std::size_t boundary_ = 0;

  void link(int32_t a, int32_t b) {
    next_[std::size_t(a)] = b;
    prev_[std::size_t(b)] = a;
  }
  // link(a, b) and b's fan size.
  void link(int32_t a, int32_t b, uint32_t fan) {
    link(a, b);
    fan_[std::size_t(b)] = fan;
  }
};

// Triangles first, first + 1, ..., first + length - 1 of the output order;
// a strip (create_strip) or a single triangle.
struct TriangleRun {
  uint32_t first, length;
};

// Numbers the vertices of an assembled mesh by first appearance along
// `order` (runs of triangle ids in output order, corners 0, 1, 2 each) and
// writes the triangles in that order. A run of more than one triangle must
// be a strip, as create_strip made it. A vertex is an orbit of corners around the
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
VertexLabels label_vertices(std::span<const int32_t> twins, std::span<const TriangleRun> order,
                            std::vector<int32_t>& triangles, std::span<int32_t> scratch);

}  // namespace surfvol::detail
