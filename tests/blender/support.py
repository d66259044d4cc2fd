"""Helpers for the Blender tests: test meshes and attribute access as numpy arrays."""
import json
import shutil
import subprocess
from pathlib import Path

import bpy
import numpy as np
import pytest

ATTRIBUTES = {"curv_k1": 'FLOAT', "curv_k2": 'FLOAT', "curv_mean": 'FLOAT', "curv_gauss": 'FLOAT',
              "curv_dir1": 'FLOAT_VECTOR', "curv_dir2": 'FLOAT_VECTOR', "curv_color": 'FLOAT_COLOR'}
_KEYS = {'FLOAT': ("value", 1), 'FLOAT_VECTOR': ("vector", 3), 'FLOAT_COLOR': ("color", 4)}


def point_attribute(mesh, name):
    """A POINT attribute as (n,) or (n, k) float array."""
    attribute = mesh.attributes[name]
    assert attribute.domain == 'POINT', (name, attribute.domain)
    key, components = _KEYS[attribute.data_type]
    values = np.empty(len(mesh.vertices) * components, np.float32)
    attribute.data.foreach_get(key, values)
    return values.reshape(-1, components) if components > 1 else values


def positions(mesh):
    values = np.empty(len(mesh.vertices) * 3, np.float32)
    mesh.vertices.foreach_get("co", values)
    return values.reshape(-1, 3).astype(np.float64)


def curvature(**properties):
    """Runs the operator on the active object; asserts that it finished."""
    result = bpy.ops.surfvol.curvature(**properties)
    assert result == {'FINISHED'}, result
    return bpy.context.active_object.data


def uv_sphere(radius, segments=32, rings=16):
    bpy.ops.mesh.primitive_uv_sphere_add(segments=segments, ring_count=rings, radius=radius)
    return bpy.context.active_object


def torus(major, minor, major_segments=48, minor_segments=12):
    bpy.ops.mesh.primitive_torus_add(major_radius=major, minor_radius=minor, major_segments=major_segments,
                                     minor_segments=minor_segments)
    return bpy.context.active_object


def mesh_object(name, vertices, faces):
    """A new object from vertex coordinates and faces (lists), made active and selected."""
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([tuple(v) for v in vertices], [], [tuple(f) for f in faces])
    mesh.update()
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    return obj


def open_tube(radius, height, segments=32, rings=11):
    """An open cylinder of quads around the z axis, `rings` rings of `segments` vertices."""
    angle = np.linspace(0, 2 * np.pi, segments, endpoint=False)
    z = np.linspace(-height / 2, height / 2, rings)
    vertices = np.column_stack([np.tile(radius * np.cos(angle), rings), np.tile(radius * np.sin(angle), rings),
                                np.repeat(z, segments)])
    i, j = np.meshgrid(np.arange(rings - 1), np.arange(segments), indexing="ij")
    a, b = i * segments + j, i * segments + (j + 1) % segments
    faces = np.stack([a, b, b + segments, a + segments], axis=-1).reshape(-1, 4)
    return mesh_object("Tube", vertices.tolist(), faces.tolist())


def topology(mesh):
    """What the operator must never change: element counts and face corners."""
    corners = np.empty(len(mesh.loops), np.int32)
    mesh.loops.foreach_get("vertex_index", corners)
    return len(mesh.vertices), len(mesh.edges), len(mesh.polygons), corners.tolist()


def user_addons_directory():
    """Where Preferences > Add-ons > Install puts legacy add-ons (in the test's user directories)."""
    return Path(bpy.utils.user_resource('SCRIPTS', path="addons", create=True))


def curve_points(obj):
    """(p, 3) points of a glyph curve object (Curves in Blender 4.1+, legacy Curve before), object space."""
    if obj.type == 'CURVES':
        points = np.empty(len(obj.data.points) * 3, np.float32)
        obj.data.position_data.foreach_get("vector", points)
        return points.reshape(-1, 3).astype(np.float64)
    chunks = []
    for spline in obj.data.splines:
        co = np.empty(len(spline.points) * 4, np.float32)
        spline.points.foreach_get("co", co)
        chunks.append(co.reshape(-1, 4)[:, :3])
    return np.concatenate(chunks).astype(np.float64) if chunks else np.zeros((0, 3))


def curve_count(obj):
    """Polylines of a glyph curve object."""
    return len(obj.data.curves) if obj.type == 'CURVES' else len(obj.data.splines)


def glyphs(obj):
    """{kind: child object} of the glyph objects made for `obj`."""
    return {child["surfvol_glyph"]: child for child in obj.children if "surfvol_glyph" in child}


def curvature_glyphs(**properties):
    result = bpy.ops.surfvol.curvature_glyphs(**properties)
    assert result == {'FINISHED'}, result
    return glyphs(bpy.context.active_object)


def undo_session(addon, tmp_path, operator, primitive="torus", **properties):
    """Runs bpy.ops.surfvol.<operator>(**properties) on a new mesh primitive ("none": on the
    startup scene), undoes and redoes it, in a Blender with a window under Xvfb (background
    Blender has no undo stack; undo_session.py). Returns {step: (object names, attribute
    names of the active mesh, its face count)} for the steps before, operator, undo, redo,
    having checked that undo restores "before" and redo restores "operator"."""
    xvfb_run = shutil.which("xvfb-run")
    if xvfb_run is None:
        pytest.fail("xvfb-run not found: the undo test needs Blender with a window (apt-get install xvfb)",
                    pytrace=False)
    result = tmp_path / f"undo_{operator}.json"
    # The user directories (environment) are this session's, so the installed add-on is found.
    command = [xvfb_run, "-a", "-s", "-screen 0 1280x720x24", bpy.app.binary_path, "--factory-startup",
               "--python-exit-code", "1", "--python", str(Path(__file__).with_name("undo_session.py")), "--",
               addon.name, operator, primitive, str(result), *(f"{k}={v}" for k, v in properties.items())]
    process = subprocess.run(command, capture_output=True, text=True, timeout=180)
    assert result.exists(), f"exit code {process.returncode}\n{process.stdout}\n{process.stderr}"
    outcome = json.loads(result.read_text())
    assert outcome["error"] is None, outcome["error"]
    steps = {step: (set(objects), set(attributes), faces) for step, objects, attributes, faces in outcome["steps"]}
    assert list(steps) == ["before", "operator", "undo", "redo"]
    assert steps["undo"] == steps["before"] and steps["redo"] == steps["operator"]
    return steps
