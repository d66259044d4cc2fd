// Line-art approach 1 of thesis Section 3.5.1 (Rössl, Kobbelt, Seidel 2000):
// lines of curvature on the triangle mesh, precomputed once per mesh, and a
// per-view tone mapping that draws each of them to a fraction of its length.
//
// Tracing (curvature_lines): the principal directions given per vertex
// define a piecewise linear direction field per family (max: dir1 of k1,
// min: dir2 of k2). Directions have no sign, so inside a triangle the three
// vertex directions are first flipped to agree with the current travel
// direction and then interpolated barycentrically (and projected into the
// triangle's plane). Streamlines are integrated with the midpoint rule and
// cut exactly at the triangle edges, where they continue in the neighbouring
// triangle. A line ends
//  - in umbilic regions: where the interpolated |k1 - k2| times the bounding
//    box diagonal falls below `umbilic` (there the directions are undefined),
//    or where the flipped vertex directions cancel (|interpolated| < 0.5,
//    near a singularity of the field),
//  - at a boundary edge or a non-manifold edge,
//  - at half the maximum length on each side of its seed,
//  - closer than separation/2 to another line of its family, or to itself
//    further than 2 separations away along the line (closed lines).
// Seeds are scattered uniformly by area (SplitMix64 with a fixed seed);
// seeds closer than `separation` to an existing line of the family are
// rejected; lines shorter than `min_length` are dropped.
//
// Hatching (hatch_curvature_lines), per view: Lambert lighting (a light
// direction, or a head light at the eye) gives the intensity I at each seed,
// darkness d = 1 - I, and the tone t = (d - highlight) / (1 - highlight)
// (0 for d <= highlight) is the ink a family should put down. The thesis draws
// each line to a fraction of its arc length (on both sides of its seed); here
// the fraction is the ink divided by the relative width the line has there
// (min_width + (1 - min_width) d), so that thin light strokes are drawn longer
// and the ink stays linear in the tone. Without cross hatching a max-curvature
// line (layer Hatch) puts down t. With it, max lines put down at most
// t_c = the tone at d = cross_threshold and a min-curvature line (layer
// CrossHatch) the rest, (t - t_c) / (1 - t_c) = (d - cross_threshold) /
// (1 - cross_threshold), so that the two layers together cover
// 1 - (1 - t_c)(1 - that) = t. The ink is the stroke width over the spacing of
// the lines on screen: stroke_width 0 (the default) makes the width at
// darkness 1 that spacing, so that a fully drawn family covers the surface and
// the blurred drawing reproduces the tone; the spacing is the family's mean
// world spacing (surface area over total line length) across the line at the
// point, projected to the screen, so lines seen at a grazing angle get thinner
// as they crowd together. Lines whose seed is
// near the silhouette (|n·v| < silhouette_band) get priority: max lines are drawn
// in full, to accentuate the contour. Visibility: every point is tested
// against the depth buffer (lineart_camera.h) and must face the viewer; a
// stroke is split at hidden points. Silhouettes (layer Silhouette): the mesh
// edges between a front- and a back-facing triangle and boundary edges,
// chained into polylines, sampled every 2 pixels and split where hidden.
// Given feature edges (layer Feature) are drawn the same way.
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "surfvol/curvature.h"
#include "surfvol/curvature_glyphs.h"
#include "surfvol/lineart_camera.h"
#include "surfvol/mesh.h"
#include "surfvol/progress.h"

namespace surfvol {

enum class LineFamily : uint8_t {
  Max = 0,  // along dir1 (k1, the larger principal curvature)
  Min = 1,  // along dir2 (k2)
};

struct CurvatureLineOptions {
  // Lengths; 0 chooses them from the mesh: separation 2% of the bounding box
  // diagonal, max_length 10% of it (the whole line, both sides of the seed),
  // step half the mean edge length (capped at separation / 2),
  // min_length = separation.
  double separation = 0, max_length = 0, step = 0, min_length = 0;
  // Umbilic test: stop where |k1 - k2| * diagonal < umbilic. A cylinder of
  // radius r has |k1 - k2| * diagonal = diagonal / r.
  double umbilic = 0.2;
  // Candidate seeds; 0: 2 * area / separation^2.
  int num_seeds = 0;
  uint64_t seed = 1;
  bool max_family = true, min_family = true;
  ProgressCallback progress;
};

struct CurvatureLines {
  Polylines lines;                      // 3D points on the surface
  std::vector<double> normals;          // 3 per point: interpolated vertex normals (unit)
  std::vector<int32_t> point_triangles; // per point: the triangle it lies in
  std::vector<double> arc;              // per point: signed arc length from the seed (< 0: backward side)
  std::vector<LineFamily> family;       // per line
  std::vector<uint32_t> seed_points;    // per line: global index of its seed point
  double separation = 0, max_length = 0, step = 0, min_length = 0;  // the values used
  std::size_t seeds_tried = 0, seeds_rejected = 0;

