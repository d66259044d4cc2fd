// Test support for the connectivity codec: shared meshes, small meshes, an
// independent topology checker (std::map based, no code shared with the
// library) and random valid strip trees.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <functional>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "surfvol/connectivity.h"
#include "surfvol/errors.h"
#include "surfvol/mesh.h"

namespace surfvol::test {

inline std::vector<std::string> shared_mesh_paths() {
  std::vector<std::string> paths;
  const std::filesystem::path dir = std::filesystem::path(SURFVOL_SHARED_DATA) / "meshes";
  if (std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".off") paths.push_back(e.path().string());
  std::sort(paths.begin(), paths.end());
  return paths;
}

inline std::string stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

// Parsed once per test run: several tests walk all 17 meshes.
inline const Mesh& mesh_at(const std::string& path) {
  static std::map<std::string, Mesh> cache;
  auto it = cache.find(path);
  if (it == cache.end()) it = cache.emplace(path, read_mesh(path)).first;
  return it->second;
}

inline const Mesh& shared_mesh(const std::string& name) {
  return mesh_at((std::filesystem::path(SURFVOL_SHARED_DATA) / "meshes" / (name + ".off")).string());
}

// A mesh from triangles only (positions on a line: connectivity does not use them).
inline Mesh mesh_of(std::vector<int32_t> triangles, int32_t vertices = -1) {
  Mesh m;
  if (vertices < 0) vertices = triangles.empty() ? 0 : *std::max_element(triangles.begin(), triangles.end()) + 1;
  for (int32_t v = 0; v < vertices; ++v) m.positions.insert(m.positions.end(), {double(v), 0.0, 0.0});
  m.triangles = std::move(triangles);
  return m;
}

// The format version byte this build writes (for hand-made headers).
inline uint8_t stream_format_version() { return encode_connectivity(mesh_of({0, 1, 2}).view()).stream[0]; }

// A rows x cols grid of quads, each split by a diagonal (a disk).
inline Mesh grid_disk(int rows, int cols, unsigned seed = 1) {
  std::vector<int32_t> t;
  std::mt19937 rng(seed);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const int a = r * (cols + 1) + c, b = a + 1, d = a + cols + 1, e = d + 1;
      if (rng() % 2) t.insert(t.end(), {a, b, e, a, e, d});
      else t.insert(t.end(), {a, b, d, b, e, d});
    }
  return mesh_of(std::move(t), (rows + 1) * (cols + 1));
}

// grid_disk(8, 9) with a vertex inserted into every 7th triangle (a 1-to-3
// split): interior valence-3 vertices for the clearance (4.3.6).
// `inserted`: how many; `grid`: the grid's triangles, rotated to start at
// their smallest vertex.
inline Mesh grid_with_inserted_vertices(std::size_t* inserted = nullptr,
                                        std::set<std::array<int32_t, 3>>* grid = nullptr) {
  Mesh m = grid_disk(8, 9);
  const std::size_t original = m.triangles.size() / 3;
  std::vector<int32_t> triangles;
  std::size_t count = 0;
  for (std::size_t t = 0; t < original; ++t) {
    const int32_t a = m.triangles[3 * t], b = m.triangles[3 * t + 1], c = m.triangles[3 * t + 2];
    std::array<int32_t, 3> key{a, b, c};
    std::rotate(key.begin(), std::min_element(key.begin(), key.end()), key.end());
    if (grid) grid->insert(key);
    if (t % 7 == 3) {
      const auto v = int32_t(m.positions.size() / 3);
      m.positions.insert(m.positions.end(), {double(v), 1.0, 0.0});
      triangles.insert(triangles.end(), {a, b, v, b, c, v, c, a, v});
      ++count;
    } else {
      triangles.insert(triangles.end(), {a, b, c});
    }
  }
  m.triangles = triangles;
  if (inserted) *inserted = count;
  return m;
}

// Topology of a triangle list, computed independently of the library.
struct Topology {
  bool manifold = true;  // oriented manifold: no repeated vertex in a triangle, each directed edge once, one fan per vertex
  std::size_t components = 0, boundary_loops = 0, edges = 0, used_vertices = 0;
  std::vector<int64_t> component_euler;          // V - E + F per component
  std::vector<std::size_t> component_loops;      // boundary loops per component
  std::vector<std::size_t> component_vertices;   // used vertices per component
};

