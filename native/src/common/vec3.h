// Internal: the small fixed-size vector type used in inner loops, and reading
// a vertex out of a flat array.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>

namespace surfvol::detail {

using V3 = Eigen::Vector3d;

inline V3 vec3_at(std::span<const double> flat, std::size_t i) {
  return V3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
}

inline void store_vec3(std::vector<double>& flat, std::size_t i, const V3& v) {
  flat[3 * i] = v.x();
  flat[3 * i + 1] = v.y();
  flat[3 * i + 2] = v.z();
}

}  // namespace surfvol::detail
