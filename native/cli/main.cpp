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
    "  glyphs IN [-o OUT.obj] [--json] [--setting triangles|vertices] [--subdivisions N]\n"
    "         [--direction-subdivisions N] [--scale-gauss S] [--scale-mean S] [--scale-directions S]\n"
    "         [--no-gauss] [--no-mean] [--no-directions] [--normals area|angle] [--threads N]\n"
    "      curvature glyphs (thesis 3.2.3): boundary curves of the focal surfaces of K and H split by\n"
    "      sign (K+ K- H+ H-) and principal-direction segments (t1 t2), per independent triangle or\n"
    "      from per-vertex curvature; scales 0 (default): automatic. -o writes OBJ line elements,\n"
    "      one object per kind.\n"
    "  conn encode IN OUT.svc [--coder fixed|huffman|arithmetic|tree_first|context|separate|tree_first_cleared]\n"
    "                         [--traversal preorder|postorder] [--position-bits N] [--json]\n"
    "                         [--tree-code letters|zaks] [--length-order preorder|inorder|postorder|level_order]\n"
    "      lossless connectivity code with zig-zag strips (thesis 4) and positions quantized to N\n"
    "      bits per coordinate (default 16, 0: none) in a .svc file; reports bits per vertex.\n"
    "      separate: the tree (child letters, or Zaks in preorder) and the lengths as two streams;\n"
    "      tree_first_cleared: tree first after removing interior valence-3 vertices (postorder).\n"
    "  conn decode IN.svc OUT.ply [--json]\n"
    "      decodes a .svc file to a binary PLY (positions 0 if the file has none).\n"
    "  conn strips IN [--extension greedy|optimal] [--json]\n"
    "      triangle strips from the strip tree (thesis 4.4): strips, swaps, vertices sent, saving.\n"
    "  volume iso IN --iso V [-o OUT.ply] [--json] [--close] [--kuhn] [--boundary interior|clamp|linear]\n"
    "             [--threads N] [--model super_spline|trilinear|triquadratic|linear_type6|freudenthal] [--grid G]\n"
    "      iso-surface s = V of the quadratic super spline (thesis 8.3) of a volume (NRRD, VTK legacy\n"
    "      STRUCTURED_POINTS, OpenVDB: --grid G, else 'density' or the first scalar grid): marching\n"
    "      tetrahedra on the type-6 partition with exact roots; --close caps it at the domain\n"
    "      faces (watertight);\n"
    "      --kuhn: a coarser mesh (about 2.4x fewer triangles) on the Kuhn split of the cubes,\n"
    "      with roots of s itself on the edges.\n"
    "      -o writes a binary PLY with vertex normals nx ny nz = -grad s / |grad s|.\n"
    "      --model: a comparison model (8.6.3) instead: marching tetrahedra on the Kuhn split\n"
    "      of the grid cells (sample spacing) at the model's own roots; --boundary: super_spline and\n"
    "      triquadratic only.\n"
    "  volume render IN --iso V [-o OUT.png] [--json] [--eye X,Y,Z] [--target X,Y,Z] [--up X,Y,Z]\n"
    "                [--fov DEG] [--shift X,Y] [--size WxH] [--boundary interior|clamp|linear] [--threads N]\n"
    "                [--model super_spline|trilinear|linear_type6|freudenthal] [--grid G]\n"
    "      exact ray casting of the iso-surface s = V (thesis 8.5), perspective camera\n"
    "      (default: looking at the volume's centre from direction (1, -1.5, 1); --shift: lens shift,\n"
    "      the image window moved right and up by fractions of its height), Phong\n"
    "      headlight; -o writes an 8-bit sRGB PNG. --model: the trilinear caster (central-\n"
    "      difference normals), the linear one on the type-6 partition or the quadratic C0\n"
    "      one on the Freudenthal partition instead.\n"
    "  features IN [-o OUT.ply] [--json] [--pipeline crease|percentile] [--threshold T] [--absolute]\n"
    "           [--refine N] [--closing N] [--opening N] [--prune M] [--boundary-complex]\n"
    "      feature lines (thesis 3.4): threshold, closing/opening, skeletonize, prune; prints counts\n"
    "      of the feature graph. crease (default): N midpoint refinements (default 3), strength\n"
    "      max |curvature| x 1-ring width, creases sharper than T degrees (default 30; --absolute:\n"
    "      strength >= T). percentile: max |curvature| of the mesh at its T-th percentile (default 85).\n"
    "  eval curvature [--json] [--surfaces torus,ellipsoid,cubic,sphere] [--triangulations grid,delaunay]\n"
    "                 [--noise 0,0.5,1,2,3] [--estimators NP,NE,...] [--trials N] [--triangles N] [--seed N]\n"
    "                 [--fit-condition X] [--threads N]\n"
    "      the evaluation of curvature estimators of thesis 3.3: distK, distH, distP of every estimator\n"
    "      against the exact curvature of analytic surfaces, per triangulation and noise level s\n"
    "      (noise up to s * bbox diagonal / 100 along the normal). Defaults: the protocol.\n"
    "      --fit-condition: min reciprocal condition of the CF/QF/QT fits (default 0.1).\n"
    "  hatch IN -o OUT.svg|OUT.pdf [--json] [--eye X,Y,Z] [--target X,Y,Z] [--up X,Y,Z] [--view X,Y,Z]\n"
    "        [--fov DEG] [--ortho] [--ortho-height H] [--width W] [--height H] [--light X,Y,Z]\n"
    "        [--ambient A] [--highlight D] [--cross-threshold D] [--no-cross] [--silhouette-band B]\n"
    "        [--no-silhouettes] [--features] [--stroke-width PX] [--separation S] [--max-length L] [--umbilic U]\n"
    "        [--seed N] [--approach curvature-lines|fishbone] [--edge-length PX] [--spacing PX]\n"
    "        [--c-min C] [--c-max C] [--crease-degrees DEG]\n"
    "        [--filter gaussian|median|none]\n"
    "      line-art drawing (thesis 3.5.1): lines of curvature drawn to a fraction of their length\n"
    "      by Lambert tone (head light unless --light), hidden lines removed, silhouettes, with\n"
    "      --features the feature lines of `features` (defaults); default\n"
    "      camera frames the bounding box from --view (default 1,-1.6,0.9). Default --stroke-width 0:\n"
    "      the width at full darkness is the lines' screen spacing, so the ink matches the tone.\n"
    "      --approach fishbone (thesis 3.5.2): per segmented frame-buffer region ribs of constant\n"
    "      width --stroke-width (default 4) with black portion (1-c)w, c clamped to [--c-min, --c-max]\n"
    "      (0.3, 0.9), bit-reversed order over white bands; cross hatches where c < c-min; regions\n"
    "      also end at creases sharper than --crease-degrees (default 30, 0: off); --filter smooths\n"
    "      the frame buffer's normals, directions and grey first (default gaussian, sigma 1 px).\n"
    "  --version, --help\n"
    "\n"
    "exit status: 0 success, 1 bad input or I/O error, 2 usage error\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace surfvol::cli;
  const std::map<std::string, int (*)(Args)> commands = {
      {"curvature", run_curvature},
      {"glyphs", run_glyphs},
      {"conn", run_conn},
      {"volume", run_volume},
      {"features", run_features},
      {"eval", run_eval},
      {"hatch", run_hatch},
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
