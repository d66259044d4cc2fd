// surfvol volume iso|render: iso-surfaces and exact ray casting of the
// quadratic super spline (thesis Chapter 8), or of a comparison model
// (8.6.3), from the shell.
#include <cctype>
#include <cmath>
#include <iostream>
#include <variant>

#include "cli_common.h"
#include "surfvol/freudenthal_quadratic.h"
#include "surfvol/isosurface.h"
#include "surfvol/linear_type6.h"
#include "surfvol/mesh.h"
#include "surfvol/raycast.h"
#include "surfvol/super_spline.h"
#include "surfvol/trilinear.h"
#include "surfvol/triquadratic_bspline.h"
#include "surfvol/volume.h"

namespace surfvol::cli {
namespace {

// --model and --boundary: which reconstruction of the samples, and the
// boundary mode of the two models that have one.
struct ModelChoice {
  std::string model = "super_spline";
  VolumeBoundary boundary = VolumeBoundary::Clamp;
};

bool has_boundary_mode(const std::string& model) { return model == "super_spline" || model == "triquadratic"; }
bool has_ray_caster(const std::string& model) {
  return model == "super_spline" || model == "trilinear" || model == "linear_type6" || model == "freudenthal";
}

ModelChoice model_choice(Args& args) {
  ModelChoice c;
  if (const auto m = args.choice("--model", {"super_spline", "trilinear", "triquadratic", "linear_type6", "freudenthal"}))
    c.model = *m;
  if (const auto b = args.choice("--boundary", {"interior", "clamp", "linear"})) {
    if (!has_boundary_mode(c.model))
      throw UsageError("--boundary applies to --model super_spline or triquadratic, not " + c.model);
    c.boundary = *b == "interior" ? VolumeBoundary::Interior : *b == "clamp" ? VolumeBoundary::Clamp : VolumeBoundary::Linear;
  }
  return c;
}

using Model = std::variant<SuperSpline, Trilinear, TriquadraticBSpline, LinearType6, FreudenthalQuadratic>;

Model build_model(const Volume& volume, const ModelChoice& c) {
  if (c.model == "trilinear") return Model(std::in_place_type<Trilinear>, volume);
  if (c.model == "triquadratic") return Model(std::in_place_type<TriquadraticBSpline>, volume, c.boundary);
  if (c.model == "linear_type6") return Model(std::in_place_type<LinearType6>, volume);
  if (c.model == "freudenthal") return Model(std::in_place_type<FreudenthalQuadratic>, volume);
  return Model(std::in_place_type<SuperSpline>, volume, SuperSplineOptions{c.boundary});
}

using Caster = std::variant<SuperSplineRaycaster, TrilinearRaycaster, LinearType6Raycaster, FreudenthalRaycaster>;

// The ray caster of a model for which has_ray_caster holds.
Caster build_caster(const Model& model, int threads) {
  if (const auto* spline = std::get_if<SuperSpline>(&model))
    return Caster(std::in_place_type<SuperSplineRaycaster>, *spline, threads);
  if (const auto* trilinear = std::get_if<Trilinear>(&model))
    return Caster(std::in_place_type<TrilinearRaycaster>, *trilinear, threads);
  if (const auto* linear = std::get_if<LinearType6>(&model))
    return Caster(std::in_place_type<LinearType6Raycaster>, *linear, threads);
  return Caster(std::in_place_type<FreudenthalRaycaster>, std::get<FreudenthalQuadratic>(model), threads);
}

// The boundary mode for the JSON report: null for the models without one.
json boundary_json(const ModelChoice& c) {
  if (!has_boundary_mode(c.model)) return nullptr;
  return c.boundary == VolumeBoundary::Interior ? "interior" : c.boundary == VolumeBoundary::Clamp ? "clamp" : "linear";
}

double required_iso(Args& args, const char* command) {
  const auto iso = args.number("--iso");
  if (!iso) throw UsageError(std::string(command) + " needs --iso V");
  return *iso;
}

// The input volume (with --grid NAME, that grid of an OpenVDB file), and
// the seconds reading it took (as read_input_mesh).
Volume read_input_volume(const std::string& path, const std::optional<std::string>& grid, double& seconds) {
  std::string extension = path.size() >= 4 ? path.substr(path.size() - 4) : "";
  for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (grid && extension != ".vdb") throw UsageError("--grid applies to OpenVDB (.vdb) files, not " + path);
  const auto t0 = Clock::now();
  Volume volume = grid ? read_vdb(path, *grid) : read_volume(path);
  seconds = seconds_since(t0);
  return volume;
}

int run_volume_iso(Args args) {
  const bool as_json = args.flag("--json");
  const auto output = args.value("-o");
  IsosurfaceOptions options;
  options.close_boundary = args.flag("--close");
  const bool kuhn = args.flag("--kuhn");
  const auto grid = args.value("--grid");
  options.iso = required_iso(args, "volume iso");
  const ModelChoice choice = model_choice(args);
  if (kuhn && choice.model != "super_spline")
    throw UsageError("--kuhn applies to --model super_spline (the comparison models are always meshed on the Kuhn "
                     "split), not " + choice.model);
  if (const auto t = args.integer("--threads", 0)) options.threads = *t;
  const std::string input = args.positional("input volume");
  args.finish();
  options.progress = progress_bar();

  double t_read = 0;
  const Volume volume = read_input_volume(input, grid, t_read);
  auto t0 = Clock::now();
  const Model model = build_model(volume, choice);
  const double t_model = seconds_since(t0);
  t0 = Clock::now();
  const IsosurfaceMesh mesh = kuhn ? isosurface_kuhn(std::get<SuperSpline>(model), options)
                                   : std::visit([&](const auto& m) { return isosurface(m, options); }, model);
  const double t_iso = seconds_since(t0);
  double t_write = 0;
  if (output) {
    t0 = Clock::now();
    // PLY's conventional normal names are nx ny nz, one scalar property each.
    const std::size_t n = mesh.positions.size() / 3;
    std::vector<double> nx(n), ny(n), nz(n);
    for (std::size_t v = 0; v < n; ++v) {
      nx[v] = mesh.normals[3 * v];
      ny[v] = mesh.normals[3 * v + 1];
      nz[v] = mesh.normals[3 * v + 2];
    }
    write_ply(*output, mesh.view(), {{"nx", nx, 1}, {"ny", ny, 1}, {"nz", nz, 1}});
    t_write = seconds_since(t0);
  }
  json out = {{"command", "volume iso"},
              {"input", input},
              {"output", output ? json(*output) : json(nullptr)},
              {"dims", {volume.dims[0], volume.dims[1], volume.dims[2]}},
              {"spacing", {volume.spacing[0], volume.spacing[1], volume.spacing[2]}},
              {"origin", {volume.origin[0], volume.origin[1], volume.origin[2]}},
              {"iso", options.iso},
              {"model", choice.model},
              {"boundary", boundary_json(choice)},
              {"closed", options.close_boundary},
              {"tetrahedra", choice.model != "super_spline" || kuhn ? "kuhn" : "type6"},
              {"active_cubes", mesh.active_cubes},
              {"vertices", mesh.positions.size() / 3},
              {"triangles", mesh.triangles.size() / 3},
              {"cap_triangles", mesh.cap_triangles},
              {"seconds", {{"read", t_read}, {"model", t_model}, {"isosurface", t_iso}, {"write", t_write}}}};
  if (const auto* spline = std::get_if<SuperSpline>(&model)) {
    const auto cubes = spline->num_cubes();
    out["cubes"] = {cubes[0], cubes[1], cubes[2]};
  }
  if (as_json) {
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << input << ": iso-surface " << options.iso << ": " << out["vertices"] << " vertices, "
              << out["triangles"] << " triangles (" << mesh.active_cubes << " active cubes) in " << t_iso << " s\n";
    if (output) std::cout << "  written to " << *output << "\n";
  }
  return 0;
}

int run_volume_render(Args args) {
  const bool as_json = args.flag("--json");
  const auto output = args.value("-o");
  RaycastOptions options;
  options.camera.up = {0, 0, 1};
  options.camera.fov_y_degrees = 35;
  options.iso = required_iso(args, "volume render");
  const auto grid = args.value("--grid");
  const auto eye = vec3_option(args, "--eye");
  const auto target = vec3_option(args, "--target");
  if (const auto up = vec3_option(args, "--up")) options.camera.up = *up;
  if (const auto fov = args.number("--fov")) options.camera.fov_y_degrees = *fov;
  if (const auto shift = numbers_option(args, "--shift", 2)) options.camera.shift = {(*shift)[0], (*shift)[1]};
  if (const auto size = args.value("--size")) {
    const std::size_t x = size->find('x');
    try {
      std::size_t u1 = 0, u2 = 0;
      if (x == std::string::npos) throw std::invalid_argument(*size);
      options.camera.width = std::stoi(size->substr(0, x), &u1);
      options.camera.height = std::stoi(size->substr(x + 1), &u2);
      if (u1 != x || u2 != size->size() - x - 1) throw std::invalid_argument(*size);
    } catch (const std::exception&) {
      throw UsageError("--size must be WxH, got '" + *size + "'");
    }
  }
  const ModelChoice choice = model_choice(args);
  if (!has_ray_caster(choice.model))
    throw UsageError("volume render: --model " + choice.model +
                     " has no ray caster (super_spline, trilinear, linear_type6 or freudenthal)");
  if (const auto t = args.integer("--threads", 0)) options.threads = *t;
  const std::string input = args.positional("input volume");
  args.finish();
  options.progress = progress_bar();

  double t_read = 0;
  const Volume volume = read_input_volume(input, grid, t_read);
  auto t0 = Clock::now();
  const Model model = build_model(volume, choice);
  const Caster caster = build_caster(model, options.threads);
  const double t_prepare = seconds_since(t0);
  // Default view: the domain's centre from direction (1, -1.5, 1), far enough to see all of it.
  const auto [lo, hi] = std::visit([](const auto& m) { return std::pair{m.domain_min(), m.domain_max()}; }, model);
  const Vec3 centre{0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
  const double diagonal = std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  options.camera.target = target ? *target : centre;
  if (eye) {
    options.camera.eye = *eye;
  } else {
    const double k = 1.4 * diagonal / std::sqrt(1 + 2.25 + 1);
    options.camera.eye = {centre[0] + k, centre[1] - 1.5 * k, centre[2] + k};
  }
  t0 = Clock::now();
  const RaycastImage image = std::visit([&](const auto& c) { return c.render(options); }, caster);
  const double t_render = seconds_since(t0);
  double t_write = 0;
  if (output) {
    t0 = Clock::now();
    write_png(*output, image);
    t_write = seconds_since(t0);
  }
  const auto& c = options.camera;
  json out = {{"command", "volume render"},
              {"input", input},
              {"output", output ? json(*output) : json(nullptr)},
              {"dims", {volume.dims[0], volume.dims[1], volume.dims[2]}},
              {"iso", options.iso},
              {"model", choice.model},
              {"boundary", boundary_json(choice)},
              {"camera",
               {{"eye", {c.eye[0], c.eye[1], c.eye[2]}},
                {"target", {c.target[0], c.target[1], c.target[2]}},
                {"up", {c.up[0], c.up[1], c.up[2]}},
                {"fov", c.fov_y_degrees},
                {"shift", {c.shift[0], c.shift[1]}},
                {"width", c.width},
                {"height", c.height}}},
              {"hits", image.hits},
              {"seconds", {{"read", t_read}, {"prepare", t_prepare}, {"render", t_render}, {"write", t_write}}}};
  if (as_json) {
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << input << ": iso-surface " << options.iso << " rendered at " << c.width << "x" << c.height << " in "
              << t_render << " s (" << image.hits << " pixels hit)\n";
    if (output) std::cout << "  written to " << *output << "\n";
  }
  return 0;
}

}  // namespace

int run_volume(Args args) {
  const std::string sub = args.positional("volume subcommand (iso or render)");
  if (sub == "iso") return run_volume_iso(std::move(args));
  if (sub == "render") return run_volume_render(std::move(args));
  throw UsageError("unknown volume subcommand '" + sub + "'");
}

}  // namespace surfvol::cli
