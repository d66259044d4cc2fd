// Benchmark: construction of the quadratic super spline's 65 coefficients
// per cube (thesis Section 8.3; the thesis reports 0.27 µs per cube on a
// 2.8 GHz Xeon, the project's target is >= 20 million cubes per second) and
// the min-max structure built from them (Section 8.5).
//
// Timed, each as the best of --runs runs:
//   single cube   super_spline_cube_coefficients on a 27-sample stencil
//                 (stencils cycle through 4096 random ones, in cache)
//   rows          SuperSpline::row_coefficients over every row of an N^3
//                 volume of random samples (the bulk path), on 1 and on all threads
//   ranges        coefficient_ranges: rows plus the min/max of each cube's 65
//                 coefficients (the min-max structure)
// Not timed: making the volume and the ghost layer (SuperSpline's constructor).
//
// Usage: bench_volume [--size N] [--runs R]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "surfvol/super_spline.h"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

template <class Fn>
double best_of(int runs, Fn&& fn) {
  double best = 1e300;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = Clock::now();
    fn();
    best = std::min(best, seconds_since(t0));
  }
  return best;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

}  // namespace

int main(int argc, char** argv) {
  int size = 256, runs = 5;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--size") size = std::atoi(argv[i + 1]);
    else if (a == "--runs") runs = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: bench_volume [--size N] [--runs R]\n");
      return 2;
    }
  }
  if (size < 3 || runs < 1) {
    std::fprintf(stderr, "bench_volume: --size must be >= 3 and --runs >= 1\n");
    return 2;
  }
  const int hw = int(std::max(1u, std::thread::hardware_concurrency()));
  std::printf("# bench_volume: super spline coefficients\n\n%s, %d hardware threads, %s, %s\n\n", cpu_model().c_str(), hw,
              __VERSION__, BENCH_BUILD);

  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 255);

  // Single cube from its stencil.
  std::vector<double> stencils(4096 * 27);
  for (double& x : stencils) x = u(rng);
  const std::size_t single_count = 20'000'000;
  double sink = 0;
  const double t_single = best_of(runs, [&] {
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
  const double t_rows1 = best_of(runs, [&] { all_rows(1); });
  const double t_rowsN = best_of(runs, [&] { all_rows(hw); });
  const double t_ranges1 = best_of(runs, [&] { sink += surfvol::coefficient_ranges(spline, 1).max[0]; });
  const double t_rangesN = best_of(runs, [&] { sink += surfvol::coefficient_ranges(spline, hw).max[0]; });

  std::printf("| what | threads | cubes | best time (s) | ns per cube | million cubes/s |\n");
  std::printf("|---|---:|---:|---:|---:|---:|\n");
  auto row = [&](const char* what, int threads, double count, double t) {
    std::printf("| %s | %d | %.0f | %.4f | %.2f | %.1f |\n", what, threads, count, t, 1e9 * t / count, count / t / 1e6);
  };
  row("single cube from 27 samples", 1, double(single_count), t_single);
  row("rows of a volume", 1, cubes, t_rows1);
  row("rows of a volume", hw, cubes, t_rowsN);
  row("min-max structure", 1, cubes, t_ranges1);
  row("min-max structure", hw, cubes, t_rangesN);
  std::printf("\nvolume %d^3 (clamp boundary: %d^3 cubes), best of %d runs (checksum %g)\n", size, n[0], runs, sink);
  return 0;
}
