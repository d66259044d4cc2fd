// Internal: a ray's piece in a tetrahedron where the model is a quadratic
// (10 Bernstein–Bézier coefficients), shared by the ray casters of such
// models (the super spline, quadratic C0 on the Freudenthal partition): the
// piece's own Bernstein coefficients from the blossom, and their first root.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>

#include "surfvol/bernstein_bezier.h"
#include "volume/ray_traversal.h"

namespace surfvol::detail {

// The blossom of the quadratic at (λ, λ') is λ·(A λ') with A the symmetric
// matrix of its 10 coefficients; A λ' is one de Casteljau step. On the piece
// from λ0 to λ1 the Bernstein coefficients are λ0·Aλ0, λ0·Aλ1, λ1·Aλ1.
SURFVOL_INLINE inline void times_lambda(const double* coefficients, const std::array<double, 4>& l, double out[4]) {
  double b[10];
  for (int q = 0; q < 10; ++q) b[q] = coefficients[q];
  bb::de_casteljau_to_linear<2>(b, l.data());
  for (int q = 0; q < 4; ++q) out[q] = b[q];
}

SURFVOL_INLINE inline double dot4(const std::array<double, 4>& l, const double b[4]) {
  return l[0] * b[0] + l[1] * b[1] + l[2] * b[2] + l[3] * b[3];
}

// The smallest τ in [0, 1] where the quadratic with Bernstein coefficients
// b0, b1, b2 on [0, 1] vanishes, or -1. Power form α τ² + β τ + γ as in
// (8.7); roots by the cancellation-free pair q/α and γ/q, the "numerically
// stable" switch of Section 8.5.
SURFVOL_INLINE inline double first_root(double b0, double b1, double b2) {
  if ((b0 > 0 && b1 > 0 && b2 > 0) || (b0 < 0 && b1 < 0 && b2 < 0)) return -1;  // convex hull
  if (b0 == 0) return 0;
  const double alpha = b0 - 2 * b1 + b2, beta = 2 * (b1 - b0), gamma = b0;
  const double scale = std::abs(b0) + std::abs(b1) + std::abs(b2);
  constexpr double slack = 1e-12;  // roots a rounding error outside [0, 1] belong to this segment
  auto in_range = [&](double r) { return r >= -slack && r <= 1 + slack; };
  if (std::abs(alpha) <= 1e-12 * scale) {
    if (beta == 0) return -1;
    const double r = -gamma / beta;
    return in_range(r) ? std::clamp(r, 0.0, 1.0) : -1;
  }
  const double disc = beta * beta - 4 * alpha * gamma;
  if (disc < 0) return -1;
  const double q = -0.5 * (beta + std::copysign(std::sqrt(disc), beta));
  double best = 2;
  for (double r : {q / alpha, q != 0 ? gamma / q : q / alpha})
    if (in_range(r)) best = std::min(best, r);
  return best <= 1 + slack ? std::clamp(best, 0.0, 1.0) : -1;
}

}  // namespace surfvol::detail
