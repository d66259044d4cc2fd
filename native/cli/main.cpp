// The `surfvol` command: the core's functions from the shell, JSON out.
//
//   surfvol curvature IN.(off|obj|ply|stl) [-o OUT.ply] [--json]
//                     [--normals area|angle] [--weights uniform|area] [--threads N]
//   surfvol conn encode IN OUT.svc [--coder fixed|huffman|arithmetic]
//                     [--traversal preorder|postorder] [--position-bits N] [--json]
//   surfvol conn decode IN.svc OUT.ply [--json]
//   surfvol conn strips IN [--extension greedy|optimal] [--json]
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "surfvol/connectivity.h"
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
    "  conn encode IN OUT.svc [--coder fixed|huffman|arithmetic] [--traversal preorder|postorder]\n"
    "                         [--position-bits N] [--json]\n"
    "      lossless connectivity code with zig-zag strips (thesis 4) and positions quantized to N\n"
    "      bits per coordinate (default 16, 0: none) in a .svc file; reports bits per vertex.\n"
    "  conn decode IN.svc OUT.ply [--json]\n"
    "      decodes a .svc file to a binary PLY (positions 0 if the file has none).\n"
    "  conn strips IN [--extension greedy|optimal] [--json]\n"
    "      triangle strips from the strip tree (thesis 4.4): strips, swaps, vertices sent, saving.\n"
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

// Value of the option at args[i], advancing i.
const std::string& option_value(const std::vector<std::string>& args, std::size_t& i) {
  if (i + 1 >= args.size()) throw UsageError(args[i] + " needs a value");
  return args[++i];
}

surfvol::ConnectivityCoder parse_coder(const std::string& v) {
  if (v == "fixed") return surfvol::ConnectivityCoder::Fixed;
  if (v == "huffman") return surfvol::ConnectivityCoder::Huffman;
  if (v == "arithmetic") return surfvol::ConnectivityCoder::Arithmetic;
  throw UsageError("--coder must be fixed, huffman or arithmetic, got '" + v + "'");
}

const char* coder_name(surfvol::ConnectivityCoder c) {
  return c == surfvol::ConnectivityCoder::Fixed ? "fixed" : c == surfvol::ConnectivityCoder::Huffman ? "huffman" : "arithmetic";
}

const char* traversal_name(surfvol::StripTraversal t) {
  return t == surfvol::StripTraversal::Preorder ? "preorder" : "postorder";
}

// Positional arguments and the flags every conn command takes.
struct ConnArgs {
  std::vector<std::string> files;
  bool as_json = false;
};

int run_conn_encode(const std::vector<std::string>& args) {
  ConnArgs a;
  surfvol::SvcOptions options;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& x = args[i];
    if (x == "--json") {
      a.as_json = true;
    } else if (x == "--coder") {
      options.stream.coder = parse_coder(option_value(args, i));
    } else if (x == "--traversal") {
      const std::string& v = option_value(args, i);
      if (v == "preorder") options.stream.traversal = surfvol::StripTraversal::Preorder;
      else if (v == "postorder") options.stream.traversal = surfvol::StripTraversal::Postorder;
      else throw UsageError("--traversal must be preorder or postorder, got '" + v + "'");
    } else if (x == "--position-bits") {
      const std::string& v = option_value(args, i);
      std::size_t used = 0;
      try {
        options.position_bits = std::stoi(v, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != v.size() || options.position_bits < 0 || options.position_bits > 31)
        throw UsageError("--position-bits must be a whole number in 0..31, got '" + v + "'");
    } else if (!x.empty() && x[0] == '-') {
      throw UsageError("unknown option '" + x + "'");
    } else {
      a.files.push_back(x);
    }
  }
  if (a.files.size() != 2) throw UsageError("conn encode needs an input mesh and an output .svc file");
  options.progress = progress_bar();
  auto t0 = Clock::now();
  const surfvol::Mesh mesh = surfvol::read_mesh(a.files[0]);
  const double t_read = seconds_since(t0);
  t0 = Clock::now();
  surfvol::EncodedConnectivity e;
  const std::vector<uint8_t> file = surfvol::write_svc(mesh.view(), options, &e);
  const double t_encode = seconds_since(t0);
  t0 = Clock::now();
  surfvol::save_svc(a.files[1], file);
  const double t_write = seconds_since(t0);
  const double v = double(mesh.view().num_vertices());
  const std::size_t connectivity_bits = 8 * e.stream.size();
  json out = {{"command", "conn encode"},
              {"input", a.files[0]},
              {"output", a.files[1]},
              {"vertices", mesh.view().num_vertices()},
              {"triangles", mesh.view().num_triangles()},
              {"components", e.encoding.tree.components.size()},
              {"nodes", e.encoding.tree.num_nodes()},
              {"splits", e.encoding.tree.splits.size()},
              {"coder", coder_name(options.stream.coder)},
              {"traversal", traversal_name(options.stream.traversal)},
              {"position_bits", options.position_bits},
              {"bits",
               {{"header", e.sizes.header_bits},
                {"table", e.sizes.table_bits},
                {"payload", e.sizes.payload_bits},
                {"connectivity", connectivity_bits},
                {"file", 8 * file.size()}}},
              {"bits_per_vertex",
               {{"payload", double(e.sizes.payload_bits) / v},
                {"connectivity", double(connectivity_bits) / v},
                {"file", 8.0 * double(file.size()) / v}}},
              {"seconds", {{"read", t_read}, {"encode", t_encode}, {"write", t_write}}}};
  if (a.as_json) {
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << a.files[0] << ": " << out["vertices"] << " vertices, " << out["triangles"] << " triangles -> "
              << a.files[1] << " (" << file.size() << " bytes)\n  connectivity " << out["bits_per_vertex"]["connectivity"]
              << " bits per vertex (" << out["coder"].get<std::string>() << ", " << out["nodes"] << " strips, "
              << out["splits"] << " splits), encoded in " << t_encode << " s\n";
  }
  return 0;
}

