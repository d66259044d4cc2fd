// The super spline kept as its a_v and a_e only (see super_spline_nodal.h).
#include "surfvol/super_spline_nodal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/parallel.h"
#include "surfvol/errors.h"
#include "volume/super_spline_kernel.h"

namespace surfvol {

namespace q2 = type6::q2;

std::size_t NodalSuperSpline::vertex_index(int i, int j, int k) const {
  return std::size_t(i) + std::size_t(cubes_[0] + 1) * (std::size_t(j) + std::size_t(cubes_[1] + 1) * std::size_t(k));
}

std::size_t NodalSuperSpline::edge_index(int axis, int i, int j, int k) const {
  const std::size_t nx = std::size_t(cubes_[0] + (axis == 0 ? 0 : 1)), ny = std::size_t(cubes_[1] + (axis == 1 ? 0 : 1));
  return std::size_t(i) + nx * (std::size_t(j) + ny * std::size_t(k));
}

NodalSuperSpline::NodalSuperSpline(const SuperSpline& spline, int threads)
    : cubes_(spline.num_cubes()),
      spacing_(spline.spacing()),
      domain_min_(spline.domain_min()),
      first_centre_(spline.cube_centre(0, 0, 0)) {
  const std::size_t cx = std::size_t(cubes_[0]), cy = std::size_t(cubes_[1]), cz = std::size_t(cubes_[2]);
  vertices_.resize((cx + 1) * (cy + 1) * (cz + 1));
  edges_[0].resize(cx * (cy + 1) * (cz + 1));
  edges_[1].resize((cx + 1) * cy * (cz + 1));
  edges_[2].resize((cx + 1) * (cy + 1) * cz);
  // Each cube stores the vertices and edges at its lower corner, and those at
  // its upper faces where it is the last cube: every entry has one writer.
  detail::parallel_for(std::size_t(cubes_[1]) * cz, threads, [&](std::size_t begin, std::size_t end) {
    double a[65];
    for (std::size_t row = begin; row < end; ++row) {
      const int j = int(row % cy), k = int(row / cy);
      for (int i = 0; i < cubes_[0]; ++i) {
        spline.cube_coefficients(i, j, k, a);
        const int cube[3] = {i, j, k};
        auto owns = [&](int axis, int bit) { return bit == 0 || cube[axis] == cubes_[axis] - 1; };
        for (int c = 0; c < 8; ++c) {
          const int bx = c & 1, by = (c >> 1) & 1, bz = c >> 2;
          if (owns(0, bx) && owns(1, by) && owns(2, bz)) vertices_[vertex_index(i + bx, j + by, k + bz)] = a[q2::vertex(c)];
        }
        for (int axis = 0; axis < 3; ++axis) {
          const int o1 = axis == 0 ? 1 : 0, o2 = axis == 2 ? 1 : 2;
          for (int b1 = 0; b1 < 2; ++b1)
            for (int b2 = 0; b2 < 2; ++b2) {
              if (!owns(o1, b1) || !owns(o2, b2)) continue;
              int at[3] = {i, j, k};
              at[o1] += b1;
              at[o2] += b2;
              edges_[std::size_t(axis)][edge_index(axis, at[0], at[1], at[2])] = a[q2::edge(axis, b1, b2)];
            }
        }
      }
    }
  });
}

Vec3 NodalSuperSpline::domain_max() const {
  Vec3 p;
  for (int a = 0; a < 3; ++a) p[a] = first_centre_[a] + (cubes_[a] - 0.5) * spacing_[a];
  return p;
}

void NodalSuperSpline::cube_coefficients(int i, int j, int k, std::span<double, 65> out) const {
  if (i < 0 || j < 0 || k < 0 || i >= cubes_[0] || j >= cubes_[1] || k >= cubes_[2])
    throw InvalidInput("cube (" + std::to_string(i) + ", " + std::to_string(j) + ", " + std::to_string(k) +
                       ") is outside the " + std::to_string(cubes_[0]) + " x " + std::to_string(cubes_[1]) + " x " +
                       std::to_string(cubes_[2]) + " cubes");
  detail::NodalCoefficients<double> n;
  for (int c = 0; c < 8; ++c) n.vertex[c] = vertices_[vertex_index(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2))];
  for (int axis = 0; axis < 3; ++axis) {
    const int o1 = axis == 0 ? 1 : 0, o2 = axis == 2 ? 1 : 2;
    for (int b1 = 0; b1 < 2; ++b1)
      for (int b2 = 0; b2 < 2; ++b2) {
        int at[3] = {i, j, k};
        at[o1] += b1;
        at[o2] += b2;
        n.edge[axis][b1][b2] = edges_[std::size_t(axis)][edge_index(axis, at[0], at[1], at[2])];
      }
  }
  detail::cube_coefficients_from_nodal<double>(n, [&](int c, double v) { out[std::size_t(c)] = v; });
}

bb::ValueGradient NodalSuperSpline::evaluate(const Vec3& p) const {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  std::array<int, 3> cube{};
  Vec3 local{};
  for (int a = 0; a < 3; ++a) {
    // Cube-local coordinates exactly as SuperSpline::locate computes them.
    const double t = (p[a] - first_centre_[a]) / spacing_[a];
    if (!(t >= -0.5 && t <= cubes_[a] - 0.5)) return {nan, {nan, nan, nan}};
    cube[a] = std::min(int(std::floor(t + 0.5)), cubes_[a] - 1);  // the upper face belongs to the last cube
    local[a] = t - cube[a];
  }
  double a[65];
  cube_coefficients(cube[0], cube[1], cube[2], a);
  return evaluate_cube_piece(a, type6::locate_tetrahedron(local[0], local[1], local[2]), local, spacing_);
}

}  // namespace surfvol
