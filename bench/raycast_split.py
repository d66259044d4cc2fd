"""Where the ray casters' frame time goes: traversal against the work per visited cube or cell.

Copies the working tree's tracked files (git ls-files: add new files first) to a scratch directory,
adds three hooks to each ray caster there (never to the real sources), builds
bench/raycast_split.cpp against that copy and runs it:

    /usr/bin/python3 bench/raycast_split.py [--size N] [--scratch DIR]

The hooks: each cast takes a ray number; a recording frame stores the cube or cell where each ray
hits; a replaying frame returns from every visit at once, true at the recorded cube or cell, so
rays traverse exactly as far as in a normal frame without doing the work inside. The copy is
otherwise identical, but its code layout differs from the real build's by the hooks: compare the
two casters within one run, not its times with bench_raycast's.
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

HOOKS = """
namespace surfvol::split {
extern int mode;  // 0: normal, 1: record, 2: replay (bench/raycast_split.cpp)
extern std::size_t spline_ray, trilinear_ray;
extern std::vector<std::size_t> spline_hits, trilinear_hits;
}  // namespace surfvol::split
"""

START = "  double g0[3], gd[3], t_in, t_out;\n"  # the first line of both casters' cast_in


def numbering(which):
    return (f"  const std::size_t ray = split::{which}_ray++;\n"
            f"  if (split::mode == 1) {{\n"
            f"    if (split::{which}_hits.size() <= ray) split::{which}_hits.resize(ray + 1);\n"
            f"    split::{which}_hits[ray] = SIZE_MAX;\n"
            f"  }}\n")


def replace_once(text, old, new, path):
    if text.count(old) != 1:
        sys.exit(f"raycast_split.py: {path} has changed: expected exactly one {old.strip()!r}")
    return text.replace(old, new)


def instrument(tree):
    cell_key = "std::size_t(c[0]) + 65536 * (std::size_t(c[1]) + 65536 * std::size_t(c[2]))"
    for name, which, visit, key, found in [
        ("raycast.cpp", "spline",
         "  auto in_cube = [&](const std::array<int, 3>& c, std::size_t cube, double t_a, double t_b)"
         " SURFVOL_INLINE {\n",
         "cube", "      if (tau < 0) return false;\n"),
        ("raycast_trilinear.cpp", "trilinear",
         "  auto in_cell = [&](const int* c, double t_a, double t_b) SURFVOL_INLINE {\n",
         cell_key, "    if (tau < 0) return false;\n"),
    ]:
        path = os.path.join(tree, "native", "src", "volume", name)
        with open(path) as f:
            text = f.read()
        text = replace_once(text, '#include "volume/ray_traversal.h"\n',
                            '#include "volume/ray_traversal.h"\n#include <cstdint>\n#include <vector>\n' + HOOKS, path)
        text = replace_once(text, START, numbering(which) + START, path)
        text = replace_once(text, visit, visit + f"    if (split::mode == 2) return {key} == split::{which}_hits[ray];\n",
                            path)
        text = replace_once(text, found, found + f"    if (split::mode == 1) split::{which}_hits[ray] = {key};\n", path)
        with open(path, "w") as f:
            f.write(text)
    with open(os.path.join(tree, "bench", "CMakeLists.txt"), "a") as f:
        f.write("\nadd_executable(raycast_split raycast_split.cpp)\n"
                "target_link_libraries(raycast_split PRIVATE surfvol_core)\n"
                "target_compile_options(raycast_split PRIVATE -Wall -Wextra -O3)\n"
                "target_compile_definitions(raycast_split PRIVATE ${SURFVOL_BENCH_DEFINITIONS})\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=256, help="Marschner-Lobb size (default 256)")
    parser.add_argument("--scratch", help="scratch directory (default: a new temporary one, removed afterwards)")
    args = parser.parse_args()
    scratch = args.scratch or tempfile.mkdtemp(prefix="surfvol-split-")
    tree = os.path.join(scratch, "surfvol")
    try:
        if os.path.exists(tree):
            shutil.rmtree(tree)
        files = subprocess.run(["git", "-C", ROOT, "ls-files", "-z"], check=True, capture_output=True).stdout
        for rel in files.decode().split("\0"):
            if rel and os.path.isfile(os.path.join(ROOT, rel)):
                os.makedirs(os.path.dirname(os.path.join(tree, rel)), exist_ok=True)
                shutil.copy2(os.path.join(ROOT, rel), os.path.join(tree, rel))
        # The benchmarks read ../shared/data next to the source tree.
        shared = os.path.join(scratch, "shared")
        if not os.path.exists(shared):
            os.symlink(os.path.join(os.path.dirname(ROOT), "shared"), shared)
        instrument(tree)
        build = os.path.join(scratch, "build")
        subprocess.run(["cmake", "-S", tree, "-B", build, "-DCMAKE_BUILD_TYPE=Release", "-DSURFVOL_BUILD_BENCH=ON",
                        "-DSURFVOL_BUILD_PYTHON=OFF", "-DSURFVOL_BUILD_TESTS=OFF"], check=True, stdout=subprocess.DEVNULL)
        subprocess.run(["cmake", "--build", build, "--target", "raycast_split", "-j", str(os.cpu_count() or 1)],
                       check=True, stdout=subprocess.DEVNULL)
        subprocess.run([os.path.join(build, "bench", "raycast_split"), str(args.size)], check=True)
    finally:
        if not args.scratch:
            shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
