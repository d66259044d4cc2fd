// Thinning of a feature region to lines: skeletonization (Algorithm 3.1),
// pre-pruning and prune^m with back-tracking (thesis 3.4.3).
#include <algorithm>
#include <deque>
#include <string>

#include "surfvol/errors.h"
#include "surfvol/features.h"

namespace surfvol {
namespace {

int marked_neighbours(const VertexRings& rings, const FeatureSet& f, std::size_t i) {
  int n = 0;
  for (int32_t j : rings.ring(i)) n += f[std::size_t(j)];
  return n;
}

void check_size(const VertexRings& rings, const FeatureSet& f) {
  if (f.size() != rings.num_vertices())
    throw InvalidInput("feature set has " + std::to_string(f.size()) + " entries, the mesh " +
                       std::to_string(rings.num_vertices()) + " vertices");
}

}  // namespace

// Algorithm 3.1: for every center i, remove each marked neighbour j that is
// neither a center nor complex. Centers are taken w.r.t. the set the step
// starts from (I_F) and complexity w.r.t. the set being thinned (I_F'):
//  - centers of I_F make each step peel exactly the outer layer, "which is
//    equivalent to erosion" (3.4.3). Taking them w.r.t. I_F' as well lets a
//    removal turn the next layer's vertices into non-centers within the same
//    step, and the region is eaten unevenly in index order;
//  - complexity w.r.t. I_F' is what preserves the topology: a vertex is
//    removed only while its marked neighbours form a single run around it.
FeatureSet skeletonize_step(const VertexRings& rings, const FeatureSet& f, bool boundary_complex) {
  check_size(rings, f);
  FeatureSet g = f;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (!is_center(rings, f, i)) continue;
    for (int32_t nj : rings.ring(i)) {
      const auto j = std::size_t(nj);
      if (g[j] && !is_center(rings, f, j) && !is_complex(rings, g, j, boundary_complex)) g[j] = 0;
    }
  }
  return g;
}

// Algorithm 3.1 iterated to its fixpoint without the full pass per step of
// skeletonize_step. A step can only remove a non-center that is adjacent to
// a center (of the step's input), so it suffices to keep that layer: the
// marked non-centers with a center neighbour. Sets only shrink, so a vertex
// never becomes a center again, and a layer vertex without a center
// neighbour is never removable again and leaves the layer for good. The
// centers next to the layer are visited in index order and their rings in
// ring order, as skeletonize_step does (removals within a step change the
// complexity of later candidates, so the order is part of the algorithm);
// the test SkeletonizeEqualsIteratedSteps checks the equality. Each marked
// vertex counts its unmarked neighbours (the virtual neighbour beyond the
// mesh boundary counts as one), so that "center" is a lookup.
FeatureSet skeletonize(const VertexRings& rings, const FeatureSet& f, bool boundary_complex, int* steps) {
  check_size(rings, f);
  const std::size_t n = f.size();
  FeatureSet g = f;
  std::vector<int32_t> unmarked(n, 0);
  for (std::size_t v = 0; v < n; ++v)
    if (g[v]) {
      int32_t c = rings.boundary[v];
      for (int32_t w : rings.ring(v)) c += !g[std::size_t(w)];
      unmarked[v] = c;
    }
  auto center = [&](std::size_t v) { return g[v] && unmarked[v] == 0; };
  // 1: in the layer; 2: a center collected for the current step.
  std::vector<uint8_t> state(n, 0);
  std::vector<int32_t> layer, centers, removed, next_layer;
  auto has_center_neighbour = [&](std::size_t v) {
    for (int32_t w : rings.ring(v))
      if (center(std::size_t(w))) return true;
    return false;
  };
  for (std::size_t v = 0; v < n; ++v)
    if (g[v] && !center(v) && has_center_neighbour(v)) {
      state[v] = 1;
      layer.push_back(int32_t(v));
    }
  int count = 0;
  for (;;) {
    centers.clear();
    for (int32_t v : layer)
      for (int32_t w : rings.ring(std::size_t(v)))
        if (state[std::size_t(w)] == 0 && center(std::size_t(w))) {
          state[std::size_t(w)] = 2;
          centers.push_back(w);
        }
    std::sort(centers.begin(), centers.end());
    removed.clear();
    for (int32_t i : centers)
      for (int32_t nj : rings.ring(std::size_t(i))) {
        const auto j = std::size_t(nj);
        if (state[j] == 1 && g[j] && !is_complex(rings, g, j, boundary_complex)) {
          g[j] = 0;
          removed.push_back(nj);
        }
      }
    for (int32_t i : centers) state[std::size_t(i)] = 0;
    if (removed.empty()) break;
    ++count;
    for (int32_t v : removed)
      for (int32_t w : rings.ring(std::size_t(v))) ++unmarked[std::size_t(w)];
    // The next layer: survivors of this one, and the marked neighbours of
    // removed vertices (they have an unmarked neighbour now); then only
    // those that still touch a center.
    next_layer.clear();
    for (int32_t v : layer)
      if (g[std::size_t(v)]) next_layer.push_back(v);
      else state[std::size_t(v)] = 0;
    for (int32_t v : removed)
      for (int32_t w : rings.ring(std::size_t(v)))
        if (g[std::size_t(w)] && state[std::size_t(w)] != 1) {
          state[std::size_t(w)] = 1;
          next_layer.push_back(w);
        }
    layer.clear();
    for (int32_t v : next_layer)
      if (has_center_neighbour(std::size_t(v))) layer.push_back(v);
      else state[std::size_t(v)] = 0;
  }
  if (steps) *steps = count;
  return g;
}

