// The `surfvol` command: the core's functions from the shell, JSON out.
//
//   surfvol curvature IN.(off|obj|ply|stl) [-o OUT.ply] [--json]
//                     [--normals area|angle] [--weights uniform|area] [--threads N]
//   surfvol volume iso IN.(nrrd|nhdr|vtk) --iso V [-o OUT.ply] [--json] [--close]
//                     [--boundary interior|clamp|linear] [--threads N]
//   surfvol volume render IN --iso V [-o OUT.png] [--json] [--eye X,Y,Z] [--target X,Y,Z]
//                     [--up X,Y,Z] [--fov DEG] [--size WxH] [--boundary ...] [--threads N]
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "surfvol/curvature.h"
#include "surfvol/errors.h"
#include "surfvol/isosurface.h"
#include "surfvol/mesh.h"
#include "surfvol/raycast.h"
#include "surfvol/super_spline.h"
#include "surfvol/volume.h"

namespace {

using json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

constexpr const char* kUsage =
    "usage: surfvol <command> [options]\n"
    "\n"
    "commands:\n"
    "  curvature IN [-o OUT.ply] [--json] [--normals area|angle] [--weights uniform|area] [--threads N]\n"
    "      per-vertex curvature tensor (normal-based estimation, thesis 3.2) of a mesh\n"
    "      (OFF, OBJ, PLY, STL). -o writes a binary PLY with vertex properties\n"
    "      curv_k1 curv_k2 curv_mean curv_gauss curv_dir1_{x,y,z} curv_dir2_{x,y,z}.\n"
    "  volume iso IN --iso V [-o OUT.ply] [--json] [--close] [--boundary interior|clamp|linear] [--threads N]\n"
    "      iso-surface s = V of the quadratic super spline (thesis 8.3) of a volume\n"
    "      (NRRD, VTK legacy STRUCTURED_POINTS): marching tetrahedra on the type-6\n"
    "      partition with exact roots; --close caps it at the domain faces (watertight).\n"
    "      -o writes a binary PLY with vertex normals nx ny nz = -grad s / |grad s|.\n"
    "  volume render IN --iso V [-o OUT.png] [--json] [--eye X,Y,Z] [--target X,Y,Z] [--up X,Y,Z]\n"
    "                [--fov DEG] [--size WxH] [--boundary interior|clamp|linear] [--threads N]\n"
    "      exact ray casting of the iso-surface s = V (thesis 8.5), perspective camera\n"
    "      (default: looking at the volume's centre from direction (1, -1.5, 1)), Phong\n"
    "      headlight; -o writes an 8-bit sRGB PNG.\n"
    "  --version, --help\n"
    "\n"
    "exit status: 0 success, 1 bad input or I/O error, 2 usage error\n";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

json summary(const std::vector<double>& values) {
  double lo = INFINITY, hi = -INFINITY, sum = 0;
  std::size_t finite = 0;
  for (double v : values)
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      sum += v;
      ++finite;
    }
  if (finite == 0) return {{"min", nullptr}, {"max", nullptr}, {"mean", nullptr}};
  return {{"min", lo}, {"max", hi}, {"mean", sum / double(finite)}};
}

// A progress bar on stderr when it is a terminal; nothing otherwise.
surfvol::ProgressCallback progress_bar() {
  if (!isatty(STDERR_FILENO)) return {};
  return [](double f) {
    const int width = 30, filled = int(std::lround(f * width));
    std::fprintf(stderr, "\r[%s%s] %3d%%", std::string(std::size_t(filled), '#').c_str(),
                 std::string(std::size_t(width - filled), ' ').c_str(), int(std::lround(100 * f)));
    if (f >= 1.0) std::fprintf(stderr, "\r%*s\r", width + 8, "");
    std::fflush(stderr);
    return true;
  };
}

// A whole number >= 0 for --threads.
int parse_threads(const std::string& v) {
  try {
    std::size_t used = 0;
    const int t = std::stoi(v, &used);
    if (used != v.size() || t < 0) throw std::invalid_argument(v);
    return t;
  } catch (const std::exception&) {
    throw UsageError("--threads must be a whole number >= 0, got '" + v + "'");
  }
}

