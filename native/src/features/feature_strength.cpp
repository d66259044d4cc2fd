// Detection strength from the normal-based curvature (thesis 3.4.2: feature
// regions "from discrete curvature analysis, e.g. thresholding ... the
// maximum curvature").
//
// max |κ| has units 1/length and grows under refinement at a crease (the
// normal turns by the same angle over a shorter distance), so one absolute
// threshold cannot serve meshes of different scale or sampling. Multiplying
// by a local length makes it dimensionless. The length that matters is the
// one across the crease: at a vertex on a crease of dihedral angle θ between
// flat faces the vertex normal bisects the crease, the normals one ring away
// are the face normals, and the normal-based estimate (the derivative of the
// normalised interpolated normal) is tan(θ/2) / h for neighbours at distance
// h across the crease. Along the principal direction (in the tangent plane
// of the bisecting normal) they lie at w = h cos(θ/2), on both sides. So
// max |κ| · w = sin(θ/2) independently of scale and sampling (the test
// PrincipalWidthIsSinOfHalfTheCreaseAngle).
//
// w is taken as the harmonic mean of how far the ring reaches on the two
// sides along the principal direction. Where one side is much narrower (a
// thin strip of triangles along the crease), the area-weighted vertex normal
// leans to the wide side, the normal turns within the narrow side, and the
// estimated curvature is about (turn) / (narrow width): the harmonic mean is
// dominated by the narrow width, as it must be. (Half the full extent
// turned a 7° edge next to a thin strip on rotor into a 52° "crease".)
// docs/features.md compares the scales on the CAD meshes.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/parallel.h"
#include "common/vec3.h"
#include "surfvol/errors.h"
#include "surfvol/features.h"

namespace surfvol {
namespace {

using detail::V3;
using detail::vec3_at;

void check(MeshView mesh, const VertexRings& rings, const CurvatureResult& c) {
  const std::size_t n = mesh.num_vertices();
  if (rings.num_vertices() != n || c.k1.size() != n || c.k2.size() != n || c.dir1.size() != 3 * n ||
      c.dir2.size() != 3 * n || c.valid.size() != n)
    throw InvalidInput("mesh (" + std::to_string(n) + " vertices), rings (" + std::to_string(rings.num_vertices()) +
                       ") and curvature (" + std::to_string(c.k1.size()) + ") do not belong together");
}

// The principal direction of the curvature with the larger magnitude.
V3 dominant_direction(const CurvatureResult& c, std::size_t i) {
  return std::abs(c.k1[i]) >= std::abs(c.k2[i]) ? vec3_at(c.dir1, i) : vec3_at(c.dir2, i);
}

double max_abs_curvature(const CurvatureResult& c, std::size_t i) { return std::max(std::abs(c.k1[i]), std::abs(c.k2[i])); }

}  // namespace

std::vector<double> feature_strength(MeshView mesh, const VertexRings& rings, const CurvatureResult& c,
                                     StrengthScale scale, int threads) {
  check(mesh, rings, c);
  if (int(scale) < int(StrengthScale::None) || int(scale) > int(StrengthScale::PrincipalWidth))
    throw InvalidInput("unknown strength scale " + std::to_string(int(scale)));
  const std::size_t n = mesh.num_vertices();
  std::vector<double> s(n, std::numeric_limits<double>::quiet_NaN());
  std::vector<double> area;
  if (scale == StrengthScale::SqrtArea) {
    area.assign(n, 0.0);
    const auto& T = mesh.triangles;
    for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
      const V3 a = vec3_at(mesh.positions, std::size_t(T[3 * t])), b = vec3_at(mesh.positions, std::size_t(T[3 * t + 1])),
               d = vec3_at(mesh.positions, std::size_t(T[3 * t + 2]));
      const double third = (b - a).cross(d - a).norm() / 6.0;
      for (int k = 0; k < 3; ++k) area[std::size_t(T[3 * t + std::size_t(k)])] += third;
    }
  }
  auto length = [&](std::size_t i) {
    const auto ring = rings.ring(i);
    const V3 xi = vec3_at(mesh.positions, i);
    switch (scale) {
      case StrengthScale::None:
        return 1.0;
      case StrengthScale::MeanEdgeLength: {
        double sum = 0;
        for (int32_t j : ring) sum += (vec3_at(mesh.positions, std::size_t(j)) - xi).norm();
        return ring.empty() ? 0.0 : sum / double(ring.size());
      }
      case StrengthScale::SqrtArea:
        return std::sqrt(area[i]);
      case StrengthScale::PrincipalWidth: {
        const V3 d = dominant_direction(c, i);
        double ahead = 0, behind = 0;  // how far the ring reaches on either side along d
        for (int32_t j : ring) {
          const double p = (vec3_at(mesh.positions, std::size_t(j)) - xi).dot(d);
          ahead = std::max(ahead, p);
          behind = std::max(behind, -p);
        }
        return ahead + behind > 0 ? 2 * ahead * behind / (ahead + behind) : 0.0;
      }
    }
    return 0.0;  // not reached: the scale was checked above
  };
  detail::parallel_for(n, threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i)
      if (c.valid[i]) s[i] = max_abs_curvature(c, i) * length(i);
  });
  return s;
}

FeatureSet ridge_valley_vertices(MeshView mesh, const VertexRings& rings, const CurvatureResult& c,
                                 std::span<const double> strength) {
  check(mesh, rings, c);
  const std::size_t n = mesh.num_vertices();
  if (strength.size() != n)
    throw InvalidInput("strength must hold one value per vertex (" + std::to_string(n) + "), got " +
                       std::to_string(strength.size()));
  const double cos45 = std::sqrt(0.5);
  FeatureSet crest(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(strength[i]) || !c.valid[i]) continue;
    const V3 d = dominant_direction(c, i);
    const V3 xi = vec3_at(mesh.positions, i);
    bool is_max = true;
    for (int32_t j : rings.ring(i)) {
      const V3 e = vec3_at(mesh.positions, std::size_t(j)) - xi;
      if (std::abs(e.dot(d)) < cos45 * e.norm()) continue;  // along the line, not across it
      if (strength[std::size_t(j)] > strength[i]) {
        is_max = false;
        break;
      }
    }
    crest[i] = is_max;
  }
  return crest;
}

}  // namespace surfvol
