// The trilinear comparison model (thesis Sections 8.1 and 8.6.3).
#include "surfvol/trilinear.h"

#include <cmath>
#include <limits>
#include <string>

#include "common/parallel.h"
#include "surfvol/errors.h"

namespace surfvol {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

Trilinear::Trilinear(const Volume& volume, TrilinearGradient gradient)
    : dims_(volume.dims), spacing_(volume.spacing), origin_(volume.origin), values_(volume.values), mode_(gradient) {
  validate_volume(volume, true);
  for (int a = 0; a < 3; ++a)
    if (dims_[a] < 2)
      throw InvalidInput("the trilinear model needs at least 2 samples per axis, axis " + std::to_string(a) + " has " +
                         std::to_string(dims_[a]));
  if (mode_ != TrilinearGradient::CentralDifferences) return;
  differences_.resize(3 * values_.size());
  const std::size_t stride[3] = {1, dims_[0], dims_[0] * dims_[1]};
  // In parallel over slices (threads = 0: all cores): 0.08 s on one thread
  // for a 256^3 volume, plus the first touch of its 200 MB.
  detail::parallel_for(dims_[2], 0, [&](std::size_t k_begin, std::size_t k_end) {
    for (std::size_t k = k_begin; k < k_end; ++k)
      for (std::size_t j = 0; j < dims_[1]; ++j)
        for (std::size_t i = 0; i < dims_[0]; ++i) {
          const std::size_t c = volume.index(i, j, k), idx[3] = {i, j, k};
          for (int a = 0; a < 3; ++a) {
            // Central inside, one-sided at the border.
            const std::size_t lo = idx[a] > 0 ? c - stride[a] : c, hi = idx[a] + 1 < dims_[a] ? c + stride[a] : c;
            const double steps = double((idx[a] + 1 < dims_[a]) + (idx[a] > 0));
            differences_[3 * c + std::size_t(a)] =
                float((double(values_[hi]) - double(values_[lo])) / (steps * spacing_[a]));
          }
        }
  });
}

Vec3 Trilinear::domain_max() const {
  return {origin_[0] + double(dims_[0] - 1) * spacing_[0], origin_[1] + double(dims_[1] - 1) * spacing_[1],
          origin_[2] + double(dims_[2] - 1) * spacing_[2]};
}

std::array<double, 8> Trilinear::cell_corners(int i, int j, int k) const {
  const auto n = num_cells();
  if (i < 0 || j < 0 || k < 0 || i >= n[0] || j >= n[1] || k >= n[2])
    throw InvalidInput("cell (" + std::to_string(i) + ", " + std::to_string(j) + ", " + std::to_string(k) +
                       ") is outside the " + std::to_string(n[0]) + " x " + std::to_string(n[1]) + " x " +
                       std::to_string(n[2]) + " cells");
  std::array<double, 8> v;
  for (int c = 0; c < 8; ++c)
    v[std::size_t(c)] = values_[(std::size_t(i) + std::size_t(c & 1)) +
                                dims_[0] * ((std::size_t(j) + std::size_t((c >> 1) & 1)) +
                                            dims_[1] * (std::size_t(k) + std::size_t(c >> 2)))];
  return v;
}

template <bool WithGradient>
bb::ValueGradient Trilinear::interpolate(const Vec3& p) const {
  std::size_t cell[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    const double t = (p[a] - origin_[a]) / spacing_[a];
    if (!(t >= 0 && t <= double(dims_[a] - 1))) return {kNaN, {kNaN, kNaN, kNaN}};
    cell[a] = std::min(std::size_t(t), dims_[a] - 2);  // the upper face belongs to the last cell
    f[a] = t - double(cell[a]);
  }
  const std::size_t base = cell[0] + dims_[0] * (cell[1] + dims_[1] * cell[2]);
  const std::size_t sy = dims_[0], sz = dims_[0] * dims_[1];
  const std::size_t corner[8] = {base, base + 1, base + sy, base + sy + 1, base + sz, base + sz + 1, base + sz + sy,
                                 base + sz + sy + 1};
  // Weights w_c = Π_a (bit ? f_a : 1 - f_a) and their derivatives.
  double value = 0;
  Vec3 analytic{}, interpolated{};
  for (int c = 0; c < 8; ++c) {
    const int b[3] = {c & 1, (c >> 1) & 1, c >> 2};
    double w = 1, dw[3] = {1, 1, 1};
    for (int a = 0; a < 3; ++a) {
      const double wa = b[a] ? f[a] : 1 - f[a], da = b[a] ? 1.0 : -1.0;
      if constexpr (WithGradient)
        for (int d = 0; d < 3; ++d) dw[d] *= d == a ? da / spacing_[a] : wa;
      w *= wa;
    }
    const double v = values_[corner[c]];
    value += w * v;
    if constexpr (WithGradient) {
      for (int d = 0; d < 3; ++d) {
        analytic[d] += dw[d] * v;
        if (mode_ == TrilinearGradient::CentralDifferences)
          interpolated[d] += w * differences_[3 * corner[c] + std::size_t(d)];
      }
    }
  }
  return {value, mode_ == TrilinearGradient::Analytic ? analytic : interpolated};
}

bb::ValueGradient Trilinear::evaluate(const Vec3& p) const { return interpolate<true>(p); }
double Trilinear::value(const Vec3& p) const { return interpolate<false>(p).value; }

}  // namespace surfvol