inline Topology topology(const std::vector<int32_t>& T, std::size_t num_vertices) {
  Topology r;
  const std::size_t m = T.size() / 3;
  // Directed edges, sorted: duplicates and reverses are neighbours in order.
  std::vector<std::pair<int32_t, int32_t>> directed;
  directed.reserve(T.size());
  for (std::size_t f = 0; f < m; ++f)
    for (int k = 0; k < 3; ++k) {
      const int32_t a = T[3 * f + k], b = T[3 * f + (k + 1) % 3];
      if (a == b) r.manifold = false;
      directed.push_back({a, b});
    }
  std::sort(directed.begin(), directed.end());
  if (std::adjacent_find(directed.begin(), directed.end()) != directed.end()) r.manifold = false;
  auto has = [&](int32_t a, int32_t b) { return std::binary_search(directed.begin(), directed.end(), std::make_pair(a, b)); };
  std::vector<int32_t> parent(num_vertices);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int32_t x) {
    while (parent[std::size_t(x)] != x) x = parent[std::size_t(x)] = parent[std::size_t(parent[std::size_t(x)])];
    return x;
  };
  std::vector<uint8_t> used(num_vertices, 0);
  for (std::size_t f = 0; f < m; ++f)
    for (int k = 0; k < 3; ++k) {
      used[std::size_t(T[3 * f + k])] = 1;
      parent[std::size_t(find(T[3 * f + k]))] = find(T[3 * f + (k + 1) % 3]);
    }
  std::vector<int64_t> comp(num_vertices, -1);  // component of each root
  for (std::size_t v = 0; v < num_vertices; ++v)
    if (used[v] && comp[std::size_t(find(int32_t(v)))] < 0) comp[std::size_t(find(int32_t(v)))] = int64_t(r.components++);
  auto component = [&](int32_t v) { return std::size_t(comp[std::size_t(find(v))]); };
  r.component_euler.assign(r.components, 0);
  r.component_loops.assign(r.components, 0);
  r.component_vertices.assign(r.components, 0);
  for (std::size_t v = 0; v < num_vertices; ++v)
    if (used[v]) {
      ++r.used_vertices;
      ++r.component_vertices[component(int32_t(v))];
      ++r.component_euler[component(int32_t(v))];
    }
  // Undirected edges: each directed edge whose reverse is absent or larger.
  std::vector<int32_t> boundary_next(num_vertices, -1);
  for (const auto& [a, b] : directed) {
    const bool reverse = has(b, a);
    if (!reverse || a < b) {
      ++r.edges;
      --r.component_euler[component(a)];
    }
    if (!reverse) {  // a boundary edge; in a manifold each boundary vertex starts exactly one
      if (boundary_next[std::size_t(a)] >= 0) r.manifold = false;
      boundary_next[std::size_t(a)] = b;
    }
  }
  for (std::size_t f = 0; f < m; ++f) ++r.component_euler[component(T[3 * f])];
  std::vector<uint8_t> visited(num_vertices, 0);
  for (std::size_t start = 0; start < num_vertices; ++start) {
    if (boundary_next[start] < 0 || visited[start]) continue;
    ++r.boundary_loops;
    ++r.component_loops[component(int32_t(start))];
    for (auto v = int32_t(start); !visited[std::size_t(v)];) {
      visited[std::size_t(v)] = 1;
      v = boundary_next[std::size_t(v)];
      if (v < 0) {
        r.manifold = false;
        break;
      }
    }
  }
  // One fan per vertex: around v, triangle (v, x, y) is followed by the one
  // with edge v -> y and preceded by the one with edge y' -> v ... i.e. the
  // triangle (v, u, x). Walking both ways from one triangle must reach all.
  using Key = std::pair<int32_t, int32_t>;
  std::vector<std::pair<Key, int32_t>> forward, backward;  // (v, x) -> y and (v, y) -> x of triangle (v, x, y)
  forward.reserve(T.size());
  backward.reserve(T.size());
  for (std::size_t f = 0; f < m; ++f)
    for (int k = 0; k < 3; ++k) {
      const int32_t v = T[3 * f + k], x = T[3 * f + (k + 1) % 3], y = T[3 * f + (k + 2) % 3];
      forward.push_back({{v, x}, y});
      backward.push_back({{v, y}, x});
    }
  std::sort(forward.begin(), forward.end());
  std::sort(backward.begin(), backward.end());
  auto lookup = [](const std::vector<std::pair<Key, int32_t>>& map, int32_t v, int32_t x) -> int32_t {
    const auto it = std::lower_bound(map.begin(), map.end(), std::make_pair(Key{v, x}, INT32_MIN));
    return it != map.end() && it->first == Key{v, x} ? it->second : -1;
  };
  std::vector<std::size_t> degree(num_vertices, 0);
  for (int32_t v : T) ++degree[std::size_t(v)];
  for (std::size_t i = 0; i < forward.size() && r.manifold; ++i) {
    if (i > 0 && forward[i - 1].first.first == forward[i].first.first) continue;  // one start per vertex
    const int32_t v = forward[i].first.first, x0 = forward[i].first.second;
    std::size_t seen = 0;
    bool closed = false;
    for (int32_t x = x0, y; seen <= degree[std::size_t(v)] && (y = lookup(forward, v, x)) >= 0; x = y) {
      ++seen;
      if (y == x0) {
        closed = true;
        break;
      }
    }
    if (!closed)
      for (int32_t w = x0, u; seen <= degree[std::size_t(v)] && (u = lookup(backward, v, w)) >= 0; w = u) ++seen;
    if (seen != degree[std::size_t(v)]) r.manifold = false;
  }
  return r;
}

