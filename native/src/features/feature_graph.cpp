// The feature graph of thinned feature lines (thesis 3.4.4), extracted in
// the thesis' order: nodes, then arcs and branches traced from the nodes,
// then isolated lines and loops, and finally the patches between them.
#include <algorithm>
#include <array>
#include <string>

#include "features/internal.h"
#include "surfvol/errors.h"
#include "surfvol/features.h"

namespace surfvol {
namespace {

struct Tracer {
  const VertexRings& rings;
  const FeatureSet& f;
  const std::vector<int32_t>& vclass;
  const std::vector<int32_t>& node_of;
  std::vector<uint8_t> visited;  // line vertices already on a traced line

  bool is_node(std::size_t v) const { return node_of[v] >= 0; }

  // Next vertex after `cur` coming from `prev`: a node vertex if one is
  // adjacent (the line ends there), otherwise an unvisited line vertex,
  // preferring one that is not also adjacent to `prev` (the line, not a
  // shortcut across a triangle). Right after leaving a node, its other
  // vertices are only taken if nothing else continues (a one-vertex arc
  // from the node back to itself). -1 if the line ends.
  int32_t next(int32_t prev, int32_t cur, int32_t start_node) const {
    int32_t line_candidate = -1, back_into_start = -1;
    bool candidate_touches_prev = true;
    for (int32_t w : rings.ring(std::size_t(cur))) {
      if (w == prev || (!f[std::size_t(w)] && !is_node(std::size_t(w)))) continue;
      if (is_node(std::size_t(w))) {
        if (node_of[std::size_t(w)] == start_node && prev >= 0 && node_of[std::size_t(prev)] == start_node) {
          if (back_into_start < 0) back_into_start = w;
          continue;
        }
        return w;
      }
      if (visited[std::size_t(w)]) continue;
      bool touches_prev = false;
      if (prev >= 0)
        for (int32_t x : rings.ring(std::size_t(w))) touches_prev |= x == prev;
      if (line_candidate < 0 || (candidate_touches_prev && !touches_prev)) {
        line_candidate = w;
        candidate_touches_prev = touches_prev;
      }
    }
    return line_candidate >= 0 ? line_candidate : back_into_start;
  }

  // Follows the line from `first` (already chosen after `from`) until a
  // node, an open end, or a vertex already on the path.
  std::vector<int32_t> trace(int32_t from, int32_t first) {
    std::vector<int32_t> path;
    if (from >= 0) path.push_back(from);
    const int32_t start_node = from >= 0 ? node_of[std::size_t(from)] : -1;
    int32_t prev = from, cur = first;
    for (;;) {
      path.push_back(cur);
      if (is_node(std::size_t(cur))) break;
      visited[std::size_t(cur)] = 1;
      if (vclass[std::size_t(cur)] == int32_t(FeatureClass::BranchEnd) && path.size() > 1) break;
      const int32_t nxt = next(prev, cur, start_node);
      if (nxt < 0) break;
      prev = cur;
      cur = nxt;
    }
    return path;
  }
};

}  // namespace

FeatureGraph feature_graph(MeshView mesh, const VertexRings& rings, const FeatureSet& f) {
  validate_mesh(mesh);
  const std::size_t n = rings.num_vertices();
  if (f.size() != n || mesh.num_vertices() != n)
    throw InvalidInput("feature set, rings and mesh must have the same number of vertices");
  FeatureGraph g;
  g.vertex_class.assign(n, int32_t(FeatureClass::None));
  g.vertex_node.assign(n, -1);
  for (std::size_t v = 0; v < n; ++v) {
    if (!f[v]) continue;
    const int c = complexity(rings, f, v);
    g.vertex_class[v] = int32_t(c > 4 ? FeatureClass::Node : c == 4 ? FeatureClass::Line : FeatureClass::BranchEnd);
  }
  // Where three lines meet at a triangle whose corners all have c_i = 4 (a
  // T junction on a regular mesh: no vertex reaches c_i > 4), the triangle
  // is the node. After pre-pruning a triangle with three feature vertices
  // only occurs where lines meet (3.4.3), so its corners join the nodes.
  const auto& T = mesh.triangles;
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const auto a = std::size_t(T[3 * t]), b = std::size_t(T[3 * t + 1]), c = std::size_t(T[3 * t + 2]);
    if (f[a] && f[b] && f[c])
      for (std::size_t v : {a, b, c}) g.vertex_class[v] = int32_t(FeatureClass::Node);
  }

