// Internal: vertex neighbourhoods of a triangle mesh. The 1-ring of every
// vertex in compressed-row form (built once, shared read-only by all
// threads), and k-rings gathered ring by ring on demand. Works on
// non-manifold meshes and boundaries: a neighbour is any vertex that shares
// a triangle.
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

#include "surfvol/mesh.h"

namespace surfvol::detail {

struct VertexNeighbours {
  std::vector<uint32_t> offsets;     // n + 1
  std::vector<uint32_t> neighbours;  // sorted and unique per vertex

  explicit VertexNeighbours(MeshView mesh) : offsets(mesh.num_vertices() + 1, 0) {
    // Each triangle corner contributes its two other corners; duplicates
    // (an edge shared by two triangles) are removed per vertex afterwards.
    const auto& T = mesh.triangles;
    for (int32_t v : T) offsets[std::size_t(v) + 1] += 2;
    for (std::size_t v = 0; v < mesh.num_vertices(); ++v) offsets[v + 1] += offsets[v];
    std::vector<uint32_t> raw(offsets.back());
    std::vector<uint32_t> fill(offsets.begin(), offsets.end() - 1);
    for (std::size_t t = 0; t < mesh.num_triangles(); ++t)
      for (int k = 0; k < 3; ++k) {
        const auto v = std::size_t(T[3 * t + k]);
        raw[fill[v]++] = uint32_t(T[3 * t + (k + 1) % 3]);
        raw[fill[v]++] = uint32_t(T[3 * t + (k + 2) % 3]);
      }
    neighbours.reserve(raw.size() / 2);
    std::vector<uint32_t> unique_offsets(offsets.size(), 0);
    for (std::size_t v = 0; v + 1 < offsets.size(); ++v) {
      auto begin = raw.begin() + offsets[v], end = raw.begin() + offsets[v + 1];
      std::sort(begin, end);
      end = std::unique(begin, end);
      for (auto it = begin; it != end; ++it)
        if (*it != v) neighbours.push_back(*it);  // a degenerate triangle may repeat v
      unique_offsets[v + 1] = uint32_t(neighbours.size());
    }
    offsets = std::move(unique_offsets);
  }

  std::size_t degree(std::size_t v) const { return offsets[v + 1] - offsets[v]; }
  const uint32_t* begin(std::size_t v) const { return neighbours.data() + offsets[v]; }
  const uint32_t* end(std::size_t v) const { return neighbours.data() + offsets[v + 1]; }
};

// The vertices at edge distance 1..rings from v (v itself excluded), ring by
// ring: out[ring_ends[k-1] .. ring_ends[k]) is ring k (ring_ends[0] = 0).
// Rings are small (tens of vertices), so membership is a linear search in
// `out`, which keeps this allocation-free once the vectors have grown.
inline void gather_rings(const VertexNeighbours& adj, uint32_t v, int rings, std::vector<uint32_t>& out,
                         std::vector<std::size_t>& ring_ends) {
  out.clear();
  ring_ends.assign(1, 0);
  auto known = [&](uint32_t w) { return w == v || std::find(out.begin(), out.end(), w) != out.end(); };
  for (const uint32_t* w = adj.begin(v); w != adj.end(v); ++w) out.push_back(*w);
  ring_ends.push_back(out.size());
  for (int k = 2; k <= rings; ++k) {
    const std::size_t from = ring_ends[std::size_t(k) - 2], to = ring_ends[std::size_t(k) - 1];
    for (std::size_t i = from; i < to; ++i)
      for (const uint32_t* w = adj.begin(out[i]); w != adj.end(out[i]); ++w)
        if (!known(*w)) out.push_back(*w);
    if (out.size() == to) break;  // the component is exhausted
    ring_ends.push_back(out.size());
  }
}

}  // namespace surfvol::detail