  std::size_t size() const { return lines.size(); }
};

// `curvature` supplies dir1, dir2, k1, k2, normals and valid per vertex (e.g.
// vertex_curvature of the mesh). Triangles with an invalid vertex end lines.
// Throws InvalidInput for bad meshes or curvature of the wrong size,
// Cancelled when progress returns false.
CurvatureLines curvature_lines(MeshView mesh, const CurvatureResult& curvature,
                               const CurvatureLineOptions& options = {});

enum class StrokeLayer : uint8_t { Silhouette = 0, Hatch = 1, CrossHatch = 2, Feature = 3 };

// Strokes in image space and in 3D; stroke i runs through points
// [offsets[i], offsets[i + 1]).
struct Drawing {
  int width = 0, height = 0;                // image size in pixels
  std::vector<double> points;               // 2 per point: pixel x, y (y down)
  std::vector<double> points3d;             // 3 per point: the point on the surface
  std::vector<double> depth;                // per point: view depth
  std::vector<double> widths;               // per point: stroke width in pixels
  std::vector<double> world_widths;         // per point: the same width in world units at the point's depth
  std::vector<uint32_t> offsets{0};
  std::vector<StrokeLayer> layers;          // per stroke
  // Per stroke (or empty: none): width in pixels of a white band drawn under
  // the stroke just before it, so that it erases what earlier strokes left
  // there (the white bands of the fishbone tone mapping, thesis 3.5.2).
  std::vector<double> bands;

  std::size_t size() const { return offsets.size() - 1; }
  std::size_t num_points() const { return depth.size(); }
  std::size_t count(StrokeLayer layer) const;
};

struct HatchOptions {
  DrawingCamera camera;
  // Direction towards the light (world space, need not be unit); zero: a head
  // light, i.e. the direction towards the viewer at every point.
  std::array<double, 3> light{0, 0, 0};
  double ambient = 0;             // I = ambient + (1 - ambient) * max(0, n·l)
  double highlight = 0.15;        // darkness at or below this draws no hatch
  bool cross_hatching = true;
  double cross_threshold = 0.6;   // darkness above which min-curvature lines are drawn
  double silhouette_band = 0.2;   // |n·v| below this at the seed: drawn in full (0: off)
  bool silhouettes = true;
  // Pixels: the width at darkness 1; 0: the local screen spacing of the
  // lines (tone-calibrated, see above), at most kMaxCalibratedWidth pixels.
  double stroke_width = 0;
  double min_width = 0.4;         // fraction of the width at darkness 0 (linear in between)
  double silhouette_width = 1.5;  // pixels
  // Depth test tolerance in view units; 0: 0.5% of the bounding box diagonal.
  double depth_tolerance = 0;
  // Mesh edges (vertex pairs) drawn as layer Feature like the silhouettes
  // (chained, depth-tested, silhouette_width), e.g. the edges of the feature
  // lines of features.h (thesis 3.4). Empty: no feature strokes.
  std::vector<std::array<int32_t, 2>> feature_edges;
};

// Lighting uses the normals stored with the lines' points; the silhouette
// test uses face normals. `mesh` must be the mesh the lines were traced on.
// Throws InvalidInput for a bad camera or mesh.
Drawing hatch_curvature_lines(MeshView mesh, const CurvatureLines& lines, const HatchOptions& options);

// The cap of the tone-calibrated stroke width (stroke_width 0), in pixels:
// close-ups of sparse lines would otherwise turn into blots.
inline constexpr double kMaxCalibratedWidth = 12;

// The darkness 1 - I used by hatch_curvature_lines at a point with unit
// normal n, for the given projection and options.
double hatch_darkness(const std::array<double, 3>& point, const std::array<double, 3>& normal,
                      const Projection& projection, const HatchOptions& options);

}  // namespace surfvol
