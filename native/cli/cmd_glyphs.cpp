// surfvol glyphs IN [-o OUT.obj] [--json] [--setting triangles|vertices] [--subdivisions N]
//                [--direction-subdivisions N] [--scale-gauss S] [--scale-mean S] [--scale-directions S]
//                [--no-gauss] [--no-mean] [--no-directions] [--normals area|angle] [--threads N]
// The curvature glyphs of thesis 3.2.3 (what the Blender operator
// surfvol.curvature_glyphs draws) as OBJ line elements, one object per kind.
#include <iostream>

#include "cli_common.h"
#include "surfvol/curvature.h"
#include "surfvol/curvature_glyphs.h"
#include "surfvol/mesh.h"

namespace surfvol::cli {

int run_glyphs(Args args) {
  const bool as_json = args.flag("--json");
  const auto output = args.value("-o");
  const bool per_vertex = args.choice("--setting", {"triangles", "vertices"}).value_or("triangles") == "vertices";
  GlyphOptions options;
  if (const auto n = args.integer("--subdivisions", 1)) options.subdivisions = *n;
  if (const auto n = args.integer("--direction-subdivisions", 1)) options.direction_subdivisions = *n;
  if (const auto s = args.number("--scale-gauss")) options.scale_gauss = *s;
  if (const auto s = args.number("--scale-mean")) options.scale_mean = *s;
  if (const auto s = args.number("--scale-directions")) options.scale_directions = *s;
  options.gauss = !args.flag("--no-gauss");
  options.mean = !args.flag("--no-mean");
  options.directions = !args.flag("--no-directions");
  if (const auto n = normals_option(args)) options.normal_weighting = *n;
  if (const auto t = args.integer("--threads", 0)) options.threads = *t;
  const std::string input = args.positional("input mesh");
  args.finish();
  options.progress = progress_bar();

  double t_read = 0;
  const Mesh mesh = read_input_mesh(input, t_read);
  auto t0 = Clock::now();
  CurvatureGlyphs glyphs;
  if (per_vertex) {
    CurvatureOptions curvature_options;
    curvature_options.normal_weighting = options.normal_weighting;
    curvature_options.threads = options.threads;
    glyphs = vertex_curvature_glyphs(mesh.view(), vertex_curvature(mesh.view(), {}, curvature_options), options);
  } else {
    glyphs = triangle_curvature_glyphs(mesh.view(), {}, options);
  }
  const double t_glyphs = seconds_since(t0);
  // The object names of the Blender operator's child objects (docs/blender.md).
  const NamedPolylines groups[] = {{"K+", &glyphs.gauss_positive}, {"K-", &glyphs.gauss_negative},
                                   {"H+", &glyphs.mean_positive},  {"H-", &glyphs.mean_negative},
                                   {"t1", &glyphs.dir1},           {"t2", &glyphs.dir2}};
  double t_write = 0;
  if (output) {
    t0 = Clock::now();
    write_obj_polylines(*output, groups);
    t_write = seconds_since(t0);
  }
  json counts = json::object();
  for (const NamedPolylines& g : groups)
    counts[g.name] = {{"polylines", g.lines->size()}, {"points", g.lines->num_points()}};
  const json out = {{"command", "glyphs"},
                    {"input", input},
                    {"output", output ? json(*output) : json(nullptr)},
                    {"setting", per_vertex ? "vertices" : "triangles"},
                    {"vertices", mesh.view().num_vertices()},
                    {"triangles", mesh.view().num_triangles()},
                    {"scale_gauss", glyphs.scale_gauss},
                    {"scale_mean", glyphs.scale_mean},
                    {"scale_directions", glyphs.scale_directions},
                    {"glyphs", counts},
                    {"seconds", {{"read", t_read}, {"glyphs", t_glyphs}, {"write", t_write}}}};
  if (as_json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::cout << input << ": glyphs of " << out["triangles"] << " triangles (" << out["setting"].get<std::string>()
            << ") in " << t_glyphs << " s; s_K " << glyphs.scale_gauss << ", s_H " << glyphs.scale_mean << ", s_L "
            << glyphs.scale_directions << "\n";
  for (const NamedPolylines& g : groups)
    std::cout << "  " << g.name << ": " << g.lines->size() << " polylines, " << g.lines->num_points() << " points\n";
  if (output) std::cout << "  written to " << *output << "\n";
  return 0;
}

}  // namespace surfvol::cli
