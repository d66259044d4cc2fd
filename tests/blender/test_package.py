"""The zips made by tools/package_addon.py: layout, manifest, bundled libraries."""
import importlib.machinery
import re
import tomllib
import zipfile

import pytest

from conftest import EXTENSION_ZIP, LEGACY_ZIP, packaged_zip

# Shared libraries that Blender's system provides and that must not be bundled.
NOT_BUNDLED = ("libtbb", "libstdc++", "libc.so", "libm.so", "libgcc_s", "libpython")


def names(path):
    with zipfile.ZipFile(path) as archive:
        return archive.namelist()


@pytest.fixture(scope="module")
def legacy():
    return packaged_zip(LEGACY_ZIP)


@pytest.fixture(scope="module")
def extension():
    return packaged_zip(EXTENSION_ZIP)


def test_legacy_zip_has_one_top_folder(legacy):
    entries = names(legacy)
    assert all(name.startswith("surfvol_blender/") for name in entries), entries
    assert "surfvol_blender/__init__.py" in entries


def test_both_zips_carry_the_same_files(legacy, extension):
    assert sorted(name.removeprefix("surfvol_blender/") for name in names(legacy)) == sorted(names(extension))


def test_extension_manifest_at_the_root(extension):
    with zipfile.ZipFile(extension) as archive:
        manifest = tomllib.loads(archive.read("blender_manifest.toml").decode())
    assert manifest["schema_version"] == "1.0.0"
    assert manifest["id"] == "surfvol"
    assert manifest["type"] == "add-on"
    assert manifest["platforms"] == ["linux-x64"]
    assert manifest["blender_version_min"] == "4.2.0"
    assert f"surfvol-{manifest['version']}-extension.zip" == extension.name


def test_bundles_a_module_for_this_python(extension):
    builds = [name for name in names(extension) if re.fullmatch(r"surfvol/_surfvol\..+\.so", name)]
    suffixes = [name.removeprefix("surfvol/_surfvol") for name in builds]
    assert any(suffix in importlib.machinery.EXTENSION_SUFFIXES for suffix in suffixes), \
        f"the zip has builds {suffixes}, none for this Python ({importlib.machinery.EXTENSION_SUFFIXES[0]})"


def test_bundles_openmesh_but_not_system_libraries(extension):
    libraries = [name for name in names(extension) if ".so." in name]
    assert any(name.startswith("surfvol/libOpenMeshCore.so.") for name in libraries), libraries
    assert not [name for name in libraries if name.split("/")[-1].startswith(NOT_BUNDLED)]


def test_no_caches_in_the_zip(extension):
    assert not [name for name in names(extension) if "__pycache__" in name or name.endswith(".pyc")]
