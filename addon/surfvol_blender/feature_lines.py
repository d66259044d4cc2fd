"""Feature lines (thesis 3.4) on the active mesh: ``surfvol.feature_lines`` and ``surfvol.feature_edit``.

The native module does all the work (surfvol.feature_lines_from_curvature,
feature_lines and feature_lines_from_region return the lines and the feature
graph on the mesh's own vertices, also when the core refined the mesh to find
them). This file turns the result into Blender data, with whole arrays:

- EDGE bool ``feature_edge``: the mesh edges of the feature lines (and inside nodes);
- POINT int ``feature_class``: 0 none, 1 line, 2 node, 3 branch end;
- FACE int ``feature_patch``: the patch (region bounded by feature edges), -1 inside a node;
- optionally Freestyle and sharp marks on the feature edges (Line Art's "Edge
  Marks", Freestyle's "Edge Mark" and "Sharp" selections render them);
- a child curve object with one spline per arc, branch, isolated line and
  (cyclic) loop.

The edit-mode operator adds or removes the selected vertices to or from the
feature set (the vertices with feature_class > 0) and re-skeletonizes it.
"""
import math
import time

import bpy
import numpy as np
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty

from . import curve_io, mesh_io, native
from .operator_support import ProgressForwarder, format_duration, poll_with_message, unavailable_message

# Public API (docs/blender.md).
EDGE_ATTRIBUTE = "feature_edge"
CLASS_ATTRIBUTE = "feature_class"
PATCH_ATTRIBUTE = "feature_patch"
CURVE_PROPERTY = "surfvol_feature_lines"  # custom property of the curve object made for a mesh object
SETTINGS_PROPERTY = "surfvol_feature_lines"  # custom property of the mesh: which marks and curves the last run made
MARK_FLAGS = {"mark_freestyle": "use_freestyle_mark", "mark_sharp": "use_edge_sharp"}  # MeshEdge flags (3.4 and 4.x)
MATERIAL_NAME = "surfvol feature lines"
MATERIAL_COLOUR = (0.02, 0.02, 0.02, 1.0)
RADIUS_OF_EDGE = 0.12  # automatic tube radius: this fraction of the mean edge length
PATH_KINDS = ("arcs", "branches", "isolated_lines", "loops")  # curve order; loops are cyclic
# What surfvol.feature_edit takes from the last run (SETTINGS_PROPERTY), if it is not recorded.
DEFAULT_SETTINGS = {"mark_freestyle": True, "mark_sharp": False, "curves": True, "curve_radius": 0.0,
                    "boundary_complex": False}


def feature_material():
    material = bpy.data.materials.get(MATERIAL_NAME)
    if material is None:
        material = bpy.data.materials.new(MATERIAL_NAME)
        material.diffuse_color = MATERIAL_COLOUR
        material.use_nodes = True
        bsdf = material.node_tree.nodes.get("Principled BSDF")
        if bsdf is not None:
            bsdf.inputs["Base Color"].default_value = MATERIAL_COLOUR
    return material


def read_flags(mesh, flag):
    values = np.empty(len(mesh.edges), np.bool_)
    mesh.edges.foreach_get(flag, values)
    return values


def curve_paths(result):
    """(vertex indices, offsets, cyclic) of the polylines of the feature graph, in PATH_KINDS order."""
    paths = [p for kind in PATH_KINDS for p in result[kind]]
    cyclic = np.concatenate([np.full(len(result[kind]), kind == "loops") for kind in PATH_KINDS])
    sizes = np.array([len(p) for p in paths], np.int64)  # one entry per path, not per vertex
    offsets = np.concatenate([[0], np.cumsum(sizes)])
    indices = np.concatenate(paths) if paths else np.zeros(0, np.int32)
    return indices, offsets, cyclic


