"""Connectivity coding in Blender (thesis Chapter 4): ``.svc`` export and
import (File menu) and the operator ``surfvol.stripify``.

The native module does all the work (surfvol.write_svc, read_svc, stripify);
this file moves whole arrays between Blender and it.

Faces with more than three corners: the exporter codes Blender's own loop
triangles (the triangles the viewport draws) of a temporary copy, the mesh
itself is not changed. ``surfvol.stripify`` stores one strip per triangle as
FACE attributes, so with Triangulate on (default) it first splits quads and
n-gons into triangles with Blender's Triangulate (bmesh, Beauty), keeping UVs
and other attributes; with it off such meshes are refused.
"""
import time
from pathlib import Path

import bmesh
import bpy
import numpy as np
from bpy.props import BoolProperty, EnumProperty, IntProperty, StringProperty
from bpy_extras.io_utils import ExportHelper, ImportHelper

from . import mesh_io, native
from .operator_support import format_duration, poll_with_message, unavailable_message

# Public API (docs/blender.md): the attributes surfvol.stripify writes.
STRIP_ID = "strip_id"  # FACE, INT: the strip of each triangle, 0 .. strips - 1
STRIP_INDEX = "strip_index"  # FACE, INT: place of the triangle in its strip, 0 .. length - 1
STRIP_COLOR = "strip_color"  # CORNER, FLOAT_COLOR: a hue per strip, darker towards the strip's end

CODERS = (
    ('ARITHMETIC', "F&AC (arithmetic)", "FIXED bits through an adaptive binary arithmetic coder"),
    ('CONTEXT', "Context", "Tree first with contexts from the partly decoded mesh and the tree, mixed "
     "(beyond the thesis): the smallest files; needs the postorder traversal"),
    ('TREE_FIRST', "Tree First", "Child bits, then the length's offset among the legal lengths, arithmetic coded "
     "(thesis 4.3.4); postorder: node by node, preorder: the whole shape first"),
    ('TREE_FIRST_CLEARED', "Tree First (Valence-3 Cleared)", "Tree first after removing interior valence-3 "
     "vertices, which are put back by the decoder (thesis 4.3.6); smaller on some meshes; needs the postorder "
     "traversal"),
    ('SEPARATE', "Separate Streams", "The tree alone, then the strip lengths alone, each arithmetic coded "
     "(thesis Table 4.2); choose Tree Code and Length Order"),
    ('HUFFMAN', "HC (Huffman)", "Huffman code of the node symbols 4 length + children"),
    ('FIXED', "FIXED", "Fixed code: length in unary, then the open child bits; under 4 bits per vertex"),
)
TRAVERSALS = (
    ('POSTORDER', "Postorder", "Reverse decoding in one pass (Algorithm 4.3)"),
    ('PREORDER', "Preorder", "Top-down decoding (Algorithm 4.2)"),
)
TREE_CODES = (
    ('LETTERS', "Child Letters", "Two child bits per node (L, R, S, E) in the file's traversal"),
    ('ZAKS', "Zaks Sequence", "Preorder of the completed tree, 1 per node and 0 per missing child; needs the "
     "preorder traversal"),
)
LENGTH_ORDERS = (
    ('POSTORDER', "Postorder", "Strip lengths in postorder"),
    ('PREORDER', "Preorder", "Strip lengths in preorder"),
    ('INORDER', "Inorder", "Strip lengths in inorder (possible because the tree comes first)"),
    ('LEVEL_ORDER', "Level Order", "Strip lengths breadth first"),
)
SVC_EXTENSION = ".svc"


def _plural(count, word, plural=None):
    return f"{count:,} {word if count == 1 else plural or word + 's'}"


def _triangulated_note(mesh):
    if not mesh.non_triangles:
        return ""
    return f" ({_plural(mesh.non_triangles, 'quad/n-gon', 'quads/n-gons')} triangulated)"


def strip_colors(strip_id, strip_index):
    """(m, 4) linear RGBA per triangle: hue from the strip (golden-ratio steps, so
    strips with nearby numbers differ), value falling from 1 to 0.55 along the
    strip, so the order of its triangles shows."""
    count = np.bincount(strip_id) if len(strip_id) else np.zeros(0, np.int64)
    length = count[strip_id]
    hue = (strip_id * 0.6180339887498949) % 1.0
    saturation = 0.7
    value = 1.0 - 0.45 * strip_index / np.maximum(length - 1, 1)
    # HSV to RGB for whole arrays: channel c is v (1 - s clamp(min(k, 4 - k), 0, 1)),
    # k = (n + 6 h) mod 6 with n = 5, 3, 1 for red, green, blue.
    k = (np.array([5.0, 3.0, 1.0]) + 6.0 * hue[:, None]) % 6.0
    rgb = value[:, None] * (1.0 - saturation * np.clip(np.minimum(k, 4.0 - k), 0.0, 1.0))
    return np.column_stack([rgb, np.ones(len(strip_id))]).astype(np.float32)


