#!/usr/bin/env python3
"""Packages the Blender add-on with the compiled surfvol module(s).

    tools/package_addon.py --build build/host [--build DIR[:SYSROOT] ...] --out dist/

writes two zips into --out:

  surfvol_blender.zip                  legacy add-on (Blender 3.4+: Preferences >
                                       Add-ons > Install...), top folder surfvol_blender/
  surfvol-<version>-extension.zip      extension (Blender 4.2+: Install from Disk),
                                       blender_manifest.toml at the zip root

Both carry addon/surfvol_blender/ plus the package DIR/python/surfvol/ of every
--build as the subpackage surfvol/: its __init__.py, each build's
_surfvol.cpython-3XY-*.so (so one zip serves several Python versions), and the
shared libraries those need that Blender does not provide (found through the
module's RPATH $ORIGIN). Which libraries are bundled and which are left to the
system is decided by BUNDLED and PROVIDED below; a library in neither list is
an error, so a new dependency is never shipped (or missed) silently.

A build made in a chroot (e.g. Debian 13 for Blender 4.3) links that system's
libraries: give its root as DIR:SYSROOT so they are looked up there.

Standard library only (plus `readelf` from binutils to read the libraries'
dependencies). Zips are reproducible: sorted entries, fixed timestamps.
"""
import argparse
import ast
import os
import re
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
ADDON_DIR = REPO / "addon" / "surfvol_blender"
LEGACY_TOP = "surfvol_blender"
PACKAGE = "surfvol"  # the subpackage name inside the add-on; native.py imports it

# Libraries copied next to _surfvol*.so (by soname prefix).
BUNDLED = ("libOpenMeshCore.so",)
# Libraries left to the system: the C/C++ runtime, and oneTBB, zlib, OpenVDB
# and Imath, which Debian's blender package depends on (libtbb12, zlib1g,
# libopenvdb10.0, libimath-3-1-29; their t64 names in Debian 13).
PROVIDED = ("libc.so", "libm.so", "libstdc++.so", "libgcc_s.so", "ld-linux-x86-64.so", "libpthread.so",
            "libdl.so", "librt.so", "libtbb.so", "libz.so", "libopenvdb.so", "libImath-3_1.so")
LIBRARY_DIRS = ("lib/x86_64-linux-gnu", "usr/lib/x86_64-linux-gnu", "usr/local/lib", "lib", "usr/lib")
ZIP_DATE = (1980, 1, 1, 0, 0, 0)


class PackagingError(Exception):
    pass


def dynamic_section(path):
    """(needed sonames, run paths) of an ELF file, read with readelf."""
    try:
        out = subprocess.run(["readelf", "--dynamic", "--wide", str(path)], check=True, capture_output=True,
                             text=True).stdout
    except FileNotFoundError:
        raise PackagingError("readelf not found: install binutils") from None
    except subprocess.CalledProcessError as error:
        raise PackagingError(f"readelf failed on {path}: {error.stderr.strip()}") from None
    needed = re.findall(r"\(NEEDED\)\s+Shared library: \[(.+?)\]", out)
    runpaths = [p for m in re.findall(r"\((?:RPATH|RUNPATH)\)\s+Library r(?:un)?path: \[(.*?)\]", out)
                for p in m.split(":")]
    return needed, runpaths


def library_kind(soname):
    """'bundled' or 'provided' per the lists above; PackagingError otherwise."""
    stem = soname.split(".so")[0] + ".so"
    if stem in BUNDLED:
        return "bundled"
    if stem in PROVIDED:
        return "provided"
    raise PackagingError(f"unknown dependency {soname}: add it to BUNDLED or PROVIDED in {Path(__file__).name}")


def resolve_in_root(root, path):
    """Follows symlinks of `path` (absolute inside `root`) without leaving `root`."""
    path = Path(path)
    for _ in range(40):
        host = root / path.relative_to("/")
        if not host.is_symlink():
            return host
        target = Path(os.readlink(host))
        path = target if target.is_absolute() else Path(os.path.normpath(path.parent / target))
    raise PackagingError(f"too many symlinks resolving {path} in {root}")


def find_library(soname, root):
    for directory in LIBRARY_DIRS:
        candidate = Path("/") / directory / soname
        host = root / candidate.relative_to("/")
        if host.exists() or host.is_symlink():
            found = resolve_in_root(root, candidate)
            if found.is_file():
                return found
    hint = "; for a build made in a chroot give its root: --build DIR:SYSROOT" if root == Path("/") else ""
    raise PackagingError(f"{soname} not found under {root} ({', '.join(LIBRARY_DIRS)}){hint}")


