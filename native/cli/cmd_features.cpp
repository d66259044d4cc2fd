// surfvol features IN [--json] [--pipeline crease|percentile] [--threshold T] [--absolute] [--refine N]
//                     [--closing N] [--opening N] [--prune M] [--boundary-complex] [-o OUT.ply]
// Feature lines (thesis 3.4). The default pipeline is the core's
// feature_lines_from_curvature with crease_options() (refinement, strength
// max |κ|·width, creases sharper than T = 30 degrees), the one measured on
// the CAD meshes; `--pipeline percentile` thresholds max |κ| of the
// unrefined mesh at its T-th percentile (default 85), as the thesis does on
// dense meshes.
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
  const bool crease = args.choice("--pipeline", {"crease", "percentile"}).value_or("crease") == "crease";
  FeatureOptions options = crease ? crease_options() : FeatureOptions{};
  if (args.flag("--absolute")) options.threshold_mode = ThresholdMode::Absolute;
  if (const auto t = args.number("--threshold")) options.threshold = *t;
  if (const auto r = args.integer("--refine", 0)) {
    if (!crease) throw UsageError("--refine needs --pipeline crease");
    options.refine_levels = *r;
  }
  if (const auto c = args.integer("--closing", 0)) options.closing_iterations = *c;
  if (const auto o = args.integer("--opening", 0)) options.opening_iterations = *o;
  if (const auto m = args.integer("--prune", 0)) options.prune_length = *m;
  options.boundary_complex = args.flag("--boundary-complex");
  const std::string input = args.positional("input mesh");
  args.finish();
  options.progress = progress_bar();

  double t_read = 0;
  const Mesh mesh = read_input_mesh(input, t_read);
  auto t0 = Clock::now();
  FeatureResult r;
  std::vector<double> strength;  // per vertex: what was thresholded
  json seconds = {{"read", t_read}};
  if (crease) {
    r = feature_lines_from_curvature(mesh.view(), options);
    strength = r.strength;
    seconds["features"] = seconds_since(t0);
  } else {
    const CurvatureResult c = vertex_curvature(mesh.view(), {});
    strength.resize(c.k1.size());
    for (std::size_t i = 0; i < strength.size(); ++i) strength[i] = std::max(std::abs(c.k1[i]), std::abs(c.k2[i]));
    seconds["curvature"] = seconds_since(t0);
    t0 = Clock::now();
    r = feature_lines(mesh.view(), strength, options);
    seconds["features"] = seconds_since(t0);
  }
  if (output) {
    std::vector<double> cls(r.graph.vertex_class.begin(), r.graph.vertex_class.end());
    write_ply(*output, mesh.view(), {{"feature_class", cls, 1}, {crease ? "feature_strength" : "curv_max_abs", strength, 1}});
  }
  const auto count = [](const FeatureSet& f) { return std::size_t(std::count(f.begin(), f.end(), 1)); };
  json out = {{"command", "features"},
              {"input", input},
              {"pipeline", crease ? "crease" : "percentile"},
              {"vertices", mesh.view().num_vertices()},
              {"triangles", mesh.view().num_triangles()},
              {"refinement_levels", r.refinement_levels},
              {"refined_vertices", crease && r.refinement_levels > 0 ? r.refined.mesh.mesh.view().num_vertices()
                                                                     : mesh.view().num_vertices()},
              {"region_vertices", count(r.region)},
              {"line_vertices", count(r.lines)},
              {"feature_edges", r.graph.edges.size() / 2},
              {"skeleton_steps", r.skeleton_steps},
              {"nodes", r.graph.nodes.size()},
              {"arcs", r.graph.arcs.size()},
              {"branches", r.graph.branches.size()},
              {"loops", r.graph.loops.size()},
              {"isolated_lines", r.graph.isolated_lines.size()},
              {"patches", r.graph.num_patches},
              {"seconds", seconds}};
  if (as_json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  double total = 0;
  for (const auto& [phase, s] : seconds.items())
    if (phase != "read") total += s.get<double>();
  std::cout << input << ": " << out["line_vertices"] << " feature-line vertices, " << out["feature_edges"]
            << " feature edges; " << out["nodes"] << " nodes, " << out["arcs"] << " arcs, " << out["branches"]
            << " branches, " << out["loops"] << " loops, " << out["isolated_lines"] << " isolated lines, "
            << out["patches"] << " patches in " << total << " s (" << out["pipeline"].get<std::string>()
            << " pipeline)\n";
  return 0;
}

}  // namespace surfvol::cli