class SURFVOL_OT_export_svc(bpy.types.Operator, ExportHelper):
    """Write the active mesh as a .svc file: connectivity coded with zig-zag strips, quantized positions"""

    bl_idname = "surfvol.export_svc"
    bl_label = "Export surfvol Connectivity (.svc)"
    bl_options = {'REGISTER', 'UNDO'}  # UNDO: the redo panel re-exports with other options

    filename_ext = SVC_EXTENSION
    filter_glob: StringProperty(default="*.svc", options={'HIDDEN'})
    coder: EnumProperty(name="Coder", description="Entropy coder of the strip tree (thesis 4.3)", items=CODERS,
                        default='ARITHMETIC')
    traversal: EnumProperty(name="Traversal", description="Node order in the file, and with it the decoder",
                            items=TRAVERSALS, default='POSTORDER')
    tree_code: EnumProperty(name="Tree Code", description="How the Separate Streams coder sends the tree",
                            items=TREE_CODES, default='LETTERS')
    length_order: EnumProperty(name="Length Order", description="Order of the strip lengths in the Separate Streams "
                               "coder", items=LENGTH_ORDERS, default='POSTORDER')
    position_bits: IntProperty(
        name="Position Bits",
        description="Bits per coordinate of the positions, quantized on a uniform grid over the bounding box "
        "(error at most extent / (2 (2^bits - 1)) per axis); 0 writes connectivity only",
        default=16, min=0, max=31)
    use_modifiers: BoolProperty(name="Apply Modifiers", description="Export the mesh as its modifiers make it",
                                default=True)

    @classmethod
    def poll(cls, context):
        # Reading only: a mesh linked from a library is fine.
        return poll_with_message(cls, unavailable_message(context, changes_mesh=False))

    def execute(self, context):
        obj = context.active_object
        start = time.perf_counter()
        mesh = mesh_io.read_triangles(obj, context.evaluated_depsgraph_get(), use_modifiers=self.use_modifiers,
                                      corner_normals=False, same_vertices=False)
        surfvol = native.module
        path = Path(bpy.path.abspath(self.filepath))
        try:
            encoded = surfvol.write_svc(str(path), mesh.vertices, mesh.triangles, coder=self.coder.lower(),
                                        traversal=self.traversal.lower(), position_bits=self.position_bits,
                                        tree_code=self.tree_code.lower(), length_order=self.length_order.lower())
        except surfvol.Error as error:
            self.report({'ERROR'}, f"surfvol: export of {obj.name!r} failed: {error}")
            return {'CANCELLED'}
        vertices = max(len(mesh.vertices), 1)
        positions = f"positions {self.position_bits} bits" if self.position_bits else "no positions"
        self.report({'INFO'}, f"surfvol: exported {obj.name!r} to {path.name}: {_plural(len(mesh.vertices), 'vertex', 'vertices')}, "
                    f"{_plural(len(mesh.triangles), 'triangle')}{_triangulated_note(mesh)}; connectivity "
                    f"{encoded.bits_per_vertex:.3f} bits per vertex ({self.coder.lower()}, payload "
                    f"{encoded.payload_bits / vertices:.3f}), {_plural(encoded.nodes, 'zig-zag strip')}, "
                    f"{_plural(encoded.splits, 'split')}; file {path.stat().st_size:,} bytes ({positions}) in "
                    f"{format_duration(time.perf_counter() - start)}")
        return {'FINISHED'}


class SURFVOL_OT_import_svc(bpy.types.Operator, ImportHelper):
    """Read a .svc file (surfvol connectivity code) as a new mesh object"""

    bl_idname = "surfvol.import_svc"
    bl_label = "Import surfvol Connectivity (.svc)"
    bl_options = {'REGISTER', 'UNDO'}

    filename_ext = SVC_EXTENSION
    filter_glob: StringProperty(default="*.svc", options={'HIDDEN'})

    @classmethod
    def poll(cls, context):
        return poll_with_message(cls, unavailable_message(context, active_mesh=False))

    def execute(self, context):
        start = time.perf_counter()
        surfvol = native.module
        path = Path(bpy.path.abspath(self.filepath))
        try:  # everything is checked before anything is created
            vertices, triangles, info = surfvol.read_svc(str(path))
        except surfvol.Error as error:
            self.report({'ERROR'}, f"surfvol: cannot import {path.name}: {error}")
            return {'CANCELLED'}
        if vertices is None:
            vertices = np.zeros((info["num_vertices"], 3))
        mesh = mesh_io.new_triangle_mesh(path.stem, vertices, triangles)
        obj = bpy.data.objects.new(path.stem, mesh)
        context.collection.objects.link(obj)
        for other in context.selected_objects:
            other.select_set(False)
        obj.select_set(True)
        context.view_layer.objects.active = obj
        message = (f"surfvol: imported {obj.name!r} from {path.name}: {_plural(len(vertices), 'vertex', 'vertices')}, "
                   f"{_plural(len(triangles), 'triangle')} ({info['coder']}, {info['traversal']}, ")
        duration = format_duration(time.perf_counter() - start)
        if info["position_bits"]:
            self.report({'INFO'}, f"{message}positions {info['position_bits']} bits) in {duration}")
        else:
            self.report({'WARNING'}, f"{message}connectivity only) in {duration}; the file has no positions, "
                        "all vertices are at the origin")
        return {'FINISHED'}


