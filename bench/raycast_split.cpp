// The split of a 1-thread frame into the traversal (everything but the
// cube or cell work: rays, clipping, the two-level DDA over the min-max
// structure, the image loop) and the work per visited cube or cell, for the
// super spline and trilinear ray casters on the bench_raycast volumes and
// view. Built only by bench/raycast_split.py, against a copy of the sources
// with three hooks in each caster (see there): a recording frame notes the
// cube or cell where each ray hits; a replaying frame visits the same cubes
// or cells but does no work in them and stops each ray where it hit.
// Traversal = replaying frame; work = normal frame - replaying frame (best
// of 11 interleaved frames each).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "raycast_bench_support.h"

namespace surfvol::split {
int mode;  // 0: normal, 1: record the hit cell of each ray, 2: replay
std::size_t spline_ray, trilinear_ray;
std::vector<std::size_t> spline_hits, trilinear_hits;
}  // namespace surfvol::split

int main(int argc, char** argv) {
  namespace split = surfvol::split;
  const int size = argc > 1 ? std::atoi(argv[1]) : 256;
  std::printf("| volume | spline frame (s) | traversal (s) | cube work (s) | trilinear frame (s) | traversal (s) | cell work "
              "(s) | frame ratio | traversal ratio | work ratio |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const bench::VolumeCase& c : bench::volume_cases(size)) {
    const surfvol::SuperSpline s(c.volume, {surfvol::VolumeBoundary::Clamp});
    const surfvol::Trilinear trilinear(c.volume, surfvol::TrilinearGradient::CentralDifferences);
    const surfvol::SuperSplineRaycaster spline_caster(s, 1);
    const surfvol::TrilinearRaycaster trilinear_caster(trilinear, 1);
    const surfvol::RaycastOptions o = bench::frame_options(c, s, 1);  // bench_raycast's view
    split::mode = 1;
    split::spline_ray = split::trilinear_ray = 0;
    spline_caster.render(o);
    trilinear_caster.render(o);
    double best[4] = {1e300, 1e300, 1e300, 1e300};  // spline normal, replay; trilinear normal, replay
    for (int run = 0; run < 11; ++run)
      for (int v = 0; v < 4; ++v) {
        split::mode = v % 2 == 0 ? 0 : 2;
        split::spline_ray = split::trilinear_ray = 0;
        const double t0 = bench::thread_cpu_seconds();
        if (v < 2) spline_caster.render(o);
        else trilinear_caster.render(o);
        best[v] = std::min(best[v], bench::thread_cpu_seconds() - t0);
      }
    const double spline_work = best[0] - best[1], trilinear_work = best[2] - best[3];
    std::printf("| %s | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f | %.3f | %.3f | %.3f |\n", c.name.c_str(), best[0], best[1],
                spline_work, best[2], best[3], trilinear_work, best[0] / best[2], best[1] / best[3],
                spline_work / trilinear_work);
    std::fflush(stdout);
  }
  return 0;
}
