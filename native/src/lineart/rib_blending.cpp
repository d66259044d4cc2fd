// Key ribs and blended ribs of the fishbone (thesis 3.5.2): the [E0, {αi}]
// representation of a polygon of constant edge length and the blend of two
// key ribs. See fishbone_hatching.h.
#include <cmath>
#include <string>
#include <vector>

#include "surfvol/errors.h"
#include "surfvol/fishbone_hatching.h"

namespace surfvol {

namespace {

double wrapped(double a) {  // into (-pi, pi]
  while (a > M_PI) a -= 2 * M_PI;
  while (a <= -M_PI) a += 2 * M_PI;
  return a;
}

}  // namespace

RibShape rib_shape(const std::vector<std::array<double, 2>>& polygon) {
  RibShape s;
  if (polygon.size() < 2) return s;
  s.e0 = {polygon[1][0] - polygon[0][0], polygon[1][1] - polygon[0][1]};
  double previous = std::atan2(s.e0[1], s.e0[0]);
  for (std::size_t i = 2; i < polygon.size(); ++i) {
    const double heading = std::atan2(polygon[i][1] - polygon[i - 1][1], polygon[i][0] - polygon[i - 1][0]);
    s.alpha.push_back(wrapped(heading - previous));
    previous = heading;
  }
  return s;
}

std::vector<std::array<double, 2>> rib_polygon(const std::array<double, 2>& p0, const RibShape& shape) {
  std::vector<std::array<double, 2>> out{p0};
  const double h = std::hypot(shape.e0[0], shape.e0[1]);
  if (!(h > 0)) return out;
  // p_k = p0 + E0 + h sum_{i=1}^{k-1} (cos, sin)(theta0 + sum_{j<=i} gamma_j), theta0 the angle of E0.
  out.push_back({p0[0] + shape.e0[0], p0[1] + shape.e0[1]});
  double heading = std::atan2(shape.e0[1], shape.e0[0]);
  for (const double a : shape.alpha) {
    heading += a;
    const auto& q = out.back();
    out.push_back({q[0] + h * std::cos(heading), q[1] + h * std::sin(heading)});
  }
  return out;
}

RibShape blend_ribs(const RibShape& a, const RibShape& b, double t) {
  if (!(t >= 0 && t <= 1)) throw InvalidInput("blend_ribs: t must be in [0, 1], got " + std::to_string(t));
  const double la = std::hypot(a.e0[0], a.e0[1]), lb = std::hypot(b.e0[0], b.e0[1]);
  if (!(la > 0) && !(lb > 0)) return {};
  if (!(la > 0) || !(lb > 0)) {  // one key rib has no polygon: the other's shape on its side of t = 0.5
    const RibShape& only = la > 0 ? a : b;
    const double weight = la > 0 ? 1 - t : t;
    if (weight < 0.5) return {};
    return only;
  }
  RibShape g;
  // G0: the weighted average of the edge directions, length the weighted
  // edge length (both are h inside one fishbone).
  const double x = (1 - t) * a.e0[0] / la + t * b.e0[0] / lb, y = (1 - t) * a.e0[1] / la + t * b.e0[1] / lb;
  const double len = std::hypot(x, y), h = (1 - t) * la + t * lb;
  if (!(len > 1e-12)) return {};  // opposite orientations do not blend
  g.e0 = {h * x / len, h * y / len};
  // gamma_i = (1 - t) alpha_i + t beta_i over the blended number of edges;
  // past the end of the shorter key rib the longer one's angles continue.
  const std::size_t n = std::size_t(std::lround((1 - t) * double(a.alpha.size()) + t * double(b.alpha.size())));
  for (std::size_t i = 0; i < n; ++i) {
    const bool in_a = i < a.alpha.size(), in_b = i < b.alpha.size();
    g.alpha.push_back(in_a && in_b ? (1 - t) * a.alpha[i] + t * b.alpha[i] : in_a ? a.alpha[i] : b.alpha[i]);
  }
  return g;
}

}  // namespace surfvol