class SURFVOL_OT_stripify(bpy.types.Operator):
    """Cover the mesh with triangle strips from its strip tree (thesis 4.4), stored as strip_id, strip_index
    and strip_color"""

    bl_idname = "surfvol.stripify"
    bl_label = "Stripify"
    bl_options = {'REGISTER', 'UNDO'}

    extension: EnumProperty(
        name="Extension",
        description="How strips continue through the strip tree",
        items=(
            ('OPTIMAL', "Optimal", "The cheapest choice at every node over the whole tree (fewest vertices sent)"),
            ('GREEDY', "Greedy", "The thesis' rule: continue into the natural child"),
        ),
        default='OPTIMAL',
    )
    triangulate: BoolProperty(
        name="Triangulate",
        description="Split quads and n-gons into triangles first (Blender's Triangulate, Beauty); strips are "
        "made of triangles, and the attributes are stored per face",
        default=True,
    )

    @classmethod
    def poll(cls, context):
        return poll_with_message(cls, unavailable_message(context))

    def execute(self, context):
        obj = context.active_object
        data = obj.data
        start = time.perf_counter()
        sizes = np.empty(len(data.polygons), np.int32)
        data.polygons.foreach_get("loop_total", sizes)
        non_triangles = int(np.count_nonzero(sizes > 3))
        if non_triangles and not self.triangulate:
            self.report({'ERROR'}, f"surfvol: {obj.name!r} has {_plural(non_triangles, 'quad/n-gon', 'quads/n-gons')}: "
                        "strips are made of triangles; turn on Triangulate or triangulate the mesh (Ctrl+T in Edit Mode)")
            return {'CANCELLED'}
        surfvol = native.module
        bm = source = None
        try:
            if non_triangles:  # the mesh changes only once the strips are made
                bm = bmesh.new()
                bm.from_mesh(data)
                bmesh.ops.triangulate(bm, faces=bm.faces[:], quad_method='BEAUTY', ngon_method='BEAUTY')
                source = bpy.data.meshes.new(f"{data.name} triangulated")
                bm.to_mesh(source)
            vertices, triangles = mesh_io.read_triangle_faces(source or data)
            try:
                strips = surfvol.stripify(vertices, triangles, extension=self.extension.lower())
            except surfvol.Error as error:
                self.report({'ERROR'}, f"surfvol: stripify of {obj.name!r} failed: {error}")
                return {'CANCELLED'}
            if bm is not None:
                bm.to_mesh(data)
        finally:
            if bm is not None:
                bm.free()
            if source is not None:
                bpy.data.meshes.remove(source)

        # Triangle i is face i: the mesh has only triangles now, and loop
        # triangles follow the faces.
        strip_id, strip_index = strips.face_strip, strips.face_strip_index
        mesh_io.write_attributes(data, 'FACE', {STRIP_ID: ('INT', strip_id), STRIP_INDEX: ('INT', strip_index)})
        colors = strip_colors(strip_id, strip_index)
        mesh_io.write_attributes(data, 'CORNER', {STRIP_COLOR: ('FLOAT_COLOR', colors[mesh_io.corner_faces(data)])})
        mesh_io.show_color_attribute(data, STRIP_COLOR)
        note = f", {_plural(non_triangles, 'quad/n-gon', 'quads/n-gons')} triangulated" if non_triangles else ""
        self.report({'INFO'}, f"surfvol: stripify {obj.name!r}: {_plural(len(triangles), 'triangle')} in "
                    f"{_plural(strips.strips, 'strip')} ({_plural(strips.swaps, 'swap')}{note}); "
                    f"{strips.cost:,} vertices sent, {100 * strips.saving:.1f}% fewer than 3 per triangle; in "
                    f"{format_duration(time.perf_counter() - start)}")
        return {'FINISHED'}


def export_menu_entry(self, context):
    self.layout.operator(SURFVOL_OT_export_svc.bl_idname, text="surfvol Connectivity (.svc)")


def import_menu_entry(self, context):
    self.layout.operator(SURFVOL_OT_import_svc.bl_idname, text="surfvol Connectivity (.svc)")


def object_menu_entry(self, context):
    self.layout.operator(SURFVOL_OT_stripify.bl_idname, text="surfvol Stripify", icon='MOD_TRIANGULATE')


def draw_panel(layout, context):
    layout.operator(SURFVOL_OT_stripify.bl_idname, icon='MOD_TRIANGULATE')
    row = layout.row(align=True)
    row.operator(SURFVOL_OT_import_svc.bl_idname, text="Import .svc", icon='IMPORT')
    row.operator(SURFVOL_OT_export_svc.bl_idname, text="Export .svc", icon='EXPORT')


# Registration (see registry.py).
CLASSES = (SURFVOL_OT_export_svc, SURFVOL_OT_import_svc, SURFVOL_OT_stripify)
MENU_ENTRIES = (("TOPBAR_MT_file_export", export_menu_entry), ("TOPBAR_MT_file_import", import_menu_entry),
                ("VIEW3D_MT_object", object_menu_entry))
