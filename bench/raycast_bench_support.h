// What bench_raycast and raycast_split share: the frame's view and the
// thread's CPU clock.
#pragma once
#include <cmath>
#include <ctime>

#include "surfvol/raycast.h"
#include "surfvol/super_spline.h"
#include "volume_bench_support.h"

namespace bench {

inline double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// The CLI's default view of the volume: its centre from direction (1, -1.5, 1), z up.
inline surfvol::RaycastOptions frame_options(const VolumeCase& c, const surfvol::SuperSpline& s, int threads) {
  surfvol::RaycastOptions o;
  o.iso = c.iso;
  o.threads = threads;
  const surfvol::Vec3 lo = s.domain_min(), hi = s.domain_max();
  const surfvol::Vec3 centre{0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
  const double k = 1.4 * std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) / std::sqrt(4.25);
  o.camera.eye = {centre[0] + k, centre[1] - 1.5 * k, centre[2] + k};
  o.camera.target = centre;
  o.camera.up = {0, 0, 1};
  o.camera.fov_y_degrees = 35;
  return o;
}

}  // namespace bench