def store(obj, triangle_mesh, result, settings):
    """Writes `result` (a feature-lines dict of the native module) to `obj` and its curve child.

    settings: DEFAULT_SETTINGS' keys (curve_radius 0: automatic); kept on the mesh for
    surfvol.feature_edit.
    Returns (feature edges on mesh edges, feature edges that are no mesh edge).
    """
    # The old curve object goes first, before the mesh changes (Blender 4.3 crashed in the
    # depsgraph evaluation when it was removed after the mesh's attributes were written).
    curve_io.remove_children(obj, CURVE_PROPERTY)
    mesh = obj.data
    edges = mesh_io.read_edges(mesh)
    index = mesh_io.edge_indices(edges, result["edges"], len(mesh.vertices))
    feature_edge = np.zeros(len(edges), np.bool_)
    feature_edge[index[index >= 0]] = True
    # Marks: the ones the previous run set on its feature edges go, this run's are set.
    previous_edges = mesh_io.read_attribute(mesh, EDGE_ATTRIBUTE, 'BOOLEAN', 'EDGE')
    previous = mesh.get(SETTINGS_PROPERTY, {})
    for setting, flag in MARK_FLAGS.items():
        if not (settings[setting] or previous.get(setting)):
            continue
        marks = read_flags(mesh, flag)
        if previous.get(setting) and previous_edges is not None:
            marks &= ~previous_edges
        if settings[setting]:
            marks |= feature_edge
        mesh.edges.foreach_set(flag, marks)
    patch = np.full(len(mesh.polygons), -1, np.int32)
    patch[triangle_mesh.polygons] = result["face_patch"]  # a polygon's triangles share a patch
    mesh_io.write_attribute(mesh, EDGE_ATTRIBUTE, 'BOOLEAN', 'EDGE', feature_edge)
    mesh_io.write_attribute(mesh, CLASS_ATTRIBUTE, 'INT', 'POINT', result["vertex_class"])
    mesh_io.write_attribute(mesh, PATCH_ATTRIBUTE, 'INT', 'FACE', patch)
    mesh[SETTINGS_PROPERTY] = settings
    mesh.update()

    indices, offsets, cyclic = curve_paths(result)
    if settings["curves"] and len(indices):
        vertices = triangle_mesh.vertices
        lengths = np.linalg.norm(vertices[edges[:, 0]] - vertices[edges[:, 1]], axis=1)
        radius = settings["curve_radius"] or RADIUS_OF_EDGE * float(lengths.mean())
        child = curve_io.polyline_object(f"{obj.name} feature lines", vertices[indices], offsets, radius,
                                         feature_material(), cyclic)
        child[CURVE_PROPERTY] = True
        for collection in obj.users_collection:
            collection.objects.link(child)
        child.parent = obj  # points are in the object's space: the curves follow it
    return int(feature_edge.sum()), int((index < 0).sum())


def summary(result, edges, missing):
    counts = ", ".join(f"{len(result[k]):,} {k.replace('_', ' ')}" for k in ("nodes",) + PATH_KINDS)
    text = f"{edges:,} feature edges; {counts}; {result['num_patches']:,} patches"
    if missing:
        text += f" ({missing:,} feature edges are diagonals of n-gons and not marked)"
    return text


def triangle_mesh_of(operator, obj, context):
    """The object's own mesh (no modifiers: the results belong to its vertices and edges), or None
    after reporting why not."""
    if len(obj.data.polygons) == 0:
        operator.report({'ERROR'}, f"surfvol: {obj.name!r} has no faces, so it has no feature lines")
        return None
    return mesh_io.read_triangles(obj, context.evaluated_depsgraph_get(), use_modifiers=False, corner_normals=False)


