// Piecewise linear, continuous interpolation on the type-6 partition Δ, one
// of the thesis' comparison models (Sections 8.1, 8.6.3; Carr et al. 2001).
//
// Choice (the thesis does not say where the values of Δ's vertices come
// from): the cells between 2 x 2 x 2 samples (as for the trilinear model)
// are split into 24 tetrahedra; the samples are the values at the cells'
// corners, a face centre gets the mean of its face's 4 corners, a cell
// centre the mean of its 8. On each tetrahedron the model is the linear
// interpolant; its gradient is constant per tetrahedron.
#pragma once
#include <array>
#include <vector>

#include "surfvol/bernstein_bezier.h"
#include "surfvol/huge_page_allocator.h"
#include "surfvol/volume.h"

namespace surfvol {

class LinearType6 {
 public:
  // Needs at least 2 samples per axis. Throws InvalidInput.
  explicit LinearType6(const Volume& volume);

  // The sample box [origin, origin + (dims - 1) * spacing].
  Vec3 domain_min() const { return origin_; }
  Vec3 domain_max() const;
  const Vec3& spacing() const { return spacing_; }  // of the samples

  // Value and gradient at a world point; NaN outside the domain.
  bb::ValueGradient evaluate(const Vec3& p) const;

  // Cells between 2 x 2 x 2 samples, as Trilinear's: cell (i, j, k) has the
  // samples (i + bx, j + by, k + bz) as corners, listed with b = bx + 2 by + 4 bz.
  std::array<int, 3> num_cells() const { return {int(dims_[0]) - 1, int(dims_[1]) - 1, int(dims_[2]) - 1}; }
  std::array<double, 8> cell_corners(int i, int j, int k) const;
  // The samples (., j, k), j < dims[1], k < dims[2], unchecked: for the
  // ray caster's min-max structure.
  const float* sample_row(int j, int k) const {
    return values_.data() + dims_[0] * (std::size_t(j) + dims_[1] * std::size_t(k));
  }
  // The values at the 4 vertices of tetrahedron t (type6 numbering) of a
  // cell with these corner values: corners, face means, the mean of all 8.
  static std::array<double, 4> tetrahedron_values(const std::array<double, 8>& corners, int t);
  // The constant gradient (world units) on tetrahedron t with these vertex values.
  Vec3 tetrahedron_gradient(const std::array<double, 4>& values, int t) const;

 private:
  std::array<std::size_t, 3> dims_{};
  Vec3 spacing_{}, origin_{};
  detail::HugePageVector<float> values_;
};

}  // namespace surfvol
