// Osculating jets. Cazals & Pouget, "Estimating differential quantities
// using polynomial fitting of osculating jets", SGP 2003 (CAGD 22(2), 2005),
// through CGAL's Monge_via_jet_fitting; thesis Section 3.1.2 cites the
// paper for the robustness of patch fitting.
//
// CGAL fits a degree-d bivariate polynomial (the jet) to the points in a
// frame from their principal component analysis, with the vertex as first
// point, and converts its second-order part into the Monge form
// z = (k_max x^2 + k_min y^2)/2 + ... along the Monge normal. CGAL's
// curvatures are positive where the surface bends towards that normal; once
// the normal is made to agree with the vertex normal (outward), our
// t -> D_t n convention is the negative: k1 = -k_min, k2 = -k_max.
//
// Neighbourhood policy (CGAL's example program grows rings the same way):
// start from the requested k-ring; while it has fewer than (d+1)(d+2)/2
// points, or the fit's condition number exceeds max_condition_number,
// add the next ring (at most kMaxExtraRings of them). If the connected
// component is exhausted first, lower the degree (not below 2).
#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Simple_cartesian.h>

#include <string>

#include "common/vertex_rings.h"
#include "curvature/per_vertex_estimator.h"

namespace surfvol {
using detail::V3;

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using JetFitter = CGAL::Monge_via_jet_fitting<Kernel>;

constexpr int kMaxExtraRings = 3;

std::size_t jet_coefficients(int degree) { return std::size_t((degree + 1) * (degree + 2) / 2); }

struct Scratch {
  std::vector<uint32_t> ring;
  std::vector<std::size_t> ring_ends;
  std::vector<Kernel::Point_3> points;
};

Kernel::Vector_3 cgal_vector(const V3& v) { return {v.x(), v.y(), v.z()}; }
V3 eigen_vector(const Kernel::Vector_3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

CurvatureResult jet_fit_curvature(MeshView mesh, std::span<const double> normals_in, const JetFitOptions& options) {
  validate_mesh(mesh);
  detail::check_common_options(options);
  if (!(options.max_condition_number >= 1))
    throw InvalidInput("max_condition_number must be >= 1, got " + std::to_string(options.max_condition_number));
  if (options.degree < 2 || options.degree > 4)
    throw InvalidInput("jet degree must be 2, 3 or 4, got " + std::to_string(options.degree));
  if (options.rings < 1 || options.rings > 8)
    throw InvalidInput("jet rings must be between 1 and 8, got " + std::to_string(options.rings));
  const std::vector<double> normals = detail::unit_vertex_normals(mesh, normals_in, options);
  if (options.progress && !options.progress(0.1)) throw Cancelled();
  const detail::VertexNeighbours adjacency(mesh);
  CurvatureResult r;
  detail::init_result(r, mesh.num_vertices());

  detail::for_each_vertex_fit<Scratch>(
      mesh.num_vertices(), options, 0.1, r, [&](std::size_t v, Scratch& s, CurvatureResult& out) {
        const V3 n = detail::vec3_at(normals, v);
        if (n.squaredNorm() == 0) return detail::FitOutcome::Failed;  // nothing to orient the jet by
        int degree = options.degree, rings = options.rings;
        for (;;) {
          detail::gather_rings(adjacency, uint32_t(v), rings, s.ring, s.ring_ends);
          const bool exhausted = int(s.ring_ends.size()) - 1 < rings || s.ring.empty();
          s.points.clear();
          s.points.emplace_back(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]);
          for (uint32_t w : s.ring)
            s.points.emplace_back(mesh.positions[3 * w], mesh.positions[3 * w + 1], mesh.positions[3 * w + 2]);
          const bool grow = !exhausted && rings < options.rings + kMaxExtraRings;
          if (s.points.size() >= jet_coefficients(degree)) {
            JetFitter fitter;
            JetFitter::Monge_form monge = fitter(s.points.begin(), s.points.end(), std::size_t(degree), 2);
            monge.comply_wrt_given_normal(cgal_vector(n));
            const double k_max = monge.principal_curvatures(0), k_min = monge.principal_curvatures(1);
            const V3 d_max = eigen_vector(monge.maximal_principal_direction());
            const V3 d_min = eigen_vector(monge.minimal_principal_direction());
            const V3 normal = eigen_vector(monge.normal_direction());
            const double condition = fitter.condition_number();
            if (condition <= options.max_condition_number && std::isfinite(k_max) && std::isfinite(k_min) && d_max.allFinite() &&
                d_min.allFinite() && normal.allFinite()) {
              detail::Principal p;
              p.k1 = -k_min;
              p.k2 = -k_max;
              p.d1 = d_min;
              p.d2 = -d_max;  // (d_max, d_min, normal) is right-handed, so normal x d_min = -d_max
              detail::store_principal(out, v, p, normal);
              return rings == options.rings && degree == options.degree ? detail::FitOutcome::Full
                                                                        : detail::FitOutcome::Reduced;
            }
          }
          if (grow) {
            ++rings;
          } else if (degree > 2) {
            --degree;
          } else {
            return detail::FitOutcome::Failed;
          }
        }
      });
  return r;
}

}  // namespace surfvol
