// What the volume benchmarks share: best-of-R timing with process CPU time,
// the machine line, and the --size N --runs R command line.
#pragma once
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "surfvol/errors.h"
#include "surfvol/test_signals.h"
#include "surfvol/volume.h"

namespace bench {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

inline double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// Best wall time of `runs` runs, and the CPU time (all threads) of that run.
struct Timing {
  double wall = 1e300, cpu = 0;
};

template <class Fn>
Timing best_of(int runs, Fn&& fn) {
  Timing best;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = Clock::now();
    const double c0 = process_cpu_seconds();
    fn();
    const double wall = seconds_since(t0), cpu = process_cpu_seconds() - c0;
    if (wall < best.wall) best = {wall, cpu};
  }
  return best;
}

inline std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

inline std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

// --size N (>= 3) and --runs R (>= 1) into size and runs; false (after a
// message naming `program`) for anything else.
inline bool parse_size_and_runs(int argc, char** argv, const char* program, int& size, int& runs) {
  for (int i = 1; i < argc; i += 2) {
    const std::string a = argv[i];
    if (i + 1 < argc && a == "--size") size = std::atoi(argv[i + 1]);
    else if (i + 1 < argc && a == "--runs") runs = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: %s [--size N] [--runs R]\n", program);
      return false;
    }
  }
  if (size < 3 || runs < 1) {
    std::fprintf(stderr, "%s: --size must be >= 3 and --runs >= 1\n", program);
    return false;
  }
  return true;
}

// The benchmark volumes: the shared ironProt, neghip and hydrogen at the
// iso-values of docs/volume.md, and Marschner-Lobb sampled at size^3, iso 1/2.
// Throws surfvol::Error when a shared file is missing or bad.
struct VolumeCase {
  std::string name;
  surfvol::Volume volume;
  double iso;
};
inline std::vector<VolumeCase> volume_cases(int size) {
  std::vector<VolumeCase> cases;
  for (const auto& [file, iso] : {std::pair<const char*, double>{"ironProt.nrrd", 128.5}, {"neghip.nrrd", 64.5},
                                  {"hydrogen.nrrd", 0.05}})
    cases.push_back({file, surfvol::read_volume(std::string(SURFVOL_SHARED_DATA) + "/volumes/" + file), iso});
  cases.push_back({"Marschner-Lobb " + std::to_string(size) + "^3", surfvol::marschner_lobb_volume(size), 0.5});
  return cases;
}

}  // namespace bench
