// Error measures of thesis Section 3.3 ("Error Measures"): distK and distH,
// the mean squared differences of Gaussian and mean curvature over the
// vertices, and distP, the mean angle deviation of the principal directions,
//   distP(i) = 1/2 min{ acos|t1·t1'| + acos|t2·t2'|, acos|t1·t2'| + acos|t2·t1'| },
// which does not depend on the signs of the directions nor on which of the
// two is called t1.
#include <algorithm>
#include <cmath>
#include <string>

#include "common/vec3.h"
#include "surfvol/curvature_evaluation.h"
#include "surfvol/errors.h"

namespace surfvol {
using detail::V3;

namespace {

// arccos |a·b| / (|a| |b|), through atan2: exact for parallel vectors, where
// arccos of a rounded cosine near 1 would give ~1e-8 instead of 0.
double line_angle(const V3& a, const V3& b) { return std::atan2(a.cross(b).norm(), std::abs(a.dot(b))); }

double direction_distance(const V3& a1, const V3& a2, const V3& b1, const V3& b2) {
  return 0.5 * std::min(line_angle(a1, b1) + line_angle(a2, b2), line_angle(a1, b2) + line_angle(a2, b1));
}

V3 v3(const Vec3& a) { return {a[0], a[1], a[2]}; }

}  // namespace

double principal_direction_distance(const Vec3& t1, const Vec3& t2, const Vec3& s1, const Vec3& s2) {
  return direction_distance(v3(t1), v3(t2), v3(s1), v3(s2));
}

CurvatureErrors curvature_distance(const CurvatureResult& a, const CurvatureResult& b, std::span<const uint8_t> mask) {
  const std::size_t n = a.gauss.size();
  if (b.gauss.size() != n)
    throw InvalidInput("curvature estimates to compare have " + std::to_string(n) + " and " +
                       std::to_string(b.gauss.size()) + " vertices");
  if (!mask.empty() && mask.size() != n)
    throw InvalidInput("mask has " + std::to_string(mask.size()) + " entries for " + std::to_string(n) + " vertices");
  for (const CurvatureResult* r : {&a, &b})
    if (r->mean.size() != n || r->dir1.size() != 3 * n || r->dir2.size() != 3 * n || r->valid.size() != n)
      throw InvalidInput("curvature estimate with inconsistent array sizes");
  CurvatureErrors e;
  double sum_K = 0, sum_H = 0, sum_P = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!mask.empty() && !mask[i]) continue;
    const V3 a1 = detail::vec3_at(a.dir1, i), a2 = detail::vec3_at(a.dir2, i);
    const V3 b1 = detail::vec3_at(b.dir1, i), b2 = detail::vec3_at(b.dir2, i);
    const double dK = a.gauss[i] - b.gauss[i], dH = a.mean[i] - b.mean[i];
    if (!a.valid[i] || !b.valid[i] || !std::isfinite(dK) || !std::isfinite(dH) || !a1.allFinite() ||
        !a2.allFinite() || !b1.allFinite() || !b2.allFinite()) {
      ++e.invalid;
      continue;
    }
    sum_K += dK * dK;
    sum_H += dH * dH;
    sum_P += direction_distance(a1, a2, b1, b2);
    ++e.vertices;
  }
  if (e.vertices) {
    e.dist_K = sum_K / double(e.vertices);
    e.dist_H = sum_H / double(e.vertices);
    e.dist_P = sum_P / double(e.vertices);
  }
  return e;
}

CurvatureErrors curvature_errors(const CurvatureResult& estimate, const TestMesh& reference) {
  return curvature_distance(estimate, reference.exact, reference.evaluated);
}

}  // namespace surfvol
