"""Without a native module for this Python the add-on still enables, and says why.

The integration test installs a copy of the installed add-on whose bundle only
has a build for another Python (3.99), the situation of a zip made for
another Blender.
"""
import importlib.machinery
import re
import shutil
import sys
from types import SimpleNamespace

import addon_utils
import bpy
import pytest

import support
from test_addon import draw_panel

PYTHON = "{}.{}".format(*sys.version_info[:2])
FOREIGN_BUILD = "_surfvol.cpython-399-x86_64-linux-gnu.so"
COPY = "surfvol_blender_without_native"


def test_message_for_a_build_for_another_python(addon, tmp_path):
    (tmp_path / FOREIGN_BUILD).touch()
    (tmp_path / "_surfvol.cpython-310-x86_64-linux-gnu.so").touch()
    message = addon.package.native.diagnose(ImportError("No module named '_surfvol'"), str(tmp_path))
    assert message == f"surfvol native module not found for Python {PYTHON} (found builds for: 3.10, 3.99)"


def test_message_without_any_build(addon, tmp_path):
    message = addon.package.native.diagnose(ImportError("No module named '_surfvol'"), str(tmp_path))
    assert message == f"surfvol native module not found for Python {PYTHON} (found builds for: none)"


def test_message_without_the_bundle_folder(addon, tmp_path):
    message = addon.package.native.diagnose(ImportError("x"), str(tmp_path / "surfvol"))
    assert "no bundled 'surfvol' folder" in message and "tools/package_addon.py" in message


def test_message_when_the_matching_build_fails_to_load(addon, tmp_path):
    (tmp_path / f"_surfvol{importlib.machinery.EXTENSION_SUFFIXES[0]}").touch()
    error = ImportError("libOpenMeshCore.so.9.0: cannot open shared object file: No such file or directory")
    message = addon.package.native.diagnose(error, str(tmp_path))
    assert message == f"surfvol native module for Python {PYTHON} failed to load: {error}"


@pytest.fixture
def addon_without_native(addon):
    """A copy of the installed add-on with only a foreign build, enabled instead of the real one."""
    target = support.user_addons_directory() / COPY
    shutil.rmtree(target, ignore_errors=True)
    (target / "surfvol").mkdir(parents=True)
    for source in [*addon.directory.glob("*.py"), addon.directory / "blender_manifest.toml"]:
        shutil.copy(source, target / source.name)
    shutil.copy(addon.directory / "surfvol" / "__init__.py", target / "surfvol" / "__init__.py")
    (target / "surfvol" / FOREIGN_BUILD).write_bytes(b"not loadable here")
    bpy.ops.preferences.addon_disable(module=addon.name)
    try:
        bpy.utils.refresh_script_paths()
        addon_utils.modules_refresh()
        assert bpy.ops.preferences.addon_enable(module=COPY) == {'FINISHED'}
        yield sys.modules[COPY]
    finally:
        bpy.ops.preferences.addon_disable(module=COPY)
        for name in [name for name in sys.modules if name == COPY or name.startswith(COPY + ".")]:
            del sys.modules[name]
        shutil.rmtree(target)
        assert bpy.ops.preferences.addon_enable(module=addon.name) == {'FINISHED'}


def test_addon_enables_and_explains(addon_without_native):
    expected = f"surfvol native module not found for Python {PYTHON} (found builds for: 3.99)"
    assert addon_without_native.native.module is None
    assert addon_without_native.native.problem == expected
    support.uv_sphere(1.0)
    assert not bpy.ops.surfvol.curvature.poll()
    with pytest.raises(RuntimeError, match=r"poll\(\) " + re.escape(expected)):  # the poll message
        bpy.ops.surfvol.curvature()
    context = SimpleNamespace(region=SimpleNamespace(width=300), preferences=bpy.context.preferences)
    layout = draw_panel(bpy.types.VIEW3D_PT_surfvol, context)
    assert " ".join(layout.texts("label")) == expected
    assert not layout.texts("operator")


def test_real_addon_works_again_afterwards(addon, surfvol):
    support.uv_sphere(1.0)
    assert support.curvature().attributes.get("curv_mean") is not None
