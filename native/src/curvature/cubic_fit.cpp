// CF: cubic height-field fit with normals. Goldfeather & Interrante, "A novel
// cubic-order algorithm for approximating principal direction vectors",
// ACM TOG 23(1), 2004; thesis Section 3.1.2, eq. (3.9).
//
// In the tangent frame (b1, b2, n) of the vertex normal, every 1-ring
// neighbour at local position (x, y, z) with unit normal (a, b, c) gives three
// equations for the cubic
//   z(x, y) = A/2 x^2 + B xy + C/2 y^2 + D x^3 + E x^2 y + F xy^2 + G y^3:
//   z(x, y) = z,   z_x(x, y) = -a/c,   z_y(x, y) = -b/c
// (the normal of a height field is (-z_x, -z_y, 1) up to length). The
// neighbours' normals are themselves estimates from their 1-rings, which is
// why the thesis counts CF among the 2-ring methods.
//
// Choices the paper leaves open, documented here:
//  - Lengths are divided by the mean neighbour distance, so the position
//    equations (a length) and the slope equations (no unit) are weighted the
//    same way at every scale. The basis is evaluated in whitened tangent
//    coordinates (height_samples), which leaves the least-squares solution
//    unchanged and makes the conditioning test affine-invariant.
//  - A neighbour whose normal is within ~84 degrees of the tangent plane
//    (c < 0.1) contributes its position only: its slopes -a/c would be huge
//    and dominate the fit.
//  - Ill-conditioned systems fall back to the quadratic terms A, B, C (same
//    equations), then to their truncated-SVD solution (solve_truncated).
#include <Eigen/Core>

#include "common/least_squares.h"
#include "common/vertex_rings.h"
#include "per_vertex_estimator.h"

namespace surfvol {
using detail::V3;

namespace {

constexpr double kMinNormalAlignment = 0.1;  // c above which a neighbour's normal is used

struct Scratch {
  std::vector<uint32_t> ring, sampled;  // sampled: the ring vertices off the normal line, in sample order
  detail::HeightSamples samples;
  Eigen::MatrixXd A;
  Eigen::VectorXd b, solution;
};

}  // namespace

CurvatureResult cubic_fit_curvature(MeshView mesh, std::span<const double> normals_in, const FitOptions& options) {
  CurvatureResult r;
  const auto [normals, adjacency] = detail::prepare_fit(mesh, normals_in, options, r);
  const double min_rcond = options.min_reciprocal_condition;

  detail::for_each_vertex_fit<Scratch>(
      mesh.num_vertices(), options, 0.1, r, [&](std::size_t v, Scratch& s, CurvatureResult& out) {
        s.ring.assign(adjacency.begin(v), adjacency.end(v));
        detail::TangentFrame frame;
        if (!detail::make_tangent_frame(mesh.positions, v, detail::vec3_at(normals, v), s.ring, frame))
          return detail::FitOutcome::Failed;
        // Positions in whitened coordinates; the slope equations keep their
        // meaning through the chain rule: d/dx = W^T d/dx' (see height_samples).
        s.sampled.clear();
        for (uint32_t w : s.ring) {
          const V3 p = frame.local(detail::vec3_at(mesh.positions, w));
          if (p.x() != 0 || p.y() != 0) s.sampled.push_back(w);
        }
        detail::height_samples(mesh.positions, frame, s.sampled, false, s.samples);
        const Eigen::Matrix2d& W = s.samples.W;
        s.A.resize(3 * Eigen::Index(s.sampled.size()), 7);
        s.b.resize(s.A.rows());
        Eigen::Index rows = 0;
        for (std::size_t i = 0; i < s.sampled.size(); ++i) {
          const V3& p = s.samples.points[i];
          const double x = p.x(), y = p.y();
          s.A.row(rows) << 0.5 * x * x, x * y, 0.5 * y * y, x * x * x, x * x * y, x * y * y, y * y * y;
          s.b(rows++) = p.z();
          const V3 nw = detail::vec3_at(normals, s.sampled[i]);
          const double a = nw.dot(frame.b1), bb = nw.dot(frame.b2), c = nw.dot(frame.n);
          if (c < kMinNormalAlignment) continue;
          Eigen::Matrix<double, 2, 7> gradient;  // d/dx', d/dy' of the basis
          gradient << x, y, 0, 3 * x * x, 2 * x * y, y * y, 0, 0, x, y, 0, x * x, 2 * x * y, 3 * y * y;
          s.A.middleRows<2>(rows) = W.transpose() * gradient;
          s.b.segment<2>(rows) << -a / c, -bb / c;
          rows += 2;
        }
        const auto A = s.A.topRows(rows);
        const auto b = s.b.head(rows);
        detail::FitOutcome outcome = detail::FitOutcome::Full;
        bool solved = s.samples.whitened && detail::solve_well_conditioned(A, b, min_rcond, s.solution);
        if (!solved) {
          outcome = detail::FitOutcome::Reduced;
          solved = (s.samples.whitened && detail::solve_well_conditioned(A.leftCols(3), b, min_rcond, s.solution)) ||
                   detail::solve_truncated(A.leftCols(3), b, min_rcond, s.solution);
        }
        if (!solved) return detail::FitOutcome::Failed;
        // Back to the frame, and undo the length scaling (second derivatives ~ 1/length).
        const Eigen::Matrix2d shape = -detail::frame_hessian(s.solution, 0, W) / frame.scale;
        detail::store_principal(out, v,
                                detail::symmetric_principal(shape(0, 0), shape(0, 1), shape(1, 1), frame.b1, frame.b2),
                                frame.n);
        return outcome;
      });
  return r;
}

}  // namespace surfvol
