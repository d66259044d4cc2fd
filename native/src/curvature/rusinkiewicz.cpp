// Curvature tensor from per-triangle normal differences. Rusinkiewicz,
// "Estimating curvatures and their derivatives on triangle meshes", 3DPVT
// 2004; thesis Section 3.1.2.
//
// Per triangle, in an orthonormal frame (t, b) of its plane, the constant
// shape operator S = [[e, f], [f, g]] should map every edge to the
// difference of the normals at its ends: S (e_i·t, e_i·b) = (Δn_i·t, Δn_i·b).
// Three edges give six equations for three unknowns, solved in the
// least-squares sense through the 3x3 normal equations (as in the paper's
// trimesh2 implementation). Per vertex, every incident triangle's tensor is
// re-expressed in the vertex's tangent frame, after rotating the vertex frame
// into the triangle's plane (the coordinate-system rotation of the paper),
// and averaged with the triangle's mixed-Voronoi area at that corner (Meyer,
// Desbrun, Schröder & Barr 2003, which the paper uses as "Voronoi area").
#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "common/vertex_corners.h"
#include "per_vertex_estimator.h"

namespace surfvol {
using detail::V3;

namespace {

struct FaceTensor {
  V3 t, b, n;                    // orthonormal frame of the triangle plane
  double e = 0, f = 0, g = 0;    // S in (t, b)
  double corner_area[3] = {0, 0, 0};
  bool valid = false;
};

// Mixed Voronoi areas of the three corners (Meyer et al. 2003, Fig. 4):
// the Voronoi region inside a non-obtuse triangle, else half the triangle at
// the obtuse corner and a quarter at the two others.
void mixed_voronoi_areas(const V3 x[3], double area, double out[3]) {
  for (int k = 0; k < 3; ++k) {
    const V3 a = x[(k + 1) % 3] - x[k], b = x[(k + 2) % 3] - x[k];
    if (a.dot(b) < 0) {  // obtuse at corner k
      out[k] = 0.5 * area;
      out[(k + 1) % 3] = out[(k + 2) % 3] = 0.25 * area;
      return;
    }
  }
  // cot of the angle at corner k, and the Voronoi part of corner k:
  // (|x_k x_{k+1}|^2 cot(angle at k+2) + |x_k x_{k+2}|^2 cot(angle at k+1)) / 8.
  double cot[3];
  for (int k = 0; k < 3; ++k) {
    const V3 a = x[(k + 1) % 3] - x[k], b = x[(k + 2) % 3] - x[k];
    cot[k] = a.dot(b) / a.cross(b).norm();
  }
  for (int k = 0; k < 3; ++k) {
    const double to_next = (x[(k + 1) % 3] - x[k]).squaredNorm(), to_prev = (x[(k + 2) % 3] - x[k]).squaredNorm();
    out[k] = (to_next * cot[(k + 2) % 3] + to_prev * cot[(k + 1) % 3]) / 8;
  }
}

FaceTensor face_tensor(MeshView mesh, std::span<const double> normals, std::size_t face) {
  FaceTensor ft;
  V3 x[3], n[3];
  for (int k = 0; k < 3; ++k) {
    const auto v = std::size_t(mesh.triangles[3 * face + std::size_t(k)]);
    x[k] = detail::vec3_at(mesh.positions, v);
    n[k] = detail::vec3_at(normals, v);
  }
  const V3 m = (x[1] - x[0]).cross(x[2] - x[0]);
  const double twice_area = m.norm();
  if (!(twice_area > 0)) return ft;
  ft.n = m / twice_area;
  ft.t = (x[2] - x[1]).normalized();
  ft.b = ft.n.cross(ft.t);
  // Normal equations of the six edge equations (e u + f v = Δn·t,
  // f u + g v = Δn·b per edge, with u = e_i·t, v = e_i·b).
  double uu = 0, uv = 0, vv = 0;
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    const V3 edge = x[(k + 2) % 3] - x[(k + 1) % 3], dn = n[(k + 2) % 3] - n[(k + 1) % 3];
    const double u = edge.dot(ft.t), v = edge.dot(ft.b), dnu = dn.dot(ft.t), dnv = dn.dot(ft.b);
    uu += u * u;
    uv += u * v;
    vv += v * v;
    rhs += Eigen::Vector3d(dnu * u, dnu * v + dnv * u, dnv * v);
  }
  Eigen::Matrix3d normal_matrix;
  normal_matrix << uu, uv, 0, uv, uu + vv, uv, 0, uv, vv;
  const Eigen::Vector3d s = normal_matrix.ldlt().solve(rhs);
  if (!s.allFinite()) return ft;
  ft.e = s(0), ft.f = s(1), ft.g = s(2);
  mixed_voronoi_areas(x, 0.5 * twice_area, ft.corner_area);
  ft.valid = true;
  return ft;
}

// The rotation of the paper: turns the orthonormal pair (u, v) about u x v
// so that its normal becomes `target` (unit), leaving it unchanged if it is
// already there.
void rotate_frame(V3& u, V3& v, const V3& target) {
  const V3 normal = u.cross(v);
  const double cos_angle = normal.dot(target);
  if (cos_angle <= -1) {
    u = -u;
    v = -v;
    return;
  }
  const V3 perpendicular = target - cos_angle * normal;
  const V3 correction = (normal + target) / (1 + cos_angle);
  u -= correction * perpendicular.dot(u);
  v -= correction * perpendicular.dot(v);
}

}  // namespace