// Decoded connectivity equals the input up to the encoder's permutations.
inline ::testing::AssertionResult same_connectivity(MeshView input, const StripTreeEncoding& e,
                                                    const DecodedConnectivity& d) {
  const std::size_t n = input.num_vertices(), m = input.num_triangles();
  if (d.num_vertices != n) return ::testing::AssertionFailure() << d.num_vertices << " vertices instead of " << n;
  if (d.triangles.size() != 3 * m) return ::testing::AssertionFailure() << d.triangles.size() / 3 << " triangles";
  std::vector<int32_t> vs(e.vertex_order), fs(e.face_order);
  std::sort(vs.begin(), vs.end());
  std::sort(fs.begin(), fs.end());
  for (std::size_t i = 0; i < n; ++i)
    if (vs[i] != int32_t(i)) return ::testing::AssertionFailure() << "vertex_order is not a permutation";
  for (std::size_t j = 0; j < m; ++j)
    if (fs[j] != int32_t(j)) return ::testing::AssertionFailure() << "face_order is not a permutation";
  for (std::size_t j = 0; j < m; ++j)
    for (int k = 0; k < 3; ++k) {
      const int32_t original = input.triangles[3 * std::size_t(e.face_order[j]) + (std::size_t(k) + e.face_rotation[j]) % 3];
      if (e.vertex_order[std::size_t(d.triangles[3 * j + std::size_t(k)])] != original)
        return ::testing::AssertionFailure() << "decoded triangle " << j << " corner " << k << " differs";
    }
  return ::testing::AssertionSuccess();
}

// A random binary tree with `nodes` nodes whose lengths satisfy Theorem 4.2:
// a valid code of a planar mesh (a disk). `long_strips` picks lengths
// uniformly from the legal set (few boundary vertices), otherwise short ones.
inline StripTree random_planar_tree(std::mt19937& rng, uint32_t nodes, bool long_strips) {
  StripTree t;
  std::vector<uint32_t> sizes{nodes};
  while (!sizes.empty()) {
    const uint32_t size = sizes.back();
    sizes.pop_back();
    const uint32_t left = uint32_t(rng() % size), right = size - 1 - left;
    t.children.push_back(uint8_t((left ? strip_children::left_bit : 0) | (right ? strip_children::right_bit : 0)));
    t.lengths.push_back(0);
    if (right) sizes.push_back(right);
    if (left) sizes.push_back(left);
  }
  // Lengths in postorder from the children's boundary sizes b = 2n - t + 2.
  struct Frame {
    std::size_t node;
    int state;
    int64_t b_left, b_right;
  };
  std::vector<Frame> stack{{0, 0, 2, 2}};
  std::size_t next = 1;
  while (!stack.empty()) {
    Frame& f = stack.back();
    const uint8_t c = t.children[f.node];
    if (f.state == 0 && (f.state = 1, c & strip_children::left_bit)) {
      stack.push_back({next++, 0, 2, 2});
      continue;
    }
    if (f.state == 1 && (f.state = 2, c & strip_children::right_bit)) {
      stack.push_back({next++, 0, 2, 2});
      continue;
    }
    std::vector<uint32_t> legal;
    for (int64_t s = 1; f.b_left + f.b_right - s >= 3; ++s) {
      if (c == strip_children::L && s % 2 == 0) continue;
      if (c == strip_children::R && s != 1 && s % 2 == 1) continue;
      legal.push_back(uint32_t(s));
    }
    const std::size_t pick = long_strips ? rng() % legal.size() : std::min<std::size_t>(rng() % 3, legal.size() - 1);
    t.lengths[f.node] = legal[pick];
    const int64_t b = f.b_left + f.b_right - legal[pick];
    stack.pop_back();
    if (!stack.empty()) (stack.back().state == 1 ? stack.back().b_left : stack.back().b_right) = b;
  }
  t.components.push_back({nodes, false});
  t.num_vertices = nodes + 2;  // Theorem 4.1
  return t;
}

