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

using Scratch = detail::RingFitScratch;

struct Taylor {
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();  // (f_u, f_v)
  Eigen::Matrix2d hessian;                             // [[f_uu, f_uv], [f_uv, f_vv]]
};

// Fits f to the first `count` vertices of s.ring over exponential-map
// coordinates: with the linear terms (`linear`) or without; `truncated`
// accepts an ill-conditioned system through solve_truncated.
bool fit(MeshView mesh, const detail::TangentFrame& frame, std::size_t count, bool linear, double min_rcond,
         bool truncated, Scratch& s, Taylor& t) {
  detail::height_samples(mesh.positions, frame, std::span(s.ring.data(), count), true, s.samples);
  const auto& points = s.samples.points;
  const Eigen::Index first = linear ? 2 : 0;  // column of u^2/2
  s.A.resize(Eigen::Index(points.size()), first + 3);
  s.b.resize(Eigen::Index(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double u = points[i].x(), v = points[i].y();
    if (linear) s.A.row(Eigen::Index(i)).head<2>() << u, v;
    s.A.row(Eigen::Index(i)).tail<3>() << 0.5 * u * u, u * v, 0.5 * v * v;
    s.b(Eigen::Index(i)) = points[i].z();
  }
  if (!detail::solve_height_fit(s.A, s.b, s.samples, min_rcond, truncated, s.solution)) return false;
  const Eigen::Matrix2d& W = s.samples.W;
  if (linear) t.gradient = W.transpose() * s.solution.head<2>();
  else t.gradient.setZero();
  t.hessian = detail::frame_hessian(s.solution, first, W);
  return true;
}

}  // namespace

CurvatureResult quadratic_taylor_curvature(MeshView mesh, std::span<const double> normals_in,
                                           const FitOptions& options) {
  CurvatureResult r;
  const auto [normals, adjacency] = detail::prepare_fit(mesh, normals_in, options, r);
  const double min_rcond = options.min_reciprocal_condition;

  detail::for_each_vertex_fit<Scratch>(
      mesh.num_vertices(), options, 0.1, r, [&](std::size_t v, Scratch& s, CurvatureResult& out) {
        detail::gather_rings(adjacency, uint32_t(v), 2, s.ring, s.ring_ends);
        const std::size_t one_ring = s.ring_ends[1], two_ring = s.ring.size();
        detail::TangentFrame frame;
        if (!detail::make_tangent_frame(mesh.positions, v, detail::vec3_at(normals, v),
                                        std::span(s.ring.data(), one_ring), frame))
          return detail::FitOutcome::Failed;
        Taylor t;
        detail::FitOutcome outcome = detail::FitOutcome::Full;
        if (!fit(mesh, frame, one_ring, true, min_rcond, false, s, t)) {
          outcome = detail::FitOutcome::Reduced;
          if (!fit(mesh, frame, one_ring, false, min_rcond, false, s, t) &&
              !fit(mesh, frame, two_ring, true, min_rcond, false, s, t) &&
              !fit(mesh, frame, two_ring, true, min_rcond, true, s, t))
            return detail::FitOutcome::Failed;
        }
        // Slopes have no unit; second derivatives scale with 1/length.
        const Eigen::Matrix2d H = t.hessian / frame.scale;
        V3 fitted_normal;
        const detail::Principal p = detail::graph_principal(frame.b1, frame.b2, frame.n, t.gradient.x(), t.gradient.y(),
                                                            H(0, 0), H(0, 1), H(1, 1), fitted_normal);
        detail::store_principal(out, v, p, fitted_normal);
        return outcome;
      });
  return r;
}

}  // namespace surfvol
