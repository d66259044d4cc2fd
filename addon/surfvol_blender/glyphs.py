"""The operator ``surfvol.curvature_glyphs``: the pictures of thesis 3.2.3 as curve objects.

Focal surfaces x_K = x + s_K |K| n and x_H = x + s_H |H| n are drawn by their
boundary curves, green where K (H) is positive and red where it is negative,
and the principal directions as segments (x - s_L t, x + s_L t). The native
module computes all the geometry (surfvol.triangle_curvature_glyphs and
vertex_curvature_glyphs); this file only reads the mesh and makes objects.
"""
import time

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty

from . import curve_io, mesh_io, native
from .operator_support import ProgressForwarder, format_duration, poll_with_message, unavailable_message

# Public API (docs/blender.md): one child object per kind, named "<object> <label>",
# with the custom property GLYPH_PROPERTY = kind.
GLYPH_PROPERTY = "surfvol_glyph"
KINDS = {
    # kind: (label, colour)
    "gauss_positive": ("K+", (0.05, 0.6, 0.05, 1.0)),
    "gauss_negative": ("K-", (0.8, 0.05, 0.05, 1.0)),
    "mean_positive": ("H+", (0.05, 0.6, 0.05, 1.0)),
    "mean_negative": ("H-", (0.8, 0.05, 0.05, 1.0)),
    "dir1": ("t1", (0.1, 0.2, 0.9, 1.0)),
    "dir2": ("t2", (0.9, 0.5, 0.05, 1.0)),
}
MATERIAL_PREFIX = "surfvol glyph "
THICKNESS_OF_SEGMENT = 0.06  # automatic tube radius: this fraction of s_L


def glyph_material(kind):
    """The shared material of a glyph kind (made once per file)."""
    label, colour = KINDS[kind]
    name = MATERIAL_PREFIX + label
    material = bpy.data.materials.get(name)
    if material is None:
        material = bpy.data.materials.new(name)
        material.diffuse_color = colour  # Solid viewport
        material.use_nodes = True
        bsdf = material.node_tree.nodes.get("Principled BSDF")
        if bsdf is not None:
            bsdf.inputs["Base Color"].default_value = colour
    return material


def remove_glyphs(obj):
    """Deletes the glyph objects made for `obj` earlier (and their curve data)."""
    for child in [c for c in obj.children if GLYPH_PROPERTY in c]:
        data = child.data
        bpy.data.objects.remove(child)
        if data is not None and data.users == 0:
            (bpy.data.hair_curves if isinstance(data, bpy.types.Curves) else bpy.data.curves).remove(data)


