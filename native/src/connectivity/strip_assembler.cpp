// create-strip and glue-meshes (thesis 4.2.2, Algorithms 4.2 and 4.3) and
// the final numbering of the decoded vertices.
//
// Gluing by zipping. The thesis glues a submesh along "the boundary of the
// strip", a number of edges known from the length and parity (4.2.2), and
// resolves strips that close on themselves by gluing both leading edges
// first. We do exactly that, but walk instead of count: after the leading
// edges are glued to the submeshes' gates, each vertex the strip conquered
// has, in the boundary loops, its strip edge next to the edge of whichever
// piece lies against it; gluing these two closes the vertex and makes the
// next pair adjacent. When the strip closes on itself (its leading vertex
// is one of its own vertices), the inner submesh runs out and the loop leads
// on, through the leading triangle and the other submesh, to the edge the
// thesis' counting would pick; at a valence-3 vertex (Figure 4.6) the strip's
// own two edges are adjacent and glue to each other. With split edges glued
// like gates (4.2.5), the same zipping completes handles and holes. The
// number of glue operations is the number of conquered vertices, so decoding
// is linear.
#include "connectivity/strip_assembler.h"

#include <algorithm>
#include <cassert>

#include "connectivity/strip_decoders.h"

namespace surfvol::detail {

StripAssembler::StripAssembler(std::size_t capacity)
    : twin_(3 * capacity, -1),
      next_(new int32_t[3 * capacity]),
      prev_(new int32_t[3 * capacity]),
      fan_(new uint32_t[3 * capacity]) {}

uint32_t StripAssembler::create_strip(uint32_t length) {
  const auto first = uint32_t(num_triangles());
  assert(size_ + 3 * std::size_t(length) <= twin_.size());
  size_ += 3 * std::size_t(length);
  boundary_ += std::size_t(length) + 2;
  const int32_t gate = strip_gate(first);
  if (length == 1) {  // the loop is the triangle
    link(gate, gate + 1, 1);
    link(gate + 1, gate + 2, 1);
    link(gate + 2, gate, 1);
    return first;
  }
  // Consecutive triangles: triangle i is left across half-edge 1 for even i,
  // half-edge 2 for odd i, into the next one's half-edge 0.
  for (uint32_t i = 0; i + 1 < length; ++i) {
    const int32_t exit = halfedge_of(first + i, i % 2 == 0 ? 1 : 2), entry = halfedge_of(first + i + 1, 0);
    twin_[std::size_t(exit)] = entry;
    twin_[std::size_t(entry)] = exit;
  }
  // The loop: gate, left side (half-edge 1 of the odd triangles, then of the
  // leading one), right side back (half-edge 2 of the leading triangle, then
  // of the even triangles from the last to the first). With the strip's
  // vertices numbered v_0, v_1, ... (triangle i has v_i, v_i+1, v_i+2), v_k
  // lies in the triangles k - 2, k - 1, k that exist; half-edge 1 of an odd
  // triangle i starts at v_i, half-edge 2 of an even one at v_i+2, the gate
  // at v_0, the leading edges at v_L (half-edge 1 of an even leading
  // triangle; of an odd one it is a left-side edge) and v_L+1.
  auto fan_at_vertex = [length](int64_t k) {
    return uint32_t(std::min<int64_t>(k, length - 1) - std::max<int64_t>(k - 2, 0) + 1);
  };
  int32_t last = gate;
  for (uint32_t i = 1; i + 1 < length; i += 2) {
    link(last, halfedge_of(first + i, 1), fan_at_vertex(i));
    last = halfedge_of(first + i, 1);
  }
  const int32_t lead = halfedge_of(first + length - 1, 0);
  link(last, lead + 1, fan_at_vertex(length % 2 == 0 ? length - 1 : length));
  link(lead + 1, lead + 2, 1);
  last = lead + 2;
  for (int64_t i = int64_t(length) - 2 - int64_t(length % 2 == 0 ? 0 : 1); i >= 0; i -= 2) {
    link(last, halfedge_of(first + uint32_t(i), 2), fan_at_vertex(i + 2));
    last = halfedge_of(first + uint32_t(i), 2);
  }
  link(last, gate, 1);
  return first;
}

uint32_t StripAssembler::reserve_triangle() {
  const auto t = uint32_t(num_triangles());
  assert(size_ + 3 <= twin_.size());
  size_ += 3;
  return t;
}

bool StripAssembler::zip_strip(uint32_t first, uint32_t length) {
  const int32_t gate = strip_gate(first);
  // Left side: the vertex between left edges k and k + 1 (k = p-1 ... 1,
  // p = ceil(length / 2)); left edge k is half-edge 1 of triangle 2k - 1.
  const uint32_t p = (length + 1) / 2, q = length / 2 + 1;
  for (uint32_t k = p - 1; k >= 1; --k) {
    const int32_t edge = halfedge_of(first + 2 * k - 1, 1);
    if (!is_boundary(edge)) return false;
    const int32_t other = next_[std::size_t(edge)];
    if (other == gate || !glue(edge, other)) return false;
  }
  // Right side: the vertex between right edges k + 1 and k (k = q-1 ... 1,
  // q = floor(length / 2) + 1); right edge k is half-edge 2 of triangle 2k - 2.
  for (uint32_t k = q - 1; k >= 1; --k) {
    const int32_t edge = halfedge_of(first + 2 * k - 2, 2);
    if (!is_boundary(edge)) return false;
    const int32_t other = prev_[std::size_t(edge)];
    if (other == gate || !glue(other, edge)) return false;
  }
  return true;
}

bool StripAssembler::close_with_triangle(uint32_t t, int32_t gate) {
  if (!is_boundary(gate)) return false;
  const int32_t after = next_[std::size_t(gate)], before = prev_[std::size_t(gate)];
  if (after == gate || after == before || next_[std::size_t(after)] != before) return false;
  // Triangle t = (end of gate, start of gate, the third loop vertex).
  const int32_t h = halfedge_of(t, 0);
  const int32_t pairs[3][2] = {{h, gate}, {h + 1, before}, {h + 2, after}};
  for (const auto& pair : pairs) {
    twin_[std::size_t(pair[0])] = pair[1];
    twin_[std::size_t(pair[1])] = pair[0];
  }
  boundary_ -= 3;
  return true;
}

VertexLabels label_vertices(std::span<const int32_t> twins, std::span<const TriangleRun> order,
                            std::vector<int32_t>& triangles, std::span<int32_t> scratch) {
  // Corner c is where half-edge c starts. Around its vertex, the corner after
  // c is twin(prev(c)) and the one before it next(twin(c)) (prev and next in
  // the triangle); twins form an involution, so both walks end (back at c,
  // or at the boundary).
  //
  // The simplicial checks ride along. Each edge around a vertex is the
  // outgoing half-edge of one corner, except the incoming boundary edge of
  // an open fan. Two edges between u and v show at whichever is numbered
  // later, when the other's number is known: so each vertex, while it is
  // numbered, marks the numbered neighbours across its edges and fails on a
  // second mark. A corner whose triangle neighbour already carries the
  // vertex's own number is a repeated vertex (one of the two corners is
  // always numbered first).
  const std::span<int32_t> label = scratch.first(twins.size());
  std::fill(label.begin(), label.end(), -1);
  std::vector<int32_t> seen_from;  // per vertex: the vertex that last marked it
  seen_from.reserve(twins.size() / 6 + 3);
  std::size_t count = 0;
  for (const TriangleRun& run : order) count += run.length;
  triangles.resize(3 * count);
  VertexLabels result;
  int32_t id = 0;
  auto visit = [&](int32_t x, bool incoming_boundary) {
    label[std::size_t(x)] = id;
    for (int side = 0; side < (incoming_boundary ? 2 : 1); ++side) {
      const int32_t neighbour = label[std::size_t(side == 0 ? next_halfedge(x) : prev_halfedge(x))];
      if (neighbour < 0) continue;  // numbered later; it will see this edge
      if (neighbour == id || seen_from[std::size_t(neighbour)] == id) {
        if (result.bad_triangle < 0) {
          result.bad_triangle = triangle_of(x);
          result.repeated_vertex = neighbour == id;
        }
        continue;
      }
      seen_from[std::size_t(neighbour)] = id;
    }
  };
  // The vertex of corner c, numbered (with its whole fan) if it is new.
  auto vertex_of = [&](int32_t c) {
    if (label[std::size_t(c)] >= 0) return label[std::size_t(c)];
    seen_from.push_back(-1);
    int32_t x = c;
    do {
      const int32_t after = twins[std::size_t(prev_halfedge(x))];
      visit(x, after < 0);
      x = after;
    } while (x >= 0 && x != c);
    if (x < 0)
      for (int32_t t = twins[std::size_t(c)]; t >= 0; t = twins[std::size_t(x)]) {
        x = next_halfedge(t);
        visit(x, false);
      }
    return id++;
  };
  // Along a strip, triangle i + 1 is entered across the exit edge of
  // triangle i (create_strip makes these twins, and nothing else can glue
  // them), so its corners 0 and 1 are corners 2 and 1 of an even triangle i,
  // 0 and 2 of an odd one: only corner 2 can be new. Numbered in the same
  // order as corner by corner.
  int32_t* out = triangles.data();
  for (const TriangleRun& run : order) {
    int32_t v0 = vertex_of(halfedge_of(run.first, 0)), v1 = vertex_of(halfedge_of(run.first, 1)),
            v2 = vertex_of(halfedge_of(run.first, 2));
    out[0] = v0, out[1] = v1, out[2] = v2;
    out += 3;
    for (uint32_t i = 1; i < run.length; ++i) {
      if (i % 2 == 1) v0 = v2;  // after an even triangle: (v2, v1)
      else v1 = v2;             // after an odd one: (v0, v2)
      v2 = vertex_of(halfedge_of(run.first + i, 2));
      out[0] = v0, out[1] = v1, out[2] = v2;
      out += 3;
    }
  }
  // The walk marks a vertex's own triangle neighbours too, but a neighbour
  // appears across two edges of the fan only if the edges differ: the two
  // corners of one triangle at v lead to its other two vertices, which
  // differ unless the triangle repeats a vertex (caught above).
  result.vertices = std::size_t(id);
  return result;
}

DecodedConnectivity finish_decoding(const StripStreamLayout& layout, StripAssembler& mesh,
                                    std::span<const TriangleRun> order, std::span<const uint32_t> node_first) {
  DecodedConnectivity out;
  const VertexLabels labels = label_vertices(mesh.twins(), order, out.triangles, mesh.scratch());
  if (labels.bad_triangle >= 0) {
    const auto t = uint32_t(labels.bad_triangle);
    const auto node = std::size_t(std::upper_bound(node_first.begin(), node_first.end(), t) - node_first.begin());
    fail_node(layout.traversal, node == 0 ? 0 : node - 1,
              std::string("a triangle of this strip ") +
                  (labels.repeated_vertex ? "repeats a vertex" : "has an edge between two vertices that another edge already joins") +
                  " (not a simplicial mesh)");
  }
  if (uint64_t(labels.vertices) + layout.isolated_vertices != layout.num_vertices)
    throw ParseError("invalid connectivity code: " + std::to_string(labels.vertices) + " vertices decoded (+" +
                     std::to_string(layout.isolated_vertices) + " isolated), the header says " +
                     std::to_string(layout.num_vertices));
  out.num_vertices = layout.num_vertices;
  return out;
}

}  // namespace surfvol::detail
