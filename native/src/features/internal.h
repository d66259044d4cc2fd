// Internal: pieces shared by the feature-line files.
#pragma once
#include <algorithm>
#include <span>
#include <string>
#include <vector>

#include "surfvol/errors.h"
#include "surfvol/features.h"

namespace surfvol::detail {

// A set of mesh edges as one flag per ring entry (both directions), so that
// a lookup is a scan of one ring and no hash table is built; the inserted
// edges are also listed, and each vertex counts its marked edges.
class EdgeFlags {
 public:
  explicit EdgeFlags(const VertexRings& rings)
      : rings_(rings), flag_(rings.neighbours.size(), 0), degree_(rings.num_vertices(), 0) {}

  // Marks the edge (a, b); false if a and b are not adjacent.
  bool insert(int32_t a, int32_t b) {
    const std::ptrdiff_t ab = slot(a, b), ba = slot(b, a);
    if (ab < 0 || ba < 0) return false;
    if (!flag_[std::size_t(ab)]) {
      flag_[std::size_t(ab)] = flag_[std::size_t(ba)] = 1;
      ++degree_[std::size_t(a)];
      ++degree_[std::size_t(b)];
      list_.push_back({std::min(a, b), std::max(a, b)});
    }
    return true;
  }
  bool contains(int32_t a, int32_t b) const {
    const std::ptrdiff_t ab = slot(a, b);
    return ab >= 0 && flag_[std::size_t(ab)];
  }
  const VertexRings& rings() const { return rings_; }
  // Whether some marked edge ends at a.
  bool touches(std::size_t a) const { return degree_[a] > 0; }
  // Pairs a < b, sorted.
  std::vector<int32_t> pairs() const {
    std::vector<std::pair<int32_t, int32_t>> sorted = list_;
    std::sort(sorted.begin(), sorted.end());
    std::vector<int32_t> out;
    out.reserve(2 * sorted.size());
    for (const auto& [a, b] : sorted) out.insert(out.end(), {a, b});
    return out;
  }

 private:
  std::ptrdiff_t slot(int32_t a, int32_t b) const {
    for (uint32_t k = rings_.offsets[std::size_t(a)]; k < rings_.offsets[std::size_t(a) + 1]; ++k)
      if (rings_.neighbours[k] == b) return std::ptrdiff_t(k);
    return -1;
  }
  const VertexRings& rings_;
  std::vector<uint8_t> flag_;
  std::vector<uint32_t> degree_;
  std::vector<std::pair<int32_t, int32_t>> list_;
};

// Patches: triangles connected across edges that are not feature edges;
// triangles with all corners in one node get -1. Returns the patch count.
int32_t face_patches(MeshView mesh, const EdgeFlags& feature_edges, const std::vector<int32_t>& vertex_node,
                     std::vector<int32_t>& face_patch);

}  // namespace surfvol::detail

namespace surfvol::detail {

// Calls options.progress with the finished fraction of the whole pipeline;
// throws Cancelled when it returns false.
void report(const FeatureOptions& options, double fraction);

// The region {i | values[i] >= threshold} for the options' threshold mode;
// non-finite values are never marked.
FeatureSet threshold_region(std::span<const double> values, const FeatureOptions& options);

// closing, then opening, with the options' neighbourhood.
FeatureSet clean_region(MeshView mesh, const VertexRings& rings, const FeatureSet& region, const FeatureOptions& options);

// skeletonize, preprune, prune and the feature graph; progress from
// `progress_begin` to `progress_end`.
FeatureResult thin_and_extract(MeshView mesh, const VertexRings& rings, FeatureSet region, const FeatureOptions& options,
                               double progress_begin, double progress_end);

// Maps the results on a refined mesh to the input mesh (see
// feature_lines_from_curvature in features.h).
void map_to_input(MeshView input, const VertexRings& input_rings, FeatureResult& result);

}  // namespace surfvol::detail
