"""Polylines (points and offsets from the native module) as Blender curve objects.

The one place where Blender versions differ for curves; everything else is shared:

- Blender with ``Curves.add_curves`` (4.1+): a Curves object (the curve type
  of hair and Geometry Nodes), filled with whole arrays: Catmull-Rom curves of
  resolution 1 (polylines, see POLY_RESOLUTION) whose points carry a
  ``radius``. Cycles and Eevee render them as strands.
- Older Blender (3.4): a legacy Curve with one POLY spline per polyline. Its
  API creates splines one at a time; that costs about 8 µs per polyline
  (0.4 s for 50,000 measured on 3.4), and there is no bulk alternative there
  (converting a mesh of edges to a curve took 56 s). The tubes come from a
  Geometry Nodes modifier (Curve to Mesh with a square profile), not from the
  curve's bevel: for 200,000 two-point splines Blender 3.4 evaluates the
  bevel in 9.5 s and the modifier in 1.1 s, and renders both as meshes.
"""
import bpy
import numpy as np

# New curves are Catmull-Rom; with resolution 1 they evaluate to their control
# points, i.e. they are polylines. Writing the "curve_type" attribute (1: poly)
# instead leaves Blender's cached per-type curve counts stale: Blender 4.3 then
# evaluated them out of bounds (segfaults in the depsgraph, garbage totals of
# unfreed memory at exit, in 4 of 6 runs of a script that made and replaced
# such a child object; 0 of 6 with resolution 1).
POLY_RESOLUTION = 1
TUBES_NODE_GROUP = "surfvol tubes"  # the legacy path's Geometry Nodes group, shared by its objects


def bulk_curves_available():
    # An RNA function: visible on instances and in bl_rna, not as a class attribute.
    return "add_curves" in bpy.types.Curves.bl_rna.functions


def _curves_object(name, points, offsets, radius, material, cyclic):
    curves = bpy.data.hair_curves.new(name)
    sizes = np.diff(offsets).astype(np.int32)
    if len(sizes):
        curves.add_curves(sizes.tolist())
        curves.position_data.foreach_set("vector", np.ascontiguousarray(points, np.float32).ravel())
        resolution = curves.attributes.get("resolution") or curves.attributes.new("resolution", 'INT', 'CURVE')
        resolution.data.foreach_set("value", np.full(len(sizes), POLY_RESOLUTION, np.int32))
        if cyclic is not None and cyclic.any():
            attribute = curves.attributes.get("cyclic") or curves.attributes.new("cyclic", 'BOOLEAN', 'CURVE')
            attribute.data.foreach_set("value", cyclic)
        radii = curves.attributes.get("radius") or curves.attributes.new("radius", 'FLOAT', 'POINT')
        radii.data.foreach_set("value", np.full(len(points), radius, np.float32))
    return bpy.data.objects.new(name, curves)


def _tubes_node_group():
    """Curve to Mesh with a square profile of the group input "Radius", in the group input
    "Material" (the tubes do not inherit the curve's material in Blender 3.4); Blender 3.x node API."""
    group = bpy.data.node_groups.get(TUBES_NODE_GROUP)
    if group is not None:
        return group
    group = bpy.data.node_groups.new(TUBES_NODE_GROUP, 'GeometryNodeTree')
    group.inputs.new('NodeSocketGeometry', "Geometry")
    group.inputs.new('NodeSocketFloat', "Radius")
    group.inputs.new('NodeSocketMaterial', "Material")
    group.outputs.new('NodeSocketGeometry', "Geometry")
    nodes, links = group.nodes, group.links
    group_in, group_out = nodes.new('NodeGroupInput'), nodes.new('NodeGroupOutput')
    profile = nodes.new('GeometryNodeCurvePrimitiveCircle')
    profile.inputs["Resolution"].default_value = 4  # as bevel_resolution 0: a square tube
    tubes = nodes.new('GeometryNodeCurveToMesh')
    tubes.inputs["Fill Caps"].default_value = True
    links.new(group_in.outputs["Radius"], profile.inputs["Radius"])
    links.new(group_in.outputs["Geometry"], tubes.inputs["Curve"])
    links.new(profile.outputs["Curve"], tubes.inputs["Profile Curve"])
    coloured = nodes.new('GeometryNodeSetMaterial')
    links.new(tubes.outputs["Mesh"], coloured.inputs["Geometry"])
    links.new(group_in.outputs["Material"], coloured.inputs["Material"])
    links.new(coloured.outputs["Geometry"], group_out.inputs["Geometry"])
    return group


def _legacy_curve_object(name, points, offsets, radius, material, cyclic):
    curve = bpy.data.curves.new(name, 'CURVE')
    curve.dimensions = '3D'
    # Spline points are (x, y, z, w); one RNA call creates each spline.
    homogeneous = np.hstack([np.asarray(points, np.float32), np.ones((len(points), 1), np.float32)])
    closed = cyclic.tolist() if cyclic is not None else [False] * (len(offsets) - 1)
    for start, end, is_cyclic in zip(offsets[:-1].tolist(), offsets[1:].tolist(), closed):
        spline = curve.splines.new('POLY')
        spline.points.add(end - start - 1)
        spline.points.foreach_set("co", homogeneous[start:end].ravel())
        if is_cyclic:  # one more RNA call per spline only where needed (glyphs make 400,000 splines)
            spline.use_cyclic_u = True
    obj = bpy.data.objects.new(name, curve)
    group = _tubes_node_group()
    modifier = obj.modifiers.new("surfvol tubes", 'NODES')
    modifier.node_group = group
    modifier[group.inputs["Radius"].identifier] = radius
    modifier[group.inputs["Material"].identifier] = material
    return obj


def polyline_object(name, points, offsets, radius, material, cyclic=None):
    """A new, unlinked curve object drawing the polylines with tubes of `radius`.

    points: (p, 3) in the object space of the object the curves belong to;
    polyline i is points[offsets[i]:offsets[i + 1]]; cyclic: optional bool per
    polyline, closed (the last point joined to the first).
    """
    make = _curves_object if bulk_curves_available() else _legacy_curve_object
    cyclic = None if cyclic is None else np.asarray(cyclic, np.bool_)
    obj = make(name, points, np.asarray(offsets), radius, material, cyclic)
    obj.data.materials.append(material)  # for the viewport's and the user's material slots
    return obj


def remove_children(obj, marker):
    """Deletes the children of `obj` that carry the custom property `marker`, and their curve data."""
    for child in [c for c in obj.children if marker in c]:
        data = child.data
        bpy.data.objects.remove(child)
        if data is not None and data.users == 0:
            (bpy.data.hair_curves if isinstance(data, bpy.types.Curves) else bpy.data.curves).remove(data)
