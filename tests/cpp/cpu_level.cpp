// Prints which of the ray casters' clones (SURFVOL_RAY_CLONES) this CPU runs:
// x86-64-v4, x86-64-v3 or default, by the checks GCC's clone resolver makes.
#include <cstdio>

int main() {
  __builtin_cpu_init();
  const char* level = __builtin_cpu_supports("x86-64-v4")   ? "x86-64-v4"
                      : __builtin_cpu_supports("x86-64-v3") ? "x86-64-v3"
                                                            : "default";
  std::puts(level);
  return 0;
}
