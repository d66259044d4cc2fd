// Normal-based curvature tensor estimation: thesis Section 3.2.2 and
// Appendix A (Theisel, Rössl, Zayer, Seidel: "Normal based estimation of the
// curvature tensor for triangular meshes", Pacific Graphics 2004).
//
// On a triangle x0 x1 x2 with vertex normals n0 n1 n2 the surface is the
// linear interpolant x̃ and the normal the normalised linear interpolant
// n = ñ/|ñ| (Phong shading). With x̃_u = x1 - x0, x̃_v = x2 - x0,
// ñ_u = n1 - n0, ñ_v = n2 - n0, Appendix A gives
//
//   W̃ = 1 / (|ñ| det(x̃_u, x̃_v, ñ)) [ -det(x̃_v, ñ_u, ñ)  -det(x̃_v, ñ_v, ñ) ]
//                                     [  det(x̃_u, ñ_u, ñ)   det(x̃_u, ñ_v, ñ) ]
//
// the matrix of t -> D_t n in the basis of the projected edges x_u, x_v (3.12).
// With that orientation a sphere with outward normals has W̃ = I / r.
//
// Sign of (3.14): as printed, H = (ñ·h) / (2 |ñ| (ñ·m̃)) is -trace(W̃)/2 (the
// thesis switches from D_t n to the classical II = x_uu·n between the two; the
// step "det(x̃_u, ñ_v, ñ) = (ñ_v × x̃_u)·ñ" in Appendix A drops a sign). We use
// H = -(ñ·h) / (2 |ñ| (ñ·m̃)) so that H = trace(W̃)/2 and convex is positive;
// tests check (3.13) against det(W̃) and this H against trace(W̃)/2.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "common/curvature_frame.h"
#include "common/given_normals.h"
#include "common/parallel.h"
#include "common/vec3.h"
#include "common/vertex_corners.h"
#include "surfvol/curvature.h"
#include "surfvol/errors.h"

namespace surfvol {
using detail::tangent_basis;
using detail::V3;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

V3 to_v3(const Vec3& a) { return V3(a[0], a[1], a[2]); }
Vec3 to_array(const V3& v) { return {v.x(), v.y(), v.z()}; }

// Principal curvatures and directions of a 2x2 tensor W given in the
// orthonormal tangent basis (b1, b2), from K and H supplied by the caller.
// symmetric == true: eigenvectors of (W + W^T)/2 (orthonormal pair);
// otherwise the eigenvectors of W itself where its eigenvalues are real.
struct Principal {
  double k1, k2;
  V3 d1, d2;
  bool real;
};

Principal principal(const Eigen::Matrix2d& W, double K, double H, const V3& b1, const V3& b2, bool symmetric) {
  const double disc = H * H - K;
  Principal p;
  p.real = disc >= 0;
  const double root = std::sqrt(std::max(disc, 0.0));
  p.k1 = H + root;
  p.k2 = H - root;
  auto to3d = [&](double a, double b) { return V3(a * b1 + b * b2).normalized(); };
  if (!symmetric && p.real && root > 0) {
    // Eigenvector of W for eigenvalue k: (w12, k - w11) or (k - w22, w21);
    // take the longer of the two candidates for stability.
    auto eigvec = [&](double k) {
      const Eigen::Vector2d a(W(0, 1), k - W(0, 0)), b(k - W(1, 1), W(1, 0));
      const Eigen::Vector2d e = a.squaredNorm() >= b.squaredNorm() ? a : b;
      return to3d(e.x(), e.y());
    };
    p.d1 = eigvec(p.k1);
    p.d2 = eigvec(p.k2);
    return p;
  }
  // The symmetric part (W + W^T)/2.
  detail::symmetric_eigenvectors(W(0, 0), 0.5 * (W(0, 1) + W(1, 0)), W(1, 1), b1, b2, p.d1, p.d2);
  return p;
}

// W̃ of a triangle at interpolated normal nt, expressed in the orthonormal
// basis (b1, b2) of the plane orthogonal to nt: the map x_u -> n_u,
// x_v -> n_v restricted to the tangent plane, W = N X^{-1} with X = [x_u x_v]
// and N = [ñ_u ñ_v] / |ñ| in (b1, b2) coordinates. This is the Appendix A
// matrix after a change of basis (same eigenvalues, det and trace); its
// denominator det X = (m̃·ñ)/|ñ| is det(x̃_u, x̃_v, ñ)/|ñ|.
Eigen::Matrix2d weingarten_in_basis(const V3& xu, const V3& xv, const V3& nu, const V3& nv, double len,
                                    const V3& b1, const V3& b2) {
  Eigen::Matrix2d X, N;
  X << xu.dot(b1), xv.dot(b1), xu.dot(b2), xv.dot(b2);
  N << nu.dot(b1), nv.dot(b1), nu.dot(b2), nv.dot(b2);
  N /= len;
  const double det = X(0, 0) * X(1, 1) - X(0, 1) * X(1, 0);
  Eigen::Matrix2d Xinv;
  Xinv << X(1, 1), -X(0, 1), -X(1, 0), X(0, 0);
  return N * Xinv / det;
}

bool aligned(double nt_dot_m, double len, double mlen, double min_alignment) {
  return std::abs(nt_dot_m) > min_alignment * len * mlen && len > 0;
}

}  // namespace

