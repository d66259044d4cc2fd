// surfvol hatch IN -o OUT.svg|OUT.pdf [--json] [--approach curvature-lines|fishbone] [--features]
// [camera, lighting and line options]: line art headless, written as SVG or
// PDF — approach 1 (thesis 3.5.1, default): lines of curvature traced once and
// tone-mapped for one view; approach 2 (3.5.2): fishbone hatching from the
// enhanced frame buffer.
#include <algorithm>
#include <cmath>
#include <iostream>

#include "cli_common.h"
#include "surfvol/curvature.h"
#include "surfvol/curvature_lines.h"
#include "surfvol/features.h"
#include "surfvol/fishbone_hatching.h"
#include "surfvol/frame_buffer.h"
#include "surfvol/mesh.h"
#include "surfvol/vector_drawing.h"

namespace surfvol::cli {
namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

int run_hatch(Args args) {
  const bool as_json = args.flag("--json");
  const auto output = args.value("-o");
  const auto eye = vec3_option(args, "--eye");
  const auto target = vec3_option(args, "--target");
  const auto up = vec3_option(args, "--up");
  const auto view = vec3_option(args, "--view");
  const auto light = vec3_option(args, "--light");
  const bool ortho = args.flag("--ortho");
  const auto fov = args.number("--fov");
  const auto ortho_height = args.number("--ortho-height");
  const int width = args.integer("--width", 1).value_or(800), height = args.integer("--height", 1).value_or(600);
  CurvatureLineOptions lo;
  if (const auto x = args.number("--separation")) lo.separation = *x;
  if (const auto x = args.number("--max-length")) lo.max_length = *x;
  if (const auto x = args.number("--umbilic")) lo.umbilic = *x;
  if (const auto x = args.integer("--seed", 0)) lo.seed = uint64_t(*x);
  HatchOptions ho;
  if (const auto x = args.number("--ambient")) ho.ambient = *x;
  if (const auto x = args.number("--highlight")) ho.highlight = *x;
  if (const auto x = args.number("--cross-threshold")) ho.cross_threshold = *x;
  if (const auto x = args.number("--silhouette-band")) ho.silhouette_band = *x;
  const auto stroke_width = args.number("--stroke-width");
  if (stroke_width) ho.stroke_width = *stroke_width;
  ho.cross_hatching = !args.flag("--no-cross");
  ho.silhouettes = !args.flag("--no-silhouettes");
  const bool features = args.flag("--features");
  const std::string approach = args.value("--approach").value_or("curvature-lines");
  FishboneOptions fo;
  if (stroke_width) fo.w = *stroke_width;
  if (const auto x = args.number("--edge-length")) fo.h = *x;
  if (const auto x = args.number("--spacing")) fo.spacing = *x;
  if (const auto x = args.number("--c-min")) fo.c_min = *x;
  if (const auto x = args.number("--c-max")) fo.c_max = *x;
  // Regions end at creases sharper than this (0: no crease patches).
  const double crease_degrees = args.number("--crease-degrees").value_or(30);
  const std::string filter = args.value("--filter").value_or("gaussian");
  fo.cross_hatching = ho.cross_hatching;
  fo.silhouettes = ho.silhouettes;
  const std::string input = args.positional("input mesh");
  args.finish();
  if (!output) throw UsageError("hatch needs -o OUT.svg or OUT.pdf");
  const bool pdf = ends_with(*output, ".pdf");
  if (!pdf && !ends_with(*output, ".svg")) throw UsageError("-o must end in .svg or .pdf, got '" + *output + "'");
  if (light) ho.light = *light;
  if (approach != "curvature-lines" && approach != "fishbone")
    throw UsageError("--approach must be curvature-lines or fishbone, got '" + approach + "'");
  const bool fishbone = approach == "fishbone";
  if (filter != "gaussian" && filter != "median" && filter != "none")
    throw UsageError("--filter must be gaussian, median or none, got '" + filter + "'");
  if (fishbone && features) throw UsageError("--features is for --approach curvature-lines");

  double t_read = 0;
  const Mesh mesh = read_input_mesh(input, t_read);
  // Default: the bounding box framed from the three-quarter view (or --view).
  ho.camera = view ? frame_bounding_box(mesh.view(), width, height, fov.value_or(35), ortho, *view)
                   : frame_bounding_box(mesh.view(), width, height, fov.value_or(35), ortho);
  if (eye) ho.camera.eye = *eye;
  if (target) ho.camera.target = *target;
  if (up) ho.camera.up = *up;
  if (ortho_height) ho.camera.ortho_height = *ortho_height;

  auto t0 = Clock::now();
  const CurvatureResult curvature = vertex_curvature(mesh.view(), {});
  const double t_curvature = seconds_since(t0);
  CurvatureLines lines;
  Drawing drawing;
  double t_lines = 0, t_features = 0, t_hatch = 0;
  int regions = 0;
  if (fishbone) {
    t0 = Clock::now();
    FrameBufferOptions fbo;
    fbo.camera = ho.camera;
    fbo.light = ho.light;
    fbo.ambient = ho.ambient;
    fbo.filter = filter == "median" ? BufferFilter::Median : filter == "none" ? BufferFilter::None : BufferFilter::Gaussian;
    if (crease_degrees != 0) fo.face_patches = crease_patches(mesh.view(), crease_degrees);
    FishboneResult res = fishbone_hatching(render_frame_buffer(mesh.view(), curvature, fbo), ho.camera, fo);
    t_hatch = seconds_since(t0);
    regions = res.num_regions;
    drawing = std::move(res.drawing);
  } else {
    t0 = Clock::now();
    lo.progress = progress_bar();
    lines = curvature_lines(mesh.view(), curvature, lo);
    t_lines = seconds_since(t0);
    if (features) {
      // The feature lines of max |k| with the defaults of `surfvol features` (thesis 3.4).
      t0 = Clock::now();
      std::vector<double> strength(curvature.k1.size());
      for (std::size_t i = 0; i < strength.size(); ++i)
        strength[i] = std::max(std::abs(curvature.k1[i]), std::abs(curvature.k2[i]));
      const FeatureResult f = feature_lines(mesh.view(), strength, FeatureOptions{});
      for (std::size_t e = 0; e + 1 < f.graph.edges.size(); e += 2) ho.feature_edges.push_back({f.graph.edges[e], f.graph.edges[e + 1]});
      t_features = seconds_since(t0);
    }
    t0 = Clock::now();
    drawing = hatch_curvature_lines(mesh.view(), lines, ho);
    t_hatch = seconds_since(t0);
  }
  t0 = Clock::now();
  if (pdf)
    write_pdf(*output, drawing);
  else
    write_svg(*output, drawing);
  const double t_write = seconds_since(t0);

  std::size_t max_lines = 0;
  for (LineFamily f : lines.family) max_lines += f == LineFamily::Max;
  const auto& c = ho.camera;
  json out = {{"command", "hatch"},
              {"input", input},
              {"output", *output},
              {"format", pdf ? "pdf" : "svg"},
              {"approach", approach},
              {"vertices", mesh.view().num_vertices()},
              {"triangles", mesh.view().num_triangles()},
              {"camera",
               {{"eye", c.eye}, {"target", c.target}, {"up", c.up}, {"fov_y_degrees", c.fov_y_degrees},
                {"orthographic", c.orthographic}, {"ortho_height", c.ortho_height}, {"width", c.width},
                {"height", c.height}}},
              {"lines", {{"max", max_lines}, {"min", lines.size() - max_lines}, {"points", lines.lines.num_points()},
                         {"separation", lines.separation}, {"max_length", lines.max_length}, {"step", lines.step}}},
              {"strokes",
               {{"silhouettes", drawing.count(StrokeLayer::Silhouette)},
                {"hatches", drawing.count(StrokeLayer::Hatch)},
                {"cross_hatches", drawing.count(StrokeLayer::CrossHatch)},
                {"feature_lines", drawing.count(StrokeLayer::Feature)},
                {"points", drawing.num_points()}}},
              {"seconds",
               {{"read", t_read}, {"curvature", t_curvature}, {"lines", t_lines}, {"features", t_features}, {"hatch", t_hatch}, {"write", t_write}}}};
  if (fishbone) {
    out.erase("lines");
    out["regions"] = regions;
  }
  if (as_json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::cout << input << ": ";
  if (fishbone)
    std::cout << regions << " fishbone regions in " << t_hatch << " s, ";
  else
    std::cout << lines.size() << " lines of curvature in " << t_lines << " s, ";
  std::cout << drawing.size()
            << " strokes (" << out["strokes"]["silhouettes"] << " silhouette, " << out["strokes"]["hatches"]
            << " hatch, " << out["strokes"]["cross_hatches"] << " cross hatch) written to " << *output << "\n";
  return 0;
}

}  // namespace surfvol::cli
