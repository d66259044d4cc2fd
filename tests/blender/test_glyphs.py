"""The operator surfvol.curvature_glyphs: focal surfaces and directions as curve objects."""
import time

import bpy
import numpy as np
import pytest

import support

CURVE_TYPE = 'CURVES' if "add_curves" in bpy.types.Curves.bl_rna.functions else 'CURVE'
# Seconds for 100,000 triangles with K, H and directions, tubes evaluated: the bulk Curves path
# measured 0.7 s (Blender 4.3); the legacy Curve path 12.6 s (Blender 3.4), of
# which 8.6 s are Blender evaluating the tubes of 400,000 splines.
LARGE_MESH_SECONDS = 4.0 if CURVE_TYPE == 'CURVES' else 40.0


def test_sphere_focal_curves_lie_at_the_scaled_curvature(addon):
    # Unit sphere: K = 1, so x_K sits at 1 + s_K |K| from the centre (the
    # linear interpolants x̃ lie slightly inside; estimated K within 10% here).
    obj = support.uv_sphere(1.0, segments=48, rings=24)
    made = support.curvature_glyphs(setting='VERTICES', show_gauss=True, show_mean=True, show_directions=True,
                                    scale_gauss=0.2, scale_mean=0.1, normals='ANGLE')
    assert set(made) == {"gauss_positive", "mean_positive", "dir1", "dir2"}
    for kind, child in made.items():
        assert child.type == CURVE_TYPE and child.parent is obj
        assert child.name.startswith(obj.name + " ")
        assert child.data.materials[0].name.startswith("surfvol glyph ")
    radius = np.linalg.norm(support.curve_points(made["gauss_positive"]), axis=1)
    assert np.all(radius > 1.1) and np.all(radius < 1.25), (radius.min(), radius.max())
    assert abs(np.median(radius) - 1.2) < 0.02
    radius = np.linalg.norm(support.curve_points(made["mean_positive"]), axis=1)
    assert abs(np.median(radius) - 1.1) < 0.01
    # One segment per vertex and direction.
    assert support.curve_count(made["dir1"]) == len(obj.data.vertices)


def test_torus_has_both_signs_and_per_triangle_curves(addon):
    obj = support.torus(1.0, 0.3, major_segments=48, minor_segments=16)
    made = support.curvature_glyphs(setting='TRIANGLES', show_mean=True, direction_subdivisions=4)
    assert {"gauss_positive", "gauss_negative", "mean_positive"} <= set(made)
    triangles = 2 * len(obj.data.polygons)
    # Every triangle gives a closed K curve (split where K changes sign).
    assert support.curve_count(made["gauss_positive"]) + support.curve_count(made["gauss_negative"]) >= triangles
    # Directions at the 3 inner points of each triangle's 4-grid.
    assert support.curve_count(made["dir1"]) == support.curve_count(made["dir2"]) == 3 * triangles


def test_running_again_replaces_and_options_select(addon):
    obj = support.torus(1.0, 0.3)
    before = support.topology(obj.data)
    support.curvature_glyphs()
    first = {kind: child.name for kind, child in support.glyphs(obj).items()}
    made = support.curvature_glyphs(show_directions=False, show_mean=True)
    # H = (1/r + cos v / (R + r cos v)) / 2 > 0 everywhere on this torus: no H- object.
    assert set(made) == {"gauss_positive", "gauss_negative", "mean_positive"}
    assert len([o for o in bpy.data.objects if "surfvol_glyph" in o]) == 3
    assert made["gauss_positive"].name == first["gauss_positive"]  # the old ones were removed, not renamed
    assert support.topology(obj.data) == before  # the mesh itself is untouched


def test_large_mesh_in_a_few_seconds(addon):
    support.torus(1.0, 0.3, major_segments=256, minor_segments=196)  # 100,352 triangles (256 is the maximum)
    start = time.perf_counter()
    made = support.curvature_glyphs(setting='TRIANGLES', show_mean=True)
    bpy.context.view_layer.update()  # evaluates the tubes, as the viewport and renderer will
    elapsed = time.perf_counter() - start
    assert support.curve_count(made["dir1"]) == 2 * 256 * 196
    print(f"glyphs of 100,000 triangles: {elapsed:.2f} s")
    assert elapsed < LARGE_MESH_SECONDS, elapsed


def test_tubes_have_the_thickness(addon):
    support.uv_sphere(1.0)
    segments = support.curvature_glyphs(show_gauss=False, thickness=0.01)["dir1"]
    if CURVE_TYPE == 'CURVES':  # Blender 4.1+: strands with a radius per point
        radius = np.zeros(len(segments.data.points), np.float32)
        segments.data.attributes["radius"].data.foreach_get("value", radius)
        np.testing.assert_allclose(radius, 0.01, rtol=1e-6)
        return
    # Blender 3.4: the tubes modifier of curve_io turns the legacy curve into square tubes.
    evaluated = segments.evaluated_get(bpy.context.evaluated_depsgraph_get())
    tubes = evaluated.to_mesh()
    try:
        corners = np.array([v.co[:] for v in tubes.vertices])
        materials = [m.name for m in tubes.materials if m is not None]  # renders in the glyph's colour
    finally:
        evaluated.to_mesh_clear()
    points = support.curve_points(segments)
    assert len(corners) == 4 * len(points)  # a square around every spline point
    # Each corner lies at the tube radius from the point it surrounds (corners follow their points in order).
    distance = np.linalg.norm(corners - np.repeat(points, 4, axis=0), axis=1)
    np.testing.assert_allclose(distance, 0.01, rtol=1e-3)
    assert materials == [segments.data.materials[0].name], materials


def test_refuses_what_it_cannot_draw(addon):
    bpy.ops.object.empty_add()
    assert not bpy.ops.surfvol.curvature_glyphs.poll()
    obj = support.torus(1.0, 0.3)
    modifier = obj.modifiers.new("Subdivide", 'SUBSURF')
    modifier.levels = 1
    with pytest.raises(RuntimeError, match="vertex count"):
        bpy.ops.surfvol.curvature_glyphs()
    assert not support.glyphs(obj)
