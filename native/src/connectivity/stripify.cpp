// Stripification for rendering: thesis Section 4.4 (Rössl et al. 2003).
//
// Every node's zig-zag strip is already a triangle strip of length l, l + 2
// vertices, 2(v - 2) + t vertices in all (Theorem 4.1). Strips get longer by
// continuing through one child at every node, greedily in preorder; the
// other child starts a new strip. A strip is a sequence of triangles where
// each shares an edge with the next; as an OpenGL strip (triangle k =
// (s_k, s_k+1, s_k+2)) it needs no extra vertex as long as the turns
// alternate (the zig-zag), and one "swap" vertex where two turns in a row
// go the same way: sending the second-to-last vertex again makes the next
// triangle pivot on it, adds a triangle with a repeated vertex and keeps the
// orientation (its two vertex orders and its position parity both flip).
//
// Which child is "natural" (4.4: "depending on the parity of the strip
// length") follows from the turns. Inside a strip, triangle i turns across
// the edge after its entry edge for even i and before it for odd i, and a
// child strip starts with the former. Entering the left child is the turn
// "after", the right child "before". So after a strip of even length (last
// inner turn "after") the right child continues without any swap and the
// left one costs two; after an odd length both cost one (the left child in
// its first turn, the right one at the junction): the thesis' zero cost
// holds for one parity only, for the other the tie is broken towards the
// left child. Children of length 1 have no first turn, and strips of length
// 1 pass on the turn they were entered with; the costs below count exactly.
// A node with one child always continues into it (at most two swaps, no
// more than the two vertices a new strip would cost).
//
// The vertex sequence is then built from the actual vertex numbers, one
// triangle at a time, which makes the output correct by construction: it
// sends the apex of each triangle, preceded by the swap vertex where the
// edge to the next triangle does not contain the last vertex sent.
#include <algorithm>
#include <array>
#include <numeric>
#include <queue>
#include <span>
#include <tuple>

#include "halfedge_table.h"
#include "surfvol/connectivity.h"
#include "surfvol/errors.h"

namespace surfvol {
namespace {

// Turns: the edge a triangle is left across, relative to its entry edge.
enum Turn : uint8_t { kNoTurn = 0, kAfter = 1, kBefore = 2 };

struct ChainTriangle {
  uint32_t position;  // in the encoder's output order
  uint8_t exit_edge;  // 0, 1, 2 (edge k runs from corner k to corner k + 1), 3: the strip ends
};

class Stripifier {
 public:
  Stripifier(MeshView mesh, const StripTreeEncoding& e, StripExtension extension)
      : mesh_(mesh), e_(e), tree_(e.tree), extension_(extension), halfedges_(mesh) {
    const std::size_t n = tree_.num_nodes();
    node_position_.resize(n);
    subtree_.resize(n);
    link_.assign(mesh.num_triangles(), {-1, -1});
    path_.resize(mesh.num_triangles());
    std::iota(path_.begin(), path_.end(), int32_t(0));
    out_.face_strip.assign(mesh.num_triangles(), -1);
    out_.face_strip_index.assign(mesh.num_triangles(), -1);
  }

  Stripification run() {
    // Node positions, subtree sizes, removed triangles.
    std::size_t node = 0, position = 0;
    struct Root {
      uint32_t node;
      int64_t removed;  // position of the removed triangle, or -1
    };
    std::vector<Root> roots;
    for (const StripTree::Component& c : tree_.components) {
      roots.push_back({uint32_t(node), c.closed ? int64_t(position) : -1});
      position += c.closed ? 1 : 0;
      for (std::size_t v = node; v < node + c.nodes; ++v) {
        node_position_[v] = uint32_t(position);
        position += tree_.lengths[v];
      }
      subtree_sizes(node, node + c.nodes);
      if (extension_ == StripExtension::Optimal) optimal_costs(node, node + c.nodes);
      node += c.nodes;
    }
    for (const Root& r : roots) {
      pending_.push_back({r.node, r.removed});
      while (!pending_.empty()) {
        const auto [start, removed] = pending_.back();
        pending_.pop_back();
        build_chain(start, removed);
      }
    }
    if (extension_ == StripExtension::Optimal) join_path_ends();
    emit_paths();
    return std::move(out_);
  }

