// Internal: the frame shared by the per-vertex estimators of
// curvature_estimators.h: input checks, vertex normals, the parallel loop
// over vertices with progress, and the result bookkeeping. Each estimator
// supplies only its per-vertex fit.
#pragma once
#include <Eigen/Eigenvalues>
#include <atomic>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/curvature_frame.h"
#include "common/least_squares.h"
#include "common/parallel.h"
#include "common/vec3.h"
#include "common/vertex_rings.h"
#include "surfvol/curvature_estimators.h"
#include "surfvol/errors.h"

namespace surfvol::detail {

// What a per-vertex fit reports.
enum class FitOutcome {
  Full,     // the estimator's own basis and neighbourhood
  Reduced,  // ill-conditioned: solved with a smaller basis or more samples
  Failed,   // no usable neighbour: the vertex stays invalid (NaN)
};

inline void check_common_options(const EstimatorOptions& options) {
  if (options.threads < 0) throw InvalidInput("threads must be >= 0 (0: all cores), got " + std::to_string(options.threads));
}

inline void check_fit_options(const FitOptions& options) {
  check_common_options(options);
  if (!(options.min_reciprocal_condition > 0 && options.min_reciprocal_condition < 1))
    throw InvalidInput("min_reciprocal_condition must be in (0, 1), got " +
                       std::to_string(options.min_reciprocal_condition));
}

// Unit vertex normals: the given ones normalised, or estimated. A zero
// normal stays zero (its vertex cannot be framed and stays invalid).
inline std::vector<double> unit_vertex_normals(MeshView mesh, std::span<const double> given,
                                               const EstimatorOptions& options) {
  if (given.empty()) return vertex_normals(mesh, options.normal_weighting, options.threads);
  validate_vertex_normals(mesh, given);
  std::vector<double> unit(given.begin(), given.end());
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
    const V3 n = vec3_at(unit, v);
    const double len = n.norm();
    store_vec3(unit, v, len > 0 ? V3(n / len) : V3::Zero());
  }
  return unit;
}

// What the height-field fits (CF, QF, QT) set up before their loop over
// vertices: checked input, unit vertex normals, the vertex neighbours, and
// the result with every vertex invalid until its fit succeeds.
struct FitInputs {
  std::vector<double> normals;
  VertexNeighbours adjacency;
};

inline FitInputs prepare_fit(MeshView mesh, std::span<const double> given_normals, const FitOptions& options,
                             CurvatureResult& r) {
  validate_mesh(mesh);
  check_fit_options(options);
  std::vector<double> normals = unit_vertex_normals(mesh, given_normals, options);
  if (options.progress && !options.progress(0.1)) throw Cancelled();
  init_result(r, mesh.num_vertices());
  return {std::move(normals), VertexNeighbours(mesh)};
}

// The tangent frame of a vertex for height-field fits: origin at the
// vertex, z along its unit normal, lengths divided by `scale` (the mean
// distance to the neighbours used), so that every fitted system is
// dimensionless and its conditioning does not depend on the unit of length.
struct TangentFrame {
  V3 origin, b1, b2, n;
  double scale = 0;

  V3 local(const V3& p) const {
    const V3 d = (p - origin) / scale;
    return V3(d.dot(b1), d.dot(b2), d.dot(n));
  }
};

// False if the normal is zero or every neighbour sits on the vertex.
inline bool make_tangent_frame(std::span<const double> positions, std::size_t v, const V3& unit_normal,
                               std::span<const uint32_t> neighbours, TangentFrame& f) {
  if (unit_normal.squaredNorm() == 0 || neighbours.empty()) return false;
  f.origin = vec3_at(positions, v);
  f.n = unit_normal;
  tangent_basis(f.n, f.b1, f.b2);
  double sum = 0;
  for (uint32_t w : neighbours) sum += (vec3_at(positions, w) - f.origin).norm();
  f.scale = sum / double(neighbours.size());
  return f.scale > 0;
}