CurvatureResult rusinkiewicz_curvature(MeshView mesh, std::span<const double> normals_in,
                                       const EstimatorOptions& options) {
  validate_mesh(mesh);
  detail::check_common_options(options);
  const std::vector<double> normals = detail::unit_vertex_normals(mesh, normals_in, options);
  if (options.progress && !options.progress(0.1)) throw Cancelled();
  std::vector<FaceTensor> faces(mesh.num_triangles());
  detail::parallel_for(
      faces.size(), options.threads,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t f = begin; f < end; ++f) faces[f] = face_tensor(mesh, normals, f);
      },
      options.progress, 0.1, 0.5);

  const detail::VertexCorners corners(mesh);
  CurvatureResult r;
  detail::init_result(r, mesh.num_vertices());
  struct NoScratch {};
  detail::for_each_vertex_fit<NoScratch>(
      mesh.num_vertices(), options, 0.5, r, [&](std::size_t v, NoScratch&, CurvatureResult& out) {
        const V3 n = detail::vec3_at(normals, v);
        if (n.squaredNorm() == 0) return detail::FitOutcome::Failed;
        V3 b1, b2;
        detail::tangent_basis(n, b1, b2);
        double s11 = 0, s12 = 0, s22 = 0, weight = 0;
        for (uint32_t i = corners.offsets[v]; i < corners.offsets[v + 1]; ++i) {
          const uint32_t c = corners.corners[i];
          const FaceTensor& ft = faces[c / 3];
          const double w = ft.corner_area[c % 3];
          if (!ft.valid || !(w > 0)) continue;
          // The vertex frame turned into the triangle plane, in (t, b).
          V3 r1 = b1, r2 = b2;
          rotate_frame(r1, r2, ft.n);
          const double u1 = r1.dot(ft.t), v1 = r1.dot(ft.b), u2 = r2.dot(ft.t), v2 = r2.dot(ft.b);
          s11 += w * (ft.e * u1 * u1 + 2 * ft.f * u1 * v1 + ft.g * v1 * v1);
          s12 += w * (ft.e * u1 * u2 + ft.f * (u1 * v2 + u2 * v1) + ft.g * v1 * v2);
          s22 += w * (ft.e * u2 * u2 + 2 * ft.f * u2 * v2 + ft.g * v2 * v2);
          weight += w;
        }
        if (!(weight > 0)) return detail::FitOutcome::Failed;
        detail::store_principal(out, v, detail::symmetric_principal(s11 / weight, s12 / weight, s22 / weight, b1, b2),
                                n);
        return detail::FitOutcome::Full;
      });
  return r;
}

}  // namespace surfvol
