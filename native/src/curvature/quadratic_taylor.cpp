// QT: quadratic Taylor fit over the exponential map. Welch & Witkin,
// "Free-form shape design using triangulated surfaces", SIGGRAPH 1994;
// thesis Section 3.1.2.
//
// Each 1-ring neighbour gets parameters (u, v) from the exponential map at
// the vertex: the direction of its projection into the tangent plane, scaled
// to its distance from the vertex (the chord approximates the geodesic
// distance; Rössl & Kobbelt 1999 found this projection more robust than the
// orthogonal one). Its height above the tangent plane is the sample of
//   f(u, v) = f_u u + f_v v + f_uu/2 u^2 + f_uv uv + f_vv/2 v^2,
// whose coefficients are the first and second partials of the local graph
// and so define both fundamental forms: unlike QF, the linear terms let the
// fit correct the tangent plane, and the normal of the result is the fitted
// one.
//
// Five unknowns need five neighbours in general position; a valence-4 vertex
// cannot have them. Welch & Witkin then reduce the basis, as here: drop the
// linear terms (keep the given normal). Four neighbours on two lines fix the
// normal curvature in two directions only, so if the reduced system is still
// ill-conditioned the 2-ring positions are added as samples (the thesis'
// alternative) for the full basis, as a last resort through solve_truncated.
// Reducing first is what makes QT depend on the given normal at such
// vertices: area-weighted normals have an O(h) error on irregular meshes,
// which the reduced fit turns into an O(1) error of the curvature (measured
// on the Delaunay sphere patch: |K - 1| up to 16 at a few valence-5
// vertices). Growing the neighbourhood first avoids that, but it is not the
// method the thesis compares.
#include <Eigen/Core>

#include "common/least_squares.h"
#include "common/vertex_rings.h"
#include "per_vertex_estimator.h"

namespace surfvol {
using detail::V3;

namespace {

struct Scratch {
  std::vector<uint32_t> ring;
  std::vector<std::size_t> ring_ends;
  Eigen::MatrixXd A;
  Eigen::VectorXd b, solution;
};

// Rows f(u, v) = height for the first `count` vertices of s.ring, with (u, v)
// their exponential-map coordinates.
Eigen::Index fill_rows(MeshView mesh, const detail::TangentFrame& frame, std::size_t count, Scratch& s) {
  s.A.resize(Eigen::Index(count), 5);
  s.b.resize(Eigen::Index(count));
  Eigen::Index rows = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const V3 p = frame.local(detail::vec3_at(mesh.positions, s.ring[i]));
    const double tangential = std::hypot(p.x(), p.y());
    if (tangential == 0) continue;  // on the normal line: no direction in the tangent plane
    const double stretch = p.norm() / tangential;  // exponential map: keep the distance
    const double eu = p.x() * stretch, ev = p.y() * stretch;
    s.A.row(rows) << eu, ev, 0.5 * eu * eu, eu * ev, 0.5 * ev * ev;
    s.b(rows++) = p.z();
  }
  return rows;
}

}  // namespace

CurvatureResult quadratic_taylor_curvature(MeshView mesh, std::span<const double> normals_in,
                                           const FitOptions& options) {
  validate_mesh(mesh);
  detail::check_fit_options(options);
  const std::vector<double> normals = detail::unit_vertex_normals(mesh, normals_in, options);
  if (options.progress && !options.progress(0.1)) throw Cancelled();
  const detail::VertexNeighbours adjacency(mesh);
  CurvatureResult r;
  detail::init_result(r, mesh.num_vertices());
  const double min_rcond = options.min_reciprocal_condition;

  detail::for_each_vertex_fit<Scratch>(
      mesh.num_vertices(), options, 0.1, r, [&](std::size_t v, Scratch& s, CurvatureResult& out) {
        detail::gather_rings(adjacency, uint32_t(v), 2, s.ring, s.ring_ends);
        const std::span<const uint32_t> one_ring(s.ring.data(), s.ring_ends[1]);
        detail::TangentFrame frame;
        if (!detail::make_tangent_frame(mesh.positions, v, detail::vec3_at(normals, v), one_ring, frame))
          return detail::FitOutcome::Failed;
        Eigen::Index rows = fill_rows(mesh, frame, one_ring.size(), s);
        double fu = 0, fv = 0, fuu, fuv, fvv;
        auto take_all = [&] {
          fu = s.solution(0), fv = s.solution(1), fuu = s.solution(2), fuv = s.solution(3), fvv = s.solution(4);
        };
        detail::FitOutcome outcome = detail::FitOutcome::Reduced;
        if (detail::solve_well_conditioned(s.A.topRows(rows), s.b.head(rows), min_rcond, s.solution)) {
          outcome = detail::FitOutcome::Full;
          take_all();
        } else if (detail::solve_well_conditioned(s.A.topRows(rows).rightCols(3), s.b.head(rows), min_rcond,
                                                  s.solution)) {
          fuu = s.solution(0), fuv = s.solution(1), fvv = s.solution(2);
        } else if (rows = fill_rows(mesh, frame, s.ring.size(), s);
                   detail::solve_well_conditioned(s.A.topRows(rows), s.b.head(rows), min_rcond, s.solution) ||
                   detail::solve_truncated(s.A.topRows(rows), s.b.head(rows), min_rcond, s.solution)) {
          take_all();
        } else {
          return detail::FitOutcome::Failed;
        }
        // Slopes have no unit; second derivatives scale with 1/length.
        const double k = 1.0 / frame.scale;
        V3 fitted_normal;
        const detail::Principal p =
            detail::graph_principal(frame.b1, frame.b2, frame.n, fu, fv, fuu * k, fuv * k, fvv * k, fitted_normal);
        detail::store_principal(out, v, p, fitted_normal);
        return outcome;
      });
  return r;
}

}  // namespace surfvol
