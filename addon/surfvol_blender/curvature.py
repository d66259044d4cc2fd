"""The operator ``surfvol.curvature``: Blender glue around ``surfvol.curvature``."""
import time

import bpy
import numpy as np
from bpy.props import BoolProperty, EnumProperty, FloatProperty

from . import mesh_io, native
from .operator_support import ProgressForwarder, format_duration, poll_with_message, unavailable_message

# Public API: the attributes the operator writes (see docs/blender.md).
SCALAR_ATTRIBUTES = {"k1": "curv_k1", "k2": "curv_k2", "mean": "curv_mean", "gauss": "curv_gauss"}
VECTOR_ATTRIBUTES = {"dir1": "curv_dir1", "dir2": "curv_dir2"}
COLOR_ATTRIBUTE = "curv_color"


class SURFVOL_OT_curvature(bpy.types.Operator):
    """Estimate curvature and principal directions per vertex, stored as curv_* attributes"""

    bl_idname = "surfvol.curvature"
    bl_label = "Curvature"
    bl_options = {'REGISTER', 'UNDO'}

    normals: EnumProperty(
        name="Normals",
        description="Vertex normals the curvature is estimated from",
        items=(
            ('AREA', "Area Weighted", "Estimate normals, weighting face normals by face area"),
            ('ANGLE', "Angle Weighted", "Estimate normals, weighting face normals by corner angle"),
            ('BLENDER', "Blender Normals",
             "Blender's own face-corner normals (smooth/flat shading, sharp edges, custom normals), "
             "averaged per vertex"),
        ),
        default='AREA',
    )
    vertex_weighting: EnumProperty(
        name="Vertex Weighting",
        description="How the tensors of the triangles around a vertex are averaged",
        items=(
            ('UNIFORM', "Uniform", "Plain average, as in the thesis"),
            ('AREA', "Area", "Weighted by triangle area"),
        ),
        default='UNIFORM',
    )
    color_by: EnumProperty(
        name="Colour",
        description="Quantity shown by the colour attribute curv_color (blue negative, white 0, red positive)",
        items=(
            ('MEAN', "Mean", "Mean curvature H = (k1 + k2) / 2"),
            ('GAUSS', "Gaussian", "Gaussian curvature K = k1 k2"),
            ('K1', "Maximal (k1)", "Maximal principal curvature"),
            ('K2', "Minimal (k2)", "Minimal principal curvature"),
        ),
        default='MEAN',
    )
    color_percentile: FloatProperty(
        name="Colour Range",
        description="Percentile of |value| that maps to full red/blue; lower it to see more contrast, "
        "extreme vertices then saturate",
        default=98.0,
        min=50.0,
        max=100.0,
        subtype='PERCENTAGE',
    )
    use_modifiers: BoolProperty(
        name="Use Modifiers",
        description="Measure the mesh as deformed by its modifiers and shape keys; modifiers must keep "
        "the vertices (deform only, e.g. Displace, Simple Deform, Armature)",
        default=True,
    )

    @classmethod
    def poll(cls, context):
        return poll_with_message(cls, unavailable_message(context))

    def execute(self, context):
        obj = context.active_object
        start = time.perf_counter()
        try:
            mesh = mesh_io.read_triangles(obj, context.evaluated_depsgraph_get(), use_modifiers=self.use_modifiers,
                                          corner_normals=self.normals == 'BLENDER')
        except mesh_io.TopologyChanged as error:
            self.report({'ERROR'}, f"surfvol: {obj.name!r}: {error}, so the curvature cannot be stored "
                        "on its vertices; apply the modifiers, or turn off Use Modifiers")
            return {'CANCELLED'}
        surfvol = native.module
        try:
            with ProgressForwarder(context.window_manager) as progress:
                if self.normals == 'BLENDER':
                    normals = surfvol.vertex_normals_from_corners(mesh.vertices, mesh.triangles, mesh.corner_normals)
                    weighting = "area"  # unused: the normals are given
                else:
                    normals, weighting = None, self.normals.lower()
                result = surfvol.curvature(mesh.vertices, mesh.triangles, normals, normal_weighting=weighting,
                                           vertex_weighting=self.vertex_weighting.lower(), progress=progress)
                values = getattr(result, self.color_by.lower())
                limit = surfvol.symmetric_range(values, self.color_percentile)
                colors = surfvol.diverging_colors(values, -limit, limit)
        except surfvol.Error as error:  # InvalidInput, Cancelled, ... derive from it
            self.report({'ERROR'}, f"surfvol: curvature of {obj.name!r} failed: {error}")
            return {'CANCELLED'}

        valid = result.valid
        attributes = {name: ('FLOAT', np.where(valid, getattr(result, key), 0.0))
                      for key, name in SCALAR_ATTRIBUTES.items()}
        attributes.update({name: ('FLOAT_VECTOR', np.where(valid[:, None], getattr(result, key), 0.0))
                           for key, name in VECTOR_ATTRIBUTES.items()})
        attributes[COLOR_ATTRIBUTE] = ('FLOAT_COLOR', colors)
        mesh_io.write_point_attributes(obj.data, attributes)
        mesh_io.show_color_attribute(obj.data, COLOR_ATTRIBUTE)

        message = (f"surfvol: curvature of {obj.name!r}: {len(mesh.vertices):,} vertices, "
                   f"{len(mesh.triangles):,} triangles in {format_duration(time.perf_counter() - start)}")
        if result.invalid_vertices:
            count = result.invalid_vertices
            self.report({'WARNING'}, f"{message}; {count:,} {'vertex' if count == 1 else 'vertices'} without a "
                        "usable triangle set to 0 (grey in curv_color)")
        else:
            self.report({'INFO'}, message)
        return {'FINISHED'}


def menu_entry(self, context):
    """Object menu entry (makes the operator findable with F3)."""
    self.layout.separator()
    self.layout.operator(SURFVOL_OT_curvature.bl_idname, text="surfvol Curvature", icon='MOD_SMOOTH')


def draw_panel(layout, context):
    """The operator in the sidebar, and how to show its colours once it has run."""
    layout.operator(SURFVOL_OT_curvature.bl_idname, icon='MOD_SMOOTH')
    obj = context.active_object
    mesh = obj.data if obj is not None and obj.type == 'MESH' else None
    if mesh is not None and COLOR_ATTRIBUTE in mesh.attributes:
        shading = context.space_data.shading
        column = layout.column(align=True)
        column.label(text=f"Shown: {COLOR_ATTRIBUTE}", icon='GROUP_VCOL')
        if shading.type == 'SOLID':
            column.prop(shading, "color_type", text="")


# Registration (see registry.py).
CLASSES = (SURFVOL_OT_curvature,)
MENU_ENTRIES = (("VIEW3D_MT_object", menu_entry),)