TriangleCurvature triangle_curvature(const std::array<Vec3, 3>& xa, const std::array<Vec3, 3>& na,
                                     const Vec3& lambda, double min_alignment) {
  const V3 x0 = to_v3(xa[0]), x1 = to_v3(xa[1]), x2 = to_v3(xa[2]);
  const V3 n0 = to_v3(na[0]), n1 = to_v3(na[1]), n2 = to_v3(na[2]);
  const V3 nt = lambda[0] * n0 + lambda[1] * n1 + lambda[2] * n2;  // ñ (3.10)
  const V3 xu = x1 - x0, xv = x2 - x0, nu = n1 - n0, nv = n2 - n0;
  const V3 m = xu.cross(xv);  // m̃
  const double len = nt.norm(), D = nt.dot(m);  // D = det(x̃_u, x̃_v, ñ) = ñ·m̃
  TriangleCurvature out;
  if (!aligned(D, len, m.norm(), min_alignment)) return out;
  out.valid = true;

  // Closed forms (3.13) and (3.14), the latter with the sign discussed above.
  const V3 r0 = x2 - x1, r1 = x0 - x2, r2 = x1 - x0;
  const V3 h = n0.cross(r0) + n1.cross(r1) + n2.cross(r2);
  out.gauss = n0.dot(n1.cross(n2)) / (nt.squaredNorm() * D);
  out.mean = -0.5 * nt.dot(h) / (len * D);

  // Determinant form of W̃ (Appendix A) in the basis x_u, x_v.
  const V3 cu = nu.cross(nt), cv = nv.cross(nt);  // det(a, ñ_u, ñ) = a·(ñ_u × ñ)
  const double s = 1.0 / (len * D);
  out.weingarten = {-xv.dot(cu) * s, -xv.dot(cv) * s, xu.dot(cu) * s, xu.dot(cv) * s};

  const V3 n = nt / len;
  V3 b1, b2;
  tangent_basis(n, b1, b2);
  const Eigen::Matrix2d W = weingarten_in_basis(xu, xv, nu, nv, len, b1, b2);
  const Principal p = principal(W, out.gauss, out.mean, b1, b2, /*symmetric=*/false);
  out.k1 = p.k1;
  out.k2 = p.k2;
  out.dir1 = to_array(p.d1);
  out.dir2 = to_array(p.d2);
  out.normal = to_array(n);
  out.real_eigenvalues = p.real;
  return out;
}

CurvatureResult vertex_curvature(MeshView mesh, std::span<const double> normals_in, const CurvatureOptions& options) {
  validate_mesh(mesh);
  const detail::VertexCorners vc(mesh);  // shared by the normals and the tensors
  CurvatureResult r;
  if (normals_in.empty()) {
    r.normals = detail::vertex_normals(mesh, vc, options.normal_weighting, options.threads);
  } else {
    validate_vertex_normals(mesh, normals_in);
    r.normals.assign(normals_in.begin(), normals_in.end());
  }
  if (options.progress && !options.progress(0.1)) throw Cancelled();
  const std::size_t n = mesh.num_vertices();
  r.k1.assign(n, kNaN);
  r.k2.assign(n, kNaN);
  r.mean.assign(n, kNaN);
  r.gauss.assign(n, kNaN);
  r.dir1.assign(3 * n, kNaN);
  r.dir2.assign(3 * n, kNaN);
  r.valid.assign(n, 0);
  const std::span<const double> normals = r.normals;
  const auto& T = mesh.triangles;
  // Unusable corners per vertex (written by the vertex's own thread only).
  std::vector<uint32_t> failed_corners(n, 0);

  detail::parallel_for(
      n, options.threads,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t v = begin; v < end; ++v) {
          const V3 nv_raw = detail::vec3_at(normals, v);
          const double nlen = nv_raw.norm();
          bool any = false;
          V3 b1, b2;
          if (nlen > 0) tangent_basis(nv_raw / nlen, b1, b2);
          Eigen::Matrix2d sum = Eigen::Matrix2d::Zero();
          double weight_sum = 0;
          for (uint32_t i = vc.offsets[v]; i < vc.offsets[v + 1]; ++i) {
            const uint32_t c = vc.corners[i];
            const std::size_t t = c / 3;
            // The tensor of triangle t at this corner: λ = e_k, so ñ = n_v.
            // Edges from x0 = the triangle's first corner, as in (3.10).
            const auto i0 = std::size_t(T[3 * t]), i1 = std::size_t(T[3 * t + 1]), i2 = std::size_t(T[3 * t + 2]);
            const V3 x0 = detail::vec3_at(mesh.positions, i0);
            const V3 xu = detail::vec3_at(mesh.positions, i1) - x0, xv = detail::vec3_at(mesh.positions, i2) - x0;
            const V3 n0 = detail::vec3_at(normals, i0);
            const V3 nu = detail::vec3_at(normals, i1) - n0, nv = detail::vec3_at(normals, i2) - n0;
            const V3 m = xu.cross(xv);
            const double mlen = m.norm();
            if (!aligned(nv_raw.dot(m), nlen, mlen, options.min_alignment)) {
              ++failed_corners[v];
              continue;
            }
            const double w = options.vertex_weighting == VertexWeighting::Area ? mlen : 1.0;
            sum += w * weingarten_in_basis(xu, xv, nu, nv, nlen, b1, b2);
            weight_sum += w;
            any = true;
          }
          if (!any) continue;
          const Eigen::Matrix2d W = sum / weight_sum;
          const double K = W.determinant(), H = 0.5 * W.trace();
          const Principal p = principal(W, K, H, b1, b2, /*symmetric=*/true);
          r.gauss[v] = K;
          r.mean[v] = H;
          r.k1[v] = p.k1;
          r.k2[v] = p.k2;
          detail::store_vec3(r.dir1, v, p.d1);
          detail::store_vec3(r.dir2, v, p.d2);
          r.valid[v] = 1;
        }
      },
      options.progress, 0.1, 1.0);
  for (uint32_t f : failed_corners) r.degenerate_corners += f;
  r.invalid_vertices = std::size_t(std::count(r.valid.begin(), r.valid.end(), 0));
  return r;
}