int run_curvature(const std::vector<std::string>& args) {
  std::string input, output;
  bool as_json = false;
  surfvol::CurvatureOptions options;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
      return args[++i];
    };
    if (a == "-o" || a == "--output") {
      output = value();
    } else if (a == "--json") {
      as_json = true;
    } else if (a == "--normals") {
      const std::string& v = value();
      if (v == "area") options.normal_weighting = surfvol::NormalWeighting::Area;
      else if (v == "angle") options.normal_weighting = surfvol::NormalWeighting::Angle;
      else throw UsageError("--normals must be area or angle, got '" + v + "'");
    } else if (a == "--weights") {
      const std::string& v = value();
      if (v == "uniform") options.vertex_weighting = surfvol::VertexWeighting::Uniform;
      else if (v == "area") options.vertex_weighting = surfvol::VertexWeighting::Area;
      else throw UsageError("--weights must be uniform or area, got '" + v + "'");
    } else if (a == "--threads") {
      options.threads = parse_threads(value());
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("unknown option '" + a + "'");
    } else if (input.empty()) {
      input = a;
    } else {
      throw UsageError("unexpected argument '" + a + "'");
    }
  }
  if (input.empty()) throw UsageError("curvature needs an input mesh");
  options.progress = progress_bar();

  auto t0 = Clock::now();
  const surfvol::Mesh mesh = surfvol::read_mesh(input);
  const double t_read = seconds_since(t0);
  t0 = Clock::now();
  const surfvol::CurvatureResult r = surfvol::vertex_curvature(mesh.view(), {}, options);
  const double t_curvature = seconds_since(t0);
  double t_write = 0;
  if (!output.empty()) {
    t0 = Clock::now();
    surfvol::write_ply(output, mesh.view(),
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
              {"output", output.empty() ? json(nullptr) : json(output)},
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
  } else {
    std::cout << input << ": " << out["vertices"] << " vertices, " << out["triangles"] << " triangles, curvature in "
              << t_curvature << " s\n";
    for (const char* q : {"k1", "k2", "mean", "gauss"})
      std::cout << "  " << q << ": min " << out[q]["min"] << ", max " << out[q]["max"] << ", mean " << out[q]["mean"]
                << "\n";
    if (r.invalid_vertices) std::cout << "  " << r.invalid_vertices << " vertices without a usable triangle (NaN)\n";
    if (!output.empty()) std::cout << "  written to " << output << "\n";
  }
  return 0;
}

// "x,y,z" for --eye, --target, --up.
surfvol::Vec3 parse_vec3(const std::string& option, const std::string& v) {
  surfvol::Vec3 out{};
  std::size_t at = 0;
  for (int a = 0; a < 3; ++a) {
    const std::size_t comma = v.find(',', at);
    const std::string part = v.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    try {
      std::size_t used = 0;
      out[a] = std::stod(part, &used);
      if (used != part.size() || !std::isfinite(out[a])) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw UsageError(option + " must be three numbers x,y,z, got '" + v + "'");
    }
    if ((a < 2) != (comma != std::string::npos)) throw UsageError(option + " must be three numbers x,y,z, got '" + v + "'");
    at = comma + 1;
  }
  return out;
}

double parse_number(const std::string& option, const std::string& v) {
  try {
    std::size_t used = 0;
    const double x = std::stod(v, &used);
    if (used != v.size()) throw std::invalid_argument(v);
    return x;
  } catch (const std::exception&) {
    throw UsageError(option + " must be a number, got '" + v + "'");
  }
}

surfvol::VolumeBoundary parse_boundary(const std::string& v) {
  if (v == "interior") return surfvol::VolumeBoundary::Interior;
  if (v == "clamp") return surfvol::VolumeBoundary::Clamp;
  if (v == "linear") return surfvol::VolumeBoundary::Linear;
  throw UsageError("--boundary must be interior, clamp or linear, got '" + v + "'");
}

