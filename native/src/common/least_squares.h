// Internal: the small dense least-squares solve behind the fitting
// estimators, with the conditioning test that decides when a fit must fall
// back to a smaller basis or a larger neighbourhood (thesis 3.1.2: "the
// polynomial basis is successively reduced ... an alternative is to provide
// more samples").
#pragma once
#include <Eigen/Core>
#include <Eigen/SVD>

namespace surfvol::detail {

// Solves min |A x - b| and returns true, or returns false (x untouched) when
// the system cannot determine x reliably: fewer rows than columns, or a
// reciprocal condition number sigma_min / sigma_max below
// `min_reciprocal_condition`. Callers scale their samples to unit size
// first, so that the columns are comparable and the condition measures the
// sample geometry. (Equilibrating the columns instead would hide exactly the
// degeneracy that matters: a basis function that is nearly zero on all
// samples, like xy on a ring of neighbours along two lines.)
inline bool solve_well_conditioned(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                   const Eigen::Ref<const Eigen::VectorXd>& b, double min_reciprocal_condition,
                                   Eigen::VectorXd& x) {
  if (A.rows() < A.cols() || A.cols() == 0 || !A.allFinite() || !b.allFinite()) return false;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& sigma = svd.singularValues();  // descending
  if (!(sigma(sigma.size() - 1) >= min_reciprocal_condition * sigma(0))) return false;
  const Eigen::VectorXd y = svd.solve(b);
  if (!y.allFinite()) return false;
  x = y;
  return true;
}

// The last resort when every basis of a fit is ill-conditioned: the
// minimum-norm least-squares solution in the span of the singular vectors
// with sigma > min_reciprocal_condition * sigma_max, i.e. the basis reduced
// to the combinations the samples determine; the others are set to zero
// (for neighbours along two lines only, the twist term). False only when A
// vanishes or holds non-finite values.
inline bool solve_truncated(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::VectorXd>& b,
                            double min_reciprocal_condition, Eigen::VectorXd& x) {
  if (A.cols() == 0 || A.rows() == 0 || !A.allFinite() || !b.allFinite()) return false;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  if (!(svd.singularValues()(0) > 0)) return false;
  svd.setThreshold(min_reciprocal_condition);
  x = svd.solve(b);
  return x.allFinite();
}

}  // namespace surfvol::detail
