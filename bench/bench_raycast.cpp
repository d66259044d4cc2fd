// Benchmark: 512 x 512 iso-surface frames (thesis Section 8.5; the thesis
// reports 2-12 s per frame of 256^3 volumes, the project's targets are
// < 0.3 s and "no slower than the trilinear ray caster"): the exact super
// spline ray caster (SuperSplineRaycaster) beside the trilinear one
// (TrilinearRaycaster: same two-level min-max skipping, DDA, tiles, threads;
// central-difference normals) on the shared volumes and Marschner-Lobb N^3,
// camera at the volume's centre from direction (1, -1.5, 1) as the CLI's
// default. Building the min-max structure is timed separately (once per
// volume, for every iso-value). Each frame time is the best of --runs runs,
// with the process CPU time (all threads) of that run.
//
// Usage: bench_raycast [--size N] [--runs R] [--pairs P] [--dump DIR] [--only NAME]
//   --only NAME times only the volumes whose name starts with NAME.
//   --pairs P then renders P interleaved 1-thread frame pairs per volume
//   (spline, trilinear, spline, ...; thread CPU time) and reports the best
//   of each and the median of the P per-pair ratios: this machine has slow
//   phases of seconds to minutes, which the interleaving shares between the
//   two casters, so the pair ratios are the steadier comparison.
//   --dump DIR writes each frame's depth and normals (float32, row-major) as
//   DIR/<volume>-<model>-{depth,normals}.f32, to compare images before and
//   after a change.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "raycast_bench_support.h"

namespace {

void dump(const std::string& path, const std::vector<float>& v) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(float)));
  if (!out) std::fprintf(stderr, "bench_raycast: cannot write %s\n", path.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  int size = 256, runs = 5, pairs = 0;
  std::string dump_dir, only;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--dump" && i + 1 < argc) dump_dir = argv[++i];
    else if (std::string(argv[i]) == "--only" && i + 1 < argc) only = argv[++i];
    else if (std::string(argv[i]) == "--pairs" && i + 1 < argc) pairs = std::atoi(argv[++i]);
    else rest.push_back(argv[i]);
  }
  if (!bench::parse_size_and_runs(int(rest.size()), rest.data(), "bench_raycast [--pairs P] [--dump DIR] [--only NAME]", size,
                                  runs))
    return 2;
  const int hw = int(std::max(1u, std::thread::hardware_concurrency()));
  std::printf("# bench_raycast: 512 x 512 iso-surface frames\n\n%s, %d hardware threads, %s, %s, load average %s\n\n",
              bench::cpu_model().c_str(), hw, __VERSION__, BENCH_BUILD, bench::load_average().c_str());
  std::vector<bench::VolumeCase> cases;
  try {
    cases = bench::volume_cases(size);
  } catch (const surfvol::Error& e) {
    std::fprintf(stderr, "bench_raycast: %s\n", e.what());
    return 1;
  }
  std::printf(
      "| volume | iso | model | threads | min-max structure (s) | 512 x 512 frame, best (s) | CPU (s) | pixels hit "
      "|\n");
  std::printf("|---|---:|---|---:|---:|---:|---:|---:|\n");
  for (const bench::VolumeCase& c : cases) {
    if (c.name.rfind(only, 0) != 0) continue;
    const surfvol::SuperSpline s(c.volume, {surfvol::VolumeBoundary::Clamp});
    const surfvol::Trilinear trilinear(c.volume, surfvol::TrilinearGradient::CentralDifferences);
    for (int model = 0; model < 2; ++model)
      for (int threads : {1, hw}) {
        const auto t0 = bench::Clock::now();
        std::unique_ptr<surfvol::SuperSplineRaycaster> spline_caster;
        std::unique_ptr<surfvol::TrilinearRaycaster> trilinear_caster;
        if (model == 0) spline_caster = std::make_unique<surfvol::SuperSplineRaycaster>(s, threads);
        else trilinear_caster = std::make_unique<surfvol::TrilinearRaycaster>(trilinear, threads);
        const double t_build = bench::seconds_since(t0);
        const surfvol::RaycastOptions o = bench::frame_options(c, s, threads);
        surfvol::RaycastImage image;
        const bench::Timing t =
            bench::best_of(runs, [&] { image = model == 0 ? spline_caster->render(o) : trilinear_caster->render(o); });
        const char* model_name = model == 0 ? "super spline" : "trilinear";
        std::printf("| %s | %g | %s | %d | %.4f | %.4f | %.4f | %zu |\n", c.name.c_str(), c.iso, model_name, threads,
                    t_build, t.wall, t.cpu, image.hits);
        std::fflush(stdout);
        if (!dump_dir.empty() && threads == 1) {
          std::string stem = dump_dir + "/" + c.name.substr(0, c.name.find_first_of(" .")) + "-" +
                             (model == 0 ? "spline" : "trilinear");
          dump(stem + "-depth.f32", image.depth);
          dump(stem + "-normals.f32", image.normals);
        }
        if (threads == hw) break;
      }
  }
  if (pairs < 1) return 0;
  std::printf("\nInterleaved 1-thread frames, %d pairs per volume (thread CPU time), load average %s:\n\n", pairs,
              bench::load_average().c_str());
  std::printf("| volume | super spline, best (s) | trilinear, best (s) | ratio of bests | median pair ratio | pair ratios "
              "(min-max) |\n|---|---:|---:|---:|---:|---|\n");
  for (const bench::VolumeCase& c : cases) {
    if (c.name.rfind(only, 0) != 0) continue;
    const surfvol::SuperSpline s(c.volume, {surfvol::VolumeBoundary::Clamp});
    const surfvol::Trilinear trilinear(c.volume, surfvol::TrilinearGradient::CentralDifferences);
    const surfvol::SuperSplineRaycaster spline_caster(s);
    const surfvol::TrilinearRaycaster trilinear_caster(trilinear);
    const surfvol::RaycastOptions o = bench::frame_options(c, s, 1);
    std::vector<double> spline_times, trilinear_times, ratios;
    for (int p = 0; p < pairs; ++p) {
      const double t0 = bench::thread_cpu_seconds();
      spline_caster.render(o);
      const double t1 = bench::thread_cpu_seconds();
      trilinear_caster.render(o);
      const double t2 = bench::thread_cpu_seconds();
      spline_times.push_back(t1 - t0);
      trilinear_times.push_back(t2 - t1);
      ratios.push_back((t1 - t0) / (t2 - t1));
    }
    std::sort(ratios.begin(), ratios.end());
    const double best_spline = *std::min_element(spline_times.begin(), spline_times.end());
    const double best_trilinear = *std::min_element(trilinear_times.begin(), trilinear_times.end());
    std::printf("| %s | %.4f | %.4f | %.3f | %.3f | %.2f-%.2f |\n", c.name.c_str(), best_spline, best_trilinear,
                best_spline / best_trilinear, ratios[ratios.size() / 2], ratios.front(), ratios.back());
    std::fflush(stdout);
  }
  return 0;
}
