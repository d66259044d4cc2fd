"""Undo of surfvol.curvature.

Blender in background mode has no undo stack (ed.undo's poll fails), so the
real undo/redo runs in a second Blender that has a window, under Xvfb.
"""
import bpy

import support

ATTRIBUTES = ["curv_color", "curv_dir1", "curv_dir2", "curv_gauss", "curv_k1", "curv_k2", "curv_mean"]


def test_operator_declares_undo(addon):
    assert {'REGISTER', 'UNDO'} <= bpy.types.SURFVOL_OT_curvature.bl_options


def test_undo_and_redo_in_a_window_session(addon, tmp_path):
    assert support.run_undo_session(addon, tmp_path) == [["operator", "Sphere", ATTRIBUTES], ["undo", "Sphere", []],
                                                         ["redo", "Sphere", ATTRIBUTES]]