 private:
  MeshView mesh_;
  const StripTreeEncoding& e_;
  const StripTree& tree_;
  StripExtension extension_;
  std::vector<uint32_t> node_position_, subtree_;
  // Optimal: the least swaps plus 2 per strip started below a node, for
  // each turn it is entered with (none: it starts a strip).
  std::vector<std::array<int64_t, 3>> best_;
  std::vector<std::pair<uint32_t, int64_t>> pending_;  // chain starts: node, removed triangle or -1
  std::vector<ChainTriangle> chain_;
  detail::HalfedgeTable halfedges_;
  // The strips as paths of faces: per face the half-edges (at most two)
  // across which its path goes on, and a union-find of the faces' paths.
  std::vector<std::array<int32_t, 2>> link_;
  std::vector<int32_t> path_;
  std::vector<int32_t> heads_;  // per path built from the tree: its first face
  std::vector<int32_t> scratch_;
  Stripification out_;

  bool is_split(uint32_t v) const {
    const auto it = std::lower_bound(tree_.splits.begin(), tree_.splits.end(), v,
                                     [](const StripTree::Split& s, uint32_t x) { return s.node < x; });
    return it != tree_.splits.end() && it->node == v;
  }
  int64_t left_child(uint32_t v) const { return tree_.children[v] & strip_children::left_bit ? int64_t(v) + 1 : -1; }
  int64_t right_child(uint32_t v) const {
    if (!(tree_.children[v] & strip_children::right_bit) || is_split(v)) return -1;
    return int64_t(v) + 1 + (left_child(v) >= 0 ? subtree_[v + 1] : 0);
  }

  void subtree_sizes(std::size_t begin, std::size_t end) {
    // Preorder: a node's subtree is followed by its right sibling's, so a
    // backward pass can add children's sizes once their positions are known.
    for (std::size_t v = end; v-- > begin;) subtree_[v] = 0;
    std::vector<std::pair<uint32_t, uint8_t>> stack{{uint32_t(begin), 0}};
    std::size_t next = begin + 1;
    while (!stack.empty()) {
      auto& [v, state] = stack.back();
      const uint8_t c = tree_.children[v];
      if (state == 0 && (state = 1, c & strip_children::left_bit)) {
        stack.push_back({uint32_t(next++), 0});
        continue;
      }
      if (state == 1 && (state = 2, (c & strip_children::right_bit) && !is_split(v))) {
        stack.push_back({uint32_t(next++), 0});
        continue;
      }
      subtree_[v] = uint32_t(next - v);
      stack.pop_back();
    }
  }

  // Continuing from node v (entered with `in`) across turn j into a child:
  // the swaps at the junction and the turn the child counts as entered
  // with. Normally that is j, and a swap is due if v's last turn (its last
  // inner one, or `in` for length 1) was j too. A strip's first triangle
  // is an exception: the builder sends it with its exit edge last, which
  // behaves like the turn "after" whichever edge that is.
  struct Junction {
    int swaps;
    Turn child_in;
  };
  Junction junction(uint32_t v, Turn in, Turn j) const {
    const uint32_t n = tree_.lengths[v];
    if (n >= 2) return {((n - 2) % 2 == 0 ? kAfter : kBefore) == j ? 1 : 0, j};
    if (in == kNoTurn) return {0, kAfter};
    return {in == j ? 1 : 0, j};
  }
  // A child's own first turn is "after": a swap if it is entered with "after".
  int entry_swaps(int64_t child, Turn child_in) const {
    return tree_.lengths[std::size_t(child)] >= 2 && child_in == kAfter ? 1 : 0;
  }

  // Where a strip goes after node v: into `child` across `turn` (-1: it
  // ends there); `restart`, `restart_other`: children that start new strips.
  struct Choice {
    int64_t child = -1;
    Turn turn = kNoTurn, child_in = kNoTurn;
    int64_t restart = -1, restart_other = -1;
  };