class SURFVOL_OT_curvature_glyphs(bpy.types.Operator):
    """Draw focal surfaces of Gaussian and mean curvature and principal directions as curve objects"""

    bl_idname = "surfvol.curvature_glyphs"
    bl_label = "Curvature Glyphs"
    bl_options = {'REGISTER', 'UNDO'}

    setting: EnumProperty(
        name="Setting",
        description="Which curvature tensor is drawn",
        items=(
            ('TRIANGLES', "Independent Triangles",
             "The normal-based tensor of each triangle (thesis 3.2.2): curves of neighbouring triangles do not "
             "meet, directions need not be perpendicular"),
            ('VERTICES', "Averaged at Vertices",
             "The per-vertex tensor (as surfvol.curvature computes it), interpolated along the edges"),
        ),
        default='TRIANGLES',
    )
    normals: EnumProperty(
        name="Normals",
        description="Vertex normals the tensor is estimated from",
        items=(
            ('AREA', "Area Weighted", "Estimate normals, weighting face normals by face area"),
            ('ANGLE', "Angle Weighted", "Estimate normals, weighting face normals by corner angle"),
            ('BLENDER', "Blender Normals", "Blender's face-corner normals, averaged per vertex"),
        ),
        default='AREA',
    )
    show_gauss: BoolProperty(name="Gaussian", description="Focal surface of K", default=True)
    show_mean: BoolProperty(name="Mean", description="Focal surface of H", default=False)
    show_directions: BoolProperty(name="Directions", description="Principal-direction segments", default=True)
    subdivisions: IntProperty(
        name="Sampling Density",
        description="Pieces per edge of the focal curves (more: smoother curves, more points)",
        default=4, min=1, max=16)
    direction_subdivisions: IntProperty(
        name="Direction Density",
        description="Independent triangles: directions at the inner points of a grid with this many pieces per "
        "edge (1-3: one per triangle, at the centroid; 4: 3 per triangle)",
        default=1, min=1, max=16)
    scale_gauss: FloatProperty(name="Scale K", description="s_K (length per unit K); 0: automatic",
                               default=0.0, min=0.0, subtype='DISTANCE')
    scale_mean: FloatProperty(name="Scale H", description="s_H (length per unit H); 0: automatic",
                              default=0.0, min=0.0, subtype='DISTANCE')
    scale_directions: FloatProperty(name="Scale Directions", description="s_L, half the segment length; "
                                    "0: automatic (40% of the mean edge length)", default=0.0, min=0.0,
                                    subtype='DISTANCE')
    thickness: FloatProperty(name="Thickness", description="Radius of the rendered tubes; 0: automatic",
                             default=0.0, min=0.0, subtype='DISTANCE')
    use_modifiers: BoolProperty(name="Use Modifiers", description="Draw the mesh as deformed by its modifiers "
                                "(they must keep the vertices)", default=True)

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
            self.report({'ERROR'}, f"surfvol: {obj.name!r}: {error}; apply the modifiers, or turn off Use Modifiers")
            return {'CANCELLED'}
        surfvol = native.module
        options = dict(subdivisions=self.subdivisions, scale_gauss=self.scale_gauss, scale_mean=self.scale_mean,
                       scale_directions=self.scale_directions, gauss=self.show_gauss, mean=self.show_mean,
                       directions=self.show_directions)
        try:
            with ProgressForwarder(context.window_manager) as progress:
                normals = None
                if self.normals == 'BLENDER':
                    normals = surfvol.vertex_normals_from_corners(mesh.vertices, mesh.triangles, mesh.corner_normals)
                weighting = "area" if self.normals == 'BLENDER' else self.normals.lower()
                if self.setting == 'TRIANGLES':
                    glyphs = surfvol.triangle_curvature_glyphs(
                        mesh.vertices, mesh.triangles, normals, direction_subdivisions=self.direction_subdivisions,
                        normal_weighting=weighting, progress=progress, **options)
                else:
                    curvature = surfvol.curvature(mesh.vertices, mesh.triangles, normals, normal_weighting=weighting)
                    glyphs = surfvol.vertex_curvature_glyphs(mesh.vertices, mesh.triangles, curvature,
                                                             progress=progress, **options)
        except surfvol.Error as error:
            self.report({'ERROR'}, f"surfvol: curvature glyphs of {obj.name!r} failed: {error}")
            return {'CANCELLED'}

        remove_glyphs(obj)
        radius = self.thickness or THICKNESS_OF_SEGMENT * glyphs.scale_directions
        made, points = [], 0
        for kind, (label, _) in KINDS.items():
            lines = getattr(glyphs, kind)
            if len(lines) == 0:
                continue
            child = curve_io.polyline_object(f"{obj.name} {label}", lines.points, lines.offsets, radius,
                                             glyph_material(kind))
            child[GLYPH_PROPERTY] = kind
            for collection in obj.users_collection:
                collection.objects.link(child)
            child.parent = obj  # points are in the object's space: the glyphs follow it
            made.append(label)
            points += len(lines.points)
        self.report({'INFO'}, f"surfvol: curvature glyphs of {obj.name!r}: {', '.join(made) or 'nothing'} "
                    f"({points:,} points; s_K {glyphs.scale_gauss:.3g}, s_H {glyphs.scale_mean:.3g}, "
                    f"s_L {glyphs.scale_directions:.3g}) in {format_duration(time.perf_counter() - start)}")
        return {'FINISHED'}


def menu_entry(self, context):
    self.layout.operator(SURFVOL_OT_curvature_glyphs.bl_idname, text="surfvol Curvature Glyphs", icon='CURVE_DATA')


def draw_panel(layout, context):
    layout.operator(SURFVOL_OT_curvature_glyphs.bl_idname, icon='CURVE_DATA')


# Registration (see registry.py).
CLASSES = (SURFVOL_OT_curvature_glyphs,)
MENU_ENTRIES = (("VIEW3D_MT_object", menu_entry),)
