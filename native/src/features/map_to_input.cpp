// Maps feature lines found on a midpoint-refined mesh back to the input
// mesh (the last step of feature_lines_from_curvature).
//
// Every refined vertex maps to the corner of its input triangle with the
// largest barycentric coordinate (RefinedMesh::input_vertex). Two refined
// vertices joined by an edge lie in one input triangle and map to corners
// of it, so a refined edge path maps to an input edge path once repeats are
// dropped: lines stay lines, made of input edges, and the patches between
// them are recomputed on the input mesh.
#include <numeric>

#include "features/internal.h"

namespace surfvol::detail {
namespace {

struct UnionFind {
  std::vector<int32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int32_t find(int32_t x) {
    while (parent[std::size_t(x)] != x) x = parent[std::size_t(x)] = parent[std::size_t(parent[std::size_t(x)])];
    return x;
  }
  void unite(int32_t a, int32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::size_t(std::max(a, b))] = std::min(a, b);
  }
};

}  // namespace

void map_to_input(MeshView input, const VertexRings& input_rings, FeatureResult& r) {
  const std::vector<int32_t>& to_input = r.refined.mesh.input_vertex;
  const FeatureGraph& rg = r.refined.graph;
  const std::size_t n = input.num_vertices();
  auto mapped_set = [&](const FeatureSet& f) {
    FeatureSet out(n, 0);
    for (std::size_t v = 0; v < f.size(); ++v)
      if (f[v]) out[std::size_t(to_input[v])] = 1;
    return out;
  };
  r.region = mapped_set(r.refined.region);

  FeatureGraph g;
  g.vertex_class.assign(n, int32_t(FeatureClass::None));
  g.vertex_node.assign(n, -1);

  // Nodes: refined nodes that share an input vertex become one node.
  UnionFind uf(rg.nodes.size());
  std::vector<int32_t> owner(n, -1);
  for (std::size_t k = 0; k < rg.nodes.size(); ++k)
    for (int32_t v : rg.nodes[k]) {
      int32_t& o = owner[std::size_t(to_input[std::size_t(v)])];
      if (o < 0) o = int32_t(k);
      else uf.unite(o, int32_t(k));
    }
  std::vector<int32_t> merged_id(rg.nodes.size(), -1);
  for (std::size_t k = 0; k < rg.nodes.size(); ++k) {
    const auto root = std::size_t(uf.find(int32_t(k)));
    if (merged_id[root] < 0) {
      merged_id[root] = int32_t(g.nodes.size());
      g.nodes.emplace_back();
    }
    merged_id[k] = merged_id[root];
  }
  for (std::size_t k = 0; k < rg.nodes.size(); ++k)
    for (int32_t v : rg.nodes[k]) {
      const auto i = std::size_t(to_input[std::size_t(v)]);
      if (g.vertex_node[i] >= 0) continue;
      g.vertex_node[i] = merged_id[k];
      g.vertex_class[i] = int32_t(FeatureClass::Node);
      g.nodes[std::size_t(merged_id[k])].push_back(int32_t(i));
    }

  // Paths, mapped vertex by vertex without consecutive repeats.
  auto map_path = [&](const std::vector<int32_t>& p, bool closed) {
    std::vector<int32_t> q;
    for (int32_t v : p) {
      const int32_t i = to_input[std::size_t(v)];
      if (q.empty() || q.back() != i) q.push_back(i);
    }
    while (closed && q.size() > 1 && q.back() == q.front()) q.pop_back();
    return q;
  };
  auto inside_one_node = [&](const std::vector<int32_t>& q) {
    const int32_t node = g.vertex_node[std::size_t(q.front())];
    if (node < 0) return false;
    for (int32_t i : q)
      if (g.vertex_node[std::size_t(i)] != node) return false;
    return true;
  };
  // A path that shrank to one vertex, or lies inside one node, is no line
  // of the input mesh; a loop that shrank to two vertices is an isolated line.
  for (const auto& p : rg.arcs)
    if (auto q = map_path(p, false); q.size() > 1 && !inside_one_node(q)) g.arcs.push_back(std::move(q));
  for (const auto& p : rg.branches)
    if (auto q = map_path(p, false); q.size() > 1 && !inside_one_node(q)) g.branches.push_back(std::move(q));
  for (const auto& p : rg.isolated_lines)
    if (auto q = map_path(p, false); q.size() > 1) g.isolated_lines.push_back(std::move(q));
  for (const auto& p : rg.loops) {
    auto q = map_path(p, true);
    if (q.size() > 2) g.loops.push_back(std::move(q));
    else if (q.size() == 2) g.isolated_lines.push_back(std::move(q));
  }

  // Classes: Node > Line > BranchEnd. An open end is a branch end unless
  // another path passes through it.
  std::vector<int32_t> uses(n, 0);
  auto count_uses = [&](const auto& paths) {
    for (const auto& q : paths)
      for (int32_t i : q) ++uses[std::size_t(i)];
  };
  count_uses(g.arcs);
  count_uses(g.branches);
  count_uses(g.isolated_lines);
  count_uses(g.loops);
  for (std::size_t i = 0; i < n; ++i)
    if (uses[i] > 0 && g.vertex_node[i] < 0) g.vertex_class[i] = int32_t(FeatureClass::Line);
  auto mark_end = [&](int32_t i) {
    if (g.vertex_node[std::size_t(i)] < 0 && uses[std::size_t(i)] == 1)
      g.vertex_class[std::size_t(i)] = int32_t(FeatureClass::BranchEnd);
  };
  for (const auto& q : g.branches) mark_end(q.back());
  for (const auto& q : g.isolated_lines) {
    mark_end(q.front());
    mark_end(q.back());
  }

  EdgeFlags feature_edges(input_rings);
  auto add_path = [&](const std::vector<int32_t>& q, bool closed) {
    for (std::size_t k = 0; k + 1 < q.size(); ++k) feature_edges.insert(q[k], q[k + 1]);
    if (closed) feature_edges.insert(q.back(), q.front());
  };
  for (const auto& q : g.arcs) add_path(q, false);
  for (const auto& q : g.branches) add_path(q, false);
  for (const auto& q : g.isolated_lines) add_path(q, false);
  for (const auto& q : g.loops) add_path(q, true);
  for (std::size_t v = 0; v < n; ++v)
    if (g.vertex_node[v] >= 0)
      for (int32_t w : input_rings.ring(v))
        if (g.vertex_node[std::size_t(w)] == g.vertex_node[v]) feature_edges.insert(int32_t(v), w);
  g.edges = feature_edges.pairs();
  g.num_patches = face_patches(input, feature_edges, g.vertex_node, g.face_patch);

  r.lines.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) r.lines[i] = g.vertex_class[i] != int32_t(FeatureClass::None);
  r.graph = std::move(g);
}

}  // namespace surfvol::detail