  Choice greedy_choice(uint32_t node, Turn in) const {
    const int64_t l = left_child(node), r = right_child(node);
    Choice c;
    if (l >= 0 && r >= 0) {
      const Junction jl = junction(node, in, kAfter), jr = junction(node, in, kBefore);
      const int cl = jl.swaps + entry_swaps(l, jl.child_in), cr = jr.swaps + entry_swaps(r, jr.child_in);
      const bool take_left = cl < cr || (cl == cr && tree_.lengths[node] % 2 == 1);
      c.child = take_left ? l : r;
      c.turn = take_left ? kAfter : kBefore;
      c.child_in = take_left ? jl.child_in : jr.child_in;
      c.restart = take_left ? r : l;
    } else if (l >= 0 || r >= 0) {
      c.child = l >= 0 ? l : r;
      c.turn = l >= 0 ? kAfter : kBefore;
      c.child_in = junction(node, in, c.turn).child_in;
    }
    return c;
  }

  // Cost of the options at node v entered with `in`: [0] end the strip
  // here, [1] continue left, [2] continue right (INT64_MAX if impossible);
  // both without v's own first-turn swap.
  std::array<int64_t, 3> options(uint32_t v, Turn in) const {
    const int64_t l = left_child(v), r = right_child(v);
    const int64_t restart_l = l >= 0 ? 2 + best_[std::size_t(l)][kNoTurn] : 0;
    const int64_t restart_r = r >= 0 ? 2 + best_[std::size_t(r)][kNoTurn] : 0;
    std::array<int64_t, 3> o{restart_l + restart_r, INT64_MAX, INT64_MAX};
    if (l >= 0) {
      const Junction j = junction(v, in, kAfter);
      o[1] = j.swaps + best_[std::size_t(l)][j.child_in] + restart_r;
    }
    if (r >= 0) {
      const Junction j = junction(v, in, kBefore);
      o[2] = j.swaps + best_[std::size_t(r)][j.child_in] + restart_l;
    }
    return o;
  }

  // Children have larger preorder numbers than their parents.
  void optimal_costs(std::size_t begin, std::size_t end) {
    best_.resize(tree_.num_nodes());
    for (std::size_t v = end; v-- > begin;)
      for (Turn in : {kNoTurn, kAfter, kBefore}) {
        const std::array<int64_t, 3> o = options(uint32_t(v), in);
        const int64_t entry = tree_.lengths[v] >= 2 && in == kAfter ? 1 : 0;
        best_[v][in] = entry + std::min({o[0], o[1], o[2]});
      }
  }

  Choice optimal_choice(uint32_t node, Turn in) const {
    const std::array<int64_t, 3> o = options(node, in);
    const int64_t l = left_child(node), r = right_child(node);
    Choice c;
    const std::size_t pick = std::size_t(std::min_element(o.begin(), o.end()) - o.begin());
    if (pick == 1) {
      c.child = l;
      c.turn = kAfter;
      c.restart = r;
    } else if (pick == 2) {
      c.child = r;
      c.turn = kBefore;
      c.restart = l;
    }
    if (pick != 0) {
      c.child_in = junction(node, in, c.turn).child_in;
    } else {
      c.restart = l;
      c.restart_other = r;
    }
    return c;
  }

  void build_chain(uint32_t start, int64_t removed) {
    chain_.clear();
    Turn last = kNoTurn;
    if (removed >= 0) {
      // The removed triangle, left across its edge 0 into the root's gate:
      // that counts as the turn "after" for the root's first turn.
      chain_.push_back({uint32_t(removed), 0});
      last = kAfter;
    }
    for (int64_t v = start; v >= 0;) {
      const auto node = uint32_t(v);
      const uint32_t n = tree_.lengths[node];
      const Choice c = extension_ == StripExtension::Greedy ? greedy_choice(node, last) : optimal_choice(node, last);
      if (c.restart >= 0) pending_.push_back({uint32_t(c.restart), -1});
      if (c.restart_other >= 0) pending_.push_back({uint32_t(c.restart_other), -1});
      const int64_t chosen = c.child;
      const Turn j = c.turn;
      for (uint32_t i = 0; i < n; ++i) {
        const uint8_t exit = i + 1 < n ? (i % 2 == 0 ? 1 : 2) : (j == kNoTurn ? 3 : uint8_t(j));
        chain_.push_back({node_position_[node] + i, exit});
      }
      last = c.child_in;
      v = chosen;
    }
    heads_.push_back(e_.face_order[chain_[0].position]);
    for (std::size_t i = 0; i + 1 < chain_.size(); ++i) {
      const ChainTriangle& t = chain_[i];
      const int32_t f = e_.face_order[t.position];
      link(3 * f + (t.exit_edge + e_.face_rotation[t.position]) % 3);
    }
  }

