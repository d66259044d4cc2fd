"""Puts the built module on sys.path: SURFVOL_BUILD (default build/host)."""
import os
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("SURFVOL_BUILD", ROOT / "build" / "host")).resolve()
sys.path.insert(0, str(BUILD / "python"))
SHARED_DATA = ROOT.parent / "shared" / "data"


@pytest.fixture
def cli():
    path = BUILD / "native" / "surfvol"
    assert path.exists(), f"CLI not built: {path}"
    return str(path)


@pytest.fixture
def meshes():
    d = SHARED_DATA / "meshes"
    assert d.is_dir(), f"test data missing: {d} (see ../shared/data/README.md)"
    return d
