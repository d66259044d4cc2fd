// Timings of line-art approach 1 (docs/lineart.md): per mesh, the phases
// curvature, curvature_lines (precomputation, once per mesh) and
// hatch_curvature_lines (per view: depth buffer, tone mapping, silhouettes)
// at 1920x1080, median of `runs`.
//
//   bench_lineart MESH... [--runs N]
//
// Build (no CMake target needed; the core and its dependencies are enough):
//   g++ -std=c++20 -O3 -DNDEBUG -I native/include bench/bench_lineart.cpp \
//       build/host/native/libsurfvol_core.a -lOpenMeshCore -ltbb -o build/bench_lineart
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "surfvol/curvature.h"
#include "surfvol/curvature_lines.h"
#include "surfvol/mesh.h"
#include "bench_timing.h"

using namespace surfvol;

using bench::median_seconds;
using bench::Seconds;

int main(int argc, char** argv) {
  int runs = 0;
  std::vector<std::string> meshes;
  if (!bench::parse_arguments(argc, argv, "bench_lineart MESH... [--runs N]", runs, meshes)) return 2;
  std::printf("wall / CPU seconds, median of %d runs\n", runs);
  std::printf("| mesh | triangles | curvature s | lines s | lines (max/min) | points | hatch 1920x1080 s | strokes |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const std::string& path : meshes) {
    const Mesh mesh = read_mesh(path);
    CurvatureResult c;
    const Seconds t_curvature = median_seconds(runs, [&] { c = vertex_curvature(mesh.view(), {}); });
    CurvatureLines lines;
    const Seconds t_lines = median_seconds(runs, [&] { lines = curvature_lines(mesh.view(), c); });
    HatchOptions o;
    o.camera = frame_bounding_box(mesh.view(), 1920, 1080);
    Drawing d;
    const Seconds t_hatch = median_seconds(runs, [&] { d = hatch_curvature_lines(mesh.view(), lines, o); });
    const auto max_lines = std::count(lines.family.begin(), lines.family.end(), LineFamily::Max);
    const std::string name = path.substr(path.find_last_of('/') + 1);
    std::printf("| %s | %zu | %.3f / %.3f | %.3f / %.3f | %zu (%td/%td) | %zu | %.3f / %.3f | %zu |\n", name.c_str(),
                mesh.view().num_triangles(), t_curvature.wall, t_curvature.cpu, t_lines.wall, t_lines.cpu,
                lines.size(), max_lines, std::ptrdiff_t(lines.size()) - max_lines, lines.lines.num_points(),
                t_hatch.wall, t_hatch.cpu, d.size());
  }
  return 0;
}
