#!/usr/bin/env bash
# Installs everything surfvol needs on Debian 12 from Debian's packages.
# Safe to run again: apt-get runs only when a package is missing.
# --bench also installs what only the benchmarks need (make bench).
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev libopenmesh-dev libtbb-dev nlohmann-json3-dev pybind11-dev python3-dev zlib1g-dev libopenvdb-dev
  libgtest-dev libbenchmark-dev libcgal-dev libdraco-dev libmeshoptimizer-dev valgrind
  python3-numpy python3-pytest python3-matplotlib
  blender xvfb xauth libgl1-mesa-dri debootstrap
  poppler-utils
)
# Benchmark-only peers: VTK's flying edges (bench/bench_flying_edges.cpp).
BENCH_PACKAGES=(libvtk9-dev)
if [ "${1:-}" = "--bench" ]; then PACKAGES+=("${BENCH_PACKAGES[@]}"); fi

sudo_if_needed() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
sudo_if_needed apt-get update -q
sudo_if_needed env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
