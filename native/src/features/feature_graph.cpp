// The feature graph of thinned feature lines (thesis 3.4.4), extracted in
// the thesis' order: nodes, then arcs and branches traced from the nodes,
// then isolated lines and loops, and finally the patches between them.
#include <algorithm>
#include <string>

#include "common/vertex_corners.h"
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
  // shortcut across a triangle). -1 if the line ends.
  int32_t next(int32_t prev, int32_t cur, int32_t start_node) const {
    int32_t line_candidate = -1;
    bool candidate_touches_prev = true;
    for (int32_t w : rings.ring(std::size_t(cur))) {
      if (w == prev || (!f[std::size_t(w)] && !is_node(std::size_t(w)))) continue;
      if (is_node(std::size_t(w))) {
        // Do not step straight back into the node we started from.
        if (node_of[std::size_t(w)] == start_node && prev >= 0 && node_of[std::size_t(prev)] == start_node) continue;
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
    return line_candidate;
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

int32_t face_patches(MeshView mesh, const EdgeFlags& feature_edges, const std::vector<int32_t>& vertex_node,
                     std::vector<int32_t>& face_patch) {
  const auto& T = mesh.triangles;
  const detail::VertexCorners vc(mesh);
  const std::size_t m = mesh.num_triangles();
  // Faces with all corners in one node are part of that node: patch -1.
  constexpr int32_t kUnassigned = -2;
  face_patch.assign(m, kUnassigned);
  for (std::size_t t = 0; t < m; ++t) {
    const int32_t node = vertex_node[std::size_t(T[3 * t])];
    if (node >= 0 && vertex_node[std::size_t(T[3 * t + 1])] == node && vertex_node[std::size_t(T[3 * t + 2])] == node)
      face_patch[t] = -1;
  }
  int32_t num_patches = 0;
  std::vector<std::size_t> stack;
  for (std::size_t s = 0; s < m; ++s) {
    if (face_patch[s] != kUnassigned) continue;
    const int32_t id = num_patches++;
    face_patch[s] = id;
    stack.assign(1, s);
    while (!stack.empty()) {
      const std::size_t t = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const int32_t a = T[3 * t + std::size_t(k)], b = T[3 * t + std::size_t(k + 1) % 3];
        if (feature_edges.contains(a, b)) continue;
        for (uint32_t i = vc.offsets[std::size_t(a)]; i < vc.offsets[std::size_t(a) + 1]; ++i) {
          const std::size_t t2 = vc.corners[i] / 3;
          if (face_patch[t2] != kUnassigned) continue;
          if (T[3 * t2] == b || T[3 * t2 + 1] == b || T[3 * t2 + 2] == b) {
            face_patch[t2] = id;
            stack.push_back(t2);
          }
        }
      }
    }
  }
  return num_patches;
}

}  // namespace detail

}  // namespace surfvol
