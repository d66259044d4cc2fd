// The feature-line pipeline of thesis 3.4: threshold a per-vertex quantity
// into a wide region, clean it (closing, opening), thin it (skeletonize,
// preprune, prune^m) and extract the feature graph.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "common/vec3.h"
#include "features/internal.h"
#include "surfvol/errors.h"
#include "surfvol/features.h"

namespace surfvol {
namespace detail {

void report(const FeatureOptions& o, double fraction) {
  if (o.progress && !o.progress(fraction)) throw Cancelled();
}

FeatureSet threshold_region(std::span<const double> values, const FeatureOptions& o) {
  double threshold = o.threshold;
  switch (o.threshold_mode) {
    case ThresholdMode::Percentile: {
      if (!(o.threshold >= 0 && o.threshold <= 100))
        throw InvalidInput("a percentile threshold must be in [0, 100], got " + std::to_string(o.threshold));
      std::vector<double> finite;
      finite.reserve(values.size());
      for (double v : values)
        if (std::isfinite(v)) finite.push_back(v);
      if (finite.empty()) throw InvalidInput("values has no finite entry");
      const auto k = std::size_t(std::llround(o.threshold / 100.0 * double(finite.size() - 1)));
      std::nth_element(finite.begin(), finite.begin() + std::ptrdiff_t(k), finite.end());
      threshold = finite[k];
      break;
    }
    case ThresholdMode::Angle:
      if (!(o.threshold > 0 && o.threshold <= 180))
        throw InvalidInput("an angle threshold must be in (0, 180] degrees, got " + std::to_string(o.threshold));
      threshold = std::sin(o.threshold * std::numbers::pi / 360.0);  // sin of half the angle
      break;
    case ThresholdMode::Absolute:
      if (!std::isfinite(threshold)) throw InvalidInput("threshold must be finite");
      break;
  }
  FeatureSet region(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) region[i] = std::isfinite(values[i]) && values[i] >= threshold;
  return region;
}

FeatureSet clean_region(MeshView mesh, const VertexRings& rings, const FeatureSet& region, const FeatureOptions& o) {
  if (o.closing_iterations < 0 || o.opening_iterations < 0)
    throw InvalidInput("closing and opening iterations must be >= 0");
  if (o.neighbourhood == Neighbourhood::Ring)
    return opening(rings, closing(rings, region, o.closing_iterations), o.opening_iterations);
  if (!(o.neighbourhood_radius > 0) || !std::isfinite(o.neighbourhood_radius))
    throw InvalidInput("neighbourhood_radius must be finite and > 0, got " + std::to_string(o.neighbourhood_radius));
  // The radius is in mean edge lengths, so that one setting fits meshes of
  // any scale (and the refined mesh of feature_lines_from_curvature).
  double sum = 0;
  for (std::size_t v = 0; v < rings.num_vertices(); ++v)
    for (int32_t w : rings.ring(v)) sum += (vec3_at(mesh.positions, v) - vec3_at(mesh.positions, std::size_t(w))).norm();
  const double mean_edge = rings.neighbours.empty() ? 0.0 : sum / double(rings.neighbours.size());
  if (!(mean_edge > 0)) throw InvalidInput("the mesh has no edge of positive length for a geometric neighbourhood");
  const double r = o.neighbourhood_radius * mean_edge;
  const FeatureSet closed = closing(rings, mesh.positions, region, o.neighbourhood, r, o.closing_iterations);
  return opening(rings, mesh.positions, closed, o.neighbourhood, r, o.opening_iterations);
}

FeatureResult thin_and_extract(MeshView mesh, const VertexRings& rings, FeatureSet region, const FeatureOptions& o,
                               double progress_begin, double progress_end) {
  if (o.prune_length < 0) throw InvalidInput("prune_length must be >= 0");
  auto at = [&](double f) { return progress_begin + (progress_end - progress_begin) * f; };
  FeatureResult r;
  r.region = std::move(region);
  FeatureSet lines = skeletonize(rings, r.region, o.boundary_complex, &r.skeleton_steps);
  report(o, at(0.5));
  lines = preprune(rings, lines, o.boundary_complex);
  lines = prune(rings, lines, o.prune_length, o.boundary_complex);
  report(o, at(0.75));
  r.graph = feature_graph(mesh, rings, lines);
  r.lines = std::move(lines);
  report(o, at(1.0));
  return r;
}

}  // namespace detail

FeatureOptions crease_options() {
  FeatureOptions o;
  o.threshold_mode = ThresholdMode::Angle;
  o.threshold = 30.0;
  return o;
}

FeatureResult feature_lines(MeshView mesh, std::span<const double> values, const FeatureOptions& o) {
  validate_mesh(mesh);
  if (values.size() != mesh.num_vertices())
    throw InvalidInput("values must hold one value per vertex (" + std::to_string(mesh.num_vertices()) + "), got " +
                       std::to_string(values.size()));
  FeatureSet region = detail::threshold_region(values, o);
  const VertexRings rings = vertex_rings(mesh, o.curvature.threads);
  detail::report(o, 0.2);
  region = detail::clean_region(mesh, rings, region, o);
  detail::report(o, 0.3);
  return detail::thin_and_extract(mesh, rings, std::move(region), o, 0.3, 1.0);
}

FeatureResult feature_lines_from_region(MeshView mesh, const FeatureSet& region, const FeatureOptions& o) {
  validate_mesh(mesh);
  if (region.size() != mesh.num_vertices())
    throw InvalidInput("region must hold one entry per vertex (" + std::to_string(mesh.num_vertices()) + "), got " +
                       std::to_string(region.size()));
  const VertexRings rings = vertex_rings(mesh, o.curvature.threads);
  detail::report(o, 0.2);
  FeatureSet normalized(region.size());
  for (std::size_t i = 0; i < region.size(); ++i) normalized[i] = region[i] != 0;
  return detail::thin_and_extract(mesh, rings, std::move(normalized), o, 0.2, 1.0);
}

}  // namespace surfvol
