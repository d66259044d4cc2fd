// Geometric pictures of the curvature tensor (thesis Section 3.2.3): focal
// surfaces of K and H and principal-direction segments, as polylines.
//
//   x_K = x̃ + s_K |K| n,   x_H = x̃ + s_H |H| n
//
// over each triangle (x̃ the linear interpolant, n the interpolated normal);
// only their boundary curves are drawn, split by the sign of K or H (the
// thesis colours positive green and negative red). Where the sign changes
// along a curve, the curve is split at the zero crossing, where the focal
// surface touches the mesh. Principal directions t1, t2 at a point x̃ are
// the segments (x̃ - s_L t, x̃ + s_L t).
//
// Two settings, as in the thesis' Figure 3.7:
//  - independent triangles: the normal-based tensor of each triangle
//    (triangle_curvature) evaluated along its edges and at interior points;
//    curves of neighbouring triangles do not meet (Theorem 3.1 (iv)), and the
//    directions need not be perpendicular (Theorem 3.1 (iii));
//  - per-vertex values (of any estimator, or exact ones): K, H and the normal
//    interpolated linearly along every mesh edge, directions at the vertices.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "surfvol/curvature.h"
#include "surfvol/mesh.h"
#include "surfvol/polylines.h"
#include "surfvol/progress.h"

namespace surfvol {

struct CurvatureGlyphs {
  Polylines gauss_positive, gauss_negative;  // boundary curves of x_K where K > 0 / K < 0
  Polylines mean_positive, mean_negative;    // boundary curves of x_H
  Polylines dir1, dir2;                      // two-point segments along t1 (k1) and t2 (k2)
  double scale_gauss = 0, scale_mean = 0, scale_directions = 0;  // s_K, s_H, s_L used
};

struct GlyphOptions {
  // Sampling density of the focal curves: every edge is cut into this many
  // pieces. 1..64.
  int subdivisions = 4;
  // Independent triangles: the directions are drawn at the interior points
  // of the barycentric grid with this many pieces per edge (1 to 3: the
  // centroid only; 4: 3 points; 5: 6 points). 1..64.
  int direction_subdivisions = 1;
  // s_K, s_H, s_L as lengths; 0 chooses them from the mesh: s_K and s_H so
  // that the 90th percentile of |K| (|H|) over the vertices lifts the focal
  // surface by 3% of the bounding-box diagonal, s_L as 40% of the mean edge
  // length.
  double scale_gauss = 0, scale_mean = 0, scale_directions = 0;
  bool gauss = true, mean = true, directions = true;  // which glyphs to make
  double min_alignment = 1e-6;  // as in CurvatureOptions: degenerate triangles are skipped
  NormalWeighting normal_weighting = NormalWeighting::Area;  // when no normals are given
  int threads = 0;
  ProgressCallback progress;
};

// Independent triangles: the normal-based tensor of every triangle from the
// vertex normals (3n; empty: estimated). Per triangle one closed curve per
// focal surface (split by sign), and segments at the interior grid points.
CurvatureGlyphs triangle_curvature_glyphs(MeshView mesh, std::span<const double> normals,
                                          const GlyphOptions& options = {});

// Per-vertex values: `curvature` supplies gauss, mean, normals, dir1, dir2 and
// valid (e.g. a CurvatureResult of any estimator, or a test mesh's exact
// values). One curve per mesh edge and focal surface (split by sign),
// segments at the vertices. Edges with an invalid end are skipped.
CurvatureGlyphs vertex_curvature_glyphs(MeshView mesh, const CurvatureResult& curvature,
                                        const GlyphOptions& options = {});

}  // namespace surfvol
