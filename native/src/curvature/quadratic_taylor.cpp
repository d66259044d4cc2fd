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
// cannot have them. Welch & Witkin then reduce the basis: first drop the
// linear terms (keep the given normal); if that is still ill-conditioned
// (four neighbours along two lines), keep the second-order combinations the
// samples determine (solve_truncated).
#include <Eigen/Core>

#include "common/least_squares.h"
#include "common/vertex_rings.h"
#include "per_vertex_estimator.h"

namespace surfvol {
using detail::V3;

namespace {

struct Scratch {
  std::vector<uint32_t> ring;
  Eigen::MatrixXd A;
  Eigen::VectorXd b, solution;
};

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
        s.ring.assign(adjacency.begin(v), adjacency.end(v));
        detail::TangentFrame frame;
        if (!detail::make_tangent_frame(mesh.positions, v, detail::vec3_at(normals, v), s.ring, frame))
          return detail::FitOutcome::Failed;
        s.A.resize(Eigen::Index(s.ring.size()), 5);
        s.b.resize(s.A.rows());
        Eigen::Index rows = 0;
        for (uint32_t w : s.ring) {
          const V3 p = frame.local(detail::vec3_at(mesh.positions, w));
          const double tangential = std::hypot(p.x(), p.y());
          if (tangential == 0) continue;  // on the normal line: no direction in the tangent plane
          const double stretch = p.norm() / tangential;  // exponential map: keep the distance
          const double eu = p.x() * stretch, ev = p.y() * stretch;  // exponential-map coordinates
          s.A.row(rows) << eu, ev, 0.5 * eu * eu, eu * ev, 0.5 * ev * ev;
          s.b(rows++) = p.z();
        }
        const auto A = s.A.topRows(rows);
        const auto b = s.b.head(rows);
        double fu = 0, fv = 0, fuu, fuv, fvv;
        detail::FitOutcome outcome = detail::FitOutcome::Reduced;
        if (detail::solve_well_conditioned(A, b, min_rcond, s.solution)) {
          outcome = detail::FitOutcome::Full;
          fu = s.solution(0), fv = s.solution(1), fuu = s.solution(2), fuv = s.solution(3), fvv = s.solution(4);
        } else if (detail::solve_well_conditioned(A.rightCols(3), b, min_rcond, s.solution)) {
          fuu = s.solution(0), fuv = s.solution(1), fvv = s.solution(2);
        } else if (detail::solve_truncated(A.rightCols(3), b, min_rcond, s.solution)) {
          fuu = s.solution(0), fuv = s.solution(1), fvv = s.solution(2);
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
