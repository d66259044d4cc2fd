// The `surfvol` command: the core's functions from the shell, JSON out.
//
//   surfvol curvature IN.(off|obj|ply|stl) [-o OUT.ply] [--json]
//                     [--normals area|angle] [--weights uniform|area] [--threads N]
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
#include "surfvol/mesh.h"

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
      const std::string& v = value();
      try {
        std::size_t used = 0;
        options.threads = std::stoi(v, &used);
        if (used != v.size() || options.threads < 0) throw std::invalid_argument(v);
      } catch (const std::exception&) {
        throw UsageError("--threads must be a whole number >= 0, got '" + v + "'");
      }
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
    throw UsageError("unknown command '" + command + "'");
  } catch (const UsageError& e) {
    std::cerr << "surfvol: " << e.what() << "\n\n" << kUsage;
    return 2;
  } catch (const surfvol::Error& e) {
    std::cerr << "surfvol: error: " << e.what() << "\n";
    return 1;
  }
}
