// The thesis' feature detection done end to end in the core (3.4.2 setup,
// 3.4.3 operators, 3.4.4 graph): resample, estimate curvature, threshold a
// scale-invariant max |κ|, thin, and map the lines back to the input mesh.
//
// Why refine: the operators are topological and "a geometric interpretation
// is only valid if ... edge lengths are approximately constant" (3.4.2).
// CAD tessellations are the opposite: vertices only on the feature curves,
// long thin triangles between them, so that every vertex of a coarse part
// can be a crease vertex and two creases are one edge apart. Midpoint
// subdivision keeps the geometry and puts vertices inside the faces: their
// curvature is zero, creases become chains of 2^levels edges, and the
// 1-ring operators act on a fraction of an input edge.
#include <algorithm>
#include <string>

#include "features/internal.h"
#include "surfvol/errors.h"
#include "surfvol/features.h"

namespace surfvol {
namespace {

// The most levels (<= requested) that keep the refined mesh within budget.
// Every edge of a manifold mesh is in the rings of both its ends.
int affordable_levels(MeshView mesh, const VertexRings& rings, const FeatureOptions& o) {
  if (o.refine_levels < 0) throw InvalidInput("refine_levels must be >= 0, got " + std::to_string(o.refine_levels));
  const std::size_t edges = rings.neighbours.size() / 2;
  int levels = 0;
  while (levels < o.refine_levels &&
         midpoint_refinement_vertices(mesh.num_vertices(), edges, mesh.num_triangles(), levels + 1) <=
             o.refine_max_vertices)
    ++levels;
  return levels;
}

}  // namespace

FeatureResult feature_lines_from_curvature(MeshView mesh, const FeatureOptions& o) {
  validate_mesh(mesh);
  // The input's rings first: a non-manifold vertex is reported by its input index.
  const VertexRings input_rings = vertex_rings(mesh, o.curvature.threads);
  const int levels = affordable_levels(mesh, input_rings, o);
  RefinedMesh refined = midpoint_refinement(mesh, levels);
  const MeshView work = refined.mesh.view();
  VertexRings refined_rings;
  if (levels > 0) refined_rings = vertex_rings(work, o.curvature.threads);
  const VertexRings& rings = levels > 0 ? refined_rings : input_rings;
  detail::report(o, 0.05);

  CurvatureOptions co = o.curvature;
  co.progress = {};
  const CurvatureResult curvature = vertex_curvature(work, {}, co);
  detail::report(o, 0.3);

  std::vector<double> strength = feature_strength(work, rings, curvature, o.strength_scale, o.curvature.threads);
  FeatureSet region = detail::threshold_region(strength, o);
  if (o.ridge_valley) {
    const FeatureSet crest = ridge_valley_vertices(work, rings, curvature, strength);
    for (std::size_t i = 0; i < region.size(); ++i) region[i] &= crest[i];
  }
  region = detail::clean_region(work, rings, region, o);
  detail::report(o, 0.4);

  FeatureResult r = detail::thin_and_extract(work, rings, std::move(region), o, 0.4, levels > 0 ? 0.9 : 1.0);
  r.refinement_levels = levels;
  strength.resize(mesh.num_vertices());  // the input vertices come first
  r.strength = std::move(strength);
  if (levels == 0) return r;

  r.refined.mesh = std::move(refined);
  r.refined.region = std::move(r.region);
  r.refined.lines = std::move(r.lines);
  r.refined.graph = std::move(r.graph);
  detail::map_to_input(mesh, input_rings, r);
  detail::report(o, 1.0);
  return r;
}

}  // namespace surfvol
