// QF: quadratic height-field fit. Goldfeather & Interrante, "A novel
// cubic-order algorithm for approximating principal direction vectors",
// ACM TOG 23(1), 2004 (their quadratic comparison method); thesis Section
// 3.1.2.
//
// In the tangent frame (b1, b2, n) of the vertex normal, the 1-ring
// positions (x, y, z) determine z(x, y) = A/2 x^2 + B xy + C/2 y^2 in the
// least-squares sense; the Weingarten matrix (t -> D_t n) is
// -[[A, B], [B, C]]. It needs three neighbours whose directions separate
// x^2, xy and y^2. Where the 1-ring does not (boundary vertices; four
// neighbours on two lines, which fix the normal curvature in two directions
// only), the 2-ring positions are added as samples ("provide more samples",
// thesis 3.1.2); failing that, the truncated-SVD solution on the 2-ring
// (the combinations of A, B, C the samples cannot determine are set to zero).
#include <Eigen/Core>

#include "common/least_squares.h"
#include "common/vertex_rings.h"
#include "per_vertex_estimator.h"

namespace surfvol {
using detail::V3;

namespace {

using Scratch = detail::RingFitScratch;

// Fits the quadratic to the first `count` vertices of s.ring; `truncated`
// accepts an ill-conditioned system through solve_truncated. H receives the
// Hessian [[A, B], [B, C]] in the (length-scaled) tangent frame.
bool fit(MeshView mesh, const detail::TangentFrame& frame, std::size_t count, double min_rcond, bool truncated,
         Scratch& s, Eigen::Matrix2d& H) {
  detail::height_samples(mesh.positions, frame, std::span(s.ring.data(), count), false, s.samples);
  const auto& points = s.samples.points;
  s.A.resize(Eigen::Index(points.size()), 3);
  s.b.resize(Eigen::Index(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double x = points[i].x(), y = points[i].y();
    s.A.row(Eigen::Index(i)) << 0.5 * x * x, x * y, 0.5 * y * y;
    s.b(Eigen::Index(i)) = points[i].z();
  }
  if (!detail::solve_height_fit(s.A, s.b, s.samples, min_rcond, truncated, s.solution)) return false;
  H = detail::frame_hessian(s.solution, 0, s.samples.W);
  return true;
}

}  // namespace

CurvatureResult quadratic_fit_curvature(MeshView mesh, std::span<const double> normals_in, const FitOptions& options) {
  CurvatureResult r;
  const auto [normals, adjacency] = detail::prepare_fit(mesh, normals_in, options, r);
  const double min_rcond = options.min_reciprocal_condition;

  detail::for_each_vertex_fit<Scratch>(
      mesh.num_vertices(), options, 0.1, r, [&](std::size_t v, Scratch& s, CurvatureResult& out) {
        detail::gather_rings(adjacency, uint32_t(v), 2, s.ring, s.ring_ends);
        const std::size_t one_ring = s.ring_ends[1];
        detail::TangentFrame frame;
        if (!detail::make_tangent_frame(mesh.positions, v, detail::vec3_at(normals, v),
                                        std::span(s.ring.data(), one_ring), frame))
          return detail::FitOutcome::Failed;
        Eigen::Matrix2d H;
        detail::FitOutcome outcome = detail::FitOutcome::Full;
        if (!fit(mesh, frame, one_ring, min_rcond, false, s, H)) {
          outcome = detail::FitOutcome::Reduced;
          if (!fit(mesh, frame, s.ring.size(), min_rcond, false, s, H) &&
              !fit(mesh, frame, s.ring.size(), min_rcond, true, s, H))
            return detail::FitOutcome::Failed;
        }
        const Eigen::Matrix2d W = -H / frame.scale;  // second derivatives scale with 1/length
        detail::store_principal(out, v, detail::symmetric_principal(W(0, 0), W(0, 1), W(1, 1), frame.b1, frame.b2),
                                frame.n);
        return outcome;
      });
  return r;
}

}  // namespace surfvol