  int32_t twin(int32_t h) const { return halfedges_.twin[std::size_t(h)]; }
  int32_t origin(int32_t h) const { return mesh_.triangles[std::size_t(h)]; }
  bool is_end(int32_t f) const { return link_[std::size_t(f)][1] < 0; }
  int32_t find(int32_t f) {
    while (path_[std::size_t(f)] != f) f = path_[std::size_t(f)] = path_[std::size_t(path_[std::size_t(f)])];
    return f;
  }
  // Joins the path through half-edge h's face to the one across h.
  void link(int32_t h) {
    const int32_t f = h / 3, g = twin(h) / 3;
    for (auto [face, edge] : {std::pair{f, h}, std::pair{g, twin(h)}}) {
      auto& l = link_[std::size_t(face)];
      (l[0] < 0 ? l[0] : l[1]) = edge;
    }
    path_[std::size_t(find(f))] = find(g);
  }

  // Walks a path from its end face f, at most `steps` faces on: the faces'
  // exit half-edges are appended to `exits`.
  void walk(int32_t f, std::size_t steps, std::vector<int32_t>& exits) const {
    for (int32_t entry = -1; steps-- > 0;) {
      const auto& l = link_[std::size_t(f)];
      const int32_t exit = l[0] >= 0 && l[0] != entry ? l[0] : l[1] != entry ? l[1] : -1;
      if (exit < 0) return;
      exits.push_back(exit);
      entry = twin(exit);
      f = entry / 3;
    }
  }

  // Sends a path as one OpenGL strip: its first face, then each face's exit
  // half-edge (into the next face). Returns the swaps. Every face sends its
  // apex, preceded by the second-to-last vertex where its exit edge does not
  // hold the last vertex sent; the first one is rotated so that its exit
  // edge comes last, which keeps its orientation.
  std::size_t send(int32_t first, std::span<const int32_t> exits, std::vector<int32_t>& out) const {
    const int32_t h = exits.empty() ? 3 * first + 1 : exits[0];
    const int32_t next = detail::next_halfedge(h);
    for (int32_t v : {origin(detail::next_halfedge(next)), origin(h), origin(next)}) out.push_back(v);
    std::size_t swaps = 0;
    for (std::size_t i = 1; i <= exits.size(); ++i) {
      const int32_t entry = twin(exits[i - 1]);
      if (i < exits.size()) {
        const int32_t exit = exits[i];
        const int32_t kept = exit == detail::next_halfedge(entry) ? origin(exit) : origin(entry);
        if (kept != out.back()) {
          out.push_back(out[out.size() - 2]);
          ++swaps;
        }
      }
      out.push_back(origin(detail::prev_halfedge(entry)));
    }
    return swaps;
  }
  std::size_t cost(int32_t first, std::span<const int32_t> exits) {
    scratch_.clear();
    return 3 + exits.size() + send(first, exits, scratch_);
  }

  // The change in vertices sent if the path ending in h's face continues
  // across h into the path that starts there. A swap depends on the turns
  // of its face and of the two before it, so the last three faces of one
  // path and the first three of the other decide it exactly (in this
  // direction; reversed, only a path's first face can differ, by one).
  int64_t join_gain(int32_t h) {
    std::vector<int32_t> tail, head, joined;
    const int32_t f = h / 3, g = twin(h) / 3;
    walk(f, 2, tail);
    int32_t tail_first = tail.empty() ? f : twin(tail.back()) / 3;
    std::reverse(tail.begin(), tail.end());
    for (int32_t& x : tail) x = twin(x);
    walk(g, 2, head);
    joined = tail;
    joined.push_back(h);
    joined.insert(joined.end(), head.begin(), head.end());
    return int64_t(cost(tail_first, joined)) - int64_t(cost(tail_first, tail)) - int64_t(cost(g, head));
  }

