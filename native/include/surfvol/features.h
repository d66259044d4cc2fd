// Feature lines by morphology and skeletonization (thesis Section 3.4;
// Rössl, Kobbelt, Seidel: "Extraction of feature lines on triangulated
// surfaces using morphological operators", 2000).
//
// A feature region is a boolean per-vertex set F. Morphological operators
// (dilate, erode, opening, closing) clean it; skeletonization (Algorithm 3.1)
// thins it to lines while preserving its topology; pre-pruning and prune^m
// remove what is not a line; the feature graph (3.4.4) names nodes, arcs,
// branches, loops, isolated lines and the patches between them.
//
// Neighbourhoods are topological (1-rings, nhd(i) = {i} ∪ neighbours, from
// surfvol::vertex_rings), as in the thesis; the mesh must be manifold around
// every vertex, which the ordered traversal of the complexity c_i needs.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "surfvol/mesh.h"
#include "surfvol/progress.h"

namespace surfvol {

// --- Operators on feature sets (one uint8 per vertex, 0 or 1) -------------

using FeatureSet = std::vector<uint8_t>;

FeatureSet dilate(const VertexRings& rings, const FeatureSet& f, int iterations = 1);
FeatureSet erode(const VertexRings& rings, const FeatureSet& f, int iterations = 1);
// opening = dilate^k(erode^k(F)), closing = erode^k(dilate^k(F)).
FeatureSet opening(const VertexRings& rings, const FeatureSet& f, int iterations = 1);
FeatureSet closing(const VertexRings& rings, const FeatureSet& f, int iterations = 1);

// c_i: the number of marked/unmarked transitions around the ring of i. An
// open (boundary) ring is closed through a virtual unmarked neighbour, so the
// mesh boundary acts like unmarked surface.
int complexity(const VertexRings& rings, const FeatureSet& f, std::size_t i);

// Complex: marked and c_i >= 4; with boundary_complex, every marked boundary
// vertex is complex too (the thesis' option: the boundary is part of the lines).
bool is_complex(const VertexRings& rings, const FeatureSet& f, std::size_t i, bool boundary_complex);

// Center: marked, and every neighbour marked.
bool is_center(const VertexRings& rings, const FeatureSet& f, std::size_t i);

// One step of Algorithm 3.1; skeletonize() iterates it to a fixpoint and
// returns the number of steps through `steps` if given.
FeatureSet skeletonize_step(const VertexRings& rings, const FeatureSet& f, bool boundary_complex);
FeatureSet skeletonize(const VertexRings& rings, const FeatureSet& f, bool boundary_complex, int* steps = nullptr);

// Pre-pruning: removes non-complex vertices with more than one marked
// neighbour, one at a time, re-checking the neighbours of each removal,
// until none is left.
FeatureSet preprune(const VertexRings& rings, const FeatureSet& f, bool boundary_complex);

// prune^m: m rounds of removing every non-complex vertex, then the removed
// vertices are restored along every open end that survived (back-tracking
// through the history), so that lines longer than m keep their full length
// and shorter branches disappear. Isolated lines (two open ends, no node)
// longer than m are restored too (the thesis' rounds would eat them from both
// ends; see docs/features.md).
FeatureSet prune(const VertexRings& rings, const FeatureSet& f, int m, bool boundary_complex);

// --- Feature graph (3.4.4) --------------------------------------------------

enum class FeatureClass : int32_t { None = 0, Line = 1, Node = 2, BranchEnd = 3 };

struct FeatureGraph {
  // Node vertices: c_i > 4, or a corner of a triangle whose three corners are
  // feature vertices (where lines meet on regular meshes), plus vertices
  // enclosed by one node; nodes are their connected clusters.
  std::vector<std::vector<int32_t>> nodes;
  std::vector<std::vector<int32_t>> arcs;             // node to node (first and last are node vertices)
  std::vector<std::vector<int32_t>> branches;         // node to open end
  std::vector<std::vector<int32_t>> loops;            // closed, no node (first vertex not repeated)
  std::vector<std::vector<int32_t>> isolated_lines;   // open end to open end
  std::vector<int32_t> vertex_class;                  // n: FeatureClass
  std::vector<int32_t> vertex_node;                   // n: node index or -1
  std::vector<int32_t> edges;                         // 2 per feature edge (vertex pairs of the lines and inside nodes)
  std::vector<int32_t> face_patch;                    // m: patch index (connected across non-feature edges); -1 inside a node
  int32_t num_patches = 0;
};

FeatureGraph feature_graph(MeshView mesh, const VertexRings& rings, const FeatureSet& f);

// --- The whole pipeline -----------------------------------------------------

enum class ThresholdMode {
  Absolute,    // marked where value >= threshold
  Percentile,  // marked where value >= the threshold-th percentile (0..100)
};

struct FeatureOptions {
  ThresholdMode threshold_mode = ThresholdMode::Percentile;
  double threshold = 85.0;
  int closing_iterations = 1;  // fills holes in the region first
  int opening_iterations = 0;  // then removes small specks
  int prune_length = 4;        // m: branches of at most m vertices are removed
  bool boundary_complex = false;
  ProgressCallback progress;
};

struct FeatureResult {
  FeatureSet region;    // the thresholded and cleaned region (before thinning)
  FeatureSet lines;     // after skeletonize, preprune, prune
  FeatureGraph graph;
  int skeleton_steps = 0;
};

// From a per-vertex quantity (e.g. max |κ|): threshold, closing, opening,
// skeletonize, preprune, prune, feature graph. Non-finite values are never
// marked.
FeatureResult feature_lines(MeshView mesh, std::span<const double> values, const FeatureOptions& options = {});

// From a given region (e.g. edited by the user): skeletonize, preprune,
// prune, feature graph. The threshold and morphology options are unused.
FeatureResult feature_lines_from_region(MeshView mesh, const FeatureSet& region, const FeatureOptions& options = {});

}  // namespace surfvol
