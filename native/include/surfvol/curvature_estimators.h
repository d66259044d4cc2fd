// Per-vertex curvature tensor estimators from the literature, compared with
// the normal-based estimator (curvature.h) in thesis Section 3.3 (surveyed in
// 3.1.2). Each has the shape of surfvol::vertex_curvature: a mesh, optional
// vertex normals (3n; empty means estimate them with
// options.normal_weighting), options, and a CurvatureResult.
//
// Conventions are those of vertex_curvature: the shape operator is
// t -> D_t n, so with outward normals convex is positive (sphere of radius r:
// k1 = k2 = 1/r); k1 >= k2; dir1, dir2 orthonormal, dir2 = normal x dir1,
// both orthogonal to `normals` of the result, which holds the normal of the
// frame each estimator worked in (for QT and the jets: the fitted one).
//
// Least-squares fits never return NaN for a vertex that has neighbours: a
// fit whose system is ill-conditioned (too few samples, or samples that do
// not separate the basis functions) is retried with a reduced basis or more
// samples, in the order each function documents, and counted in
// CurvatureResult::reduced_fits. The last resort is the truncated-SVD
// solution: the basis reduced to the combinations of coefficients that the
// samples determine (singular values above min_reciprocal_condition times
// the largest), the others set to zero. Only vertices without any usable
// neighbour (isolated, or all neighbours on the normal line) are invalid (NaN).
#pragma once
#include <span>

#include "surfvol/curvature.h"
#include "surfvol/mesh.h"
#include "surfvol/progress.h"

namespace surfvol {

// What every estimator takes besides the mesh.
struct EstimatorOptions {
  NormalWeighting normal_weighting = NormalWeighting::Area;  // used when no normals are given
  int threads = 0;                                           // 0: all cores
  ProgressCallback progress;                                 // optional; may cancel
};

// Height-field fits (CF, QF, QT) work in the vertex's tangent frame with the
// samples' tangent coordinates whitened (their second moment made the
// identity). That changes no least-squares solution, but makes the
// condition number affine-invariant: it measures how well the directions
// of the samples separate the basis functions, not the scale or the
// anisotropy of the neighbourhood. A system counts as ill-conditioned when
// its reciprocal condition number sigma_min / sigma_max is below
// `min_reciprocal_condition` (docs/curvature-evaluation.md shows how the
// errors depend on it).
struct FitOptions : EstimatorOptions {
  double min_reciprocal_condition = 0.1;
};

// CF: cubic height-field fit with normals (Goldfeather & Interrante 2004;
// thesis eq. 3.9). In the tangent frame of the vertex normal, the 1-ring
// positions and the 1-ring normals (as slopes) determine
// z = a20/2 x^2 + a11 xy + a02/2 y^2 + a30 x^3 + a21 x^2 y + a12 xy^2 + a03 y^3;
// the Weingarten matrix is -[[a20, a11], [a11, a02]]. Fallbacks: the
// quadratic terms only, then their truncated-SVD solution (see below).
CurvatureResult cubic_fit_curvature(MeshView mesh, std::span<const double> normals, const FitOptions& options = {});

// QF: quadratic height-field fit (Goldfeather & Interrante 2004) of the
// 1-ring positions, z = a20/2 x^2 + a11 xy + a02/2 y^2. Fallbacks: the 2-ring
// positions as extra samples, then the truncated-SVD solution on the 2-ring.
CurvatureResult quadratic_fit_curvature(MeshView mesh, std::span<const double> normals,
                                        const FitOptions& options = {});

// QT: quadratic Taylor polynomial (Welch & Witkin 1994)
// f(u, v) = f_u u + f_v v + f_uu u^2/2 + f_uv uv + f_vv v^2/2 of the 1-ring
// heights over exponential-map coordinates (the tangential direction of each
// neighbour, scaled to its distance). The linear terms tilt the frame, so the
// result's normal is the fitted one. Fallbacks: without the linear terms
// (the basis reduction of Welch & Witkin), then the full basis on the 2-ring,
// then its truncated-SVD solution.
CurvatureResult quadratic_taylor_curvature(MeshView mesh, std::span<const double> normals,
                                           const FitOptions& options = {});

// Rusinkiewicz 2004: per triangle, the constant tensor that best maps the
// three edges to the differences of their vertex normals (least squares,
// 6 equations, 3 unknowns); per vertex, the tensors of the incident
// triangles rotated into the vertex's tangent plane and averaged with
// mixed-Voronoi corner areas (Meyer et al. 2003). No fallback is needed: a
// triangle whose system is singular (zero area) is left out.
CurvatureResult rusinkiewicz_curvature(MeshView mesh, std::span<const double> normals,
                                       const EstimatorOptions& options = {});

// Osculating jet (Cazals & Pouget 2003, CGAL's Monge_via_jet_fitting): a
// bivariate polynomial of `degree` (2..4) fitted to the vertex and its
// `rings`-ring, converted to the Monge form; its normal is oriented along the
// given (or estimated) vertex normal. A jet of degree d needs
// (d+1)(d+2)/2 points; as in CGAL's example program, a neighbourhood with
// fewer points (a 1-ring has about 7, a cubic jet needs 10) or an
// ill-conditioned fit (CGAL's condition number above max_condition_number;
// it stays below 100 on all test meshes) is grown by whole rings; a degree
// that the connected component cannot support is lowered (to 2 at least).
struct JetFitOptions : EstimatorOptions {
  int degree = 2;
  int rings = 1;
  double max_condition_number = 1e3;
};
CurvatureResult jet_fit_curvature(MeshView mesh, std::span<const double> normals, const JetFitOptions& options = {});

}  // namespace surfvol
