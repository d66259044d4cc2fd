// Piecewise quadratic, continuous interpolation on the Freudenthal partition
// ∆F, one of the thesis' comparison models (Section 8.6.3; Carr et al.
// 2001): cubes of 2 x 2 x 2 sample cells (edge 2h, corners at even sample
// indices), each cut into 6 tetrahedra along its main diagonal from the
// lowest to the highest corner; on each tetrahedron the quadratic that
// interpolates the samples at its 10 domain points (its vertices and edge
// midpoints are samples). Reproduces every quadratic exactly; C0 only, and
// not symmetric (the diagonal is a choice), as the thesis remarks.
#pragma once
#include <array>
#include <vector>

#include "surfvol/bernstein_bezier.h"
#include "surfvol/volume.h"

namespace surfvol {

class FreudenthalQuadratic {
 public:
  // Needs at least 3 samples per axis (one cube); with an even count the
  // last sample layer of that axis is not used. Throws InvalidInput.
  explicit FreudenthalQuadratic(const Volume& volume);

  // [origin, origin + 2 m spacing] with m = (dims - 1) / 2 cubes per axis.
  Vec3 domain_min() const { return origin_; }
  Vec3 domain_max() const;
  const Vec3& spacing() const { return spacing_; }  // of the samples

  // Value and gradient at a world point; NaN outside the domain.
  bb::ValueGradient evaluate(const Vec3& p) const;

  // The cubes of 2 x 2 x 2 sample cells per axis.
  const std::array<int, 3>& num_cubes() const { return cubes_; }
  // The Bernstein–Bézier coefficients (bb order: a2000 a1100 a1010 a1001
  // a0200 ...) of the tetrahedron {u[order[0]] >= u[order[1]] >= u[order[2]]}
  // of cube (i, j, k), u its local coordinates in [0, 1]^3; its vertices are
  // 0, e_order[0], e_order[0] + e_order[1], (1, 1, 1), and its barycentric
  // coordinates 1 - u[order[0]], u[order[0]] - u[order[1]], u[order[1]] - u[order[2]], u[order[2]].
  std::array<double, 10> tetrahedron_coefficients(int i, int j, int k, const int order[3]) const;

 private:
  std::array<std::size_t, 3> dims_{};
  std::array<int, 3> cubes_{};
  Vec3 spacing_{}, origin_{};
  detail::HugePageVector<float> values_;
};

}  // namespace surfvol
