// Shared by the line-art benchmarks (bench_lineart, bench_fishbone): their
// command line and the median wall-clock and process CPU seconds of repeated
// runs (the CPU time is the better number on a shared machine).
#pragma once
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <ctime>
#include <functional>
#include <vector>

namespace surfvol::bench {

struct Seconds {
  double wall, cpu;
};

inline Seconds median_seconds(int runs, const std::function<void()>& f) {
  std::vector<double> wall, cpu;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    f();
    cpu.push_back(double(std::clock() - c0) / CLOCKS_PER_SEC);
    wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {wall[wall.size() / 2], cpu[cpu.size() / 2]};
}

// `MESH... [--runs N]` (default 5 runs); false after printing `usage` when no mesh is given.
inline bool parse_arguments(int argc, char** argv, const char* usage, int& runs, std::vector<std::string>& meshes) {
  runs = 5;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--runs") && i + 1 < argc)
      runs = std::max(1, std::atoi(argv[++i]));
    else
      meshes.emplace_back(argv[i]);
  }
  if (meshes.empty()) std::fprintf(stderr, "usage: %s\n", usage);
  return !meshes.empty();
}

}  // namespace surfvol::bench
