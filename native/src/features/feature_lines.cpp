// The feature-line pipeline of thesis 3.4: threshold a per-vertex quantity
// into a wide region, clean it (closing, opening), thin it (skeletonize,
// preprune, prune^m) and extract the feature graph.
#include <algorithm>
#include <cmath>
#include <string>

#include "surfvol/errors.h"
#include "surfvol/features.h"

namespace surfvol {
namespace {

void report(const FeatureOptions& o, double fraction) {
  if (o.progress && !o.progress(fraction)) throw Cancelled();
}

FeatureResult thin_and_extract(MeshView mesh, const VertexRings& rings, FeatureSet region, const FeatureOptions& o) {
  if (o.prune_length < 0) throw InvalidInput("prune_length must be >= 0");
  FeatureResult r;
  r.region = std::move(region);
  FeatureSet lines = skeletonize(rings, r.region, o.boundary_complex, &r.skeleton_steps);
  report(o, 0.6);
  lines = preprune(rings, lines, o.boundary_complex);
  lines = prune(rings, lines, o.prune_length, o.boundary_complex);
  report(o, 0.8);
  r.graph = feature_graph(mesh, rings, lines);
  r.lines = std::move(lines);
  report(o, 1.0);
  return r;
}

}  // namespace

FeatureResult feature_lines(MeshView mesh, std::span<const double> values, const FeatureOptions& o) {
  validate_mesh(mesh);
  if (values.size() != mesh.num_vertices())
    throw InvalidInput("values must hold one value per vertex (" + std::to_string(mesh.num_vertices()) + "), got " +
                       std::to_string(values.size()));
  if (o.closing_iterations < 0 || o.opening_iterations < 0)
    throw InvalidInput("closing and opening iterations must be >= 0");
  double threshold = o.threshold;
  if (o.threshold_mode == ThresholdMode::Percentile) {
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
  } else if (!std::isfinite(threshold)) {
    throw InvalidInput("threshold must be finite");
  }
  const VertexRings rings = vertex_rings(mesh);
  report(o, 0.2);
  FeatureSet region(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) region[i] = std::isfinite(values[i]) && values[i] >= threshold;
  region = opening(rings, closing(rings, region, o.closing_iterations), o.opening_iterations);
  report(o, 0.3);
  return thin_and_extract(mesh, rings, std::move(region), o);
}

FeatureResult feature_lines_from_region(MeshView mesh, const FeatureSet& region, const FeatureOptions& o) {
  validate_mesh(mesh);
  if (region.size() != mesh.num_vertices())
    throw InvalidInput("region must hold one entry per vertex (" + std::to_string(mesh.num_vertices()) + "), got " +
                       std::to_string(region.size()));
  const VertexRings rings = vertex_rings(mesh);
  report(o, 0.2);
  FeatureSet normalized(region.size());
  for (std::size_t i = 0; i < region.size(); ++i) normalized[i] = region[i] != 0;
  return thin_and_extract(mesh, rings, std::move(normalized), o);
}

}  // namespace surfvol
