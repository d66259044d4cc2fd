// Iso-surface meshes of the quadratic super spline (thesis Chapter 8): marching
// tetrahedra on the type-6 partition Δ, with each crossing at the exact root
// of the spline's quadratic along the tetrahedron edge and the normal from ∇s.
//
// The restriction of s to an edge of Δ is a univariate quadratic whose
// Bernstein coefficients are the three spline coefficients on that edge
// (the two endpoints and the midpoint), the same from every tetrahedron and
// cube that shares the edge; so crossings are shared exactly and the mesh is
// watertight and manifold wherever it does not leave the domain.
//
// Conventions. The region s >= iso is "inside" (a value equal to iso counts
// as inside, which is a consistent symbolic perturbation of iso). Triangles
// are oriented counter-clockwise seen from outside, and normals are
// -∇s/|∇s|: both point out of the region s >= iso, as for density data.
// Where an edge's quadratic has two roots (the surface dips in and out
// between two inside endpoints), marching tetrahedra sees no crossing:
// features smaller than a tetrahedron of Δ (1/24 of a cube) can be missed.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "surfvol/freudenthal_quadratic.h"
#include "surfvol/huge_page_allocator.h"
#include "surfvol/mesh.h"
#include "surfvol/progress.h"
#include "surfvol/linear_type6.h"
#include "surfvol/super_spline.h"
#include "surfvol/trilinear.h"
#include "surfvol/triquadratic_bspline.h"

namespace surfvol {

struct IsosurfaceOptions {
  double iso = 0;
  // Close the surface where it leaves the domain with caps on the domain's
  // faces (the parts of the faces inside the region s >= iso), so that the
  // mesh is watertight. Cap-only vertices get the face's outward normal.
  bool close_boundary = false;
  int threads = 0;            // 0: all cores
  ProgressCallback progress;  // optional
};

struct IsosurfaceMesh {
  // In huge pages (huge_page_allocator.h): the first touch of 4 KiB pages
  // was about a third of a large extraction's time.
  detail::HugePageVector<double> positions;   // 3 per vertex, world coordinates
  detail::HugePageVector<int32_t> triangles;  // 3 per triangle
  detail::HugePageVector<double> normals;     // 3 per vertex, unit (zero where ∇s = 0 at a surface vertex)
  std::size_t active_cubes = 0;               // cubes whose coefficient range contains iso (the others are skipped)
  std::size_t cap_triangles = 0;              // triangles on the domain faces (close_boundary)

  MeshView view() const { return {positions, triangles}; }
};

// Throws InvalidInput for a non-finite iso-value; Cancelled if progress says so.
IsosurfaceMesh isosurface(const SuperSpline& spline, const IsosurfaceOptions& options = {});

// Iso-surfaces of the comparison models, for side-by-side pictures (thesis
// Figure 8.1): marching tetrahedra on the Kuhn split (6 tetrahedra along
// the main diagonal) of the grid with the model's sample spacing that starts
// at domain_min. Each crossing is a root of the model itself along the
// tetrahedron edge (bracketed, found by the Illinois variant of regula
// falsi to |s - iso| <= 1e-12 relative, or the bracket's width to 1e-14), so
// vertices lie on the model's iso-surface; for the trilinear model on the
// cell edges this is its exact linear root. Normals are -∇/|∇| of the model
// (for Trilinear: its gradient mode). Edges are shared by key and roots
// solved in one canonical direction, so the mesh is watertight inside the
// domain like the spline's. Features between grid nodes whose signs agree
// are missed (as with any marching method). close_boundary caps the surface
// on the domain faces: the Kuhn triangles of the boundary cell faces clipped
// to the inside (value >= iso at their nodes), sharing the crossings, so the
// result is closed. No empty-space skipping (every node is evaluated once).
IsosurfaceMesh isosurface(const Trilinear& model, const IsosurfaceOptions& options = {});
IsosurfaceMesh isosurface(const TriquadraticBSpline& model, const IsosurfaceOptions& options = {});
IsosurfaceMesh isosurface(const LinearType6& model, const IsosurfaceOptions& options = {});
IsosurfaceMesh isosurface(const FreudenthalQuadratic& model, const IsosurfaceOptions& options = {});

// A coarser mesh of the super spline's iso-surface: marching tetrahedra on
// the Kuhn split of its cubes (the grid of cube corners, as for the
// comparison models above), about 2.4 times fewer triangles than on Δ. The
// vertices are still roots of s itself (regula falsi on each Kuhn edge, which
// crosses several pieces of s) and the normals -∇s/|∇s|; the triangles are
// larger chords of the surface, and features between cube corners whose
// signs agree are missed. Watertight and manifold inside the domain.
IsosurfaceMesh isosurface_kuhn(const SuperSpline& spline, const IsosurfaceOptions& options = {});

}  // namespace surfvol
