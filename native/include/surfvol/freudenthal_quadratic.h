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
  // A cube's tetrahedra are {u[order[0]] >= u[order[1]] >= u[order[2]]} for
  // the six orders of the axes, u the cube's local coordinates in [0, 1]^3;
  // the vertices of one are 0, e_order[0], e_order[0] + e_order[1], (1, 1, 1).
  // The order of the tetrahedron that holds u (ties by axis number):
  static std::array<int, 3> tetrahedron_order(const std::array<double, 3>& u);
  // u's barycentric coordinates in the tetrahedron of `order`.
  static std::array<double, 4> barycentric(const std::array<int, 3>& order, const std::array<double, 3>& u);
  // The Bernstein–Bézier coefficients (bb order: a2000 a1100 a1010 a1001
  // a0200 ...) of the tetrahedron of `order` in cube (i, j, k).
  std::array<double, 10> tetrahedron_coefficients(int i, int j, int k, const std::array<int, 3>& order) const;

 private:
  std::array<std::size_t, 3> dims_{};
  std::array<int, 3> cubes_{};
  Vec3 spacing_{}, origin_{};
  detail::HugePageVector<float> values_;
};

}  // namespace surfvol
