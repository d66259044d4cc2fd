#include "connectivity/halfedge_table.h"

#include <string>

#include "surfvol/errors.h"

namespace surfvol::detail {
namespace {

std::string edge_name(int32_t a, int32_t b) { return "(" + std::to_string(a) + ", " + std::to_string(b) + ")"; }

}  // namespace

HalfedgeTable::HalfedgeTable(MeshView mesh) : twin(mesh.triangles.size(), -1) {
  const auto& T = mesh.triangles;
  const std::size_t n = mesh.num_vertices();
  if (T.size() > std::size_t(INT32_MAX))
    throw InvalidInput("too many triangles for 32-bit half-edge indices: " + std::to_string(mesh.num_triangles()));
  // Per vertex, its corners in compressed rows, and for each corner c (where
  // half-edge c starts) the vertex half-edge c leads to and the one the
  // triangle's previous half-edge comes from. All searches below scan one
  // vertex's short contiguous rows instead of chasing triangles.
  std::vector<uint32_t> offsets(n + 1, 0);
  for (std::size_t c = 0; c < T.size(); ++c) {
    const int32_t a = T[c], b = T[std::size_t(next_halfedge(int32_t(c)))];
    if (a == b)
      throw InvalidInput("triangle " + std::to_string(c / 3) + " uses vertex " + std::to_string(a) +
                         " twice (degenerate triangle)");
    ++offsets[std::size_t(a) + 1];
  }
  for (std::size_t v = 0; v < n; ++v) offsets[v + 1] += offsets[v];
  // One record per corner (a cache line per scattered write and per row).
  struct Corner {
    int32_t corner, to, from;
  };
  std::vector<Corner> rows(T.size());
  {
    std::vector<uint32_t> fill(offsets.begin(), offsets.end() - 1);
    for (std::size_t c = 0; c < T.size(); ++c)
      rows[fill[std::size_t(T[c])]++] = {int32_t(c), T[std::size_t(next_halfedge(int32_t(c)))],
                                         T[std::size_t(prev_halfedge(int32_t(c)))]};
  }
  for (std::size_t a = 0; a < n; ++a) {
    const uint32_t begin = offsets[a], end = offsets[a + 1];
    for (uint32_t i = begin; i < end; ++i) {
      const int32_t b = rows[i].to;
      // A second half-edge a -> b: a non-manifold edge, or neighbours with
      // opposite orientations.
      for (uint32_t j = i + 1; j < end; ++j)
        if (rows[j].to == b)
          throw InvalidInput("edge " + edge_name(int32_t(a), b) + " is used in the same direction by triangles " +
                             std::to_string(rows[i].corner / 3) + " and " + std::to_string(rows[j].corner / 3) +
                             " (non-manifold edge or inconsistently oriented triangles)");
      // Its twin b -> a starts at a corner of b; each pair is found once,
      // from its lower vertex (half the random accesses).
      if (b < int32_t(a)) continue;
      for (uint32_t j = offsets[std::size_t(b)]; j < offsets[std::size_t(b) + 1]; ++j)
        if (rows[j].to == int32_t(a)) {
          twin[std::size_t(rows[i].corner)] = rows[j].corner;
          twin[std::size_t(rows[j].corner)] = rows[i].corner;
          break;
        }
    }
  }
  // One fan per vertex. Around a, the triangle (a, x, y) of corner i is
  // followed by the one whose half-edge from a leads to y, and preceded by
  // the one whose previous half-edge comes from x; walking both ways from
  // one corner must reach all of them. (Outgoing targets are distinct, so
  // are incoming sources by the same check from the other side.)
  for (std::size_t a = 0; a < n; ++a) {
    const uint32_t begin = offsets[a], end = offsets[a + 1];
    if (begin == end) continue;
    auto find = [&](int32_t Corner::*key, int32_t value) -> int64_t {
      for (uint32_t j = begin; j < end; ++j)
        if (rows[j].*key == value) return j;
      return -1;
    };
    std::size_t count = 1;
    int64_t i = begin;
    while ((i = find(&Corner::to, rows[std::size_t(i)].from)) >= 0 && i != begin && count <= end - begin) ++count;
    if (i < 0)  // an open fan: count the corners before the first one too
      for (i = begin; (i = find(&Corner::from, rows[std::size_t(i)].to)) >= 0 && count <= end - begin;) ++count;
    if (count != end - begin)
      throw InvalidInput("vertex " + std::to_string(a) +
                         " is non-manifold: its triangles form more than one fan (e.g. two surfaces touching at it)");
  }
}

}  // namespace surfvol::detail