// A postorder stream of `coder` for 200 random planar trees decodes to the
// same triangles as the tree itself; trees with a double edge (Theorem 4.2
// admits them, see docs) are refused by the stream decoder as by every coder.
inline void expect_random_trees_round_trip(ConnectivityCoder coder, unsigned seed) {
  std::mt19937 rng(seed);
  for (int i = 0; i < 200; ++i) {
    const StripTree tree = random_planar_tree(rng, 1 + rng() % 50, i % 2 == 0);
    const std::vector<uint8_t> stream = write_connectivity_stream(tree, {coder, StripTraversal::Postorder});
    std::vector<int32_t> expected;
    try {
      expected = decode_strip_tree(tree, StripTraversal::Postorder).triangles;
    } catch (const ParseError&) {
      EXPECT_THROW(decode_connectivity_stream(stream), ParseError) << "random tree " << i;
      continue;
    }
    EXPECT_EQ(decode_connectivity_stream(stream).triangles, expected) << "random tree " << i;
  }
}

// The first node, in the order a postorder walk checks them, at which a
// planar tree breaks Theorem 4.2: {preorder index, postorder index}, or
// {-1, -1}. (ii) L-nodes odd, R-nodes 1 or even; (i) b = 2n - t + 2 >= 3.
inline std::pair<int64_t, int64_t> first_theorem_42_violation(const StripTree& t) {
  struct Frame {
    std::size_t node;
    int state;
    int64_t n, w;  // nodes and length sum of the subtree so far
  };
  std::vector<Frame> stack{{0, 0, 0, 0}};
  std::size_t next = 1;
  int64_t post = 0;
  while (!stack.empty()) {
    Frame& f = stack.back();
    const uint8_t c = t.children[f.node];
    if (f.state == 0 && (f.state = 1, c & strip_children::left_bit)) {
      stack.push_back({next++, 0, 0, 0});
      continue;
    }
    if (f.state == 1 && (f.state = 2, c & strip_children::right_bit)) {
      stack.push_back({next++, 0, 0, 0});
      continue;
    }
    const int64_t s = t.lengths[f.node], n = f.n + 1, w = f.w + s;
    const bool parity_ok = !(c == strip_children::L && s % 2 == 0) && !(c == strip_children::R && s > 1 && s % 2 == 1);
    if (!parity_ok || w + 1 > 2 * n) return {int64_t(f.node), post};
    ++post;
    stack.pop_back();
    if (!stack.empty()) {
      stack.back().n += n;
      stack.back().w += w;
    }
  }
  return {-1, -1};
}

// The thesis' preorder output of Algorithm 4.1 with 0 for every empty subtree (Figure 4.3).
inline std::vector<uint32_t> preorder_with_zeros(const StripTree& t) {
  std::vector<uint32_t> out;
  std::size_t next = 1;
  std::vector<std::pair<std::size_t, int>> frames{{0, 0}};
  out.push_back(t.lengths[0]);
  while (!frames.empty()) {
    auto& [v, state] = frames.back();
    if (state == 2) {
      frames.pop_back();
      continue;
    }
    const uint8_t bit = state == 0 ? strip_children::left_bit : strip_children::right_bit;
    ++state;
    if (t.children[v] & bit) {
      out.push_back(t.lengths[next]);
      frames.push_back({next++, 0});
    } else {
      out.push_back(0);
    }
  }
  return out;
}

// What decode_connectivity_stream says of `stream`: the ParseError's message, or "accepted".
inline std::string parse_error(std::span<const uint8_t> stream, const ConnectivityDecodeOptions& options = {}) {
  try {
    decode_connectivity_stream(stream, options);
  } catch (const ParseError& e) {
    return e.what();
  }
  return "accepted";
}

// Bytes of x as a LEB128 varint (the streams' counts and sizes).
inline std::size_t varint_bytes(std::size_t x) {
  std::size_t n = 1;
  for (; x >= 0x80; x >>= 7) ++n;
  return n;
}

// `stream` with each single bit from byte `from` on flipped must be refused
// (ParseError; `refused` gets its message) or decode to an oriented manifold.
template <class Refused>
void expect_bit_flips_refused_or_manifold(const std::vector<uint8_t>& stream, std::size_t from, Refused refused) {
  for (std::size_t at = from; at < stream.size(); ++at)
    for (int bit = 0; bit < 8; ++bit) {
      std::vector<uint8_t> bad = stream;
      bad[at] ^= uint8_t(1u << bit);
      try {
        const DecodedConnectivity d = decode_connectivity_stream(bad);
        EXPECT_TRUE(topology(d.triangles, d.num_vertices).manifold) << "byte " << at << " bit " << bit;
      } catch (const ParseError& e) {
        refused(std::string(e.what()));
      }
    }
}

}  // namespace surfvol::test
