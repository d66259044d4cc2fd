// surfvol features IN [--json] [--threshold P] [--absolute] [--closing N] [--opening N] [--prune M]
//                     [--boundary-complex] [-o OUT.ply]
// Curvature (normal-based, area-weighted normals), then the feature lines of
// max |κ| (thesis 3.4).
#include <algorithm>
#include <cmath>
#include <iostream>

#include "cli_common.h"
#include "surfvol/curvature.h"
#include "surfvol/features.h"
#include "surfvol/mesh.h"

namespace surfvol::cli {

int run_features(Args args) {
  const bool as_json = args.flag("--json");
  const auto output = args.value("-o");
  FeatureOptions options;
  if (args.flag("--absolute")) options.threshold_mode = ThresholdMode::Absolute;
  if (const auto t = args.number("--threshold")) options.threshold = *t;
  if (const auto c = args.integer("--closing", 0)) options.closing_iterations = *c;
  if (const auto o = args.integer("--opening", 0)) options.opening_iterations = *o;
  if (const auto m = args.integer("--prune", 0)) options.prune_length = *m;
  options.boundary_complex = args.flag("--boundary-complex");
  const std::string input = args.positional("input mesh");
  args.finish();
  options.progress = progress_bar();

  auto t0 = Clock::now();
  const Mesh mesh = read_mesh(input);
  const double t_read = seconds_since(t0);
  t0 = Clock::now();
  const CurvatureResult c = vertex_curvature(mesh.view(), {});
  std::vector<double> strength(c.k1.size());
  for (std::size_t i = 0; i < strength.size(); ++i) strength[i] = std::max(std::abs(c.k1[i]), std::abs(c.k2[i]));
  const double t_curvature = seconds_since(t0);
  t0 = Clock::now();
  const FeatureResult r = feature_lines(mesh.view(), strength, options);
  const double t_features = seconds_since(t0);
  if (output) {
    std::vector<double> cls(r.graph.vertex_class.begin(), r.graph.vertex_class.end());
    write_ply(*output, mesh.view(), {{"feature_class", cls, 1}, {"curv_max_abs", strength, 1}});
  }
  const auto count = [](const FeatureSet& f) { return std::size_t(std::count(f.begin(), f.end(), 1)); };
  json out = {{"command", "features"},
              {"input", input},
              {"vertices", mesh.view().num_vertices()},
              {"triangles", mesh.view().num_triangles()},
              {"region_vertices", count(r.region)},
              {"line_vertices", count(r.lines)},
              {"skeleton_steps", r.skeleton_steps},
              {"nodes", r.graph.nodes.size()},
              {"arcs", r.graph.arcs.size()},
              {"branches", r.graph.branches.size()},
              {"loops", r.graph.loops.size()},
              {"isolated_lines", r.graph.isolated_lines.size()},
              {"patches", r.graph.num_patches},
              {"seconds", {{"read", t_read}, {"curvature", t_curvature}, {"features", t_features}}}};
  if (as_json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::cout << input << ": " << out["line_vertices"] << " feature-line vertices; " << out["nodes"] << " nodes, "
            << out["arcs"] << " arcs, " << out["branches"] << " branches, " << out["loops"] << " loops, "
            << out["isolated_lines"] << " isolated lines, " << out["patches"] << " patches in "
            << t_curvature + t_features << " s\n";
  return 0;
}

}  // namespace surfvol::cli