  // Nodes: connected clusters of node vertices ...
  for (std::size_t s = 0; s < n; ++s) {
    if (g.vertex_class[s] != int32_t(FeatureClass::Node) || g.vertex_node[s] >= 0) continue;
    const auto id = int32_t(g.nodes.size());
    std::vector<int32_t> cluster{int32_t(s)};
    g.vertex_node[s] = id;
    for (std::size_t k = 0; k < cluster.size(); ++k)
      for (int32_t w : rings.ring(std::size_t(cluster[k])))
        if (g.vertex_class[std::size_t(w)] == int32_t(FeatureClass::Node) && g.vertex_node[std::size_t(w)] < 0) {
          g.vertex_node[std::size_t(w)] = id;
          cluster.push_back(w);
        }
    g.nodes.push_back(std::move(cluster));
  }
  // ... plus the vertices enclosed by one node (all neighbours in it), such
  // as centers that pre-pruning removed (Figure 3.19 (b)).
  for (std::size_t v = 0; v < n; ++v) {
    const auto ring = rings.ring(v);
    if (g.vertex_node[v] >= 0 || ring.empty() || rings.boundary[v]) continue;
    const int32_t id = g.vertex_node[std::size_t(ring[0])];
    if (id < 0) continue;
    bool enclosed = true;
    for (int32_t w : ring) enclosed &= g.vertex_node[std::size_t(w)] == id;
    if (!enclosed) continue;
    g.vertex_node[v] = id;
    g.vertex_class[v] = int32_t(FeatureClass::Node);
    g.nodes[std::size_t(id)].push_back(int32_t(v));
  }

  Tracer tracer{rings, f, g.vertex_class, g.vertex_node, std::vector<uint8_t>(n, 0)};
  // Arcs and branches, traced from every node vertex along each line leaving it.
  for (const auto& node : g.nodes)
    for (int32_t u : node)
      for (int32_t w : rings.ring(std::size_t(u))) {
        if (!f[std::size_t(w)] || g.vertex_node[std::size_t(w)] >= 0 || tracer.visited[std::size_t(w)]) continue;
        std::vector<int32_t> path = tracer.trace(u, w);
        (g.vertex_node[std::size_t(path.back())] >= 0 ? g.arcs : g.branches).push_back(std::move(path));
      }
  // Isolated lines: from the open ends nothing has reached.
  for (std::size_t v = 0; v < n; ++v)
    if (g.vertex_class[v] == int32_t(FeatureClass::BranchEnd) && !tracer.visited[v])
      g.isolated_lines.push_back(tracer.trace(-1, int32_t(v)));
  // Loops: what remains are closed lines.
  for (std::size_t v = 0; v < n; ++v)
    if (f[v] && g.vertex_node[v] < 0 && !tracer.visited[v]) g.loops.push_back(tracer.trace(-1, int32_t(v)));

  // Feature edges: consecutive vertices of every line (loops closed), and
  // edges inside nodes.
  detail::EdgeFlags feature_edges(rings);
  auto add_path = [&](const std::vector<int32_t>& p, bool closed) {
    for (std::size_t k = 0; k + 1 < p.size(); ++k) feature_edges.insert(p[k], p[k + 1]);
    if (closed && p.size() > 2) feature_edges.insert(p.back(), p.front());
  };
  for (const auto& p : g.arcs) add_path(p, false);
  for (const auto& p : g.branches) add_path(p, false);
  for (const auto& p : g.isolated_lines) add_path(p, false);
  for (const auto& p : g.loops) add_path(p, true);
  for (std::size_t v = 0; v < n; ++v)
    if (g.vertex_node[v] >= 0)
      for (int32_t w : rings.ring(v))
        if (g.vertex_node[std::size_t(w)] == g.vertex_node[v]) feature_edges.insert(int32_t(v), w);
  g.edges = feature_edges.pairs();
  g.num_patches = detail::face_patches(mesh, feature_edges, g.vertex_node, g.face_patch);
  return g;
}

