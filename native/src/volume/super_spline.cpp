// Quadratic super spline on the type-6 partition (thesis Sections 8.3 and
// 7.4): point location, the piece's coefficients by the averaging rules
// (super_spline_kernel.h; the ghost layer comes from cube_centred_samples.cpp),
// and evaluation with the de Casteljau algorithm.
#include "surfvol/super_spline.h"

#include <cmath>
#include <limits>
#include <string>

#include "common/parallel.h"
#include "surfvol/errors.h"
#include "volume/cube_centred_samples.h"
#include "volume/super_spline_kernel.h"

namespace surfvol {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The (μ, ν) of each quadratic coefficient a_{e_μ + e_ν} in bernstein_bezier.h order.
constexpr int kQuadraticPairs[10][2] = {{0, 0}, {0, 1}, {0, 2}, {0, 3}, {1, 1},
                                        {1, 2}, {1, 3}, {2, 2}, {2, 3}, {3, 3}};

}  // namespace

void super_spline_cube_coefficients(std::span<const double, 27> stencil, std::span<double, 65> coefficients) {
  detail::super_spline_coefficients<double>(
      [&](int x, int y, int z) { return stencil[std::size_t((x + 1) + 3 * (y + 1) + 9 * (z + 1))]; },
      coefficients.data(), 1);
}

SuperSpline::SuperSpline(const Volume& volume, const SuperSplineOptions& options) : boundary_(options.boundary) {
  detail::CubeCentredSamples samples = detail::cube_centred_samples(volume, boundary_, "super spline");
  cubes_ = samples.cubes;
  dims_ = samples.dims;
  data_ = std::move(samples.data);
  first_centre_ = samples.first_centre;
  spacing_ = volume.spacing;
}

Vec3 SuperSpline::domain_min() const {
  return {first_centre_[0] - 0.5 * spacing_[0], first_centre_[1] - 0.5 * spacing_[1],
          first_centre_[2] - 0.5 * spacing_[2]};
}

Vec3 SuperSpline::domain_max() const {
  Vec3 p;
  for (int a = 0; a < 3; ++a) p[a] = first_centre_[a] + (cubes_[a] - 0.5) * spacing_[a];
  return p;
}

Vec3 SuperSpline::cube_centre(int i, int j, int k) const {
  return {first_centre_[0] + i * spacing_[0], first_centre_[1] + j * spacing_[1], first_centre_[2] + k * spacing_[2]};
}

void SuperSpline::cube_coefficients(int i, int j, int k, std::span<double, 65> out) const {
  if (i < 0 || j < 0 || k < 0 || i >= cubes_[0] || j >= cubes_[1] || k >= cubes_[2])
    throw InvalidInput("cube (" + std::to_string(i) + ", " + std::to_string(j) + ", " + std::to_string(k) +
                       ") is outside the " + std::to_string(cubes_[0]) + " x " + std::to_string(cubes_[1]) + " x " +
                       std::to_string(cubes_[2]) + " cubes");
  const float* centre =
      data_.data() + (std::size_t(i) + 1) + dims_[0] * ((std::size_t(j) + 1) + dims_[1] * (std::size_t(k) + 1));
  const std::ptrdiff_t sy = std::ptrdiff_t(dims_[0]), sz = std::ptrdiff_t(dims_[0] * dims_[1]);
  detail::super_spline_coefficients<double>([&](int x, int y, int z) { return double(centre[x + y * sy + z * sz]); },
                                            out.data(), 1);
}

double SuperSpline::corner_value(int i, int j, int k) const {
  // The samples around corner (i, j, k) are those of cubes i - 1 and i, at
  // data indices i and i + 1 (the data have a one-sample frame). Summed as
  // super_spline_kernel.h sums a_v: pairs along z, then along y, then x.
  const std::size_t sy = dims_[0], sz = dims_[0] * dims_[1];
  const float* low = data_.data() + std::size_t(i) + sy * std::size_t(j) + sz * std::size_t(k);
  auto z_pair = [&](std::size_t x, std::size_t y) { return double(low[x + sy * y]) + double(low[x + sy * y + sz]); };
  auto yz_quad = [&](std::size_t x) { return z_pair(x, 0) + z_pair(x, 1); };
  return 0.125 * (yz_quad(0) + yz_quad(1));
}

SuperSpline::Located SuperSpline::locate(const Vec3& p) const {
  Located r{};
  r.inside = true;
  for (int a = 0; a < 3; ++a) {
    const double t = (p[a] - first_centre_[a]) / spacing_[a];
    if (!(t >= -0.5 && t <= cubes_[a] - 0.5)) {  // also false for NaN
      r.inside = false;
      return r;
    }
    // The upper domain face belongs to the last cube.
    const int c = std::min(int(std::floor(t + 0.5)), cubes_[a] - 1);
    r.cube[a] = c;
    r.local[a] = t - c;
  }
  return r;
}

