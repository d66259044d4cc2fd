"""Fixtures for the tests that run inside Blender (see run_in_blender.py).

The add-on is installed once per session the way a user installs it: the
legacy zip through Preferences > Add-ons > Install (Blender < 4.2), the
extension zip through Install from Disk (4.2+), both made by
tools/package_addon.py into $SURFVOL_DIST (default <repo>/dist).
"""
import os
import sys
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

import addon_utils
import bpy
import pytest

REPO = Path(__file__).resolve().parents[2]
DIST = Path(os.environ.get("SURFVOL_DIST") or REPO / "dist")
EXTENSIONS = bpy.app.version >= (4, 2, 0)
LEGACY_ZIP = "surfvol_blender.zip"
EXTENSION_ZIP = "surfvol-*-extension.zip"
EXTENSION_REPO = "user_default"


def packaged_zip(pattern):
    """The one zip in DIST matching `pattern`; fails with how to make it."""
    found = sorted(DIST.glob(pattern))
    if len(found) != 1:
        pytest.fail(f"expected one {pattern} in {DIST}, found {[p.name for p in found]}: make them with "
                    "tools/package_addon.py --build build/host [--build ...] --out dist (make package), "
                    "or point SURFVOL_DIST at them", pytrace=False)
    return found[0]


@dataclass
class InstalledAddon:
    name: str  # the module name Blender knows it by (addon_enable/disable)
    package: ModuleType  # the imported add-on package
    zip: Path

    @property
    def directory(self):
        return Path(self.package.__file__).parent


def _install_legacy(path):
    assert bpy.ops.preferences.addon_install(filepath=str(path), overwrite=True) == {'FINISHED'}
    name = "surfvol_blender"
    assert bpy.ops.preferences.addon_enable(module=name) == {'FINISHED'}
    return name


def _install_extension(path):
    result = bpy.ops.extensions.package_install_files(filepath=str(path), repo=EXTENSION_REPO, enable_on_install=True)
    assert result == {'FINISHED'}, result
    return f"bl_ext.{EXTENSION_REPO}.surfvol"


@pytest.fixture(scope="session")
def addon():
    """The add-on, installed from its zip into the (temporary) user directories and enabled."""
    for variable in ("BLENDER_USER_SCRIPTS", "BLENDER_USER_CONFIG") + (("BLENDER_USER_EXTENSIONS",) if EXTENSIONS else ()):
        if not os.environ.get(variable):
            pytest.fail(f"{variable} is not set: run the tests through tests/blender/run_in_blender.py, "
                        "which keeps them out of the real user directories", pytrace=False)
    path = packaged_zip(EXTENSION_ZIP if EXTENSIONS else LEGACY_ZIP)
    name = _install_extension(path) if EXTENSIONS else _install_legacy(path)
    loaded_default, loaded_state = addon_utils.check(name)
    assert loaded_state, f"{name} installed from {path} but not enabled"
    yield InstalledAddon(name, sys.modules[name], path)
    bpy.ops.preferences.addon_disable(module=name)


@pytest.fixture
def surfvol(addon):
    """The native module as the add-on loaded it (fails, with the add-on's message, if it did not)."""
    native = addon.package.native
    assert native.module is not None, native.problem
    return native.module


@pytest.fixture(autouse=True)
def empty_scene():
    """Each test starts without objects, meshes or materials, in Object Mode."""
    if bpy.context.mode != 'OBJECT':
        bpy.ops.object.mode_set(mode='OBJECT')
    for collection in (bpy.data.objects, bpy.data.meshes, bpy.data.materials):
        for block in list(collection):
            collection.remove(block)
    yield
