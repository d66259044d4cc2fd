// surfvol curvature IN [-o OUT.ply] [--json] [--normals area|angle] [--weights uniform|area] [--threads N]
#include <iostream>

#include "cli_common.h"
#include "surfvol/curvature.h"
#include "surfvol/mesh.h"

namespace surfvol::cli {

int run_curvature(Args args) {
  const bool as_json = args.flag("--json");
  const auto output = args.value("-o");
  CurvatureOptions options;
  if (const auto n = normals_option(args)) options.normal_weighting = *n;
  if (const auto w = args.choice("--weights", {"uniform", "area"}))
    options.vertex_weighting = *w == "uniform" ? VertexWeighting::Uniform : VertexWeighting::Area;
  if (const auto t = args.integer("--threads", 0)) options.threads = *t;
  const std::string input = args.positional("input mesh");
  args.finish();
  options.progress = progress_bar();

  double t_read = 0;
  const Mesh mesh = read_input_mesh(input, t_read);
  auto t0 = Clock::now();
  const CurvatureResult r = vertex_curvature(mesh.view(), {}, options);
  const double t_curvature = seconds_since(t0);
  double t_write = 0;
  if (output) {
    t0 = Clock::now();
    write_ply(*output, mesh.view(),
              {{"curv_k1", r.k1, 1},
               {"curv_k2", r.k2, 1},
               {"curv_mean", r.mean, 1},
               {"curv_gauss", r.gauss, 1},
               {"curv_dir1", r.dir1, 3},
               {"curv_dir2", r.dir2, 3}});
    t_write = seconds_since(t0);
  }
  json out = {{"command", "curvature"},
              {"input", input},
              {"output", output ? json(*output) : json(nullptr)},
              {"vertices", mesh.view().num_vertices()},
              {"triangles", mesh.view().num_triangles()},
              {"polygons_triangulated", mesh.polygons_triangulated},
              {"invalid_vertices", r.invalid_vertices},
              {"degenerate_corners", r.degenerate_corners},
              {"k1", summary(r.k1)},
              {"k2", summary(r.k2)},
              {"mean", summary(r.mean)},
              {"gauss", summary(r.gauss)},
              {"seconds", {{"read", t_read}, {"curvature", t_curvature}, {"write", t_write}}}};
  if (as_json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::cout << input << ": " << out["vertices"] << " vertices, " << out["triangles"] << " triangles, curvature in "
            << t_curvature << " s\n";
  for (const char* q : {"k1", "k2", "mean", "gauss"})
    std::cout << "  " << q << ": min " << out[q]["min"] << ", max " << out[q]["max"] << ", mean " << out[q]["mean"]
              << "\n";
  if (r.invalid_vertices) std::cout << "  " << r.invalid_vertices << " vertices without a usable triangle (NaN)\n";
  if (output) std::cout << "  written to " << *output << "\n";
  return 0;
}

}  // namespace surfvol::cli
