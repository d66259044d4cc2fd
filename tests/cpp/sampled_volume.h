// Test helper: a volume sampled from a function of world coordinates.
#pragma once
#include <array>
#include <functional>

#include "surfvol/volume.h"

namespace surfvol::test {

using Fn = std::function<double(double, double, double)>;

// Samples f at origin + (i, j, k) * spacing. Dyadic spacings and origins keep
// the samples of low-degree polynomials exact in float.
inline Volume sample(std::array<std::size_t, 3> dims, Vec3 spacing, Vec3 origin, const Fn& f) {
  Volume v;
  v.dims = dims;
  v.spacing = spacing;
  v.origin = origin;
  v.values.resize(v.num_samples());
  for (std::size_t k = 0; k < dims[2]; ++k)
    for (std::size_t j = 0; j < dims[1]; ++j)
      for (std::size_t i = 0; i < dims[0]; ++i) {
        const Vec3 p = v.position(double(i), double(j), double(k));
        v.values[v.index(i, j, k)] = float(f(p[0], p[1], p[2]));
      }
  return v;
}

}  // namespace surfvol::test
