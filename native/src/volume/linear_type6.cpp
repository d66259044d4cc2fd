// Linear interpolation on the type-6 partition (thesis 8.6.3), with the
// point location and L-table barycentric coordinates of Section 7.4.
#include "surfvol/linear_type6.h"

#include <cmath>
#include <limits>
#include <string>

#include "surfvol/errors.h"
#include "surfvol/type6_partition.h"

namespace surfvol {

LinearType6::LinearType6(const Volume& volume)
    : dims_(volume.dims), spacing_(volume.spacing), origin_(volume.origin), values_(volume.values) {
  validate_volume(volume, true);
  for (int a = 0; a < 3; ++a)
    if (dims_[a] < 2)
      throw InvalidInput("the linear type-6 model needs at least 2 samples per axis, axis " + std::to_string(a) +
                         " has " + std::to_string(dims_[a]));
}

Vec3 LinearType6::domain_max() const {
  return {origin_[0] + double(dims_[0] - 1) * spacing_[0], origin_[1] + double(dims_[1] - 1) * spacing_[1],
          origin_[2] + double(dims_[2] - 1) * spacing_[2]};
}

std::array<double, 8> LinearType6::cell_corners(int i, int j, int k) const {
  std::array<double, 8> corner;
  for (std::size_t c = 0; c < 8; ++c)
    corner[c] = values_[(std::size_t(i) + (c & 1)) +
                        dims_[0] * ((std::size_t(j) + ((c >> 1) & 1)) + dims_[1] * (std::size_t(k) + (c >> 2)))];
  return corner;
}

std::array<double, 4> LinearType6::tetrahedron_values(const std::array<double, 8>& corners, int t) {
  // The value at a vertex of Δ given in doubled local coordinates: a corner,
  // the mean of a face's corners, or the mean of all eight.
  auto vertex_value = [&](const std::array<int, 3>& v) {
    double sum = 0;
    int count = 0;
    for (std::size_t c = 0; c < 8; ++c) {
      bool on = true;
      for (int a = 0; a < 3; ++a)
        if (v[a] != 0 && ((c >> a) & 1) != (v[a] > 0)) on = false;
      if (on) {
        sum += corners[c];
        ++count;
      }
    }
    return sum / count;
  };
  const auto& tet = type6::detail::kTets[std::size_t(t)];
  return {vertex_value(tet.v[0]), vertex_value(tet.v[1]), vertex_value(tet.v[2]), vertex_value(tet.v[3])};
}

Vec3 LinearType6::tetrahedron_gradient(const std::array<double, 4>& values, int t) const {
  const auto& G = type6::detail::kBarycentricGradients[std::size_t(t)];
  Vec3 g{0, 0, 0};
  for (int v = 0; v < 4; ++v)
    for (int d = 0; d < 3; ++d) g[d] += values[std::size_t(v)] * G[std::size_t(v)][std::size_t(d)] / spacing_[d];
  return g;
}

bb::ValueGradient LinearType6::evaluate(const Vec3& p) const {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::size_t cell[3];
  Vec3 local;
  for (int a = 0; a < 3; ++a) {
    const double t = (p[a] - origin_[a]) / spacing_[a];
    if (!(t >= 0 && t <= double(dims_[a] - 1))) return {kNaN, {kNaN, kNaN, kNaN}};
    cell[a] = std::min(std::size_t(t), dims_[a] - 2);  // the upper face belongs to the last cell
    local[a] = t - double(cell[a]) - 0.5;
  }
  const int t = type6::locate_tetrahedron(local[0], local[1], local[2]);
  const auto lambda = type6::barycentric_in_cube(t, local[0], local[1], local[2]);
  const auto values = tetrahedron_values(cell_corners(int(cell[0]), int(cell[1]), int(cell[2])), t);
  bb::ValueGradient r{0, tetrahedron_gradient(values, t)};
  for (int v = 0; v < 4; ++v) r.value += lambda[std::size_t(v)] * values[std::size_t(v)];
  return r;
}

}  // namespace surfvol
