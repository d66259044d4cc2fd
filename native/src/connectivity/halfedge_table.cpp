#include "connectivity/halfedge_table.h"

#include <string>

#include "common/vertex_corners.h"
#include "surfvol/errors.h"

namespace surfvol::detail {
namespace {

std::string edge_name(int32_t a, int32_t b) { return "(" + std::to_string(a) + ", " + std::to_string(b) + ")"; }

}  // namespace

HalfedgeTable::HalfedgeTable(MeshView mesh) : twin(mesh.triangles.size(), -1), is_used(mesh.num_vertices(), 0) {
  const auto& T = mesh.triangles;
  if (T.size() > std::size_t(INT32_MAX))
    throw InvalidInput("too many triangles for 32-bit half-edge indices: " + std::to_string(mesh.num_triangles()));
  for (std::size_t c = 0; c < T.size(); ++c) {
    const auto h = int32_t(c);
    if (T[c] == T[std::size_t(next_halfedge(h))])
      throw InvalidInput("triangle " + std::to_string(c / 3) + " uses vertex " + std::to_string(T[c]) +
                         " twice (degenerate triangle)");
    is_used[std::size_t(T[c])] = 1;
  }
  const VertexCorners vc(mesh);
  // Half-edge h = a -> b: its twin is the half-edge b -> a, which starts at a
  // corner of b. A second half-edge a -> b is an error (the one that would
  // be found twice from b's side is caught the same way from its own start).
  for (std::size_t c = 0; c < T.size(); ++c) {
    const auto h = int32_t(c);
    const int32_t a = T[c], b = T[std::size_t(next_halfedge(h))];
    for (uint32_t i = vc.offsets[std::size_t(a)]; i < vc.offsets[std::size_t(a) + 1]; ++i) {
      const auto d = int32_t(vc.corners[i]);
      if (d != h && T[std::size_t(next_halfedge(d))] == b)
        throw InvalidInput("edge " + edge_name(a, b) + " is used in the same direction by triangles " +
                           std::to_string(c / 3) + " and " + std::to_string(d / 3) +
                           " (non-manifold edge or inconsistently oriented triangles)");
    }
    for (uint32_t i = vc.offsets[std::size_t(b)]; i < vc.offsets[std::size_t(b) + 1]; ++i) {
      const auto d = int32_t(vc.corners[i]);
      if (T[std::size_t(next_halfedge(d))] == a) {
        twin[c] = d;
        break;
      }
    }
  }
  // One fan per vertex: rotating from one corner through the twins must
  // reach every corner of the vertex (both ways where the fan is open).
  // Around vertex v the corner after c is twin(prev(c)); before it, next(twin(c)).
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
    const uint32_t begin = vc.offsets[v], end = vc.offsets[v + 1];
    if (begin == end) continue;
    const auto start = int32_t(vc.corners[begin]);
    std::size_t count = 0;
    int32_t c = start;
    do {
      ++count;
      c = twin[std::size_t(prev_halfedge(c))];
    } while (c >= 0 && c != start);
    if (c < 0)
      for (int32_t t = twin[std::size_t(start)]; t >= 0;) {
        ++count;
        t = twin[std::size_t(next_halfedge(t))];
      }
    if (count != end - begin)
      throw InvalidInput("vertex " + std::to_string(v) +
                         " is non-manifold: its triangles form more than one fan (e.g. two surfaces touching at it)");
  }
}

}  // namespace surfvol::detail
