// The `surfvol` command: the core's functions from the shell, JSON out.
// One run_<command>() per subcommand, each in its own cmd_<command>.cpp.
#include <iostream>
#include <map>

#include "cli_common.h"
#include "surfvol/errors.h"

namespace {

constexpr const char* kUsage =
    "usage: surfvol <command> [options]\n"
    "\n"
    "commands:\n"
    "  curvature IN [-o OUT.ply] [--json] [--normals area|angle] [--weights uniform|area] [--threads N]\n"
    "      per-vertex curvature tensor (normal-based estimation, thesis 3.2) of a mesh\n"
    "      (OFF, OBJ, PLY, STL). -o writes a binary PLY with vertex properties\n"
    "      curv_k1 curv_k2 curv_mean curv_gauss curv_dir1_{x,y,z} curv_dir2_{x,y,z}.\n"
    "  eval curvature [--json] [--surfaces torus,ellipsoid,cubic,sphere] [--triangulations grid,delaunay]\n"
    "                 [--noise 0,0.5,1,2,3] [--estimators NP,NE,...] [--trials N] [--triangles N] [--seed N]\n"
    "                 [--fit-condition X] [--threads N]\n"
    "      the evaluation of curvature estimators of thesis 3.3: distK, distH, distP of every estimator\n"
    "      against the exact curvature of analytic surfaces, per triangulation and noise level s\n"
    "      (noise up to s * bbox diagonal / 100 along the normal). Defaults: the protocol.\n"
    "      --fit-condition: min reciprocal condition of the CF/QF/QT fits (default 0.1).\n"
    "  --version, --help\n"
    "\n"
    "exit status: 0 success, 1 bad input or I/O error, 2 usage error\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace surfvol::cli;
  const std::map<std::string, int (*)(Args)> commands = {
      {"curvature", run_curvature},
      {"eval", run_eval},
  };
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty()) throw UsageError("no command given");
    const std::string command = args.front();
    args.erase(args.begin());
    if (command == "--help" || command == "-h" || command == "help") {
      std::cout << kUsage;
      return 0;
    }
    if (command == "--version") {
      std::cout << "surfvol " << SURFVOL_VERSION << "\n";
      return 0;
    }
    const auto it = commands.find(command);
    if (it == commands.end()) throw UsageError("unknown command '" + command + "'");
    return it->second(Args(std::move(args)));
  } catch (const UsageError& e) {
    std::cerr << "surfvol: " << e.what() << "\n\n" << kUsage;
    return 2;
  } catch (const surfvol::Error& e) {
    std::cerr << "surfvol: error: " << e.what() << "\n";
    return 1;
  }
}
