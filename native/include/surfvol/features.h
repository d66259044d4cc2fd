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
// Dilation and erosion can optionally use geometric neighbourhoods
// (Euclidean or geodesic radius), which the thesis suggests for irregular
// meshes; skeletonization always works on the ordered 1-rings.
//
// Two pipelines:
//  - feature_lines(mesh, values): any per-vertex quantity the caller passes;
//  - feature_lines_from_curvature(mesh): the thesis' setup (3.4.2) done in
//    the core: coarse meshes are refined first (midpoint subdivision), the
//    normal-based curvature is computed on the refined mesh, its max |κ| is
//    made scale-invariant (max |κ| times a local length: sin of half the
//    angle the normal turns across a crease), thresholded, thinned, and the lines are
//    mapped back to the input mesh. docs/features.md has the measurements
//    behind every default.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "surfvol/curvature.h"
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

// Structure element of dilate and erode.
enum class Neighbourhood {
  Ring,       // nhd(i) = {i} ∪ 1-ring(i): the thesis' topological operators
  Euclidean,  // the vertices reachable from i along edges without leaving the ball |x - x_i| <= radius
  Geodesic,   // the vertices whose shortest edge path from i is at most radius long
};

// Geometric dilate/erode/opening/closing with the structure element N(i) of
// `kind` (Ring ignores positions and radius): dilate(F) = ∪_{i∈F} N(i),
// erode(F) = {j | N(j) ⊆ F}. They form an adjunction, so closing is
// extensive and opening anti-extensive, and both are idempotent, for any
// radius. `positions` are the mesh's (3n); radius is a length (> 0).
FeatureSet dilate(const VertexRings& rings, std::span<const double> positions, const FeatureSet& f,
                  Neighbourhood kind, double radius, int iterations = 1);
FeatureSet erode(const VertexRings& rings, std::span<const double> positions, const FeatureSet& f,
                 Neighbourhood kind, double radius, int iterations = 1);
FeatureSet opening(const VertexRings& rings, std::span<const double> positions, const FeatureSet& f,
                   Neighbourhood kind, double radius, int iterations = 1);
FeatureSet closing(const VertexRings& rings, std::span<const double> positions, const FeatureSet& f,
                   Neighbourhood kind, double radius, int iterations = 1);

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
// returns the number of steps through `steps` if given. skeletonize() only
// visits the outer layer of the region in each step; its result is
// identical to iterating skeletonize_step.
FeatureSet skeletonize_step(const VertexRings& rings, const FeatureSet& f, bool boundary_complex);
FeatureSet skeletonize(const VertexRings& rings, const FeatureSet& f, bool boundary_complex, int* steps = nullptr);

// Pre-pruning: removes non-complex vertices with more than one marked
// neighbour, one at a time, re-checking the neighbours of each removal,
// until none is left.
FeatureSet preprune(const VertexRings& rings, const FeatureSet& f, bool boundary_complex);

// prune^m: m rounds of removing every non-complex vertex, then the removed
// vertices are restored from every open end that survived (back-tracking
// through the history, keeping the restored vertices a line: not the
// branches of a node that dissolved on the way), so that lines longer than
// m keep their full length and shorter branches disappear. Lines without a surviving end
// (eaten from both ends) are restored along their longest path if it is
// longer than m (the thesis' rounds would lose them; see docs/features.md).
// Finally pre-pruning removes what the removals left thick (a full-triangle
// node without its branches).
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
  std::vector<int32_t> edges;                         // 2 per feature edge (vertex pairs of the lines and inside nodes), a < b, sorted
  std::vector<int32_t> face_patch;                    // m: patch index (connected across non-feature edges); -1 inside a node
  int32_t num_patches = 0;
};

FeatureGraph feature_graph(MeshView mesh, const VertexRings& rings, const FeatureSet& f);

// --- Refinement and feature strength (for feature_lines_from_curvature) ------

// `levels` rounds of 1-to-4 midpoint subdivision (each triangle into four
// by its edge midpoints; the geometry is unchanged, the sampling is denser).
// The first num_vertices() vertices are the input's, in order.
struct RefinedMesh {
  Mesh mesh;
  int levels = 0;
  // Per refined vertex: the corner of its input triangle with the largest
  // barycentric coordinate (ties: the smaller vertex index). Consecutive
  // vertices of a refined edge path map to equal or adjacent input vertices.
  std::vector<int32_t> input_vertex;
  std::vector<int32_t> input_triangle;  // per refined triangle: the input triangle it lies in
};
RefinedMesh midpoint_refinement(MeshView mesh, int levels);

// Vertex count after `levels` rounds of midpoint_refinement (exact: V + E
// per round), without refining; the second form from the counts of
// vertices, distinct edges and triangles.
std::size_t midpoint_refinement_vertices(MeshView mesh, int levels);
std::size_t midpoint_refinement_vertices(std::size_t vertices, std::size_t edges, std::size_t triangles, int levels);

