// Benchmark: iso-surface extraction by surfvol beside VTK's flying edges
// (vtkFlyingEdges3D, Schroeder et al. 2015; Debian's libvtk9-dev), on the
// shared volumes and the Marschner–Lobb function sampled at N^3, same
// iso-values. Flying edges is marching cubes on the trilinear model (linear
// interpolation on the grid edges), with gradient normals here, so the
// fair neighbour is surfvol's trilinear-model iso-surface (marching
// tetrahedra on the Kuhn split with the model's roots, no empty-space
// skipping); the super spline row shows what the quadratic model costs.
//
// Timed, each the best of --runs runs, on 1 thread and on all threads
// (VTK: vtkSMPTools::Initialize(threads) with the backend Debian built):
//   vtk flying edges  vtkFlyingEdges3D::Update() with normals, from a
//                     vtkImageData of the float samples (made once)
//   surfvol trilinear surfvol::isosurface(Trilinear), vertices and normals
//   surfvol spline    surfvol::isosurface(SuperSpline, clamp), no caps
// Not timed: reading the files, building the models.
//
// Every method allocates its output afresh in each run. glibc hands large
// blocks back to the kernel on free and raises its mmap threshold only after
// the first such free, so by default the first runs of a process pay page
// faults for their output that later runs do not: VTK's 1-thread flying
// edges, timed first, took 3.5 times the CPU time of its 2-thread runs
// (2026-12-24). This benchmark therefore keeps freed memory in the heap
// (mallopt below): every run after the first reuses it, and the table times
// the extraction rather than the first touch of the output pages.
// --default-malloc leaves glibc's defaults: every run then pays the first
// touch of its output, as a single extraction in a user's process does.
//
// Usage: bench_flying_edges [--size N] [--runs R] [--default-malloc]
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "surfvol/errors.h"
#include "surfvol/isosurface.h"
#include "surfvol/test_signals.h"
#include "volume_bench_support.h"
#include "vtk_flying_edges.h"

namespace {

using bench::best_of;
using bench::Timing;

struct Case {
  std::string name;
  surfvol::Volume volume;
  double iso;
};

void row(const Case& c, const char* method, int threads, const Timing& t, std::size_t triangles, std::size_t vertices) {
  std::printf("| %s (%zu x %zu x %zu) | %g | %s | %d | %.4f | %.4f | %zu | %zu |\n", c.name.c_str(), c.volume.dims[0],
              c.volume.dims[1], c.volume.dims[2], c.iso, method, threads, t.wall, t.cpu, triangles, vertices);
}

}  // namespace

int main(int argc, char** argv) {
  int size = 256, runs = 5;
  bool default_malloc = false;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--default-malloc") default_malloc = true;
    else rest.push_back(argv[i]);
  }
  if (!bench::parse_size_and_runs(int(rest.size()), rest.data(), "bench_flying_edges [--default-malloc]", size, runs))
    return 2;
  if (!default_malloc && (!mallopt(M_MMAP_MAX, 0) || !mallopt(M_TRIM_THRESHOLD, INT_MAX))) {
    std::fprintf(stderr, "bench_flying_edges: mallopt failed\n");
    return 1;
  }
  const int hw = int(std::max(1u, std::thread::hardware_concurrency()));
  std::printf("# bench_flying_edges: surfvol iso-surfaces beside vtkFlyingEdges3D\n\n%s, %d hardware threads, %s, "
              "%s, VTK SMP backend %s, %s, load average %s\n\n",
              bench::cpu_model().c_str(), hw, __VERSION__, BENCH_BUILD, FlyingEdges::backend().c_str(),
              default_malloc ? "glibc's default malloc" : "freed memory kept in the heap", bench::load_average().c_str());

  std::vector<Case> cases;
  for (const auto& [file, iso] : {std::pair{"ironProt.nrrd", 128.5}, {"neghip.nrrd", 64.5}, {"hydrogen.nrrd", 0.05}}) {
    try {
      cases.push_back({file, surfvol::read_volume(std::string(SURFVOL_SHARED_DATA) + "/volumes/" + file), iso});
    } catch (const surfvol::Error& e) {
      std::fprintf(stderr, "bench_flying_edges: %s\n", e.what());
      return 1;
    }
  }
  cases.push_back({"Marschner-Lobb " + std::to_string(size) + "^3", surfvol::marschner_lobb_volume(size), 0.5});

  std::printf("| volume | iso | method | threads | best time (s) | CPU time (s) | triangles | vertices |\n");
  std::printf("|---|---:|---|---:|---:|---:|---:|---:|\n");
  for (const Case& c : cases) {
    FlyingEdges flying(c.volume.dims, c.volume.spacing, c.volume.origin, c.volume.values.data());
    const surfvol::Trilinear trilinear(c.volume);
    const surfvol::SuperSpline spline(c.volume, {surfvol::VolumeBoundary::Clamp});
    for (int threads : {1, hw}) {
      FlyingEdgesRun fe;
      const Timing tv = best_of(runs, [&] { fe = flying.run(c.iso, threads); });
      row(c, "vtk flying edges", threads, tv, fe.triangles, fe.vertices);
      surfvol::IsosurfaceOptions o;
      o.iso = c.iso;
      o.threads = threads;
      surfvol::IsosurfaceMesh mesh;
      const Timing tt = best_of(runs, [&] { mesh = surfvol::isosurface(trilinear, o); });
      row(c, "surfvol trilinear", threads, tt, mesh.triangles.size() / 3, mesh.positions.size() / 3);
      const Timing ts = best_of(runs, [&] { mesh = surfvol::isosurface(spline, o); });
      row(c, "surfvol super spline", threads, ts, mesh.triangles.size() / 3, mesh.positions.size() / 3);
      if (threads == hw) break;
    }
  }
  return 0;
}