void SuperSpline::gather_tetrahedron(const std::array<int, 3>& cube, int t, double out[10]) const {
  double a[65];
  cube_coefficients(cube[0], cube[1], cube[2], a);
  for (int p = 0; p < 10; ++p) out[p] = a[type6::q2::kTetrahedronCoefficients[std::size_t(t)][std::size_t(p)]];
}

Vec3 cube_piece_gradient(int t, const std::array<double, 3>& edge_derivatives, const Vec3& spacing) {
  // (7.5): ∇ = Σ_ν dp/dς_ν ∇λ_{ν+1} in local units, then the chain rule of local = (p - centre) / spacing.
  const auto& G = type6::detail::kBarycentricGradients[std::size_t(t)];
  Vec3 gradient;
  for (int d = 0; d < 3; ++d)
    gradient[d] = (edge_derivatives[0] * G[1][d] + edge_derivatives[1] * G[2][d] + edge_derivatives[2] * G[3][d]) /
                  spacing[d];
  return gradient;
}

bb::ValueGradient evaluate_cube_piece(std::span<const double, 65> cube, int t, const Vec3& local, const Vec3& spacing) {
  double a[10];
  for (int p = 0; p < 10; ++p) a[p] = cube[type6::q2::kTetrahedronCoefficients[std::size_t(t)][std::size_t(p)]];
  const auto lambda = type6::barycentric_in_cube(t, local[0], local[1], local[2]);
  const bb::ValueAndEdgeDerivatives r = bb::de_casteljau_value_and_derivatives<2>(a, lambda.data());
  return {r.value, cube_piece_gradient(t, r.edge_derivatives, spacing)};
}

bb::ValueGradient SuperSpline::evaluate_piece(const std::array<int, 3>& cube, int t, const Vec3& local) const {
  if (t < 0 || t >= type6::kTetrahedraPerCube)
    throw InvalidInput("tetrahedron index " + std::to_string(t) + " is outside 0..23");
  double a[65];
  cube_coefficients(cube[0], cube[1], cube[2], a);
  return evaluate_cube_piece(a, t, local, spacing_);
}

bb::ValueGradient SuperSpline::evaluate(const Vec3& p) const {
  const Located l = locate(p);
  if (!l.inside) return {kNaN, {kNaN, kNaN, kNaN}};
  return evaluate_piece(l.cube, type6::locate_tetrahedron(l.local[0], l.local[1], l.local[2]), l.local);
}

std::array<double, 6> SuperSpline::hessian(const Vec3& p) const {
  const Located l = locate(p);
  if (!l.inside) return {kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
  const int t = type6::locate_tetrahedron(l.local[0], l.local[1], l.local[2]);
  double a[10];
  gather_tetrahedron(l.cube, t, a);
  // p = λ^T A λ with A_{μν} = a_{e_μ + e_ν}, so ∇²p = 2 G^T A G with G's rows ∇λ_μ.
  double A[4][4];
  for (int c = 0; c < 10; ++c) {
    A[kQuadraticPairs[c][0]][kQuadraticPairs[c][1]] = a[c];
    A[kQuadraticPairs[c][1]][kQuadraticPairs[c][0]] = a[c];
  }
  const auto& G = type6::detail::kBarycentricGradients[std::size_t(t)];
  auto entry = [&](int d, int e) {
    double sum = 0;
    for (int mu = 0; mu < 4; ++mu)
      for (int nu = 0; nu < 4; ++nu) sum += G[mu][d] * A[mu][nu] * G[nu][e];
    return 2 * sum / (spacing_[d] * spacing_[e]);
  };
  return {entry(0, 0), entry(1, 1), entry(2, 2), entry(0, 1), entry(0, 2), entry(1, 2)};
}

SplineSamples evaluate_super_spline(const SuperSpline& spline, std::span<const double> points, int threads,
                                    const ProgressCallback& progress) {
  if (points.size() % 3 != 0)
    throw InvalidInput("points must hold 3 coordinates per point, got " + std::to_string(points.size()) + " values");
  const std::size_t n = points.size() / 3;
  SplineSamples out;
  out.values.resize(n);
  out.gradients.resize(3 * n);
  detail::parallel_for(
      n, threads,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
          const bb::ValueGradient r = spline.evaluate({points[3 * i], points[3 * i + 1], points[3 * i + 2]});
          out.values[i] = r.value;
          for (int d = 0; d < 3; ++d) out.gradients[3 * i + std::size_t(d)] = r.gradient[std::size_t(d)];
        }
      },
      progress);
  return out;
}

}  // namespace surfvol