// How max |κ| is turned into a detection strength.
enum class StrengthScale {
  None,            // max |κ| itself: 1/length, depends on the scale and the sampling of the mesh
  MeanEdgeLength,  // max |κ| times the mean length of the vertex's edges
  SqrtArea,        // max |κ| times sqrt of the vertex area (a third of its triangles' area)
  PrincipalWidth,  // max |κ| times the width of the 1-ring along the principal direction of max |κ|
                   // (harmonic mean of its reach on the two sides): at a crease of dihedral angle θ
                   // between flat faces this is sin(θ/2)
};

// Per-vertex strength from a curvature result of the same mesh; NaN where the
// curvature is invalid. threads = 0: all cores.
std::vector<double> feature_strength(MeshView mesh, const VertexRings& rings, const CurvatureResult& curvature,
                                     StrengthScale scale, int threads = 0);

// The ridge/valley criterion: vertex i passes if strength[i] is not smaller
// than the strength of any neighbour j that lies across the line, i.e. whose
// edge makes an angle of at most 45° with the principal direction of max |κ|
// at i (a crest of max |κ|: a ridge where that curvature is positive, a
// valley where it is negative). NaN strength never passes.
FeatureSet ridge_valley_vertices(MeshView mesh, const VertexRings& rings, const CurvatureResult& curvature,
                                 std::span<const double> strength);

// --- The whole pipeline -----------------------------------------------------

enum class ThresholdMode {
  Absolute,    // marked where value >= threshold
  Percentile,  // marked where value >= the threshold-th percentile (0..100)
  Angle,       // marked where value >= sin(threshold / 2), threshold in degrees (0, 180]: with
               // StrengthScale::PrincipalWidth this marks creases sharper than `threshold` degrees
};

struct FeatureOptions {
  ThresholdMode threshold_mode = ThresholdMode::Percentile;
  double threshold = 85.0;
  int closing_iterations = 1;  // fills holes in the region first
  int opening_iterations = 0;  // then removes small specks
  int prune_length = 4;        // m: branches of at most m vertices are removed
  bool boundary_complex = false;
  // Structure element of closing and opening; the radius is in mean edge
  // lengths of the mesh the operators run on (the refined mesh, if any).
  Neighbourhood neighbourhood = Neighbourhood::Ring;
  double neighbourhood_radius = 2.0;
  // Only feature_lines_from_curvature:
  StrengthScale strength_scale = StrengthScale::PrincipalWidth;
  bool ridge_valley = false;   // region = thresholded and ridge_valley_vertices
  int refine_levels = 3;       // midpoint subdivisions before the curvature ...
  std::size_t refine_max_vertices = 1'000'000;  // ... as many as keep the refined mesh at most this large
  CurvatureOptions curvature;  // normals are estimated on the (refined) mesh; its threads are used
                               // throughout (rings, strength); its progress is unused (see `progress`)
  ProgressCallback progress;
};

// The parameter set measured on the CAD meshes (docs/features.md): the
// defaults, with threshold_mode = Angle and threshold = 30 (degrees).
FeatureOptions crease_options();

struct FeatureResult {
  FeatureSet region;    // the thresholded and cleaned region (before thinning)
  FeatureSet lines;     // after skeletonize, preprune, prune
  FeatureGraph graph;
  int skeleton_steps = 0;
  // feature_lines_from_curvature only:
  std::vector<double> strength;  // per input vertex (taken on the refined mesh, whose first n vertices they are)
  int refinement_levels = 0;
  // With refinement, region, lines and graph are those of `refined`, mapped
  // to the input mesh through RefinedMesh::input_vertex (see
  // feature_lines_from_curvature; `lines` is then every vertex of the mapped
  // graph); `refined` holds the originals.
  struct Refined {
    RefinedMesh mesh;
    FeatureSet region, lines;
    FeatureGraph graph;
  } refined;
};

// From a per-vertex quantity (e.g. max |κ|): threshold, closing, opening,
// skeletonize, preprune, prune, feature graph. Non-finite values are never
// marked. The strength, ridge and refinement options are unused.
FeatureResult feature_lines(MeshView mesh, std::span<const double> values, const FeatureOptions& options = {});

// From a given region (e.g. edited by the user): skeletonize, preprune,
// prune, feature graph. The threshold and morphology options are unused.
FeatureResult feature_lines_from_region(MeshView mesh, const FeatureSet& region, const FeatureOptions& options = {});

// The thesis' pipeline on a mesh: midpoint refinement (refine_levels, capped
// by refine_max_vertices), normal-based curvature on the refined mesh,
// strength (strength_scale), threshold (optionally ∧ ridge_valley), closing,
// opening, skeletonize, preprune, prune and feature graph on the refined
// mesh; then everything is mapped to the input mesh: a vertex is a line
// (region) vertex if a refined line (region) vertex maps to it, graph paths
// are mapped vertex by vertex (repeats dropped), nodes that share an input
// vertex merge, feature edges are the mapped consecutive pairs, and the
// patches are recomputed on the input mesh from them.
FeatureResult feature_lines_from_curvature(MeshView mesh, const FeatureOptions& options = crease_options());

}  // namespace surfvol
