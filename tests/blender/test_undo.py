"""Undo of the surfvol operators that change the scene from a mesh.

Blender in background mode has no undo stack (ed.undo's poll fails), so the
real undo/redo runs in a second Blender that has a window, under Xvfb
(support.undo_session).
"""
import bpy

import support

CURVATURE_ATTRIBUTES = {"curv_color", "curv_dir1", "curv_dir2", "curv_gauss", "curv_k1", "curv_k2", "curv_mean"}
GLYPH_OBJECTS = {"Torus K+", "Torus K-", "Torus t1", "Torus t2"}  # the defaults draw K and the directions


def test_operators_declare_undo(addon):
    for operator in (bpy.types.SURFVOL_OT_curvature, bpy.types.SURFVOL_OT_curvature_glyphs,
                     bpy.types.SURFVOL_OT_hatching):
        assert {'REGISTER', 'UNDO'} <= operator.bl_options


def added(steps):
    """(objects, attributes) the operator added."""
    return steps["operator"][0] - steps["before"][0], steps["operator"][1] - steps["before"][1]


def test_undo_and_redo_of_curvature(addon, tmp_path):
    assert added(support.undo_session(addon, tmp_path, "curvature")) == (set(), CURVATURE_ATTRIBUTES)


def test_undo_and_redo_of_curvature_glyphs(addon, tmp_path):
    assert added(support.undo_session(addon, tmp_path, "curvature_glyphs")) == (GLYPH_OBJECTS, set())


def test_undo_and_redo_of_hatching(addon, tmp_path):
    assert added(support.undo_session(addon, tmp_path, "hatching")) == ({"Torus Hatching"}, set())
