// Timings of line-art approach 2, fishbone hatching (docs/lineart.md): per
// mesh the phases curvature (vertex_curvature), crease patches, enhanced frame
// buffer and fishbone_hatching (segmentation, backbones, ribs, cross hatches,
// silhouettes) with default options for the default camera at 1920x1080,
// median of `runs`, and their sum: the whole of approach 2 for one view of a
// new mesh (the target: under 2 s for 100k triangles).
//
//   bench_fishbone MESH... [--runs N]     MESH: a mesh file or torus:TRIANGLES
//                                          (R = 1, r = 0.4, grid 5:2)
//
// Build (no CMake target needed; the core and its dependencies are enough):
//   g++ -std=c++20 -O3 -DNDEBUG -I native/include -I tests/cpp bench/bench_fishbone.cpp \
//       build/host/native/libsurfvol_core.a -lOpenMeshCore -ltbb -o build/bench_fishbone
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench_timing.h"
#include "surfaces.h"
#include "surfvol/curvature.h"
#include "surfvol/fishbone_hatching.h"
#include "surfvol/frame_buffer.h"
#include "surfvol/mesh.h"

using namespace surfvol;
using bench::median_seconds;
using bench::Seconds;

namespace {

// A file, or "torus:N": a torus grid of nu x nv cells (nu = 2.5 nv) with about N triangles.
Mesh load(const std::string& spec) {
  if (spec.rfind("torus:", 0) != 0) return read_mesh(spec);
  const double triangles = std::atof(spec.c_str() + 6);
  const int nv = std::max(3, int(std::lround(std::sqrt(triangles / 5)))), nu = int(std::lround(triangles / (2.0 * nv)));
  return test::torus(1, 0.4, nu, nv).mesh;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 0;
  std::vector<std::string> meshes;
  if (!bench::parse_arguments(argc, argv, "bench_fishbone MESH... [--runs N]   (MESH: file or torus:TRIANGLES)", runs, meshes)) return 2;
  std::printf("wall / CPU seconds, median of %d runs, 1920x1080\n", runs);
  std::printf("| mesh | triangles | curvature s | crease patches s | frame buffer s | fishbone s | total s | regions | strokes | points |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const std::string& spec : meshes) {
    const Mesh mesh = load(spec);
    CurvatureResult c;
    const Seconds t_curvature = median_seconds(runs, [&] { c = vertex_curvature(mesh.view(), {}); });
    FishboneOptions o;
    const Seconds t_patches = median_seconds(runs, [&] { o.face_patches = crease_patches(mesh.view()); });
    FrameBufferOptions fo;
    fo.camera = frame_bounding_box(mesh.view(), 1920, 1080);
    FrameBuffer fb;
    const Seconds t_fb = median_seconds(runs, [&] { fb = render_frame_buffer(mesh.view(), c, fo); });
    FishboneResult r;
    const Seconds t_fish = median_seconds(runs, [&] { r = fishbone_hatching(fb, fo.camera, o); });
    const std::string name = spec.substr(spec.find_last_of('/') + 1);
    std::printf("| %s | %zu | %.3f / %.3f | %.3f / %.3f | %.3f / %.3f | %.3f / %.3f | %.3f / %.3f | %d | %zu | %zu |\n",
                name.c_str(), mesh.view().num_triangles(), t_curvature.wall, t_curvature.cpu, t_patches.wall,
                t_patches.cpu, t_fb.wall, t_fb.cpu, t_fish.wall, t_fish.cpu,
                t_curvature.wall + t_patches.wall + t_fb.wall + t_fish.wall,
                t_curvature.cpu + t_patches.cpu + t_fb.cpu + t_fish.cpu, r.num_regions, r.drawing.size(),
                r.drawing.num_points());
  }
  return 0;
}