class SURFVOL_OT_feature_lines(bpy.types.Operator):
    """Detect feature lines and the patches between them, stored as feature_* attributes and a curve object"""

    bl_idname = "surfvol.feature_lines"
    bl_label = "Feature Lines"
    bl_options = {'REGISTER', 'UNDO'}

    pipeline: EnumProperty(
        name="Pipeline",
        description="How the feature region is found before it is thinned to lines",
        items=(
            ('CREASE', "Creases",
             "Refine the mesh, estimate curvature, mark creases sharper than the crease angle (max |k| times "
             "the 1-ring width); measured on CAD meshes"),
            ('PERCENTILE', "Curvature Percentile",
             "Mark the vertices whose max |k| is above a percentile, on the mesh as it is (the thesis' "
             "setting for dense, evenly sampled meshes)"),
        ),
        default='CREASE',
    )
    crease_angle: FloatProperty(name="Crease Angle", description="Creases whose faces bend by more than this "
                                "are features", default=math.radians(30.0), min=math.radians(1.0),
                                max=math.radians(180.0), subtype='ANGLE')
    refine_levels: IntProperty(name="Refinement", description="Rounds of midpoint subdivision before the "
                               "curvature (fewer if the refined mesh would exceed a million vertices)",
                               default=3, min=0, max=6)
    percentile: FloatProperty(name="Percentile", description="Vertices above this percentile of max |k| form "
                              "the feature region", default=85.0, min=0.0, max=100.0, subtype='PERCENTAGE')
    closing: IntProperty(name="Closing", description="Closing iterations: fill holes in the region",
                         default=1, min=0, max=20)
    opening: IntProperty(name="Opening", description="Opening iterations: remove small specks of the region",
                         default=0, min=0, max=20)
    prune_length: IntProperty(name="Prune Length (m)", description="Branches of at most m vertices are removed "
                              "(on the refined mesh with the crease pipeline)", default=4, min=0, max=1000)
    boundary_complex: BoolProperty(name="Boundary Is Complex", description="Mesh boundaries are part of the "
                                   "lines (marked boundary vertices are never thinned away)", default=False)
    mark_freestyle: BoolProperty(
        name="Mark Freestyle Edges",
        description="Mark the feature edges as Freestyle edges (Line Art and Freestyle render them with "
        "Edge Marks on); marks made by the previous run are removed first",
        default=True)
    mark_sharp: BoolProperty(
        name="Mark Sharp",
        description="Mark the feature edges as sharp (shading, Freestyle's Sharp edges); sharp marks made "
        "by the previous run are removed first",
        default=False)
    curves: BoolProperty(name="Curves", description="A child curve object with one spline per arc, branch, "
                         "isolated line and loop", default=True)
    curve_radius: FloatProperty(name="Curve Radius", description="Radius of the curve tubes; 0: automatic "
                                f"({RADIUS_OF_EDGE:g} of the mean edge length)", default=0.0, min=0.0,
                                subtype='DISTANCE')


    @classmethod
    def poll(cls, context):
        return poll_with_message(cls, unavailable_message(context))

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.prop(self, "pipeline")
        if self.pipeline == 'CREASE':
            layout.prop(self, "crease_angle")
            layout.prop(self, "refine_levels")
        else:
            layout.prop(self, "percentile")
        layout.prop(self, "closing")
        layout.prop(self, "opening")
        layout.prop(self, "prune_length")
        layout.prop(self, "boundary_complex")
        layout.prop(self, "mark_freestyle")
        layout.prop(self, "mark_sharp")
        row = layout.row(align=True)
        row.prop(self, "curves")
        sub = row.row()
        sub.active = self.curves
        sub.prop(self, "curve_radius", text="Radius")

    def execute(self, context):
        obj = context.active_object
        start = time.perf_counter()
        mesh = triangle_mesh_of(self, obj, context)
        if mesh is None:
            return {'CANCELLED'}
        surfvol = native.module
        options = dict(closing=self.closing, opening=self.opening, prune_length=self.prune_length,
                       boundary_complex=self.boundary_complex)
        try:
            with ProgressForwarder(context.window_manager) as progress:
                if self.pipeline == 'CREASE':
                    result = surfvol.feature_lines_from_curvature(
                        mesh.vertices, mesh.triangles, threshold=math.degrees(self.crease_angle),
                        threshold_mode="angle", refine_levels=self.refine_levels, progress=progress, **options)
                else:
                    curvature = surfvol.curvature(mesh.vertices, mesh.triangles)
                    values = np.maximum(np.abs(curvature.k1), np.abs(curvature.k2))
                    result = surfvol.feature_lines(mesh.vertices, mesh.triangles, values, threshold=self.percentile,
                                                   threshold_mode="percentile", progress=progress, **options)
        except surfvol.Error as error:  # InvalidInput (e.g. non-manifold), Cancelled, ...
            self.report({'ERROR'}, f"surfvol: feature lines of {obj.name!r} failed: {error}")
            return {'CANCELLED'}
        settings = {"mark_freestyle": self.mark_freestyle, "mark_sharp": self.mark_sharp, "curves": self.curves,
                    "curve_radius": self.curve_radius, "boundary_complex": self.boundary_complex}
        edges, missing = store(obj, mesh, result, settings)
        refined = (f", found on {result['refined_vertices']:,} vertices after {result['refinement_levels']} "
                   "refinements" if self.pipeline == 'CREASE' else "")
        self.report({'WARNING' if missing else 'INFO'},
                    f"surfvol: feature lines of {obj.name!r}: {summary(result, edges, missing)}{refined} "
                    f"in {format_duration(time.perf_counter() - start)}")
        return {'FINISHED'}


def edit_unavailable_message(context):
    if native.module is None:
        return native.problem
    obj = context.active_object
    if obj is None or obj.type != 'MESH' or context.mode != 'EDIT_MESH':
        return "Edit a mesh in Edit Mode"
    if obj.data.library is not None:
        return f"The mesh {obj.data.name!r} is linked from a library and cannot be changed"
    if CLASS_ATTRIBUTE not in obj.data.attributes:
        return "Run surfvol Feature Lines on the mesh first"
    return None