  // Beyond the thesis: two strips whose end faces share an edge become one
  // (the tree links only a node's strip to its children's). Greedily, the
  // best gain first; gains of short paths change as they grow, so each is
  // checked again when it comes up.
  void join_path_ends() {
    using Candidate = std::pair<int64_t, int32_t>;  // gain (negative: fewer vertices), half-edge
    std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> queue;
    auto joinable = [&](int32_t h) {
      const int32_t f = h / 3, t = twin(h);
      if (t < 0 || !is_end(f) || !is_end(t / 3)) return false;
      const auto& l = link_[std::size_t(f)];
      return l[0] != h && find(f) != find(t / 3);
    };
    for (int32_t h = 0; h < int32_t(3 * mesh_.num_triangles()); ++h)
      if (joinable(h))
        if (const int64_t gain = join_gain(h); gain < 0) queue.push({gain, h});
    while (!queue.empty()) {
      const auto [gain, h] = queue.top();
      queue.pop();
      if (!joinable(h)) continue;
      const int64_t now = join_gain(h);
      if (now != gain) {
        if (now < 0) queue.push({now, h});
        continue;
      }
      link(h);
    }
  }

  // Each path once, from the first face of the first strip in it (the
  // tree's order) or, for joined paths, from whichever end costs less.
  void emit_paths() {
    std::vector<int32_t> exits, back;
    std::vector<uint8_t> sent(mesh_.num_triangles(), 0);
    for (int32_t first : heads_) {
      if (sent[std::size_t(find(first))]) continue;
      sent[std::size_t(find(first))] = 1;
      if (!is_end(first)) {
        // Joined at both sides: walk to an end.
        exits.clear();
        walk(first, mesh_.num_triangles(), exits);
        first = twin(exits.back()) / 3;
      }
      exits.clear();
      walk(first, mesh_.num_triangles(), exits);
      if (extension_ == StripExtension::Optimal && !exits.empty()) {
        back.assign(exits.rbegin(), exits.rend());
        for (int32_t& x : back) x = twin(x);
        const int32_t last = twin(exits.back()) / 3;
        if (cost(last, back) < cost(first, exits)) {
          first = last;
          exits.swap(back);
        }
      }
      emit_path(first, exits);
    }
  }

  void emit_path(int32_t first, std::span<const int32_t> exits) {
    if (out_.strips > 0) out_.indices.push_back(Stripification::restart_index);
    const auto strip = int32_t(out_.strips++);
    const std::size_t begin = out_.indices.size();
    out_.swaps += send(first, exits, out_.indices);
    out_.cost += out_.indices.size() - begin;
    int32_t f = first;
    for (std::size_t i = 0;; ++i) {
      out_.face_strip[std::size_t(f)] = strip;
      out_.face_strip_index[std::size_t(f)] = int32_t(i);
      if (i == exits.size()) break;
      f = twin(exits[i]) / 3;
    }
  }
};

}  // namespace

Stripification stripify(MeshView mesh, const StripTreeEncoding& encoding, StripExtension extension) {
  if (encoding.face_order.size() != mesh.num_triangles() || encoding.tree.num_triangles() != mesh.num_triangles())
    throw InvalidInput("stripify: the encoding has " + std::to_string(encoding.face_order.size()) +
                       " triangles, the mesh " + std::to_string(mesh.num_triangles()));
  return Stripifier(mesh, encoding, extension).run();
}

Stripification stripify(MeshView mesh, StripExtension extension, const ProgressCallback& progress) {
  return stripify(mesh, encode_strip_tree(mesh, progress), extension);
}

std::vector<int32_t> join_strips(const Stripification& strips) {
  std::vector<int32_t> joined;
  joined.reserve(strips.indices.size() + 3 * strips.strips);
  bool at_start = true;  // of a strip
  for (int32_t index : strips.indices) {
    if (index == Stripification::restart_index) {
      joined.push_back(joined.back());
      at_start = true;
      continue;
    }
    if (at_start && !joined.empty()) {
      // The strip's first triangle must start at an even position.
      joined.push_back(index);
      if (joined.size() % 2 == 1) joined.push_back(index);
    }
    at_start = false;
    joined.push_back(index);
  }
  return joined;
}

}  // namespace surfvol
