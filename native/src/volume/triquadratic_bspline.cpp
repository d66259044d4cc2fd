// The triquadratic B-spline comparison model (thesis Sections 8.1, 8.6.3).
#include "surfvol/triquadratic_bspline.h"

#include <cmath>
#include <limits>

#include "volume/cube_centred_samples.h"

namespace surfvol {

TriquadraticBSpline::TriquadraticBSpline(const Volume& volume, VolumeBoundary boundary) : spacing_(volume.spacing) {
  detail::CubeCentredSamples s = detail::cube_centred_samples(volume, boundary, "triquadratic B-spline");
  cubes_ = s.cubes;
  dims_ = s.dims;
  data_ = std::move(s.data);
  first_centre_ = s.first_centre;
}

Vec3 TriquadraticBSpline::domain_min() const {
  return {first_centre_[0] - 0.5 * spacing_[0], first_centre_[1] - 0.5 * spacing_[1],
          first_centre_[2] - 0.5 * spacing_[2]};
}

Vec3 TriquadraticBSpline::domain_max() const {
  Vec3 p;
  for (int a = 0; a < 3; ++a) p[a] = first_centre_[a] + (cubes_[a] - 0.5) * spacing_[a];
  return p;
}

bb::ValueGradient TriquadraticBSpline::evaluate(const Vec3& p) const {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  // Per axis: the cube (centred at sample c) and the weights of samples
  // c-1, c, c+1: B(u+1), B(u), B(u-1) for the local u in [-1/2, 1/2], with
  // B(t) = 3/4 - t² on |t| <= 1/2 and (|t| - 3/2)²/2 on 1/2 <= |t| <= 3/2.
  std::size_t c[3];
  double w[3][3], dw[3][3];
  for (int a = 0; a < 3; ++a) {
    const double t = (p[a] - first_centre_[a]) / spacing_[a];
    if (!(t >= -0.5 && t <= cubes_[a] - 0.5)) return {kNaN, {kNaN, kNaN, kNaN}};
    const int cube = std::min(int(std::floor(t + 0.5)), cubes_[a] - 1);
    const double u = t - cube;
    c[a] = std::size_t(cube) + 1;  // data index of the cube's own sample
    w[a][0] = 0.5 * (0.5 - u) * (0.5 - u);
    w[a][1] = 0.75 - u * u;
    w[a][2] = 0.5 * (0.5 + u) * (0.5 + u);
    dw[a][0] = (u - 0.5) / spacing_[a];
    dw[a][1] = -2 * u / spacing_[a];
    dw[a][2] = (u + 0.5) / spacing_[a];
  }
  bb::ValueGradient r{0, {0, 0, 0}};
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 3; ++x) {
        const double f = data_[(c[0] + x - 1) + dims_[0] * ((c[1] + y - 1) + dims_[1] * (c[2] + z - 1))];
        r.value += f * w[0][x] * w[1][y] * w[2][z];
        r.gradient[0] += f * dw[0][x] * w[1][y] * w[2][z];
        r.gradient[1] += f * w[0][x] * dw[1][y] * w[2][z];
        r.gradient[2] += f * w[0][x] * w[1][y] * dw[2][z];
      }
  return r;
}

}  // namespace surfvol
