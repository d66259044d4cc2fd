"""Failures become operator reports, return CANCELLED and leave the data untouched.

Called from Python, an operator that reports an ERROR raises RuntimeError with
the report's text: that is what these tests match.
"""
import bpy
import numpy as np
import pytest

import support


def attribute_snapshot(mesh):
    return {a.name: (a.data_type, a.domain, support.point_attribute(mesh, a.name).tolist())
            for a in mesh.attributes if a.name.startswith("curv_")}


def test_topology_changing_modifier_is_refused(addon):
    obj = support.uv_sphere(1.0)
    support.curvature()
    before_attributes, before_topology = attribute_snapshot(obj.data), support.topology(obj.data)
    obj.modifiers.new("Subdivision", 'SUBSURF')
    with pytest.raises(RuntimeError, match=r"'Sphere': the modifiers change the vertex count \(482 -> 1,986\).*"
                                           r"apply the modifiers, or turn off Use Modifiers"):
        bpy.ops.surfvol.curvature(color_by='GAUSS')
    assert attribute_snapshot(obj.data) == before_attributes
    assert support.topology(obj.data) == before_topology
    assert support.curvature(use_modifiers=False) is obj.data


def test_no_attributes_written_when_refused(addon):
    obj = support.uv_sphere(1.0)
    obj.modifiers.new("Subdivision", 'SUBSURF')
    with pytest.raises(RuntimeError, match="vertex count"):
        bpy.ops.surfvol.curvature()
    assert not attribute_snapshot(obj.data)


def test_module_error_is_reported(addon):
    obj = support.mesh_object("Broken", [(0, 0, 0), (1, 0, 0), (0, 1, 0)], [(0, 1, 2)])
    obj.data.vertices[1].co.x = float("nan")
    with pytest.raises(RuntimeError, match=r"surfvol: curvature of 'Broken' failed: .*vertex 1"):
        bpy.ops.surfvol.curvature()
    assert not attribute_snapshot(obj.data)
    assert np.isnan(obj.data.vertices[1].co.x)


def test_mesh_without_faces_is_reported(addon):
    obj = support.mesh_object("Points", [(0, 0, 0), (1, 0, 0)], [])
    with pytest.raises(RuntimeError, match="curvature of 'Points' failed: .*no triangles"):
        bpy.ops.surfvol.curvature()
    assert not attribute_snapshot(obj.data)