namespace detail {

// Patches without a triangle adjacency structure. A vertex that no feature
// edge touches ("free") has all its triangles in one patch: they form one
// fan joined by non-feature edges. So the free corners of a triangle are in
// one patch, and a triangle with a free corner is in that corner's patch.
// What remains are the triangles whose three corners are on lines (few: at
// nodes and between lines one edge apart) and the non-feature edges between
// two line vertices; across each such edge the two triangles are united
// explicitly. Union-find over vertices and those triangles; the passes over
// the triangles run in storage order (a breadth-first search over the rings
// of a large mesh is dominated by cache misses).
int32_t face_patches(MeshView mesh, const EdgeFlags& feature_edges, const std::vector<int32_t>& vertex_node,
                     std::vector<int32_t>& face_patch) {
  const VertexRings& rings = feature_edges.rings();
  const auto& T = mesh.triangles;
  const std::size_t n = rings.num_vertices(), m = mesh.num_triangles();
  std::vector<uint8_t> on_line(n);
  for (std::size_t v = 0; v < n; ++v) on_line[v] = feature_edges.touches(v);

  // Triangles with three line corners, by sorted corner triple; they are
  // union-find elements n + index.
  struct Lined {
    std::array<int32_t, 3> key;
    bool operator<(const Lined& o) const { return key < o.key; }
  };
  auto sorted = [](int32_t a, int32_t b, int32_t c) {
    std::array<int32_t, 3> k{a, b, c};
    std::sort(k.begin(), k.end());
    return k;
  };
  std::vector<Lined> lined;
  for (std::size_t t = 0; t < m; ++t) {
    const int32_t a = T[3 * t], b = T[3 * t + 1], c = T[3 * t + 2];
    if (on_line[std::size_t(a)] && on_line[std::size_t(b)] && on_line[std::size_t(c)]) lined.push_back({sorted(a, b, c)});
  }
  std::sort(lined.begin(), lined.end());
  // Union-find element of triangle (a, b, c); -1 for a node triangle.
  auto element = [&](int32_t a, int32_t b, int32_t c) -> int32_t {
    for (int32_t v : {a, b, c})
      if (!on_line[std::size_t(v)]) return v;
    const int32_t node = vertex_node[std::size_t(a)];
    if (node >= 0 && vertex_node[std::size_t(b)] == node && vertex_node[std::size_t(c)] == node) return -1;
    const auto it = std::lower_bound(lined.begin(), lined.end(), Lined{sorted(a, b, c)});
    return int32_t(n) + int32_t(it - lined.begin());
  };

  std::vector<int32_t> parent(n + lined.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = int32_t(i);
  auto find = [&](int32_t x) {
    while (parent[std::size_t(x)] != x) x = parent[std::size_t(x)] = parent[std::size_t(parent[std::size_t(x)])];
    return x;
  };
  auto unite = [&](int32_t a, int32_t b) {
    if (a < 0 || b < 0) return;  // node triangles join no patch
    a = find(a);
    b = find(b);
    if (a != b) parent[std::size_t(std::max(a, b))] = std::min(a, b);
  };
  for (std::size_t t = 0; t < m; ++t) {
    int32_t first = -1;
    for (int k = 0; k < 3; ++k) {
      const int32_t v = T[3 * t + std::size_t(k)];
      if (on_line[std::size_t(v)]) continue;
      if (first < 0) first = v;
      else unite(first, v);
    }
  }
  // Non-feature edges (a, b) between line vertices: the triangles (a, b, c)
  // and (a, b, d) on both sides, c and d a's ring neighbours next to b.
  for (std::size_t a = 0; a < n; ++a) {
    if (!on_line[a]) continue;
    const auto ring = rings.ring(a);
    const std::size_t k = ring.size();
    const bool closed = !rings.boundary[a];
    for (std::size_t i = 0; i < k; ++i) {
      const int32_t b = ring[i];
      if (std::size_t(b) < a || !on_line[std::size_t(b)] || feature_edges.contains(int32_t(a), b)) continue;
      if (!closed && (i == 0 || i + 1 == k)) continue;  // a boundary edge: one triangle only
      const int32_t c = ring[(i + k - 1) % k], d = ring[(i + 1) % k];
      unite(element(int32_t(a), b, c), element(int32_t(a), b, d));
    }
  }

  // Patch ids in the order of their first triangle; -1 inside nodes. The
  // roots are resolved once per element, not once per triangle.
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = find(int32_t(i));
  face_patch.assign(m, -1);
  std::vector<int32_t> id_of_root(parent.size(), -1);
  int32_t num_patches = 0;
  for (std::size_t t = 0; t < m; ++t) {
    const int32_t e = element(T[3 * t], T[3 * t + 1], T[3 * t + 2]);
    if (e < 0) continue;
    int32_t& id = id_of_root[std::size_t(parent[std::size_t(e)])];
    if (id < 0) id = num_patches++;
    face_patch[t] = id;
  }
  return num_patches;
}

}  // namespace detail

}  // namespace surfvol