int run_conn_decode(const std::vector<std::string>& args) {
  ConnArgs a;
  for (const std::string& x : args) {
    if (x == "--json") a.as_json = true;
    else if (!x.empty() && x[0] == '-') throw UsageError("unknown option '" + x + "'");
    else a.files.push_back(x);
  }
  if (a.files.size() != 2) throw UsageError("conn decode needs an input .svc file and an output .ply file");
  auto t0 = Clock::now();
  const std::vector<uint8_t> file = surfvol::load_file(a.files[0]);
  surfvol::SvcContents c = surfvol::read_svc(file);
  const double t_decode = seconds_since(t0);
  if (c.positions.empty()) c.positions.assign(3 * c.connectivity.num_vertices, 0.0);
  t0 = Clock::now();
  surfvol::write_ply(a.files[1], {c.positions, c.connectivity.triangles}, {});
  const double t_write = seconds_since(t0);
  json out = {{"command", "conn decode"},
              {"input", a.files[0]},
              {"output", a.files[1]},
              {"vertices", c.connectivity.num_vertices},
              {"triangles", c.connectivity.triangles.size() / 3},
              {"coder", coder_name(c.coder)},
              {"traversal", traversal_name(c.traversal)},
              {"position_bits", c.position_bits},
              {"seconds", {{"decode", t_decode}, {"write", t_write}}}};
  if (a.as_json)
    std::cout << out.dump(2) << "\n";
  else
    std::cout << a.files[0] << ": " << out["vertices"] << " vertices, " << out["triangles"] << " triangles decoded in "
              << t_decode << " s -> " << a.files[1] << "\n";
  return 0;
}

int run_conn_strips(const std::vector<std::string>& args) {
  ConnArgs a;
  surfvol::StripExtension extension = surfvol::StripExtension::Optimal;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& x = args[i];
    if (x == "--json") {
      a.as_json = true;
    } else if (x == "--extension") {
      const std::string& v = option_value(args, i);
      if (v == "greedy") extension = surfvol::StripExtension::Greedy;
      else if (v == "optimal") extension = surfvol::StripExtension::Optimal;
      else throw UsageError("--extension must be greedy or optimal, got '" + v + "'");
    } else if (!x.empty() && x[0] == '-') {
      throw UsageError("unknown option '" + x + "'");
    } else {
      a.files.push_back(x);
    }
  }
  if (a.files.size() != 1) throw UsageError("conn strips needs an input mesh");
  const surfvol::Mesh mesh = surfvol::read_mesh(a.files[0]);
  auto t0 = Clock::now();
  const surfvol::Stripification s = surfvol::stripify(mesh.view(), extension, progress_bar());
  const double t_strips = seconds_since(t0);
  const std::size_t t = mesh.view().num_triangles();
  json out = {{"command", "conn strips"},
              {"input", a.files[0]},
              {"extension", extension == surfvol::StripExtension::Greedy ? "greedy" : "optimal"},
              {"triangles", t},
              {"strips", s.strips},
              {"swaps", s.swaps},
              {"cost", s.cost},
              {"saving", 1.0 - double(s.cost) / double(3 * t)},
              {"restart_indices", s.indices.size()},
              {"joined_indices", surfvol::join_strips(s).size()},
              {"seconds", t_strips}};
  if (a.as_json)
    std::cout << out.dump(2) << "\n";
  else
    std::cout << a.files[0] << ": " << t << " triangles in " << s.strips << " strips with " << s.swaps << " swaps, "
              << s.cost << " vertices sent (" << 100 * out["saving"].get<double>() << "% saved against 3 per triangle)\n";
  return 0;
}

int run_conn(std::vector<std::string> args) {
  if (args.empty()) throw UsageError("conn needs a subcommand: encode, decode or strips");
  const std::string sub = args[0];
  args.erase(args.begin());
  if (sub == "encode") return run_conn_encode(args);
  if (sub == "decode") return run_conn_decode(args);
  if (sub == "strips") return run_conn_strips(args);
  throw UsageError("unknown conn subcommand '" + sub + "'");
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
    if (command == "conn") return run_conn(args);
    throw UsageError("unknown command '" + command + "'");
  } catch (const UsageError& e) {
    std::cerr << "surfvol: " << e.what() << "\n\n" << kUsage;
    return 2;
  } catch (const surfvol::Error& e) {
    std::cerr << "surfvol: error: " << e.what() << "\n";
    return 1;
  }
}
