// Ordered 1-rings from a triangle list, without a half-edge structure: per
// vertex, its triangles are chained into a fan by their shared edges. This
// is linear in the mesh size and independent of triangle orientation.
#include <algorithm>
#include <atomic>
#include <span>
#include <string>

#include "common/parallel.h"
#include "surfvol/errors.h"
#include "surfvol/mesh.h"

namespace surfvol {
namespace {

// Why a vertex cannot have an ordered ring.
enum class RingError { None, RepeatedVertex, EdgeWithMoreThanTwoTriangles, SeveralFans };

struct Pair {
  int32_t a, b;
};

// Chains the triangle pairs (a, b) around a vertex into one fan (reordering
// them in place); writes the ring to `out` and returns its length, or sets
// `error`.
std::size_t walk_fan(std::span<Pair> pairs, int32_t* out, bool& open, RingError& error) {
  const std::size_t k = pairs.size();
  open = false;
  if (k == 0) return 0;
  // A boundary fan starts at a neighbour that occurs in one pair only.
  auto count = [&](int32_t x) {
    std::size_t c = 0;
    for (const Pair& p : pairs) c += (p.a == x) + (p.b == x);
    return c;
  };
  std::size_t start = 0;
  bool start_at_a = true;
  std::size_t ends = 0;
  for (std::size_t i = 0; i < k; ++i) {
    for (int32_t x : {pairs[i].a, pairs[i].b}) {
      const std::size_t c = count(x);
      if (c > 2) {
        error = RingError::EdgeWithMoreThanTwoTriangles;
        return 0;
      }
      if (c == 1) {
        if (ends == 0) {
          start = i;
          start_at_a = x == pairs[i].a;
        }
        ++ends;
      }
    }
  }
  open = ends > 0;
  std::swap(pairs[0], pairs[start]);
  if (!start_at_a) std::swap(pairs[0].a, pairs[0].b);
  std::size_t n = 0;
  out[n] = pairs[0].a;
  ++n;
  int32_t current = pairs[0].b;
  for (std::size_t used = 1;; ++used) {
    if (used == k && !open) {  // a closed fan must return to its start
      if (current != pairs[0].a) error = RingError::SeveralFans;
      break;
    }
    out[n] = current;
    ++n;
    if (used == k) break;
    // The next triangle of the fan shares the edge (v, current).
    std::size_t next = used;
    while (next < k && pairs[next].a != current && pairs[next].b != current) ++next;
    if (next == k) {  // the fan ends (or closes) before all triangles were used
      error = RingError::SeveralFans;
      break;
    }
    std::swap(pairs[used], pairs[next]);
    current = pairs[used].a == current ? pairs[used].b : pairs[used].a;
  }
  return n;
}

}  // namespace

VertexRings vertex_rings(MeshView mesh, int threads) {
  validate_mesh(mesh);
  const std::size_t nv = mesh.num_vertices();
  const auto& T = mesh.triangles;
  VertexRings rings;
  rings.offsets.assign(nv + 1, 0);
  rings.boundary.assign(nv, 0);
  std::atomic<std::size_t> first_bad{nv};
  std::vector<uint8_t> error_kind(nv, 0);
  auto fail = [&](std::size_t v, RingError e) {
    error_kind[v] = uint8_t(e);
    std::size_t seen = first_bad.load();
    while (v < seen && !first_bad.compare_exchange_weak(seen, v)) {
    }
  };
  // The pairs (next, previous corner) of every triangle at each vertex, in
  // triangle order, grouped by vertex (a counting sort over one sequential
  // pass through the triangles).
  std::vector<uint32_t> begin(nv + 1, 0);
  for (int32_t v : T) ++begin[std::size_t(v) + 1];
  for (std::size_t v = 0; v < nv; ++v) begin[v + 1] += begin[v];
  std::vector<Pair> pairs(T.size());
  {
    std::vector<uint32_t> fill(begin.begin(), begin.end() - 1);
    for (std::size_t t = 0; t < T.size() / 3; ++t)
      for (std::size_t k = 0; k < 3; ++k)
        pairs[fill[std::size_t(T[3 * t + k])]++] = Pair{T[3 * t + (k + 1) % 3], T[3 * t + (k + 2) % 3]};
  }
  // One walk per vertex into a scratch array with room for every ring (a
  // ring has at most one neighbour more than the vertex has triangles), then
  // the rings are packed.
  std::vector<int32_t> scratch(T.size() + nv);
  detail::parallel_for(nv, threads, [&](std::size_t b, std::size_t e) {
    for (std::size_t v = b; v < e; ++v) {
      const std::span<Pair> fan(pairs.data() + begin[v], begin[v + 1] - begin[v]);
      bool repeated = false;
      for (const Pair& p : fan) repeated |= p.a == int32_t(v) || p.b == int32_t(v) || p.a == p.b;
      if (repeated) {
        fail(v, RingError::RepeatedVertex);
        continue;
      }
      bool open;
      RingError err = RingError::None;
      rings.offsets[v + 1] = uint32_t(walk_fan(fan, scratch.data() + begin[v] + v, open, err));
      rings.boundary[v] = open;
      if (err != RingError::None) fail(v, err);
    }
  });
  if (const std::size_t v = first_bad.load(); v < nv) {
    static const char* why[] = {"", "one of its triangles repeats a vertex",
                                "an edge at it has more than two triangles",
                                "its triangles form more than one fan (non-manifold vertex)"};
    throw InvalidInput("vertex " + std::to_string(v) + " has no ordered 1-ring: " + why[error_kind[v]]);
  }
  for (std::size_t v = 0; v < nv; ++v) rings.offsets[v + 1] += rings.offsets[v];
  rings.neighbours.resize(rings.offsets[nv]);
  detail::parallel_for(nv, threads, [&](std::size_t b, std::size_t e) {
    for (std::size_t v = b; v < e; ++v)
      std::copy_n(scratch.data() + begin[v] + v, rings.offsets[v + 1] - rings.offsets[v],
                  rings.neighbours.data() + rings.offsets[v]);
  });
  return rings;
}

}  // namespace surfvol