int run_volume_iso(const std::vector<std::string>& args) {
  std::string input, output;
  bool as_json = false, have_iso = false;
  surfvol::SuperSplineOptions spline_options;
  surfvol::IsosurfaceOptions options;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
      return args[++i];
    };
    if (a == "-o" || a == "--output") {
      output = value();
    } else if (a == "--json") {
      as_json = true;
    } else if (a == "--close") {
      options.close_boundary = true;
    } else if (a == "--iso") {
      options.iso = parse_number(a, value());
      have_iso = true;
    } else if (a == "--boundary") {
      spline_options.boundary = parse_boundary(value());
    } else if (a == "--threads") {
      options.threads = parse_threads(value());
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("unknown option '" + a + "'");
    } else if (input.empty()) {
      input = a;
    } else {
      throw UsageError("unexpected argument '" + a + "'");
    }
  }
  if (input.empty()) throw UsageError("volume iso needs an input volume");
  if (!have_iso) throw UsageError("volume iso needs --iso V");
  options.progress = progress_bar();

  auto t0 = Clock::now();
  const surfvol::Volume volume = surfvol::read_volume(input);
  const double t_read = seconds_since(t0);
  t0 = Clock::now();
  const surfvol::SuperSpline spline(volume, spline_options);
  const double t_spline = seconds_since(t0);
  t0 = Clock::now();
  const surfvol::IsosurfaceMesh mesh = surfvol::isosurface(spline, options);
  const double t_iso = seconds_since(t0);
  double t_write = 0;
  if (!output.empty()) {
    t0 = Clock::now();
    const std::size_t n = mesh.positions.size() / 3;
    std::vector<double> nx(n), ny(n), nz(n);
    for (std::size_t v = 0; v < n; ++v) {
      nx[v] = mesh.normals[3 * v];
      ny[v] = mesh.normals[3 * v + 1];
      nz[v] = mesh.normals[3 * v + 2];
    }
    surfvol::write_ply(output, mesh.view(), {{"nx", nx, 1}, {"ny", ny, 1}, {"nz", nz, 1}});
    t_write = seconds_since(t0);
  }
  const char* boundary = spline_options.boundary == surfvol::VolumeBoundary::Interior ? "interior"
                         : spline_options.boundary == surfvol::VolumeBoundary::Clamp  ? "clamp"
                                                                                       : "linear";
  const auto cubes = spline.num_cubes();
  json out = {{"command", "volume iso"},
              {"input", input},
              {"output", output.empty() ? json(nullptr) : json(output)},
              {"dims", {volume.dims[0], volume.dims[1], volume.dims[2]}},
              {"spacing", {volume.spacing[0], volume.spacing[1], volume.spacing[2]}},
              {"origin", {volume.origin[0], volume.origin[1], volume.origin[2]}},
              {"iso", options.iso},
              {"boundary", boundary},
              {"closed", options.close_boundary},
              {"cubes", {cubes[0], cubes[1], cubes[2]}},
              {"active_cubes", mesh.active_cubes},
              {"vertices", mesh.positions.size() / 3},
              {"triangles", mesh.triangles.size() / 3},
              {"cap_triangles", mesh.cap_triangles},
              {"seconds", {{"read", t_read}, {"spline", t_spline}, {"isosurface", t_iso}, {"write", t_write}}}};
  if (as_json) {
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << input << ": iso-surface " << options.iso << ": " << out["vertices"] << " vertices, "
              << out["triangles"] << " triangles (" << mesh.active_cubes << " active cubes) in " << t_iso << " s\n";
    if (!output.empty()) std::cout << "  written to " << output << "\n";
  }
  return 0;
}

