// The trilinear model of gridded volume data, the standard the thesis
// compares the super spline with (Section 8.1, 8.6.3; Marschner & Lobb
// 1994): the samples are the grid nodes, each cell between 8 samples holds
// the trilinear interpolant, C0 across cells.
//
// Gradients, as volume renderers use them:
//  - Analytic: the derivative of the trilinear interpolant (discontinuous
//    across cell faces; it is what the model itself says);
//  - CentralDifferences: central differences at the samples (one-sided at
//    the border), interpolated trilinearly (continuous; the usual shading
//    gradient, "high-quality, non-local gradients" in Section 8.6.4).
#pragma once
#include <vector>

#include "surfvol/bernstein_bezier.h"
#include "surfvol/huge_page_allocator.h"
#include "surfvol/volume.h"

namespace surfvol {

enum class TrilinearGradient { Analytic, CentralDifferences };

class Trilinear {
 public:
  // Throws InvalidInput for invalid volumes (finite samples) and for fewer
  // than 2 samples on an axis.
  explicit Trilinear(const Volume& volume, TrilinearGradient gradient = TrilinearGradient::CentralDifferences);

  // The sample box [origin, origin + (dims - 1) * spacing].
  Vec3 domain_min() const { return origin_; }
  Vec3 domain_max() const;
  TrilinearGradient gradient_mode() const { return mode_; }

  // Value and gradient at a world point; NaN outside the domain.
  bb::ValueGradient evaluate(const Vec3& p) const;
  // evaluate(p).value without the gradient (which reads 3 more floats per
  // corner in the CentralDifferences mode): what iso-surface extraction
  // asks at the grid nodes and along edges.
  double value(const Vec3& p) const;

  // Cells between 2 x 2 x 2 samples: dims - 1 per axis. Cell (i, j, k) has
  // the samples (i + bx, j + by, k + bz) as corners, listed with
  // b = bx + 2 by + 4 bz.
  std::array<int, 3> num_cells() const { return {int(dims_[0]) - 1, int(dims_[1]) - 1, int(dims_[2]) - 1}; }
  std::array<double, 8> cell_corners(int i, int j, int k) const;
  // The samples (., j, k), j < dims[1], k < dims[2], unchecked: for the
  // ray caster's min-max structure.
  const float* sample_row(int j, int k) const {
    return values_.data() + dims_[0] * (std::size_t(j) + dims_[1] * std::size_t(k));
  }
  const Vec3& spacing() const { return spacing_; }

 private:
  std::array<std::size_t, 3> dims_{};
  Vec3 spacing_{}, origin_{};
  detail::HugePageVector<float> values_;
  detail::HugePageVector<float> differences_;  // 3 per sample (CentralDifferences only), world units
  TrilinearGradient mode_;

  template <bool WithGradient>
  bb::ValueGradient interpolate(const Vec3& p) const;
};

}  // namespace surfvol
