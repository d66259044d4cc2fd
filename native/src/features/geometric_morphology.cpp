// Dilation and erosion with geometric structure elements: the end of thesis
// 3.4.4 suggests "defining nhd in terms of Euclidean or geodesic distances
// instead of topological distance" to trade simplicity for robustness on
// irregular meshes, where a 1-ring can be a sliver or a wide fan.
//
// For a family of structure elements N(i) ∋ i, dilate(F) = ∪_{i∈F} N(i) and
// erode(F) = {j | N(j) ⊆ F} form an adjunction (dilate(A) ⊆ B ⟺ A ⊆
// erode(B)) whether or not N is symmetric, which is what makes closing
// extensive, opening anti-extensive and both idempotent.
//  - Geodesic: N(i) = vertices with shortest edge-path length <= r from i.
//    Symmetric, so both operators are one multi-source Dijkstra each (from
//    F for dilate, from the unmarked vertices for erode), cut off at r.
//  - Euclidean: N(i) = vertices reachable from i along edges that stay in
//    the ball |x - x_i| <= r: the part of the ball connected to i, so that a
//    thin wall's other side is not a neighbour. Not symmetric; one bounded
//    search per vertex.
#include <cmath>
#include <limits>
#include <queue>
#include <string>

#include "common/vec3.h"
#include "surfvol/errors.h"
#include "surfvol/features.h"

namespace surfvol {
namespace {

using detail::V3;
using detail::vec3_at;

void check(const VertexRings& rings, std::span<const double> positions, const FeatureSet& f, Neighbourhood kind,
           double radius, int iterations) {
  if (f.size() != rings.num_vertices())
    throw InvalidInput("feature set has " + std::to_string(f.size()) + " entries, the mesh " +
                       std::to_string(rings.num_vertices()) + " vertices");
  if (iterations < 0) throw InvalidInput("iterations must be >= 0, got " + std::to_string(iterations));
  if (kind == Neighbourhood::Ring) return;
  if (positions.size() != 3 * rings.num_vertices())
    throw InvalidInput("positions must hold 3 values per vertex (" + std::to_string(3 * rings.num_vertices()) +
                       "), got " + std::to_string(positions.size()));
  if (!(radius > 0) || !std::isfinite(radius))
    throw InvalidInput("a geometric neighbourhood needs a finite radius > 0, got " + std::to_string(radius));
}

// Vertices within edge-path distance r of the sources (value == source_value).
FeatureSet within_geodesic(const VertexRings& rings, std::span<const double> x, const FeatureSet& f,
                           uint8_t source_value, double r) {
  const std::size_t n = f.size();
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  for (std::size_t i = 0; i < n; ++i)
    if (f[i] == source_value) {
      dist[i] = 0;
      heap.push({0.0, int32_t(i)});
    }
  FeatureSet reached(n, 0);
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (d > dist[std::size_t(v)]) continue;
    reached[std::size_t(v)] = 1;
    const V3 xv = vec3_at(x, std::size_t(v));
    for (int32_t w : rings.ring(std::size_t(v))) {
      const double dw = d + (vec3_at(x, std::size_t(w)) - xv).norm();
      if (dw <= r && dw < dist[std::size_t(w)]) {
        dist[std::size_t(w)] = dw;
        heap.push({dw, w});
      }
    }
  }
  return reached;
}

// Breadth-first search from `center` through vertices inside the ball of
// radius r around it; calls visit(v) for each, stops early when it returns
// false. `stamp` marks visited vertices with `center + 1` (no clearing).
template <class Visit>
bool search_ball(const VertexRings& rings, std::span<const double> x, std::size_t center, double r,
                 std::vector<uint32_t>& stamp, std::vector<int32_t>& queue, Visit visit) {
  const V3 c = vec3_at(x, center);
  const double r2 = r * r;
  const auto mark = uint32_t(center + 1);
  queue.assign(1, int32_t(center));
  stamp[center] = mark;
  for (std::size_t k = 0; k < queue.size(); ++k) {
    const auto v = std::size_t(queue[k]);
    if (!visit(v)) return false;
    for (int32_t w : rings.ring(v)) {
      if (stamp[std::size_t(w)] == mark || (vec3_at(x, std::size_t(w)) - c).squaredNorm() > r2) continue;
      stamp[std::size_t(w)] = mark;
      queue.push_back(w);
    }
  }
  return true;
}

FeatureSet dilate_once(const VertexRings& rings, std::span<const double> x, const FeatureSet& f, Neighbourhood kind,
                       double r) {
  if (kind == Neighbourhood::Geodesic) return within_geodesic(rings, x, f, 1, r);
  FeatureSet out = f;
  std::vector<uint32_t> stamp(f.size(), 0);
  std::vector<int32_t> queue;
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f[i]) search_ball(rings, x, i, r, stamp, queue, [&](std::size_t v) { return out[v] = 1, true; });
  return out;
}

FeatureSet erode_once(const VertexRings& rings, std::span<const double> x, const FeatureSet& f, Neighbourhood kind,
                      double r) {
  if (kind == Neighbourhood::Geodesic) {
    const FeatureSet near_unmarked = within_geodesic(rings, x, f, 0, r);
    FeatureSet out(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) out[i] = f[i] && !near_unmarked[i];
    return out;
  }
  FeatureSet out(f.size(), 0);
  std::vector<uint32_t> stamp(f.size(), 0);
  std::vector<int32_t> queue;
  for (std::size_t j = 0; j < f.size(); ++j)
    if (f[j]) out[j] = search_ball(rings, x, j, r, stamp, queue, [&](std::size_t v) { return f[v] != 0; });
  return out;
}

}  // namespace

FeatureSet dilate(const VertexRings& rings, std::span<const double> positions, const FeatureSet& f,
                  Neighbourhood kind, double radius, int iterations) {
  check(rings, positions, f, kind, radius, iterations);
  if (kind == Neighbourhood::Ring) return dilate(rings, f, iterations);
  FeatureSet current = f;
  for (int it = 0; it < iterations; ++it) current = dilate_once(rings, positions, current, kind, radius);
  return current;
}

FeatureSet erode(const VertexRings& rings, std::span<const double> positions, const FeatureSet& f,
                 Neighbourhood kind, double radius, int iterations) {
  check(rings, positions, f, kind, radius, iterations);
  if (kind == Neighbourhood::Ring) return erode(rings, f, iterations);
  FeatureSet current = f;
  for (int it = 0; it < iterations; ++it) current = erode_once(rings, positions, current, kind, radius);
  return current;
}

FeatureSet opening(const VertexRings& rings, std::span<const double> positions, const FeatureSet& f,
                   Neighbourhood kind, double radius, int iterations) {
  return dilate(rings, positions, erode(rings, positions, f, kind, radius, iterations), kind, radius, iterations);
}

FeatureSet closing(const VertexRings& rings, std::span<const double> positions, const FeatureSet& f,
                   Neighbourhood kind, double radius, int iterations) {
  return erode(rings, positions, dilate(rings, positions, f, kind, radius, iterations), kind, radius, iterations);
}

}  // namespace surfvol
