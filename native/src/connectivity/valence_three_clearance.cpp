// Valence-3 clearance (thesis 4.3.6): interior valence-3 vertices removed in
// one pass, each fan of 3 triangles merged into one; the re-insertion code
// that tells a decoder which decoded triangles get a vertex back, and the
// encoder and decoder sides of the coder TreeFirstCleared.
#include "connectivity/valence_three_clearance.h"

#include <algorithm>
#include <array>
#include <set>
#include <string>
#include <unordered_set>

#include "connectivity/bit_io.h"
#include "connectivity/halfedge_table.h"
#include "connectivity/range_coder.h"
#include "surfvol/connectivity_streams.h"
#include "surfvol/errors.h"

namespace surfvol {
namespace {

uint64_t edge_key(int32_t a, int32_t b) { return uint64_t(uint32_t(a)) << 32 | uint32_t(b); }

std::array<int32_t, 3> sorted(std::array<int32_t, 3> t) {
  std::sort(t.begin(), t.end());
  return t;
}

// One pass of the clearance.
struct ClearancePass {
  std::vector<int32_t> triangles;              // the kept triangles (input order), then the merged ones
  std::vector<int32_t> kept_source;            // input triangle of each kept triangle
  std::vector<int32_t> removed;                // per merged triangle: the vertex it lost
  std::vector<std::array<uint32_t, 3>> fans;   // per merged triangle: the 3 input triangles it replaces
  std::size_t blocked = 0;                     // interior valence-3 vertices that could not be removed
};

ClearancePass clear_pass(std::span<const int32_t> triangles, std::size_t vertices) {
  const std::size_t m = triangles.size() / 3;
  std::vector<std::vector<uint32_t>> around(vertices);  // triangles of each vertex
  std::unordered_set<uint64_t> half_edges;
  std::set<std::array<int32_t, 3>> faces;
  for (std::size_t t = 0; t < m; ++t) {
    std::array<int32_t, 3> f{triangles[3 * t], triangles[3 * t + 1], triangles[3 * t + 2]};
    for (int k = 0; k < 3; ++k) {
      around[std::size_t(f[k])].push_back(uint32_t(t));
      half_edges.insert(edge_key(f[k], f[(k + 1) % 3]));
    }
    faces.insert(sorted(f));
  }
  std::vector<bool> boundary(vertices, false);
  for (std::size_t t = 0; t < m; ++t)
    for (int k = 0; k < 3; ++k) {
      const int32_t a = triangles[3 * t + k], b = triangles[3 * t + (k + 1) % 3];
      if (!half_edges.count(edge_key(b, a))) boundary[std::size_t(a)] = boundary[std::size_t(b)] = true;
    }
  std::vector<std::size_t> valence(vertices);
  for (std::size_t v = 0; v < vertices; ++v) valence[v] = around[v].size();
  std::vector<bool> dropped(m, false), touched(vertices, false);
  std::vector<std::array<int32_t, 3>> merged;
  ClearancePass pass;
  std::size_t candidates = 0;
  for (std::size_t v = 0; v < vertices; ++v) {
    if (boundary[v] || valence[v] != 3 || around[v].size() != 3) continue;
    ++candidates;
    // The ring a -> b -> c: each fan triangle rotated to start at v is (v, x, y).
    std::array<std::pair<int32_t, int32_t>, 3> ring;
    for (int i = 0; i < 3; ++i) {
      const uint32_t t = around[v][std::size_t(i)];
      int k = 0;
      while (triangles[3 * t + k] != int32_t(v)) ++k;
      ring[std::size_t(i)] = {triangles[3 * t + (k + 1) % 3], triangles[3 * t + (k + 2) % 3]};
    }
    const int32_t a = ring[0].first, b = ring[0].second;
    int32_t c = -1;
    for (const auto& [x, y] : ring)
      if (x == b) c = y;
    const std::array<int32_t, 3> face{a, b, c};
    // Keep the mesh simple: v's fan is still whole (v is not on the ring of a
    // vertex removed before), interior neighbours keep valence >= 3 (boundary
    // ones >= 1), and no triangle on the ring exists yet.
    if (c < 0 || touched[v] || faces.count(sorted(face)) || std::any_of(face.begin(), face.end(), [&](int32_t u) {
          return valence[std::size_t(u)] < (boundary[std::size_t(u)] ? 2u : 4u);
        }))
      continue;
    for (uint32_t t : around[v]) dropped[t] = true;
    for (int32_t u : face) {
      --valence[std::size_t(u)];
      touched[std::size_t(u)] = true;  // its fan changed: not removable in this pass
    }
    valence[v] = 0;
    faces.insert(sorted(face));
    merged.push_back(face);
    pass.removed.push_back(int32_t(v));
    pass.fans.push_back({around[v][0], around[v][1], around[v][2]});
  }
  pass.triangles.reserve(triangles.size());
  for (std::size_t t = 0; t < m; ++t)
    if (!dropped[t]) {
      pass.triangles.insert(pass.triangles.end(), {triangles[3 * t], triangles[3 * t + 1], triangles[3 * t + 2]});
      pass.kept_source.push_back(int32_t(t));
    }
  for (const auto& f : merged) pass.triangles.insert(pass.triangles.end(), f.begin(), f.end());
  pass.blocked = candidates - merged.size();
  return pass;
}

std::size_t index_bits(std::size_t triangles) {
  std::size_t bits = 0;
  while ((std::size_t(1) << bits) < triangles) ++bits;
  return bits;
}

// Which decoded triangles get a vertex back: the count (a varint), then the
// cheaper of a flag per triangle (range coded, one adaptive model; choice
// byte 0) and the triangles' numbers in increasing order (ceil(log2 t) bits
// each; choice byte 1).
std::vector<uint8_t> reinsertion_code(const std::vector<bool>& flags_in_decoded_order, std::size_t count) {
  detail::ByteWriter w;
  w.varint(count);
  if (count == 0) return std::move(w.bytes);
  detail::RangeEncoder rc;
  detail::BitModel model;
  for (bool f : flags_in_decoded_order) rc.encode(model, f);
  std::vector<uint8_t> flags = rc.finish();
  const std::size_t bits = index_bits(flags_in_decoded_order.size());
  if (count * bits < 8 * flags.size()) {
    detail::BitWriter numbers;
    for (std::size_t j = 0; j < flags_in_decoded_order.size(); ++j)
      if (flags_in_decoded_order[j]) numbers.put(uint32_t(j), int(bits));
    w.byte(1);
    w.append(numbers.finish());
  } else {
    w.byte(0);
    w.append(flags);
  }
  return std::move(w.bytes);
}

struct Cleared {
  ClearancePass pass;
  StripTreeEncoding encoding;  // of the cleared mesh
  std::vector<bool> flags;     // per decoded triangle of the cleared mesh: it gets a vertex back
};

Cleared clear_and_encode(MeshView mesh, const ProgressCallback& progress) {
  // The encoder's input checks (valid arrays, oriented manifold) with their
  // messages, before the clearance relies on them.
  validate_mesh(mesh);
  detail::HalfedgeTable{mesh};
  Cleared c;
  c.pass = clear_pass(mesh.triangles, mesh.num_vertices());
  c.encoding = encode_strip_tree({mesh.positions, c.pass.triangles}, progress);
  const std::size_t kept = c.pass.kept_source.size();
  c.flags.resize(c.encoding.face_order.size());
  for (std::size_t j = 0; j < c.flags.size(); ++j) c.flags[j] = std::size_t(c.encoding.face_order[j]) >= kept;
  return c;
}

}  // namespace

ValenceThreeClearance clear_valence_three(MeshView mesh) {
  Cleared c = clear_and_encode(mesh, {});
  ValenceThreeClearance out;
  out.removed = c.pass.removed.size();
  // A second pass counts the valence-3 vertices left (old and new ones).
  const ClearancePass probe = clear_pass(c.pass.triangles, mesh.num_vertices());
  out.kept = probe.removed.size() + probe.blocked;
  out.reinsertion_bits = 8 * reinsertion_code(c.flags, out.removed).size();
  out.triangles = std::move(c.pass.triangles);
  out.encoding = std::move(c.encoding);
  return out;
}

namespace detail {

ClearedMeshCode encode_with_valence_three_clearance(MeshView mesh, const ProgressCallback& progress) {
  const Cleared c = clear_and_encode(mesh, progress);
  const StripTreeEncoding& ce = c.encoding;
  const std::size_t kept = c.pass.kept_source.size();
  ClearedMeshCode out;
  out.reinsertion = reinsertion_code(c.flags, c.pass.removed.size());
  out.encoding.tree = ce.tree;
  // Vertices: the cleared mesh's used ones, then the removed ones in the
  // order of their decoded triangles (the decoder numbers them so), then the
  // truly isolated ones.
  const std::size_t used = ce.vertex_order.size() - ce.tree.isolated_vertices;
  out.encoding.vertex_order.assign(ce.vertex_order.begin(), ce.vertex_order.begin() + std::ptrdiff_t(used));
  std::vector<bool> removed(mesh.num_vertices(), false);
  for (int32_t v : c.pass.removed) removed[std::size_t(v)] = true;
  for (std::size_t j = 0; j < c.flags.size(); ++j)
    if (c.flags[j]) out.encoding.vertex_order.push_back(c.pass.removed[std::size_t(ce.face_order[j]) - kept]);
  for (std::size_t i = used; i < ce.vertex_order.size(); ++i)
    if (!removed[std::size_t(ce.vertex_order[i])]) out.encoding.vertex_order.push_back(ce.vertex_order[i]);
  // Triangles: a kept one as in the cleared code; a merged one (c0 c1 c2) in
  // decoded corner order becomes (c0 c1 w) (c1 c2 w) (c2 c0 w), each the
  // input fan triangle (v x y) with x -> y = c_i -> c_i+1, rotated to start at x.
  const std::span<const int32_t> input = mesh.triangles;
  for (std::size_t j = 0; j < c.flags.size(); ++j) {
    const auto cleared = std::size_t(ce.face_order[j]);
    const uint8_t rotation = ce.face_rotation[j];
    if (!c.flags[j]) {
      out.encoding.face_order.push_back(c.pass.kept_source[cleared]);
      out.encoding.face_rotation.push_back(rotation);
      continue;
    }
    std::array<int32_t, 3> corner;
    for (int k = 0; k < 3; ++k) corner[std::size_t(k)] = c.pass.triangles[3 * cleared + std::size_t((k + rotation) % 3)];
    for (int i = 0; i < 3; ++i) {
      const int32_t x = corner[std::size_t(i)], y = corner[std::size_t((i + 1) % 3)];
      for (uint32_t t : c.pass.fans[cleared - kept])
        for (uint8_t k0 = 0; k0 < 3; ++k0)
          if (input[3 * t + k0] == x && input[3 * t + (k0 + 1) % 3] == y) {
            out.encoding.face_order.push_back(int32_t(t));
            out.encoding.face_rotation.push_back(k0);
          }
    }
  }
  return out;
}

void reinsert_valence_three(DecodedConnectivity& d, std::span<const uint8_t> bytes, uint32_t isolated_vertices) {
  ByteReader r(bytes);
  const uint64_t count = r.varint("valence-3 re-insertion count");
  if (count > isolated_vertices)
    r.fail("valence-3 re-insertion count", std::to_string(count) + " vertices to put back, only " +
                                               std::to_string(isolated_vertices) + " unused");
  const std::size_t triangles = d.triangles.size() / 3;
  if (count > triangles)
    r.fail("valence-3 re-insertion count", std::to_string(count) + " vertices for " + std::to_string(triangles) + " triangles");
  if (count == 0) {
    if (r.remaining() != 0) r.fail("valence-3 re-insertion", "bytes after a count of 0");
    return;
  }
  const uint8_t choice = r.byte("valence-3 re-insertion choice");
  if (choice > 1) r.fail("valence-3 re-insertion choice", "unknown choice " + std::to_string(choice));
  const std::span<const uint8_t> code = r.bytes(r.remaining(), "valence-3 re-insertion code");
  std::vector<bool> flags(triangles, false);
  std::size_t flagged = 0;
  if (choice == 0) {
    if (triangles > max_decisions(code.size()))
      r.fail("valence-3 re-insertion code", std::to_string(triangles) + " flags cannot fit " +
                                                std::to_string(code.size()) + " bytes");
    RangeDecoder rc(code);
    BitModel model;
    for (std::size_t j = 0; j < triangles; ++j) {
      const bool flag = rc.decode(model);
      flags[j] = flag;
      flagged += flag;
    }
    if (rc.exhausted()) r.fail("valence-3 re-insertion code", "the flags end early");
  } else {
    const std::size_t bits = index_bits(triangles);
    if (bits == 0 || count * bits > 8 * uint64_t(code.size()))
      r.fail("valence-3 re-insertion code", std::to_string(count) + " triangle numbers cannot fit " +
                                                std::to_string(code.size()) + " bytes");
    BitReader numbers(code);
    std::size_t previous = 0;
    for (uint64_t k = 0; k < count; ++k) {
      const std::size_t j = numbers.get(int(bits));
      if (j >= triangles || (k > 0 && j <= previous))
        r.fail("valence-3 re-insertion code", "triangle numbers must increase and exist (" + std::to_string(j) + ")");
      flags[j] = true;
      previous = j;
    }
    flagged = count;
  }
  if (flagged != count)
    r.fail("valence-3 re-insertion code", std::to_string(flagged) + " triangles flagged, the count says " +
                                              std::to_string(count));
  // Splitting a triangle 1-to-3 around an unused vertex keeps the mesh an
  // oriented manifold: nothing after this needs checking.
  std::vector<int32_t> out;
  out.reserve(d.triangles.size() + 6 * count);
  auto w = int32_t(d.num_vertices - isolated_vertices);
  for (std::size_t j = 0; j < triangles; ++j) {
    const int32_t a = d.triangles[3 * j], b = d.triangles[3 * j + 1], c = d.triangles[3 * j + 2];
    if (!flags[j]) {
      out.insert(out.end(), {a, b, c});
      continue;
    }
    out.insert(out.end(), {a, b, w, b, c, w, c, a, w});
    ++w;
  }
  d.triangles = std::move(out);
}

}  // namespace detail
}  // namespace surfvol
