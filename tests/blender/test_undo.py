"""Undo of the surfvol operators.

Blender in background mode has no undo stack (ed.undo's poll fails), so the
real undo/redo runs in a second Blender that has a window, under Xvfb.
"""
import json
import shutil
import subprocess
from pathlib import Path

import bpy
import pytest

SESSION = Path(__file__).with_name("undo_session.py")
CURVATURE_ATTRIBUTES = {"curv_color", "curv_dir1", "curv_dir2", "curv_gauss", "curv_k1", "curv_k2", "curv_mean"}
GLYPH_OBJECTS = {"Torus K+", "Torus K-", "Torus t1", "Torus t2"}  # the defaults draw K and the directions


def test_operators_declare_undo(addon):
    for operator in (bpy.types.SURFVOL_OT_curvature, bpy.types.SURFVOL_OT_curvature_glyphs,
                     bpy.types.SURFVOL_OT_hatching):
        assert {'REGISTER', 'UNDO'} <= operator.bl_options


def undo_session(addon, operator, tmp_path):
    """The steps (before, operator, undo, redo) of undo_session.py as {step: (objects, attributes)}."""
    xvfb_run = shutil.which("xvfb-run")
    if xvfb_run is None:
        pytest.fail("xvfb-run not found: the undo test needs Blender with a window (apt-get install xvfb)",
                    pytrace=False)
    result = tmp_path / f"undo_{operator}.json"
    # The user directories (environment) are this session's, so the installed add-on is found.
    command = [xvfb_run, "-a", "-s", "-screen 0 1280x720x24", bpy.app.binary_path, "--factory-startup",
               "--python-exit-code", "1", "--python", str(SESSION), "--", addon.name, operator, str(result)]
    process = subprocess.run(command, capture_output=True, text=True, timeout=180)
    assert result.exists(), f"exit code {process.returncode}\n{process.stdout}\n{process.stderr}"
    outcome = json.loads(result.read_text())
    assert outcome["error"] is None, outcome["error"]
    steps = {step: (set(objects), set(attributes)) for step, objects, attributes in outcome["steps"]}
    assert list(steps) == ["before", "operator", "undo", "redo"]
    assert steps["undo"] == steps["before"] and steps["redo"] == steps["operator"]
    return steps


def test_undo_and_redo_of_curvature(addon, tmp_path):
    steps = undo_session(addon, "curvature", tmp_path)
    objects, attributes = steps["operator"]
    assert attributes - steps["before"][1] == CURVATURE_ATTRIBUTES and objects == steps["before"][0]


def test_undo_and_redo_of_curvature_glyphs(addon, tmp_path):
    steps = undo_session(addon, "curvature_glyphs", tmp_path)
    objects, attributes = steps["operator"]
    assert objects - steps["before"][0] == GLYPH_OBJECTS and attributes == steps["before"][1]


def test_undo_and_redo_of_hatching(addon, tmp_path):
    steps = undo_session(addon, "hatching", tmp_path)
    objects, attributes = steps["operator"]
    assert objects - steps["before"][0] == {"Torus Hatching"} and attributes == steps["before"][1]