// Removes non-complex vertices that are not line ends (more than one marked
// neighbour) one at a time; each removal may make a neighbour removable, so
// neighbours go back on the work list.
FeatureSet preprune(const VertexRings& rings, const FeatureSet& f, bool boundary_complex) {
  check_size(rings, f);
  FeatureSet g = f;
  std::deque<std::size_t> work;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g[i]) work.push_back(i);
  std::vector<uint8_t> queued(g.begin(), g.end());
  while (!work.empty()) {
    const std::size_t i = work.front();
    work.pop_front();
    queued[i] = 0;
    if (!g[i] || is_complex(rings, g, i, boundary_complex) || marked_neighbours(rings, g, i) <= 1) continue;
    g[i] = 0;
    for (int32_t nj : rings.ring(i)) {
      const auto j = std::size_t(nj);
      if (g[j] && !queued[j]) {
        queued[j] = 1;
        work.push_back(j);
      }
    }
  }
  return g;
}

FeatureSet prune(const VertexRings& rings, const FeatureSet& f, int m, bool boundary_complex) {
  check_size(rings, f);
  if (m < 0) throw InvalidInput("prune length must be >= 0, got " + std::to_string(m));
  FeatureSet g = f;
  // History: the round (1..m) in which each vertex was removed, 0 if never.
  std::vector<int32_t> removed_in(g.size(), 0);
  // The rounds only look at marked vertices: kept in a list, so that a round
  // costs the size of the lines, not of the mesh.
  std::vector<std::size_t> marked, round, removed;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g[i]) marked.push_back(i);
  for (int r = 1; r <= m; ++r) {
    round.clear();
    for (std::size_t i : marked)
      if (!is_complex(rings, g, i, boundary_complex)) round.push_back(i);
    if (round.empty()) break;
    for (std::size_t i : round) {
      g[i] = 0;
      removed_in[i] = r;
    }
    removed.insert(removed.end(), round.begin(), round.end());
    std::erase_if(marked, [&](std::size_t i) { return !g[i]; });
  }
  // Back-tracking from every open end that survived: its line was longer
  // than m, so restore the vertices removed from it, newest first (each one
  // removed in the round before its restored neighbour). The restored
  // vertices must form lines: a vertex continues into at most 2 - (its
  // marked neighbours) removed ones, the smallest indices first. So a
  // survivor that was eaten from both sides (the middle of a line) gets both
  // sides back, and where a line was eaten through a node that turned into a
  // line vertex once its short branches were gone, only one of those
  // branches continues the line and the others stay removed.
  std::vector<std::pair<std::size_t, int32_t>> stack;
  for (std::size_t e : marked)
    if (!is_complex(rings, g, e, boundary_complex)) stack.push_back({e, m});
  std::vector<std::size_t> candidates;
  while (!stack.empty()) {
    const auto [v, r] = stack.back();
    stack.pop_back();
    if (r == 0) continue;
    candidates.clear();
    int marked_around = 0;
    for (int32_t nu : rings.ring(v)) {
      const auto u = std::size_t(nu);
      marked_around += g[u];
      if (!g[u] && removed_in[u] == r) candidates.push_back(u);
    }
    std::sort(candidates.begin(), candidates.end());
    const auto allowed = std::size_t(std::max(0, 2 - marked_around));
    for (std::size_t k = 0; k < candidates.size() && k < allowed; ++k) {
      g[candidates[k]] = 1;
      stack.push_back({candidates[k], r - 1});
    }
  }
  // Lines of m+1 .. 2m vertices without a node were eaten from both ends
  // and left no open end to start from. Every removed component that
  // touches no feature vertex was such a line, possibly with short branches
  // at a node that dissolved; its longest path (double sweep of breadth-first
  // searches: exact on trees, which thin lines are) is restored if it is
  // longer than m.
  std::vector<uint8_t> seen(g.size(), 0);
  std::vector<int32_t> parent(g.size(), -1);
  std::vector<std::size_t> component, order;
  auto in_component = [&](std::size_t u) { return !g[u] && removed_in[u] != 0; };
  // Breadth-first from `start` inside the component; returns the last vertex
  // reached (a farthest one) and leaves the search tree in `parent`.
  auto farthest = [&](std::size_t start) {
    for (std::size_t u : component) parent[u] = -1;
    order.assign(1, start);
    parent[start] = int32_t(start);
    for (std::size_t k = 0; k < order.size(); ++k)
      for (int32_t nu : rings.ring(order[k]))
        if (in_component(std::size_t(nu)) && parent[std::size_t(nu)] < 0) {
          parent[std::size_t(nu)] = int32_t(order[k]);
          order.push_back(std::size_t(nu));
        }
    return order.back();
  };
  for (std::size_t s : removed) {
    if (g[s] || seen[s]) continue;
    component.assign(1, s);
    seen[s] = 1;
    bool touches_feature = false;
    for (std::size_t k = 0; k < component.size(); ++k)
      for (int32_t nu : rings.ring(component[k])) {
        const auto u = std::size_t(nu);
        if (g[u]) touches_feature = true;
        if (in_component(u) && !seen[u]) {
          seen[u] = 1;
          component.push_back(u);
        }
      }
    if (touches_feature || component.size() <= std::size_t(m)) continue;
    const std::size_t a = farthest(s), b = farthest(a);
    std::size_t length = 1;
    for (std::size_t u = b; u != a; u = std::size_t(parent[u])) ++length;
    if (length <= std::size_t(m)) continue;
    for (std::size_t u = b;; u = std::size_t(parent[u])) {
      g[u] = 1;
      if (u == a) break;
    }
  }
  // A node made of a full triangle (3.4.4) that lost its branches leaves a
  // corner that is neither complex nor an end; pre-pruning removes it, as
  // it would have before pruning.
  return preprune(rings, g, boundary_complex);
}

}  // namespace surfvol
