// Morphological operators on boolean vertex sets of a triangle mesh, and the
// complexity c_i that skeletonization needs (thesis 3.4.3; Rössl, Kobbelt,
// Seidel 2000). nhd(i) = {i} ∪ 1-ring(i), the only structure element.
#include "surfvol/errors.h"
#include "surfvol/features.h"

namespace surfvol {
namespace {

void check_size(const VertexRings& rings, const FeatureSet& f) {
  if (f.size() != rings.num_vertices())
    throw InvalidInput("feature set has " + std::to_string(f.size()) + " entries, the mesh " +
                       std::to_string(rings.num_vertices()) + " vertices");
}

void check_iterations(int iterations) {
  if (iterations < 0) throw InvalidInput("iterations must be >= 0, got " + std::to_string(iterations));
}

}  // namespace

// dilate(I_F) = { j | ∃ i ∈ I_F : j ∈ nhd(i) }; nhd is symmetric, so j is
// marked iff some member of nhd(j) is.
FeatureSet dilate(const VertexRings& rings, const FeatureSet& f, int iterations) {
  check_size(rings, f);
  check_iterations(iterations);
  FeatureSet current = f, next(f.size());
  for (int it = 0; it < iterations; ++it) {
    for (std::size_t j = 0; j < current.size(); ++j) {
      uint8_t any = current[j];
      for (int32_t i : rings.ring(j)) any |= current[std::size_t(i)];
      next[j] = any;
    }
    current.swap(next);
  }
  return current;
}

// erode(I_F) = { j | nhd(j) ⊆ I_F }.
FeatureSet erode(const VertexRings& rings, const FeatureSet& f, int iterations) {
  check_size(rings, f);
  check_iterations(iterations);
  FeatureSet current = f, next(f.size());
  for (int it = 0; it < iterations; ++it) {
    for (std::size_t j = 0; j < current.size(); ++j) {
      uint8_t all = current[j];
      for (int32_t i : rings.ring(j)) all &= current[std::size_t(i)];
      next[j] = all;
    }
    current.swap(next);
  }
  return current;
}

FeatureSet opening(const VertexRings& rings, const FeatureSet& f, int iterations) {
  return dilate(rings, erode(rings, f, iterations), iterations);
}

FeatureSet closing(const VertexRings& rings, const FeatureSet& f, int iterations) {
  return erode(rings, dilate(rings, f, iterations), iterations);
}

int complexity(const VertexRings& rings, const FeatureSet& f, std::size_t i) {
  const auto ring = rings.ring(i);
  if (ring.empty()) return 0;
  int transitions = 0;
  for (std::size_t k = 0; k + 1 < ring.size(); ++k)
    transitions += f[std::size_t(ring[k])] != f[std::size_t(ring[k + 1])];
  // Closing the cycle: directly for an interior vertex; through a virtual
  // unmarked neighbour outside the mesh for a boundary vertex.
  if (rings.boundary[i])
    transitions += f[std::size_t(ring.front())] + f[std::size_t(ring.back())];
  else
    transitions += f[std::size_t(ring.back())] != f[std::size_t(ring.front())];
  return transitions;
}

bool is_complex(const VertexRings& rings, const FeatureSet& f, std::size_t i, bool boundary_complex) {
  if (!f[i]) return false;
  if (boundary_complex && rings.boundary[i]) return true;
  return complexity(rings, f, i) >= 4;
}

// A boundary vertex is never a center: beyond the boundary is unmarked.
bool is_center(const VertexRings& rings, const FeatureSet& f, std::size_t i) {
  if (!f[i] || rings.boundary[i]) return false;
  for (int32_t j : rings.ring(i))
    if (!f[std::size_t(j)]) return false;
  return true;
}

}  // namespace surfvol
