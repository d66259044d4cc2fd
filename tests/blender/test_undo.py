"""Undo of surfvol.curvature.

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
ATTRIBUTES = ["curv_color", "curv_dir1", "curv_dir2", "curv_gauss", "curv_k1", "curv_k2", "curv_mean"]


def test_operator_declares_undo(addon):
    assert {'REGISTER', 'UNDO'} <= bpy.types.SURFVOL_OT_curvature.bl_options


def test_undo_and_redo_in_a_window_session(addon, tmp_path):
    xvfb_run = shutil.which("xvfb-run")
    if xvfb_run is None:
        pytest.fail("xvfb-run not found: the undo test needs Blender with a window (apt-get install xvfb)",
                    pytrace=False)
    result = tmp_path / "undo.json"
    # The user directories (environment) are this session's, so the installed add-on is found.
    command = [xvfb_run, "-a", "-s", "-screen 0 1280x720x24", bpy.app.binary_path, "--factory-startup",
               "--python-exit-code", "1", "--python", str(SESSION), "--", addon.name, str(result)]
    process = subprocess.run(command, capture_output=True, text=True, timeout=180)
    assert result.exists(), f"exit code {process.returncode}\n{process.stdout}\n{process.stderr}"
    outcome = json.loads(result.read_text())
    assert outcome["error"] is None, outcome["error"]
    assert outcome["steps"] == [["operator", "Sphere", ATTRIBUTES, 0], ["undo", "Sphere", [], 0],
                                ["redo", "Sphere", ATTRIBUTES, 0]]
