// The memory option of thesis Section 8.3 (end of 8.6.4): a quadratic super
// spline kept as its coefficients on the cube vertices (a_v) and cube edges
// (a_e) only, one a_v and three a_e per grid vertex: about 4 n³ coefficients
// for n³ cubes, and the samples are not needed any more. The other 45 of a
// cube's 65 coefficients follow from these 20 by rules (8.3)-(8.5), with the
// same arithmetic as SuperSpline, so cube coefficients and values are
// bit-identical to the full model.
//
// Trade-off against SuperSpline, which keeps the samples (one float per
// cube, plus the ghost layer) and derives everything per cube: four doubles
// per cube instead of one float, but a cube's coefficients cost only the 137
// additions after (8.2) instead of the stencil sums as well. Against storing
// all coefficients (65 per cube) it needs 16x less memory.
#pragma once
#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "surfvol/super_spline.h"

namespace surfvol {

class NodalSuperSpline {
 public:
  // Computes and keeps the a_v and a_e of `spline` (which need not outlive
  // this object), in parallel over slices of cubes.
  explicit NodalSuperSpline(const SuperSpline& spline, int threads = 0);

  const std::array<int, 3>& num_cubes() const { return cubes_; }
  Vec3 domain_min() const { return domain_min_; }
  Vec3 domain_max() const;

  // As SuperSpline::cube_coefficients (InvalidInput outside the cubes).
  void cube_coefficients(int i, int j, int k, std::span<double, 65> coefficients) const;
  // As SuperSpline::evaluate: s and ∇s, NaN outside the closed domain.
  bb::ValueGradient evaluate(const Vec3& p) const;

  // (cx+1)(cy+1)(cz+1) a_v plus the a_e of every cube edge: 4 n³ + O(n²).
  std::size_t stored_coefficients() const {
    return vertices_.size() + edges_[0].size() + edges_[1].size() + edges_[2].size();
  }
  std::size_t memory_bytes() const { return stored_coefficients() * sizeof(double); }

 private:
  // Grid vertex (i, j, k) of the (cubes + 1)³ cube corners, and edge
  // `axis` starting there (its extent along axis is cubes, +1 on the others).
  std::size_t vertex_index(int i, int j, int k) const;
  std::size_t edge_index(int axis, int i, int j, int k) const;

  std::array<int, 3> cubes_{};
  Vec3 spacing_{}, domain_min_{}, first_centre_{};  // first_centre_: of cube (0, 0, 0), as SuperSpline locates
  std::vector<double> vertices_;
  std::array<std::vector<double>, 3> edges_;
};

}  // namespace surfvol
