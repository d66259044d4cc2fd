// Synthetic direction fields from bilinear Coons patches for fishbone regions
// without a natural one (thesis 3.5.2, after Ostromoukhov 1999). See
// fishbone_hatching.h.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "surfvol/errors.h"
#include "surfvol/fishbone_hatching.h"

namespace surfvol {

void coons_direction_field(const std::vector<int32_t>& labels, int width, int height, int32_t region,
                           std::vector<float>& dir1, std::vector<float>& dir2) {
  const std::size_t n = std::size_t(std::max(width, 0)) * std::size_t(std::max(height, 0));
  if (width <= 0 || height <= 0 || labels.size() != n || dir1.size() != 2 * n || dir2.size() != 2 * n)
    throw InvalidInput("coons_direction_field: labels and fields must have width x height pixels");
  // The region's principal frame: a along its longest extent (PCA of the
  // pixel centres), b across.
  double cx = 0, cy = 0, count = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (labels[i] == region) cx += double(i % std::size_t(width)) + 0.5, cy += double(i / std::size_t(width)) + 0.5, ++count;
  if (count < 2) throw InvalidInput("coons_direction_field: region " + std::to_string(region) + " has fewer than 2 pixels");
  cx /= count, cy /= count;
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (labels[i] == region) {
      const double x = double(i % std::size_t(width)) + 0.5 - cx, y = double(i / std::size_t(width)) + 0.5 - cy;
      sxx += x * x, sxy += x * y, syy += y * y;
    }
  const double theta = 0.5 * std::atan2(2 * sxy, sxx - syy);
  const double ax = std::cos(theta), ay = std::sin(theta), bx = -ay, by = ax;
  const auto frame = [&](std::size_t i) {
    const double x = double(i % std::size_t(width)) + 0.5 - cx, y = double(i / std::size_t(width)) + 0.5 - cy;
    return std::array<double, 2>{x * ax + y * ay, x * bx + y * by};
  };
  // Boundary curves c0 (lower, t = lo(s)) and c1 (upper, t = hi(s)) over
  // unit bins of s, from the pixels' extents; empty bins (a concave region)
  // are bridged linearly, and both are smoothed so the tangents are not a
  // pixel staircase.
  double s_min = INFINITY, s_max = -INFINITY;
  for (std::size_t i = 0; i < n; ++i)
    if (labels[i] == region) {
      const double s = frame(i)[0];
      s_min = std::min(s_min, s), s_max = std::max(s_max, s);
    }
  const auto bins = std::size_t(std::floor(s_max - s_min)) + 1;
  std::vector<double> lo(bins, INFINITY), hi(bins, -INFINITY);
  for (std::size_t i = 0; i < n; ++i)
    if (labels[i] == region) {
      const auto st = frame(i);
      const auto k = std::min(bins - 1, std::size_t(st[0] - s_min));
      lo[k] = std::min(lo[k], st[1] - 0.5), hi[k] = std::max(hi[k], st[1] + 0.5);
    }
  for (std::vector<double>* curve : {&lo, &hi}) {
    auto& c = *curve;
    std::size_t last = SIZE_MAX;
    for (std::size_t k = 0; k < bins; ++k) {
      if (!std::isfinite(c[k])) continue;
      if (last == SIZE_MAX)
        for (std::size_t j = 0; j < k; ++j) c[j] = c[k];
      else
        for (std::size_t j = last + 1; j < k; ++j) c[j] = c[last] + (c[k] - c[last]) * double(j - last) / double(k - last);
      last = k;
    }
    for (std::size_t j = last + 1; j < bins; ++j) c[j] = c[last];
    // Two box passes (about a Gaussian) over 1/16 of the length: the pixel
    // extents jitter by up to a pixel per bin on a turned grid.
    const long reach = std::max(2L, long(bins) / 16);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<double> smooth(bins);
      for (std::size_t k = 0; k < bins; ++k) {
        double sum = 0;
        int m = 0;
        for (long j = long(k) - reach; j <= long(k) + reach; ++j)
          if (j >= 0 && j < long(bins)) sum += c[std::size_t(j)], ++m;
        smooth[k] = sum / m;
      }
      c = std::move(smooth);
    }
  }
  const auto at = [&](const std::vector<double>& c, double s) {  // c(s), dc/ds (linear between bin centres)
    const double f = std::clamp(s - s_min - 0.5, 0.0, double(bins - 1));
    const auto k = std::min(bins - 1, std::size_t(f));
    const auto k1 = std::min(bins - 1, k + 1);
    const double value = c[k] + (f - double(k)) * (c[k1] - c[k]);
    const auto a = k == 0 ? 0 : k - 1, b = std::min(bins - 1, k + 2);  // central difference around the cell
    const double slope = b > a ? (c[b] - c[a]) / double(b - a) : 0.0;
    return std::array<double, 2>{value, slope};
  };
  // The bilinear Coons patch of c0, c1 and the straight end segments d0, d1
  // between their endpoints: with straight d0, d1 its corner terms cancel
  // and S(u, v) = (1 - v) c0(u) + v c1(u) with s = s_min + u (s_max - s_min).
  // dir1 = dS/du (ribs follow the lower and upper boundaries and blend
  // between them), dir2 = dS/dv (straight across, the backbone).
  for (std::size_t i = 0; i < n; ++i) {
    if (labels[i] != region) continue;
    const auto st = frame(i);
    const auto l = at(lo, st[0]), h = at(hi, st[0]);
    const double v = h[0] > l[0] ? std::clamp((st[1] - l[0]) / (h[0] - l[0]), 0.0, 1.0) : 0.5;
    const double slope = (1 - v) * l[1] + v * h[1];
    const double ux = ax + slope * bx, uy = ay + slope * by, len = std::hypot(ux, uy);
    dir1[2 * i] = float(ux / len), dir1[2 * i + 1] = float(uy / len);
    dir2[2 * i] = float(bx), dir2[2 * i + 1] = float(by);
  }
}

}  // namespace surfvol
