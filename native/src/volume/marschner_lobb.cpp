// The Marschner–Lobb test signal (thesis (8.9); Marschner & Lobb 1994).
#include <cmath>
#include <numbers>
#include <string>

#include "surfvol/errors.h"
#include "surfvol/test_signals.h"

namespace surfvol {

double marschner_lobb(const Vec3& p) {
  constexpr double alpha = 0.25, f_m = 6.0, pi = std::numbers::pi;
  const double r = std::sqrt(p[0] * p[0] + p[1] * p[1]);
  return (1 - std::sin(pi * p[2] / 2) + alpha * (1 + std::cos(2 * pi * f_m * std::cos(pi * r / 2)))) /
         (2 * (1 + alpha));
}

std::vector<double> marschner_lobb(std::span<const double> points) {
  if (points.size() % 3 != 0) throw InvalidInput("points must have 3 coordinates each");
  std::vector<double> values(points.size() / 3);
  for (std::size_t i = 0; i < values.size(); ++i)
    values[i] = marschner_lobb(Vec3{points[3 * i], points[3 * i + 1], points[3 * i + 2]});
  return values;
}

Volume marschner_lobb_volume(int n) {
  if (n < 2) throw InvalidInput("marschner_lobb_volume needs n >= 2 samples per axis, got " + std::to_string(n));
  Volume v;
  const double h = 2.0 / n;
  v.dims = {std::size_t(n), std::size_t(n), std::size_t(n)};
  v.spacing = {h, h, h};
  v.origin = {-1 + h / 2, -1 + h / 2, -1 + h / 2};
  v.values.resize(v.num_samples());
  for (std::size_t k = 0; k < v.dims[2]; ++k)
    for (std::size_t j = 0; j < v.dims[1]; ++j)
      for (std::size_t i = 0; i < v.dims[0]; ++i)
        v.values[v.index(i, j, k)] = float(marschner_lobb(v.position(double(i), double(j), double(k))));
  return v;
}

}  // namespace surfvol
