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

#include "connectivity/strip_decoders.h"

namespace surfvol::detail {

void StripAssembler::reserve(std::size_t triangles) {
  twin_.reserve(3 * triangles);
  next_.reserve(3 * triangles);
  prev_.reserve(3 * triangles);
}

uint32_t StripAssembler::create_strip(uint32_t length) {
  const auto first = uint32_t(num_triangles());
  const std::size_t size = twin_.size() + 3 * std::size_t(length);
  twin_.resize(size, -1);
  next_.resize(size);
  prev_.resize(size);
  const auto base = int32_t(3 * first);
  // Consecutive triangles: triangle i is left across half-edge 1 for even i,
  // half-edge 2 for odd i, into the next one's half-edge 0.
  for (uint32_t i = 0; i + 1 < length; ++i) {
    const int32_t exit = base + int32_t(3 * i) + (i % 2 == 0 ? 1 : 2), entry = base + int32_t(3 * (i + 1));
    twin_[std::size_t(exit)] = entry;
    twin_[std::size_t(entry)] = exit;
  }
  // The loop: gate, left side (half-edge 1 of the odd triangles, then of the
  // leading one), right side back (half-edge 2 of the leading triangle, then
  // of the even triangles from the last to the first).
  const int32_t gate = base;
  int32_t last = gate;
  for (uint32_t i = 1; i + 1 < length; i += 2) {
    link(last, base + int32_t(3 * i) + 1);
    last = base + int32_t(3 * i) + 1;
  }
  const int32_t lead = base + int32_t(3 * (length - 1));
  link(last, lead + 1);
  link(lead + 1, lead + 2);
  last = lead + 2;
  for (int64_t i = int64_t(length) - 2 - int64_t(length % 2 == 0 ? 0 : 1); i >= 0; i -= 2) {
    link(last, base + int32_t(3 * i) + 2);
    last = base + int32_t(3 * i) + 2;
  }
  link(last, gate);
  boundary_ += std::size_t(length) + 2;
  return first;
}

uint32_t StripAssembler::reserve_triangle() {
  const auto t = uint32_t(num_triangles());
  twin_.resize(twin_.size() + 3, -1);
  next_.resize(twin_.size());
  prev_.resize(twin_.size());
  return t;
}

bool StripAssembler::glue(int32_t a, int32_t b) {
  if (a == b || !is_boundary(a) || !is_boundary(b)) return false;
  twin_[std::size_t(a)] = b;
  twin_[std::size_t(b)] = a;
  const int32_t an = next_[std::size_t(a)], ap = prev_[std::size_t(a)];
  const int32_t bn = next_[std::size_t(b)], bp = prev_[std::size_t(b)];
  // a runs x -> y and b y -> x. At y the boundary continues from b's
  // predecessor to a's successor, at x from a's predecessor to b's successor;
  // where a and b were adjacent that vertex is closed instead.
  if (an == b) {
    if (ap != b) link(ap, bn);  // else a and b were a whole loop
  } else if (bn == a) {
    link(bp, an);
  } else {
    link(bp, an);
    link(ap, bn);
  }
  boundary_ -= 2;
  return true;
}

bool StripAssembler::zip_strip(uint32_t first, uint32_t length) {
  const int32_t gate = strip_gate(first), base = gate;
  // Left side: the vertex between left edges k and k + 1 (k = p-1 ... 1,
  // p = ceil(length / 2)); left edge k is half-edge 1 of triangle 2k - 1.
  const uint32_t p = (length + 1) / 2, q = length / 2 + 1;
  for (uint32_t k = p - 1; k >= 1; --k) {
    const int32_t edge = base + int32_t(3 * (2 * k - 1)) + 1;
    if (!is_boundary(edge)) return false;
    const int32_t other = next_[std::size_t(edge)];
    if (other == gate || !glue(edge, other)) return false;
  }
  // Right side: the vertex between right edges k + 1 and k (k = q-1 ... 1,
  // q = floor(length / 2) + 1); right edge k is half-edge 2 of triangle 2k - 2.
  for (uint32_t k = q - 1; k >= 1; --k) {
    const int32_t edge = base + int32_t(3 * (2 * k - 2)) + 2;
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
  const auto h = int32_t(3 * t);
  const int32_t pairs[3][2] = {{h, gate}, {h + 1, before}, {h + 2, after}};
  for (const auto& pair : pairs) {
    twin_[std::size_t(pair[0])] = pair[1];
    twin_[std::size_t(pair[1])] = pair[0];
  }
  boundary_ -= 3;
  return true;
}

VertexLabels label_vertices(std::span<const int32_t> twins, std::span<const uint32_t> order,
                            std::vector<int32_t>& triangles) {
  auto next = [](int32_t c) { return c % 3 == 2 ? c - 2 : c + 1; };
  auto prev = [](int32_t c) { return c % 3 == 0 ? c + 2 : c - 1; };
  // Corner c is where half-edge c starts. Around its vertex, the corner after
  // c is twin(prev(c)) and the one before it next(twin(c)); twins form an
  // involution, so both walks end (back at c, or at the boundary).
  std::vector<int32_t> label(twins.size(), -1);
  std::vector<int32_t> first_corner;  // per vertex
  first_corner.reserve(twins.size() / 6 + 3);
  triangles.resize(3 * order.size());
  for (std::size_t j = 0; j < order.size(); ++j)
    for (int k = 0; k < 3; ++k) {
      const auto c = int32_t(3 * order[j]) + k;
      if (label[std::size_t(c)] < 0) {
        const auto id = int32_t(first_corner.size());
        first_corner.push_back(c);
        int32_t x = c;
        do {
          label[std::size_t(x)] = id;
          x = twins[std::size_t(prev(x))];
        } while (x >= 0 && x != c);
        if (x < 0)
          for (int32_t t = twins[std::size_t(c)]; t >= 0; t = twins[std::size_t(x)]) {
            x = next(t);
            label[std::size_t(x)] = id;
          }
      }
      triangles[3 * j + std::size_t(k)] = label[std::size_t(c)];
    }
  // Per vertex, every edge around it must lead to a different vertex (no
  // loops, no double edges): mark the neighbour across each edge of the fan.
  // An open fan has one edge more than corners: the incoming boundary edge
  // at its start.
  std::vector<int32_t> seen_from(first_corner.size(), -1);
  std::vector<uint32_t> output_index(twins.size() / 3);
  for (std::size_t j = 0; j < order.size(); ++j) output_index[order[j]] = uint32_t(j);
  for (std::size_t v = 0; v < first_corner.size(); ++v) {
    // Walk back to the fan's start so that open fans are covered from one end.
    int32_t start = first_corner[v];
    for (int32_t t = twins[std::size_t(start)]; t >= 0 && next(t) != first_corner[v]; t = twins[std::size_t(start)])
      start = next(t);
    VertexLabels bad;
    auto mark = [&](int32_t neighbour, int32_t corner) {
      if (neighbour != int32_t(v) && seen_from[std::size_t(neighbour)] != int32_t(v)) {
        seen_from[std::size_t(neighbour)] = int32_t(v);
        return true;
      }
      bad.bad_triangle = int64_t(output_index[std::size_t(corner / 3)]);
      bad.repeated_vertex = neighbour == int32_t(v);
      return false;
    };
    int32_t c = start;
    if (twins[std::size_t(c)] < 0 && !mark(label[std::size_t(next(c))], c)) return bad;
    do {
      if (!mark(label[std::size_t(prev(c))], c)) return bad;
      c = twins[std::size_t(prev(c))];
    } while (c >= 0 && c != start);
  }
  VertexLabels good;
  good.vertices = first_corner.size();
  return good;
}

DecodedConnectivity finish_decoding(const StripStreamLayout& layout, std::span<const int32_t> twins,
                                    std::span<const uint32_t> order, std::span<const uint32_t> node_first) {
  DecodedConnectivity out;
  const VertexLabels labels = label_vertices(twins, order, out.triangles);
  if (labels.bad_triangle >= 0) {
    const uint32_t t = order[std::size_t(labels.bad_triangle)];
    const auto node = std::size_t(std::upper_bound(node_first.begin(), node_first.end(), t) - node_first.begin());
    fail_node(layout.traversal, node == 0 ? 0 : node - 1,
              "decoded triangle " + std::to_string(labels.bad_triangle) +
                  (labels.repeated_vertex ? " repeats a vertex" : " has an edge between two vertices that another edge already joins") +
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
