// The triquadratic tensor-product B-spline model of gridded volume data, one
// of the thesis' comparison models (Section 8.1, 8.6.3; Thévenaz & Unser
// 2001, Barthe et al. 2002, Mora et al. 2001): s = Σ f_ijk B(x-i) B(y-j) B(z-k)
// with the centred quadratic B-spline B and the samples as coefficients (an
// approximation, as in the thesis' comparison, not an interpolating prefilter).
// C1 everywhere, polynomial of degree 2 per variable (total degree 6) on each
// cube around a sample, from the same 27 samples as the super spline.
// Reproduces 1, x, y, z, xy, xz, yz, xyz exactly and x² as x² + h²/4.
#pragma once
#include <array>
#include <vector>

#include "surfvol/bernstein_bezier.h"
#include "surfvol/huge_page_allocator.h"
#include "surfvol/volume.h"

namespace surfvol {

class TriquadraticBSpline {
 public:
  // Cubes centred at the samples with the same boundary modes (and domains)
  // as the super spline. Throws InvalidInput like SuperSpline.
  explicit TriquadraticBSpline(const Volume& volume, VolumeBoundary boundary = VolumeBoundary::Clamp);

  Vec3 domain_min() const;
  Vec3 domain_max() const;
  const Vec3& spacing() const { return spacing_; }  // of the samples

  // Value and gradient at a world point; NaN outside the domain.
  bb::ValueGradient evaluate(const Vec3& p) const;

 private:
  std::array<int, 3> cubes_{};
  std::array<std::size_t, 3> dims_{};
  detail::HugePageVector<float> data_;
  Vec3 spacing_{}, first_centre_{};
};

}  // namespace surfvol
