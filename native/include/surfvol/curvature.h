// Normal-based estimation of the curvature tensor (thesis Section 3.2 and
// Appendix A; Theisel, Rössl, Zayer, Seidel 2004).
//
// Per triangle, positions and normals are interpolated linearly (as in Phong
// shading); the tensor is a smooth function of the barycentric coordinates.
// K and H come from the closed forms (3.13) and (3.14), the Weingarten matrix
// from the determinant form of Appendix A.
//
// Sign convention: the shape operator is t -> D_t n, so with outward normals
// convex surfaces have positive curvature (a sphere of radius r: K = 1/r^2,
// H = 1/r). k1 >= k2 always.
//
// Non-symmetry (Theorem 3.1 (iii)): the estimated Weingarten matrix W is not
// symmetric in general.
//  - Per triangle we return the eigenvectors of W itself, which need not be
//    perpendicular. If W has complex eigenvalues (H^2 < K, only possible
//    because of the asymmetry) then k1 = k2 = H, `real_eigenvalues` is false,
//    and the directions are those of the symmetric part (W + W^T)/2.
//  - Per vertex we return K = det(W) and H = trace(W)/2 of the averaged tensor
//    (as the thesis does), k1,2 = H +- sqrt(max(H^2 - K, 0)), and the
//    eigenvectors of the symmetric part: an orthonormal pair in the tangent
//    plane, dir1 for k1, dir2 = normal x dir1.
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "surfvol/mesh.h"
#include "surfvol/progress.h"

namespace surfvol {

using Vec3 = std::array<double, 3>;

// Curvature of one triangle at one barycentric point.
struct TriangleCurvature {
  double gauss = 0, mean = 0, k1 = 0, k2 = 0;
  Vec3 dir1{}, dir2{};     // unit 3D vectors in the tangent plane of `normal`
  Vec3 normal{};           // unit interpolated normal n = ñ / |ñ|
  std::array<double, 4> weingarten{};  // W (w11 w12 w21 w22) in the basis of the projected edges x_u, x_v
  bool real_eigenvalues = true;
  bool valid = false;      // false: degenerate triangle or ñ·m̃ ≈ 0; all values are 0
};

// x: positions x0, x1, x2; n: normals n0, n1, n2 (not necessarily unit; their
// length matters, Theorem 3.1 (ii)); lambda: barycentric coordinates.
// `min_alignment`: the triangle counts as degenerate where
// |ñ·m̃| <= min_alignment * |ñ| * |m̃| (normal (nearly) in the triangle plane, or zero area).
TriangleCurvature triangle_curvature(const std::array<Vec3, 3>& x, const std::array<Vec3, 3>& n,
                                     const Vec3& lambda, double min_alignment = 1e-6);

enum class VertexWeighting {
  Uniform,  // the thesis: plain average of the incident triangles' tensors
  Area,     // weighted by triangle area
};

struct CurvatureOptions {
  NormalWeighting normal_weighting = NormalWeighting::Area;  // used when no normals are given
  VertexWeighting vertex_weighting = VertexWeighting::Uniform;
  double min_alignment = 1e-6;  // see triangle_curvature
  int threads = 0;              // 0: all cores
  ProgressCallback progress;    // optional
};

struct CurvatureResult {
  std::vector<double> k1, k2, mean, gauss;  // n each
  std::vector<double> dir1, dir2;           // 3n each, unit, orthogonal to the normal
  std::vector<double> normals;              // 3n, the vertex normals used
  std::vector<uint8_t> valid;               // n: 0 where no incident triangle was usable (values are NaN there)
  std::size_t degenerate_corners = 0;       // triangle corners left out of the average (zero area, or ñ·m̃ ≈ 0 there)
  std::size_t invalid_vertices = 0;         // vertices with valid == 0 (isolated, or only degenerate triangles)
  // Least-squares estimators (curvature_estimators.h): vertices whose
  // least-squares system was ill-conditioned and that were solved with a
  // reduced basis or a larger neighbourhood instead. 0 for the others.
  std::size_t reduced_fits = 0;
};

// Per-vertex curvature: the average of the incident triangles' tensors at the
// vertex. `normals` (3n) are used as given; empty means estimate them with
// options.normal_weighting. Throws InvalidInput for bad meshes or normals.
// Non-manifold meshes and boundaries are fine: every vertex averages what it has.
CurvatureResult vertex_curvature(MeshView mesh, std::span<const double> normals,
                                 const CurvatureOptions& options = {});

struct TriangleSamples {
  std::vector<double> k1, k2, mean, gauss;  // one per sample
  std::vector<double> dir1, dir2, normal;   // 3 per sample
  std::vector<uint8_t> valid, real_eigenvalues;
};

// Evaluates the per-triangle tensor at samples: triangle index and
// barycentric coordinates (3 per sample, need not sum to 1: they are used as
// given, like the thesis' formulas).
TriangleSamples sample_triangle_curvature(MeshView mesh, std::span<const double> normals,
                                          std::span<const int32_t> triangle_ids,
                                          std::span<const double> barycentric,
                                          const CurvatureOptions& options = {});

}  // namespace surfvol