TriangleSamples sample_triangle_curvature(MeshView mesh, std::span<const double> normals_in,
                                          std::span<const int32_t> triangle_ids, std::span<const double> barycentric,
                                          const CurvatureOptions& options) {
  validate_mesh(mesh);
  std::vector<double> estimated;
  normals_in = detail::given_or_estimated_normals(mesh, normals_in, options.normal_weighting, options.threads,
                                                  estimated);
  const std::size_t s = triangle_ids.size();
  if (barycentric.size() != 3 * s)
    throw InvalidInput("barycentric must hold 3 values per sample (" + std::to_string(3 * s) + "), got " +
                       std::to_string(barycentric.size()));
  for (std::size_t i = 0; i < s; ++i) {
    if (triangle_ids[i] < 0 || std::size_t(triangle_ids[i]) >= mesh.num_triangles())
      throw InvalidInput("sample " + std::to_string(i) + " references triangle " + std::to_string(triangle_ids[i]) +
                         ", but the mesh has " + std::to_string(mesh.num_triangles()) + " triangles");
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(barycentric[3 * i + k]))
        throw InvalidInput("sample " + std::to_string(i) + " has a non-finite barycentric coordinate");
  }
  TriangleSamples out;
  out.k1.resize(s);
  out.k2.resize(s);
  out.mean.resize(s);
  out.gauss.resize(s);
  out.dir1.resize(3 * s);
  out.dir2.resize(3 * s);
  out.normal.resize(3 * s);
  out.valid.resize(s);
  out.real_eigenvalues.resize(s);
  detail::parallel_for(
      s, options.threads,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
          const std::size_t t = std::size_t(triangle_ids[i]);
          std::array<Vec3, 3> x, nn;
          for (int k = 0; k < 3; ++k) {
            const std::size_t v = std::size_t(mesh.triangles[3 * t + k]);
            x[k] = {mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]};
            nn[k] = {normals_in[3 * v], normals_in[3 * v + 1], normals_in[3 * v + 2]};
          }
          const TriangleCurvature c =
              triangle_curvature(x, nn, {barycentric[3 * i], barycentric[3 * i + 1], barycentric[3 * i + 2]},
                                 options.min_alignment);
          const double nan_if_invalid = c.valid ? 1.0 : kNaN;
          out.k1[i] = c.k1 * nan_if_invalid;
          out.k2[i] = c.k2 * nan_if_invalid;
          out.mean[i] = c.mean * nan_if_invalid;
          out.gauss[i] = c.gauss * nan_if_invalid;
          for (int k = 0; k < 3; ++k) {
            out.dir1[3 * i + k] = c.dir1[k] * nan_if_invalid;
            out.dir2[3 * i + k] = c.dir2[k] * nan_if_invalid;
            out.normal[3 * i + k] = c.normal[k] * nan_if_invalid;
          }
          out.valid[i] = c.valid;
          out.real_eigenvalues[i] = c.real_eigenvalues;
        }
      },
      options.progress);
  return out;
}

}  // namespace surfvol
