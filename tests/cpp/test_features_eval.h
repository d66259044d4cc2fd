// Evaluation of detected feature lines against reference creases, shared by
// tests/cpp/test_features_cad.cpp and bench/bench_features.cpp.
//
// Reference (issue 4): the interior edges whose dihedral angle (the angle
// between the two face normals) exceeds 30°; reference vertices are their
// endpoints. Boundary edges are never creases. The reference uses dihedral
// angles; the detection must not.
//
// Within one ring: precision = detected vertices that are a reference vertex
// or adjacent to one; recall = reference vertices that are a detected vertex
// or adjacent to one.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>
#include <vector>

#include "surfvol/features.h"
#include "surfvol/mesh.h"

namespace surfvol::test {

// The reference crease edges: pairs a < b, sorted.
inline std::vector<std::pair<int32_t, int32_t>> dihedral_reference_edges(MeshView mesh, double degrees) {
  const auto& P = mesh.positions;
  const auto& T = mesh.triangles;
  const std::size_t m = mesh.num_triangles();
  std::vector<std::array<double, 3>> normal(m);
  for (std::size_t t = 0; t < m; ++t) {
    const double* a = &P[3 * std::size_t(T[3 * t])];
    const double* b = &P[3 * std::size_t(T[3 * t + 1])];
    const double* c = &P[3 * std::size_t(T[3 * t + 2])];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    std::array<double, 3> nn = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double len = std::sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
    for (double& x : nn) x /= len;
    normal[t] = nn;
  }
  std::map<std::pair<int32_t, int32_t>, std::vector<std::size_t>> faces_of_edge;
  for (std::size_t t = 0; t < m; ++t)
    for (int k = 0; k < 3; ++k) {
      int32_t a = T[3 * t + std::size_t(k)], b = T[3 * t + std::size_t(k + 1) % 3];
      if (a > b) std::swap(a, b);
      faces_of_edge[{a, b}].push_back(t);
    }
  const double cos_limit = std::cos(degrees * std::numbers::pi / 180.0);
  std::vector<std::pair<int32_t, int32_t>> edges;
  for (const auto& [e, faces] : faces_of_edge) {
    if (faces.size() != 2) continue;
    const auto& n0 = normal[faces[0]];
    const auto& n1 = normal[faces[1]];
    if (n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2] < cos_limit) edges.push_back(e);
  }
  return edges;
}

inline std::vector<uint8_t> dihedral_reference(MeshView mesh, double degrees) {
  std::vector<uint8_t> ref(mesh.num_vertices(), 0);
  for (const auto& [a, b] : dihedral_reference_edges(mesh, degrees)) ref[std::size_t(a)] = ref[std::size_t(b)] = 1;
  return ref;
}

inline std::vector<uint8_t> with_one_ring(const VertexRings& rings, const std::vector<uint8_t>& f) {
  std::vector<uint8_t> out = f;
  for (std::size_t v = 0; v < f.size(); ++v)
    if (f[v])
      for (int32_t w : rings.ring(v)) out[std::size_t(w)] = 1;
  return out;
}

struct PrecisionRecall {
  double precision = 0, recall = 0;
  std::size_t detected = 0, reference = 0;
};

inline PrecisionRecall within_one_ring(const VertexRings& rings, const std::vector<uint8_t>& detected,
                                       const std::vector<uint8_t>& reference) {
  const auto near_ref = with_one_ring(rings, reference), near_det = with_one_ring(rings, detected);
  PrecisionRecall pr;
  std::size_t tp_det = 0, tp_ref = 0;
  for (std::size_t v = 0; v < detected.size(); ++v) {
    pr.detected += detected[v] != 0;
    pr.reference += reference[v] != 0;
    tp_det += detected[v] && near_ref[v];
    tp_ref += reference[v] && near_det[v];
  }
  // An empty detection has no false positive, an empty reference nothing to miss.
  pr.precision = pr.detected ? double(tp_det) / double(pr.detected) : 1.0;
  pr.recall = pr.reference ? double(tp_ref) / double(pr.reference) : 1.0;
  return pr;
}

// Exact, per edge (stricter than within one ring): detected feature edges
// (FeatureGraph::edges) that are reference edges, and reference edges that
// were detected.
inline PrecisionRecall edges_exact(const std::vector<int32_t>& detected_pairs,
                                   const std::vector<std::pair<int32_t, int32_t>>& reference) {
  PrecisionRecall pr;
  pr.detected = detected_pairs.size() / 2;
  pr.reference = reference.size();
  std::size_t hits = 0;
  for (std::size_t k = 0; k < detected_pairs.size(); k += 2)
    hits += std::binary_search(reference.begin(), reference.end(), std::pair{detected_pairs[k], detected_pairs[k + 1]});
  pr.precision = pr.detected ? double(hits) / double(pr.detected) : 1.0;
  pr.recall = pr.reference ? double(hits) / double(pr.reference) : 1.0;
  return pr;
}

}  // namespace surfvol::test
