# surfvol. The README's two commands are `make demo` and `make test`.
#
#   make demo    install packages, build, render the demo scene (build/demo/)
#   make test    everything CI runs: C++ (ctest), Python (pytest) and Blender
#                tests on Debian 12's Blender 3.4 and on Debian 13's Blender
#                4.3 (in a chroot made by tools/chroot.sh)
SHELL := /bin/bash
.SHELLFLAGS := -euo pipefail -c
JOBS ?= $(shell nproc)
# The interpreter of Debian's blender, not whatever python3 is first on PATH.
PYTHON ?= /usr/bin/python3
HOST_BUILD := build/host
TRIXIE_BUILD := build/trixie
DIST := dist
CHROOT ?= /var/lib/surfvol/trixie
export SURFVOL_CHROOT := $(CHROOT)
BLENDER_TEST = blender --background --factory-startup --python-exit-code 1 --python tests/blender/run_in_blender.py --

.PHONY: all setup build test test-cpp test-python test-blender chroot build-trixie test-trixie package demo bench clean
all: build

setup:
	tools/setup.sh

build: setup
	mkdir -p build
	cmake -S . -B $(HOST_BUILD) -DSURFVOL_PYTHON=$(PYTHON) > $(HOST_BUILD).cmake.log 2>&1 || { cat $(HOST_BUILD).cmake.log; exit 1; }
	cmake --build $(HOST_BUILD) -j$(JOBS)

test-cpp: build
	cd $(HOST_BUILD) && ctest --output-on-failure -j$(JOBS)

test-python: build
	SURFVOL_BUILD=$(HOST_BUILD) $(PYTHON) -m pytest -q tests/python

chroot: setup
	tools/chroot.sh create

# The module for Blender 4.3's Python 3.13, built and unit-tested inside the chroot.
build-trixie: chroot
	tools/chroot.sh run bash -c 'cmake -S . -B $(TRIXIE_BUILD) -DSURFVOL_PYTHON=/usr/bin/python3 > /dev/null && cmake --build $(TRIXIE_BUILD) -j$(JOBS)'

test-trixie: build-trixie
	tools/chroot.sh run bash -c 'cd $(TRIXIE_BUILD) && ctest --output-on-failure -j$(JOBS)'
	tools/chroot.sh run env SURFVOL_BUILD=$(TRIXIE_BUILD) python3 -m pytest -q tests/python

# Add-on zips (legacy for 3.4, extension for 4.2+) carrying both module builds.
package: build build-trixie
	$(PYTHON) tools/package_addon.py --build $(HOST_BUILD) --build $(TRIXIE_BUILD):$(CHROOT) --out $(DIST)

test-blender: package
	SURFVOL_DIST=$(abspath $(DIST)) $(BLENDER_TEST) tests/blender -q
	tools/chroot.sh run env SURFVOL_DIST=$(abspath $(DIST)) $(BLENDER_TEST) tests/blender -q

test: test-cpp test-python test-trixie test-blender

demo: build
	$(PYTHON) tools/package_addon.py --build $(HOST_BUILD) --out build/demo/dist
	blender --background --factory-startup --python-exit-code 1 --python blend_examples/curvature_demo.py -- \
	  --addon build/demo/dist/surfvol_blender.zip --out build/demo
	@echo "demo: wrote build/demo/curvature_demo.blend and build/demo/curvature_demo.png"

bench:
	tools/setup.sh --bench
	cmake -S . -B build/bench -DSURFVOL_BUILD_BENCH=ON -DSURFVOL_BUILD_PYTHON=OFF -DSURFVOL_BUILD_TESTS=OFF > /dev/null
	cmake --build build/bench -j$(JOBS)
	build/bench/bench/bench_curvature

clean:
	rm -rf build $(DIST)
