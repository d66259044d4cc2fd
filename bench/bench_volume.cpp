// Benchmark: construction of the quadratic super spline's 65 coefficients
// per cube (thesis Section 8.3; the thesis reports 0.27 µs per cube on a
// 2.8 GHz Xeon, the project's target is >= 20 million cubes per second), the
// min-max structure built from them (Section 8.5), and iso-surface
// extraction (surfvol::isosurface) on the shared volumes and on the
// Marschner–Lobb function sampled at N^3.
//
// Timed, each as the best of --runs runs:
//   single cube   super_spline_cube_coefficients on a 27-sample stencil
//                 (stencils cycle through 4096 random ones, in cache)
//   rows          SuperSpline::row_coefficients over every row of an N^3
//                 volume of random samples (the bulk path), on 1 and on all threads
//   ranges        coefficient_ranges: rows plus the min/max of each cube's 65
//                 coefficients (the min-max structure)
//   isosurface    surfvol::isosurface (min-max structure, marching
//                 tetrahedra, vertices and normals), without caps
// Ray casting: bench_raycast.cpp.
// Not timed: making the volume and the ghost layer (SuperSpline's constructor).
// The header line gives /proc/loadavg: other work on the machine slows the
// multi-threaded rows down first. The CPU columns (process CPU time of the
// best run, all threads) are less sensitive to such load.
//
// Usage: bench_volume [--size N] [--runs R]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "surfvol/errors.h"
#include "surfvol/isosurface.h"
#include "surfvol/super_spline.h"
#include "surfvol/test_signals.h"
#include "volume_bench_support.h"

using bench::best_of;
using bench::Clock;
using bench::seconds_since;
using bench::Timing;

int main(int argc, char** argv) {
  int size = 256, runs = 5;
  if (!bench::parse_size_and_runs(argc, argv, "bench_volume", size, runs)) return 2;
  const int hw = int(std::max(1u, std::thread::hardware_concurrency()));
  std::printf("# bench_volume: super spline coefficients and iso-surfaces\n\n%s, %d hardware threads, %s, %s, "
              "load average %s\n\n",
              bench::cpu_model().c_str(), hw, __VERSION__, BENCH_BUILD, bench::load_average().c_str());

  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 255);

  // Single cube from its stencil.
  std::vector<double> stencils(4096 * 27);
  for (double& x : stencils) x = u(rng);
  const std::size_t single_count = 20'000'000;
  double sink = 0;
  const Timing t_single = best_of(runs, [&] {
    std::array<double, 65> a;
    for (std::size_t n = 0; n < single_count; ++n) {
      surfvol::super_spline_cube_coefficients(std::span<const double, 27>(stencils.data() + 27 * (n & 4095), 27), a);
      sink += a[64];
    }
  });

  // A random N^3 volume; the cost does not depend on the values.
  surfvol::Volume v;
  v.dims = {std::size_t(size), std::size_t(size), std::size_t(size)};
  v.values.resize(v.num_samples());
  for (float& x : v.values) x = float(u(rng));
  const surfvol::SuperSpline spline(v, {surfvol::VolumeBoundary::Clamp});
  const auto n = spline.num_cubes();
  const double cubes = double(n[0]) * n[1] * n[2];
  const std::size_t stride = surfvol::row_buffer_stride(n[0]);
  auto all_rows = [&](int threads) {
    tbb::task_arena arena(threads);
    arena.execute([&] {
      tbb::parallel_for(0, n[1] * n[2], [&](int jk) {
        thread_local std::vector<double> row;
        row.resize(65 * stride);
        spline.row_coefficients(jk % n[1], jk / n[1], row.data(), stride);
      });
    });
  };
  const Timing t_rows1 = best_of(runs, [&] { all_rows(1); });
  const Timing t_rowsN = best_of(runs, [&] { all_rows(hw); });
  const Timing t_ranges1 = best_of(runs, [&] { sink += surfvol::coefficient_ranges(spline, 1).max[0]; });
  const Timing t_rangesN = best_of(runs, [&] { sink += surfvol::coefficient_ranges(spline, hw).max[0]; });

  std::printf("| what | threads | cubes | best time (s) | ns per cube | million cubes/s | CPU ns per cube |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|\n");
  auto row = [&](const char* what, int threads, double count, const Timing& t) {
    std::printf("| %s | %d | %.0f | %.4f | %.2f | %.1f | %.2f |\n", what, threads, count, t.wall, 1e9 * t.wall / count,
                count / t.wall / 1e6, 1e9 * t.cpu / count);
  };
  row("single cube from 27 samples", 1, double(single_count), t_single);
  row("rows of a volume", 1, cubes, t_rows1);
  row("rows of a volume", hw, cubes, t_rowsN);
  row("min-max structure", 1, cubes, t_ranges1);
  row("min-max structure", hw, cubes, t_rangesN);
  std::printf("\nvolume %d^3 (clamp boundary: %d^3 cubes), best of %d runs (checksum %g)\n\n", size, n[0], runs, sink);

  // Iso-surfaces.
  std::vector<bench::VolumeCase> cases;
  try {
    cases = bench::volume_cases(size);
  } catch (const surfvol::Error& e) {
    std::fprintf(stderr, "bench_volume: %s\n", e.what());
    return 1;
  }
  std::printf("| volume | iso | threads | best time (s) | CPU time (s) | triangles | vertices | active cubes |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const bench::VolumeCase& c : cases) {
    const surfvol::SuperSpline s(c.volume, {surfvol::VolumeBoundary::Clamp});
    for (int threads : {1, hw}) {
      surfvol::IsosurfaceOptions o;
      o.iso = c.iso;
      o.threads = threads;
      surfvol::IsosurfaceMesh mesh;
      const Timing t = best_of(runs, [&] { mesh = surfvol::isosurface(s, o); });
      std::printf("| %s (%zu x %zu x %zu) | %g | %d | %.4f | %.4f | %zu | %zu | %zu |\n", c.name.c_str(),
                  c.volume.dims[0], c.volume.dims[1], c.volume.dims[2], c.iso, threads, t.wall, t.cpu,
                  mesh.triangles.size() / 3,
                  mesh.positions.size() / 3, mesh.active_cubes);
      if (threads == hw) break;
    }
  }
  return 0;
}
