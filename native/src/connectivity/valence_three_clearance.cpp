// Valence-3 clearance (thesis 4.3.6): interior valence-3 vertices removed in
// one pass, each fan of 3 triangles merged into one, and the cost of flagging
// the merged triangles so that a decoder could put the vertices back.
#include <algorithm>
#include <array>
#include <set>
#include <unordered_set>

#include "connectivity/range_coder.h"
#include "surfvol/connectivity_streams.h"

namespace surfvol {
namespace {

uint64_t edge_key(int32_t a, int32_t b) { return uint64_t(uint32_t(a)) << 32 | uint32_t(b); }

std::array<int32_t, 3> sorted(std::array<int32_t, 3> t) {
  std::sort(t.begin(), t.end());
  return t;
}

// One pass: removes what it can; returns a flag per triangle of the result (merged or not).
// `removed`: vertices removed; `kept`: interior valence-3 vertices that could not be.
std::vector<bool> clear_level(std::vector<int32_t>& triangles, std::size_t vertices, std::size_t& removed,
                              std::size_t& kept) {
  const std::size_t m = triangles.size() / 3;
  std::vector<std::vector<uint32_t>> around(vertices);  // triangles of each vertex
  std::unordered_set<uint64_t> half_edges;
  std::set<std::array<int32_t, 3>> faces;
  for (std::size_t t = 0; t < m; ++t) {
    std::array<int32_t, 3> f{triangles[3 * t], triangles[3 * t + 1], triangles[3 * t + 2]};
    for (int k = 0; k < 3; ++k) {
      around[std::size_t(f[k])].push_back(uint32_t(t));
      half_edges.insert(edge_key(f[k], f[(k + 1) % 3]));
    }
    faces.insert(sorted(f));
  }
  std::vector<bool> boundary(vertices, false);
  for (std::size_t t = 0; t < m; ++t)
    for (int k = 0; k < 3; ++k) {
      const int32_t a = triangles[3 * t + k], b = triangles[3 * t + (k + 1) % 3];
      if (!half_edges.count(edge_key(b, a))) boundary[std::size_t(a)] = boundary[std::size_t(b)] = true;
    }
  std::vector<std::size_t> valence(vertices);
  for (std::size_t v = 0; v < vertices; ++v) valence[v] = around[v].size();
  std::vector<bool> dropped(m, false), touched(vertices, false);
  std::vector<std::array<int32_t, 3>> merged;
  std::size_t candidates = 0;
  for (std::size_t v = 0; v < vertices; ++v) {
    if (boundary[v] || valence[v] != 3 || around[v].size() != 3) continue;
    ++candidates;
    // The ring a -> b -> c: each fan triangle rotated to start at v is (v, x, y).
    std::array<std::pair<int32_t, int32_t>, 3> ring;
    for (int i = 0; i < 3; ++i) {
      const uint32_t t = around[v][std::size_t(i)];
      int k = 0;
      while (triangles[3 * t + k] != int32_t(v)) ++k;
      ring[std::size_t(i)] = {triangles[3 * t + (k + 1) % 3], triangles[3 * t + (k + 2) % 3]};
    }
    const int32_t a = ring[0].first, b = ring[0].second;
    int32_t c = -1;
    for (const auto& [x, y] : ring)
      if (x == b) c = y;
    const std::array<int32_t, 3> face{a, b, c};
    // Keep the mesh simple: v's fan is still whole (v is not on the ring of a
    // vertex removed before), interior neighbours keep valence >= 3 (boundary
    // ones >= 1), and no triangle on the ring exists yet.
    if (c < 0 || touched[v] || faces.count(sorted(face)) || std::any_of(face.begin(), face.end(), [&](int32_t u) {
          return valence[std::size_t(u)] < (boundary[std::size_t(u)] ? 2u : 4u);
        }))
      continue;
    for (uint32_t t : around[v]) dropped[t] = true;
    for (int32_t u : face) {
      --valence[std::size_t(u)];
      touched[std::size_t(u)] = true;  // its fan changed: not removable in this pass
    }
    valence[v] = 0;
    faces.insert(sorted(face));
    merged.push_back(face);
  }
  std::vector<int32_t> out;
  out.reserve(triangles.size());
  for (std::size_t t = 0; t < m; ++t)
    if (!dropped[t]) out.insert(out.end(), {triangles[3 * t], triangles[3 * t + 1], triangles[3 * t + 2]});
  std::vector<bool> flags(out.size() / 3, false);
  for (const auto& f : merged) out.insert(out.end(), f.begin(), f.end());
  flags.resize(out.size() / 3, true);
  triangles = std::move(out);
  removed = merged.size();
  kept = candidates - merged.size();
  return flags;
}

}  // namespace

ValenceThreeClearance clear_valence_three(MeshView mesh) {
  encode_strip_tree(mesh);  // the same input checks (manifold, orientation) as the encoder, with their messages
  ValenceThreeClearance out;
  out.triangles.assign(mesh.triangles.begin(), mesh.triangles.end());
  const std::size_t vertices = mesh.num_vertices();
  std::size_t not_removed = 0;
  const std::vector<bool> merged = clear_level(out.triangles, vertices, out.removed, not_removed);
  // A second pass on a copy counts the valence-3 vertices left (old and new ones).
  std::vector<int32_t> probe = out.triangles;
  std::size_t removable = 0, blocked = 0;
  clear_level(probe, vertices, removable, blocked);
  out.kept = removable + blocked;
  out.encoding = encode_strip_tree({mesh.positions, out.triangles});
  // Which decoded triangles get a vertex back: the count (a varint), then the
  // cheaper of a flag per triangle (one adaptive model) and the triangles'
  // numbers (ceil(log2 t) bits each), with a bit saying which.
  std::size_t count_bits = 8;
  for (std::size_t r = out.removed; r >= 128; r >>= 7) count_bits += 8;
  out.reinsertion_bits = count_bits;
  if (out.removed > 0) {
    detail::RangeEncoder rc;
    detail::BitModel model;
    for (int32_t t : out.encoding.face_order) rc.encode(model, merged[std::size_t(t)]);
    std::size_t index_bits = 0;
    while ((std::size_t(1) << index_bits) < out.encoding.face_order.size()) ++index_bits;
    out.reinsertion_bits += 1 + std::min(8 * rc.finish().size(), out.removed * index_bits);
  }
  return out;
}

}  // namespace surfvol
