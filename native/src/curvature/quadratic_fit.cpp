// QF: quadratic height-field fit. Goldfeather & Interrante, "A novel
// cubic-order algorithm for approximating principal direction vectors",
// ACM TOG 23(1), 2004 (their quadratic comparison method); thesis Section
// 3.1.2.
//
// In the tangent frame (b1, b2, n) of the vertex normal, the 1-ring
// positions (x, y, z) determine z(x, y) = A/2 x^2 + B xy + C/2 y^2 in the
// least-squares sense; the Weingarten matrix (t -> D_t n) is
// -[[A, B], [B, C]]. It needs three neighbours whose directions separate
// x^2, xy and y^2. Where the 1-ring does not (boundary vertices, valence 3
// with two nearly opposite neighbours), the 2-ring positions are added as
// samples ("provide more samples", thesis 3.1.2); failing that, the
// truncated-SVD solution on the 2-ring (solve_truncated: the combinations of
// A, B, C the samples cannot determine are set to zero).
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

// Rows z = A/2 x^2 + B xy + C/2 y^2 for the first `count` vertices of s.ring.
Eigen::Index fill_rows(MeshView mesh, const detail::TangentFrame& frame, std::size_t count, Scratch& s) {
  s.A.resize(Eigen::Index(count), 3);
  s.b.resize(Eigen::Index(count));
  Eigen::Index rows = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const V3 p = frame.local(detail::vec3_at(mesh.positions, s.ring[i]));
    if (p.x() == 0 && p.y() == 0) continue;  // on the normal line: no information on the shape
    s.A.row(rows) << 0.5 * p.x() * p.x(), p.x() * p.y(), 0.5 * p.y() * p.y();
    s.b(rows++) = p.z();
  }
  return rows;
}

}  // namespace

CurvatureResult quadratic_fit_curvature(MeshView mesh, std::span<const double> normals_in, const FitOptions& options) {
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
        double a20, a11, a02;
        detail::FitOutcome outcome = detail::FitOutcome::Reduced;
        Eigen::Index rows = fill_rows(mesh, frame, one_ring.size(), s);
        if (detail::solve_well_conditioned(s.A.topRows(rows), s.b.head(rows), min_rcond, s.solution)) {
          outcome = detail::FitOutcome::Full;
          a20 = s.solution(0), a11 = s.solution(1), a02 = s.solution(2);
        } else if (rows = fill_rows(mesh, frame, s.ring.size(), s);
                   detail::solve_well_conditioned(s.A.topRows(rows), s.b.head(rows), min_rcond, s.solution)) {
          a20 = s.solution(0), a11 = s.solution(1), a02 = s.solution(2);
        } else if (detail::solve_truncated(s.A.topRows(rows), s.b.head(rows), min_rcond, s.solution)) {
          a20 = s.solution(0), a11 = s.solution(1), a02 = s.solution(2);
        } else {
          return detail::FitOutcome::Failed;
        }
        const double k = 1.0 / frame.scale;  // second derivatives scale with 1/length
        detail::store_principal(out, v, detail::symmetric_principal(-a20 * k, -a11 * k, -a02 * k, frame.b1, frame.b2),
                                frame.n);
        return outcome;
      });
  return r;
}

}  // namespace surfvol