// Whitening of the tangent coordinates (x, y) of a sample set: W with
// W M W^T = I for their second moment M = mean of (x, y)(x, y)^T about the
// vertex. Fitting polynomials in (x', y') = W (x, y) spans the same function
// space, so least-squares solutions do not change, but the condition number
// becomes affine-invariant: it no longer grows with the anisotropy of a
// stretched but regular neighbourhood (sigma ratio ~ aspect^-2 otherwise),
// while samples on two lines still give an exactly rank-deficient quadratic
// basis. False when the samples span no plane (all on one line).
inline bool whitening(std::span<const V3> local_points, Eigen::Matrix2d& W) {
  Eigen::Matrix2d M = Eigen::Matrix2d::Zero();
  for (const V3& p : local_points) M += Eigen::Vector2d(p.x(), p.y()) * Eigen::Vector2d(p.x(), p.y()).transpose();
  if (local_points.empty()) return false;
  M /= double(local_points.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(M);
  const Eigen::Vector2d lambda = eigen.eigenvalues();  // ascending
  if (!(lambda(0) > 1e-12 * lambda(1)) || !(lambda(1) > 0)) return false;
  W = eigen.eigenvectors() * lambda.cwiseSqrt().cwiseInverse().asDiagonal() * eigen.eigenvectors().transpose();
  return true;
}

// The samples of a height-field fit: the given vertices in the tangent frame
// (those on the normal line dropped: they carry no shape information), with
// (x, y) optionally replaced by exponential-map coordinates (the tangential
// direction scaled to the distance), then whitened. `W` is the whitening
// (the identity if the samples span no plane), so that coefficients found
// in whitened coordinates map back by gradient = W^T g', Hessian = W^T H' W.
struct HeightSamples {
  std::vector<V3> points;
  Eigen::Matrix2d W = Eigen::Matrix2d::Identity();
  bool whitened = false;
};

inline void height_samples(std::span<const double> positions, const TangentFrame& frame,
                           std::span<const uint32_t> vertices, bool exponential_map, HeightSamples& s) {
  s.points.clear();
  for (uint32_t w : vertices) {
    V3 p = frame.local(vec3_at(positions, w));
    const double tangential = std::hypot(p.x(), p.y());
    if (tangential == 0) continue;
    if (exponential_map) p.head<2>() *= p.norm() / tangential;
    s.points.push_back(p);
  }
  s.whitened = whitening(s.points, s.W);
  if (!s.whitened) s.W.setIdentity();
  for (V3& p : s.points) p.head<2>() = s.W * p.head<2>();
}

// Least squares for the coefficients of a fit in whitened coordinates:
// only a well-conditioned system (which needs whitened samples), or with
// `truncated` any system through the truncated SVD.
inline bool solve_height_fit(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::VectorXd>& b,
                             const HeightSamples& samples, double min_rcond, bool truncated, Eigen::VectorXd& x) {
  return truncated ? solve_truncated(A, b, min_rcond, x)
                   : samples.whitened && solve_well_conditioned(A, b, min_rcond, x);
}

// The Hessian [[A, B], [B, C]] in the tangent frame from the coefficients
// of A/2 x^2 + B xy + C/2 y^2 at `first` in a whitened solution.
inline Eigen::Matrix2d frame_hessian(const Eigen::VectorXd& solution, Eigen::Index first, const Eigen::Matrix2d& W) {
  Eigen::Matrix2d whitened;
  whitened << solution(first), solution(first + 1), solution(first + 1), solution(first + 2);
  return W.transpose() * whitened * W;
}

// The work arrays of a fit over gathered rings (QF, QT), kept per chunk of
// vertices by for_each_vertex_fit: the rings and their ends, the samples and
// the least-squares system.
struct RingFitScratch {
  std::vector<uint32_t> ring;
  std::vector<std::size_t> ring_ends;
  HeightSamples samples;
  Eigen::MatrixXd A;
  Eigen::VectorXd b, solution;
};

// Runs fit(v, scratch, result) for every vertex in parallel; `fit` stores
// its estimate with store_principal and returns the outcome. `Scratch` is
// default-constructed once per chunk of vertices, so fits can keep their
// work arrays without allocating per vertex.
template <class Scratch, class Fit>
void for_each_vertex_fit(std::size_t n, const EstimatorOptions& options, double progress_begin, CurvatureResult& r,
                         const Fit& fit) {
  std::atomic<std::size_t> reduced{0};
  parallel_for(
      n, options.threads,
      [&](std::size_t begin, std::size_t end) {
        Scratch scratch;
        std::size_t local_reduced = 0;
        for (std::size_t v = begin; v < end; ++v)
          if (fit(v, scratch, r) == FitOutcome::Reduced) ++local_reduced;
        reduced += local_reduced;
      },
      options.progress, progress_begin, 1.0);
  r.reduced_fits = reduced;
  finish_result(r);
}

}  // namespace surfvol::detail