int run_volume_render(const std::vector<std::string>& args) {
  std::string input, output;
  bool as_json = false, have_iso = false, have_eye = false, have_target = false;
  surfvol::SuperSplineOptions spline_options;
  surfvol::RaycastOptions options;
  options.camera.up = {0, 0, 1};
  options.camera.fov_y_degrees = 35;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
      return args[++i];
    };
    if (a == "-o" || a == "--output") {
      output = value();
    } else if (a == "--json") {
      as_json = true;
    } else if (a == "--iso") {
      options.iso = parse_number(a, value());
      have_iso = true;
    } else if (a == "--eye") {
      options.camera.eye = parse_vec3(a, value());
      have_eye = true;
    } else if (a == "--target") {
      options.camera.target = parse_vec3(a, value());
      have_target = true;
    } else if (a == "--up") {
      options.camera.up = parse_vec3(a, value());
    } else if (a == "--fov") {
      options.camera.fov_y_degrees = parse_number(a, value());
    } else if (a == "--size") {
      const std::string& v = value();
      const std::size_t x = v.find('x');
      try {
        std::size_t u1 = 0, u2 = 0;
        if (x == std::string::npos) throw std::invalid_argument(v);
        options.camera.width = std::stoi(v.substr(0, x), &u1);
        options.camera.height = std::stoi(v.substr(x + 1), &u2);
        if (u1 != x || u2 != v.size() - x - 1) throw std::invalid_argument(v);
      } catch (const std::exception&) {
        throw UsageError("--size must be WxH, got '" + v + "'");
      }
    } else if (a == "--boundary") {
      spline_options.boundary = parse_boundary(value());
    } else if (a == "--threads") {
      options.threads = parse_threads(value());
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("unknown option '" + a + "'");
    } else if (input.empty()) {
      input = a;
    } else {
      throw UsageError("unexpected argument '" + a + "'");
    }
  }
  if (input.empty()) throw UsageError("volume render needs an input volume");
  if (!have_iso) throw UsageError("volume render needs --iso V");
  options.progress = progress_bar();

  auto t0 = Clock::now();
  const surfvol::Volume volume = surfvol::read_volume(input);
  const double t_read = seconds_since(t0);
  t0 = Clock::now();
  const surfvol::SuperSpline spline(volume, spline_options);
  const surfvol::SuperSplineRaycaster caster(spline, options.threads);
  const double t_prepare = seconds_since(t0);
  // Default view: the domain's centre from direction (1, -1.5, 1), far enough to see all of it.
  const surfvol::Vec3 lo = spline.domain_min(), hi = spline.domain_max();
  const surfvol::Vec3 centre{0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
  const double diagonal = std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  if (!have_target) options.camera.target = centre;
  if (!have_eye) {
    const double k = 1.4 * diagonal / std::sqrt(1 + 2.25 + 1);
    options.camera.eye = {centre[0] + k, centre[1] - 1.5 * k, centre[2] + k};
  }
  t0 = Clock::now();
  const surfvol::RaycastImage image = caster.render(options);
  const double t_render = seconds_since(t0);
  double t_write = 0;
  if (!output.empty()) {
    t0 = Clock::now();
    surfvol::write_png(output, image);
    t_write = seconds_since(t0);
  }
  const auto& c = options.camera;
  json out = {{"command", "volume render"},
              {"input", input},
              {"output", output.empty() ? json(nullptr) : json(output)},
              {"dims", {volume.dims[0], volume.dims[1], volume.dims[2]}},
              {"iso", options.iso},
              {"boundary", spline_options.boundary == surfvol::VolumeBoundary::Interior ? "interior"
                           : spline_options.boundary == surfvol::VolumeBoundary::Clamp  ? "clamp"
                                                                                         : "linear"},
              {"camera",
               {{"eye", {c.eye[0], c.eye[1], c.eye[2]}},
                {"target", {c.target[0], c.target[1], c.target[2]}},
                {"up", {c.up[0], c.up[1], c.up[2]}},
                {"fov", c.fov_y_degrees},
                {"width", c.width},
                {"height", c.height}}},
              {"hits", image.hits},
              {"seconds", {{"read", t_read}, {"prepare", t_prepare}, {"render", t_render}, {"write", t_write}}}};
  if (as_json) {
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << input << ": iso-surface " << options.iso << " rendered at " << c.width << "x" << c.height << " in "
              << t_render << " s (" << image.hits << " pixels hit)\n";
    if (!output.empty()) std::cout << "  written to " << output << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty()) throw UsageError("no command given");
    const std::string command = args[0];
    args.erase(args.begin());
    if (command == "--help" || command == "-h" || command == "help") {
      std::cout << kUsage;
      return 0;
    }
    if (command == "--version") {
      std::cout << "surfvol " << SURFVOL_VERSION << "\n";
      return 0;
    }
    if (command == "curvature") return run_curvature(args);
    if (command == "volume") {
      if (args.empty() || (args[0] != "iso" && args[0] != "render"))
        throw UsageError("volume needs a subcommand: iso or render");
      const std::vector<std::string> rest(args.begin() + 1, args.end());
      return args[0] == "iso" ? run_volume_iso(rest) : run_volume_render(rest);
    }
    throw UsageError("unknown command '" + command + "'");
  } catch (const UsageError& e) {
    std::cerr << "surfvol: " << e.what() << "\n\n" << kUsage;
    return 2;
  } catch (const surfvol::Error& e) {
    std::cerr << "surfvol: error: " << e.what() << "\n";
    return 1;
  }
}