def libraries_to_bundle(module_so, root):
    """{soname: file} of the libraries `module_so` needs, directly or not, that are BUNDLED."""
    needed, runpaths = dynamic_section(module_so)
    bundle = {}
    pending = list(needed)
    while pending:
        soname = pending.pop()
        if library_kind(soname) == "provided" or soname in bundle:
            continue
        bundle[soname] = find_library(soname, root)
        pending.extend(dynamic_section(bundle[soname])[0])
    if bundle and "$ORIGIN" not in runpaths:
        raise PackagingError(f"{module_so} has no RPATH $ORIGIN, so the bundled {', '.join(bundle)} "
                             "would not be found; build it with the project's CMake setup")
    return bundle


def collect_native(builds):
    """{name in the subpackage: source file} for all builds: one __init__.py,
    every _surfvol*.so, and the libraries to bundle."""
    files = {}
    for build_dir, root in builds:
        package = build_dir / "python" / PACKAGE
        init = package / "__init__.py"
        modules = sorted(package.glob("_surfvol*.so"))
        if not init.is_file() or not modules:
            raise PackagingError(f"{package} has no __init__.py or no _surfvol*.so: build it first "
                                 f"(cmake --build {build_dir})")
        if "__init__.py" in files and files["__init__.py"].read_bytes() != init.read_bytes():
            raise PackagingError(f"{init} differs from {files['__init__.py']}: the builds are from different sources")
        files["__init__.py"] = init
        for module in modules:
            if module.name in files:
                raise PackagingError(f"two builds provide {module.name}: {files[module.name]} and {module}")
            files[module.name] = module
            for soname, library in libraries_to_bundle(module, root).items():
                # Same soname, same ABI: the first build's copy serves all
                # (list the build for the oldest system first).
                files.setdefault(soname, library)
    return files


def addon_version(addon_dir):
    """The version of blender_manifest.toml, after checking that bl_info agrees."""
    manifest = tomllib.loads((addon_dir / "blender_manifest.toml").read_text())
    tree = ast.parse((addon_dir / "__init__.py").read_text())
    bl_info = next(ast.literal_eval(node.value) for node in tree.body if isinstance(node, ast.Assign)
                   and any(getattr(t, "id", None) == "bl_info" for t in node.targets))
    legacy = ".".join(map(str, bl_info["version"]))
    if legacy != manifest["version"]:
        raise PackagingError(f"bl_info version {legacy} != blender_manifest.toml version {manifest['version']}")
    return manifest["version"]


def addon_sources(addon_dir):
    """{relative name: file} of the add-on's own files (no caches)."""
    return {path.relative_to(addon_dir).as_posix(): path for path in sorted(addon_dir.rglob("*"))
            if path.is_file() and "__pycache__" not in path.parts and path.suffix != ".pyc"}


def write_zip(path, entries):
    """Writes {archive name: file} with sorted names and fixed timestamps."""
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as archive:
        for name in sorted(entries):
            info = zipfile.ZipInfo(name, ZIP_DATE)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = (0o755 if name.endswith(".so") or ".so." in name else 0o644) << 16
            archive.writestr(info, entries[name].read_bytes())


def parse_build(text):
    build, _, root = text.partition(":")
    return Path(build).resolve(), Path(root or "/").resolve()


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", action="append", required=True, type=parse_build, metavar="DIR[:SYSROOT]",
                        help="CMake build directory with python/surfvol/; SYSROOT: where its libraries live")
    parser.add_argument("--out", required=True, type=Path, help="output directory")
    parser.add_argument("--addon", type=Path, default=ADDON_DIR, help=f"add-on source (default: {ADDON_DIR})")
    args = parser.parse_args(argv)
    try:
        if (args.addon / PACKAGE).exists():
            raise PackagingError(f"{args.addon / PACKAGE} exists: remove it, the bundled module comes from --build")
        version = addon_version(args.addon)
        files = addon_sources(args.addon)
        files.update({f"{PACKAGE}/{name}": path for name, path in collect_native(args.build).items()})
        args.out.mkdir(parents=True, exist_ok=True)
        legacy = args.out / "surfvol_blender.zip"
        extension = args.out / f"surfvol-{version}-extension.zip"
        write_zip(legacy, {f"{LEGACY_TOP}/{name}": path for name, path in files.items()})
        write_zip(extension, files)
    except PackagingError as error:
        sys.exit(f"package_addon: {error}")
    native = ", ".join(sorted(name.split("/")[-1] for name in files if name.startswith(f"{PACKAGE}/_surfvol")
                              or ".so." in name))
    for path in (legacy, extension):
        print(f"{path} ({path.stat().st_size / 1e6:.1f} MB): {native}")


if __name__ == "__main__":
    main()