class SURFVOL_OT_feature_edit(bpy.types.Operator):
    """Add or remove the selected vertices to or from the feature lines and re-skeletonize them"""

    bl_idname = "surfvol.feature_edit"
    bl_label = "Edit Feature Lines"
    bl_options = {'REGISTER', 'UNDO'}

    action: EnumProperty(
        name="Action",
        items=(('ADD', "Add", "Add the selected vertices to the feature set"),
               ('REMOVE', "Remove", "Remove the selected vertices from the feature set")),
        default='ADD')
    prune_length: IntProperty(name="Prune Length (m)", description="Branches of at most m vertices are removed "
                              "after thinning; 0 keeps every line drawn by hand", default=0, min=0, max=1000)

    @classmethod
    def poll(cls, context):
        return poll_with_message(cls, edit_unavailable_message(context))

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.prop(self, "action", expand=True)
        layout.prop(self, "prune_length")

    def execute(self, context):
        obj = context.active_object
        # The edit mesh is written to obj.data on leaving Edit Mode, and
        # attributes written there are read back on entering it.
        bpy.ops.object.mode_set(mode='OBJECT')
        try:
            return self.edit(context, obj)
        finally:
            bpy.ops.object.mode_set(mode='EDIT')

    def edit(self, context, obj):
        start = time.perf_counter()
        data = obj.data
        selected = np.empty(len(data.vertices), np.bool_)
        data.vertices.foreach_get("select", selected)
        if not selected.any():
            self.report({'ERROR'}, f"surfvol: no vertices of {obj.name!r} are selected")
            return {'CANCELLED'}
        classes = mesh_io.read_attribute(data, CLASS_ATTRIBUTE, 'INT', 'POINT')
        if classes is None:
            self.report({'ERROR'}, f"surfvol: {CLASS_ATTRIBUTE!r} of {obj.name!r} is not an INT POINT attribute; "
                        "run surfvol Feature Lines first")
            return {'CANCELLED'}
        mesh = triangle_mesh_of(self, obj, context)
        if mesh is None:
            return {'CANCELLED'}
        current = classes > 0
        region = current | selected if self.action == 'ADD' else current & ~selected
        # Marks, curves and boundary as the last run made them.
        settings = {**DEFAULT_SETTINGS, **data.get(SETTINGS_PROPERTY, {})}
        boundary_complex = bool(settings["boundary_complex"])
        surfvol = native.module
        try:
            result = surfvol.feature_lines_from_region(mesh.vertices, mesh.triangles, region,
                                                       prune_length=self.prune_length,
                                                       boundary_complex=boundary_complex)
        except surfvol.Error as error:
            self.report({'ERROR'}, f"surfvol: editing the feature lines of {obj.name!r} failed: {error}")
            return {'CANCELLED'}
        edges, missing = store(obj, mesh, result, settings)
        verb = "added" if self.action == 'ADD' else "removed"
        self.report({'WARNING' if missing else 'INFO'},
                    f"surfvol: {int(selected.sum()):,} vertices {verb}, feature lines of {obj.name!r}: "
                    f"{summary(result, edges, missing)} in {format_duration(time.perf_counter() - start)}")
        return {'FINISHED'}


def menu_entry(self, context):
    self.layout.operator(SURFVOL_OT_feature_lines.bl_idname, text="surfvol Feature Lines", icon='EDGESEL')


def edit_menu_entry(self, context):
    self.layout.separator()
    self.layout.operator(SURFVOL_OT_feature_edit.bl_idname, text="surfvol Add to Feature Lines",
                         icon='ADD').action = 'ADD'
    self.layout.operator(SURFVOL_OT_feature_edit.bl_idname, text="surfvol Remove from Feature Lines",
                         icon='REMOVE').action = 'REMOVE'


def draw_panel(layout, context):
    layout.operator(SURFVOL_OT_feature_lines.bl_idname, icon='EDGESEL')
    row = layout.row(align=True)
    row.operator(SURFVOL_OT_feature_edit.bl_idname, text="Add", icon='ADD').action = 'ADD'
    row.operator(SURFVOL_OT_feature_edit.bl_idname, text="Remove", icon='REMOVE').action = 'REMOVE'


# Registration (see registry.py).
CLASSES = (SURFVOL_OT_feature_lines, SURFVOL_OT_feature_edit)
MENU_ENTRIES = (("VIEW3D_MT_object", menu_entry), ("VIEW3D_MT_edit_mesh_vertices", edit_menu_entry))
