"""The volume operators: ``surfvol.volume_isosurface`` (an iso-surface mesh of a
volume file), ``surfvol.volume_raycast`` (the active camera's view of an
iso-surface, ray cast exactly into an image datablock), thesis Chapter 8, and
``surfvol.volume_object`` (a volume file as a Blender Volume object, through
an OpenVDB file, for Blender's own volume rendering).

The native module reads the file, builds the model, extracts or ray casts the
surface; this file only moves arrays into Blender datablocks.
"""
import math
import os
import time

import bpy
import numpy as np
from mathutils import Vector
from bpy.app.handlers import persistent
from bpy.props import BoolProperty, EnumProperty, FloatProperty, FloatVectorProperty, IntProperty, \
    IntVectorProperty, StringProperty

from . import mesh_io, native
from .operator_support import ProgressForwarder, format_duration, poll_with_message, unavailable_message

# Public API (docs/blender.md): custom properties of the iso-surface objects,
# which surfvol.volume_raycast reads back.
PATH_PROPERTY = "surfvol_volume_path"
ISO_PROPERTY = "surfvol_volume_iso"
MODEL_PROPERTY = "surfvol_volume_model"
BOUNDARY_PROPERTY = "surfvol_volume_boundary"
RAW_PROPERTY = "surfvol_volume_raw"  # only for .raw files: {dims, dtype, spacing, origin, byte_order, header_bytes}
IMAGE_NAME = "surfvol Ray Cast"
# Ends an operator's report when the model was not rebuilt (ModelCache).
REUSED_NOTE = " (model reused: the file is unchanged)"
FILE_FILTER = "*.nrrd;*.nhdr;*.vtk;*.vdb;*.raw"

MODELS = (
    ('SUPER_SPLINE', "Super Spline", "Quadratic super spline on the type-6 partition (thesis 8.3): exact roots, "
     "smooth normals from its gradient"),
    ('TRILINEAR', "Trilinear", "Trilinear interpolation of the samples, central-difference gradients"),
    ('TRIQUADRATIC', "Triquadratic B-Spline", "Triquadratic tensor B-spline with the samples as coefficients"),
    ('LINEAR_TYPE6', "Linear on Type-6", "Linear interpolation on the type-6 partition of the sample cells"),
    ('FREUDENTHAL', "Quadratic C0 (Freudenthal)", "Quadratic interpolation on the Freudenthal partition"),
)
# The models with a ray caster, and its class in the native module.
RAYCASTERS = {'SUPER_SPLINE': "Raycaster", 'TRILINEAR': "TrilinearRaycaster", 'LINEAR_TYPE6': "LinearType6Raycaster",
              'FREUDENTHAL': "FreudenthalRaycaster"}
BOUNDARY_MODELS = ('SUPER_SPLINE', 'TRIQUADRATIC')  # the models with a boundary mode
BOUNDARIES = (
    ('CLAMP', "Clamp", "One cube per sample, the border repeated outside (a zero background stays zero)"),
    ('INTERIOR', "Interior", "Cubes of the inner samples only (the thesis' setting)"),
    ('LINEAR', "Linear", "One cube per sample, the data extrapolated linearly outside"),
)
NORMALS = (
    ('EXACT', "Exact (Gradient)", "Custom split normals -grad s / |grad s| of the model at the vertices: exact "
     "shading, but Blender takes about 2 s (3.4) or 0.7 s (4.3) per million triangles to set them"),
    ('SMOOTH', "Blender's Smooth Shading", "Blender's own smooth vertex normals, fast; the exact normals are kept "
     "in the point attribute surfvol_normal"),
)
TETRAHEDRA = (
    ('TYPE6', "Type-6 Partition", "24 tetrahedra per cube of the spline (thesis 7.2), exact quadratic roots on "
     "their edges"),
    ('KUHN', "Kuhn Split (Coarser)", "6 tetrahedra per cube: about 2.4 times fewer triangles, which Blender "
     "builds faster; the vertices are still on s = iso and the normals from the gradient"),
)
NORMAL_ATTRIBUTE = "surfvol_normal"
SLOW_NORMALS_SECONDS = 2.0  # a mesh that took longer with exact normals gets a hint in the report
EXTRACTION_SHARE = 0.25  # of the progress indicator; Blender's mesh takes the rest
RAW_TYPES = tuple((t, t, f"{t} samples") for t in ("uint8", "int8", "uint16", "int16", "uint32", "int32",
                                                    "float32", "float64"))


def is_raw(path):
    return path.lower().endswith(".raw")


def raw_layout(source):
    """The raw layout of an operator (its raw_* properties) as a dict for read_raw and RAW_PROPERTY."""
    return {"dims": list(source.raw_dims), "dtype": source.raw_type, "spacing": list(source.raw_spacing),
            "origin": list(source.raw_origin), "byte_order": source.raw_byte_order.lower(),
            "header_bytes": source.raw_header_bytes}


def read_volume(path, raw=None):
    """The volume in `path` (NRRD, VTK, OpenVDB, or raw with the layout `raw`); surfvol.ParseError if
    unreadable."""
    surfvol = native.module
    if not os.path.isfile(path):
        raise surfvol.ParseError(f"{path}: no such file")
    if is_raw(path):
        return surfvol.read_raw(path, raw["dims"], raw["dtype"], spacing=raw["spacing"], origin=raw["origin"],
                                byte_order=raw["byte_order"], header_bytes=raw["header_bytes"])
    return surfvol.read_volume(path)


def build_model(volume, model, boundary):
    surfvol = native.module
    b = boundary.lower()
    return {'SUPER_SPLINE': lambda: surfvol.SuperSpline(volume, b),
            'TRILINEAR': lambda: surfvol.Trilinear(volume),
            'TRIQUADRATIC': lambda: surfvol.TriquadraticBSpline(volume, b),
            'LINEAR_TYPE6': lambda: surfvol.LinearType6(volume),
            'FREUDENTHAL': lambda: surfvol.FreudenthalQuadratic(volume)}[model]()


def file_version(path, raw=None):
    """What identifies the contents of `path` as read with the raw layout `raw`; OSError if it cannot be stat'ed."""
    stat = os.stat(path)
    return (os.path.realpath(path), stat.st_mtime_ns, stat.st_size, repr(raw) if is_raw(path) else None)


class BuiltModel:
    """A volume file read and reconstructed: the model, the data's dimensions and range, and its ray caster
    once one was asked for (built lazily)."""

    def __init__(self, volume, model_name, boundary):
        values = volume.values
        self.dims = tuple(volume.dims)
        self.data_range = (float(values.min()), float(values.max()))
        self.model_name = model_name
        self.model = build_model(volume, model_name, boundary)
        self.caster = None
        self.image = None  # the last ray-cast image, whose memory the next one of its size reuses

    def render(self, iso, width, height, **camera_and_shading):
        """A ray-cast image of the model (its ray caster is built on the first call)."""
        if self.caster is None:
            self.caster = getattr(native.module, RAYCASTERS[self.model_name])(self.model)
        same_size = self.image is not None and self.image.rgb.shape[:2] == (height, width)
        self.image = self.caster.render(iso, width=width, height=height, out=self.image if same_size else None,
                                        **camera_and_shading)
        return self.image


class ModelCache:
    """The last model (and ray caster) the volume operators built, kept for the next call on the same file.

    Reading a file and building its model and ray caster costs far more than a frame or an extraction: for
    Marschner-Lobb 256^3, 0.6-0.9 s against 0.03 s per 512 x 512 frame (docs/blender.md). Trying camera angles
    or iso-values repeats the same file, so one entry is kept, keyed by the file's real path, modification time
    and size, its raw layout, the model and the boundary mode. It holds the model, its min-max structure and
    the last image (about 200 MB for a 256^3 volume) until another file or model replaces it, a .blend file is
    loaded, or the add-on is disabled."""

    def __init__(self):
        self.key = None
        self.entry = None

    def get(self, path, raw, model_name, boundary):
        """(BuiltModel, True if it was cached); surfvol.Error if the file cannot be read."""
        try:
            key = (file_version(path, raw), model_name, boundary if model_name in BOUNDARY_MODELS else None)
        except OSError:
            key = None  # read_volume reports the missing file
        if key is not None and key == self.key:
            return self.entry, True
        self.clear()  # the old model's memory goes before the new one is built
        entry = BuiltModel(read_volume(path, raw), model_name, boundary)
        self.key, self.entry = key, entry
        return entry, False

    def clear(self):
        self.key = self.entry = None


model_cache = ModelCache()


@persistent
def _clear_model_cache(*args):
    model_cache.clear()


_range_cache = {}  # path -> (file version, (min, max)), for the operator's draw()


def data_range(path, raw=None):
    """(min, max) of the samples in `path`, or None if it cannot be read; cached per file version."""
    try:
        key = file_version(path, raw)
    except OSError:
        return None
    cached = _range_cache.get(path)
    if cached is not None and cached[0] == key:
        return cached[1]
    try:
        values = read_volume(path, raw).values
        result = (float(values.min()), float(values.max()))
    except native.module.Error:
        result = None
    _range_cache[path] = (key, result)
    return result


def _draw_raw_layout(layout, operator):
    box = layout.box()
    box.label(text="Raw layout")
    box.prop(operator, "raw_dims")
    box.prop(operator, "raw_type")
    box.prop(operator, "raw_byte_order")
    box.prop(operator, "raw_header_bytes")
    box.prop(operator, "raw_spacing")
    box.prop(operator, "raw_origin")


class RawLayoutProperties:
    """How a headerless .raw file is laid out (NRRD and VTK files say it themselves)."""

    raw_dims: IntVectorProperty(name="Dimensions", description="Samples along x, y, z (x fastest)",
                                size=3, default=(64, 64, 64), min=1)
    raw_type: EnumProperty(name="Sample Type", items=RAW_TYPES, default='uint8')
    raw_byte_order: EnumProperty(name="Byte Order", items=(('LITTLE', "Little Endian", ""),
                                                           ('BIG', "Big Endian", "")), default='LITTLE')
    raw_header_bytes: IntProperty(name="Header Bytes", description="Bytes before the samples", default=0, min=0)
    raw_spacing: FloatVectorProperty(name="Spacing", size=3, default=(1.0, 1.0, 1.0), min=1e-9, subtype='XYZ')
    raw_origin: FloatVectorProperty(name="Origin", size=3, default=(0.0, 0.0, 0.0), subtype='XYZ')

    def raw_layout_for(self, path):
        """The raw layout for reading `path`: these properties for a .raw file, else None."""
        return raw_layout(self) if is_raw(path) else None


class VolumeFileImport(RawLayoutProperties):
    """Mixin for the operators that read a volume file chosen in a file browser, in Object Mode."""

    def draw_file(self, context, layout):
        """The file (unless the file browser shows it) and, for a .raw file, its layout."""
        if not isinstance(context.space_data, bpy.types.SpaceFileBrowser):
            layout.prop(self, "filepath")
        if is_raw(self.filepath):
            _draw_raw_layout(layout, self)

    @classmethod
    def poll(cls, context):
        return poll_with_message(cls, unavailable_message(context, active_mesh=False))

    def invoke(self, context, event):
        context.window_manager.fileselect_add(self)
        return {'RUNNING_MODAL'}


class SURFVOL_OT_volume_isosurface(bpy.types.Operator, VolumeFileImport):
    """Import the iso-surface of a volume file (NRRD, VTK, OpenVDB, raw) as a mesh with smooth normals from the
    model's gradient"""

    bl_idname = "surfvol.volume_isosurface"
    bl_label = "Volume Iso-Surface"
    bl_options = {'REGISTER', 'UNDO'}

    filepath: StringProperty(name="File", description="Volume file: NRRD (.nrrd, .nhdr), VTK legacy structured "
                             "points (.vtk), OpenVDB (.vdb: its 'density' or first scalar grid) or headerless raw "
                             "(.raw)", subtype='FILE_PATH')
    filter_glob: StringProperty(default=FILE_FILTER, options={'HIDDEN'})
    mid_range: BoolProperty(name="Mid-Range", description="Use the middle of the data range as iso-value",
                            default=True, options={'SKIP_SAVE'})
    iso: FloatProperty(name="Iso-Value", description="The surface s = iso; s >= iso is inside", default=0.5,
                       precision=4)
    model: EnumProperty(name="Model", description="Reconstruction of the samples", items=MODELS,
                        default='SUPER_SPLINE')
    boundary: EnumProperty(name="Boundary", description="Cubes at the border of the data", items=BOUNDARIES,
                           default='CLAMP')
    close_boundary: BoolProperty(name="Close at Domain Faces", description="Cap the surface where it leaves the "
                                 "domain, so that it is watertight", default=False)
    normals: EnumProperty(name="Normals", description="How the faces are shaded", items=NORMALS, default='EXACT')
    tetrahedra: EnumProperty(name="Mesh", description="The super spline's tetrahedra that marching tetrahedra "
                             "runs on (the comparison models always use the Kuhn split of their sample grid)",
                             items=TETRAHEDRA, default='TYPE6')

    # The model cache, shared with surfvol.volume_raycast, lives as long as the add-on, per .blend session.
    @classmethod
    def register(cls):
        if _clear_model_cache not in bpy.app.handlers.load_pre:
            bpy.app.handlers.load_pre.append(_clear_model_cache)

    @classmethod
    def unregister(cls):
        model_cache.clear()
        if _clear_model_cache in bpy.app.handlers.load_pre:
            bpy.app.handlers.load_pre.remove(_clear_model_cache)

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        self.draw_file(context, layout)
        layout.prop(self, "model")
        if self.model in BOUNDARY_MODELS:
            layout.prop(self, "boundary")
        if self.model == 'SUPER_SPLINE':
            layout.prop(self, "tetrahedra")
        layout.prop(self, "close_boundary")
        layout.prop(self, "normals")
        layout.prop(self, "mid_range")
        row = layout.row()
        row.enabled = not self.mid_range
        row.prop(self, "iso")
        found = data_range(bpy.path.abspath(self.filepath), raw_layout(self)) if self.filepath else None
        if found is not None:
            layout.label(text=f"Data range: {found[0]:.6g} .. {found[1]:.6g}", icon='INFO')

    def execute(self, context):
        surfvol = native.module
        path = bpy.path.abspath(self.filepath)
        if not self.filepath:
            self.report({'ERROR'}, "surfvol: choose a volume file (NRRD, VTK, OpenVDB or raw)")
            return {'CANCELLED'}
        raw = self.raw_layout_for(path)
        start = time.perf_counter()
        # One progress indicator for the extraction and Blender's mesh, which
        # takes longer for large surfaces (docs/blender.md, "Large meshes").
        with ProgressForwarder(context.window_manager) as progress:
            try:
                built, reused = model_cache.get(path, raw, self.model, self.boundary)
                low, high = built.data_range
                # Mid-range unless a script gave only the iso-value; afterwards the redo
                # panel shows the value used, editable (a new invocation starts over).
                given = self.properties.is_property_set("iso") and not self.properties.is_property_set("mid_range")
                if self.mid_range and not given:
                    self.iso = 0.5 * (low + high)
                self.mid_range = False
                surface = surfvol.isosurface(built.model, self.iso, close_boundary=self.close_boundary,
                                             kuhn=self.model == 'SUPER_SPLINE' and self.tetrahedra == 'KUHN',
                                             progress=progress.scaled(0.0, EXTRACTION_SHARE))
            except surfvol.Error as error:
                self.report({'ERROR'}, f"surfvol: iso-surface of {os.path.basename(path)!r} failed: {error}")
                return {'CANCELLED'}

            name = f"{bpy.path.display_name_from_filepath(path)} iso {self.iso:.4g}"
            # The extractors' meshes are valid by construction (watertight and manifold: tests), so Blender's
            # Mesh.validate, the slowest step after the normals, is left out.
            exact = self.normals == 'EXACT'
            mesh_start = time.perf_counter()
            mesh = mesh_io.new_triangle_mesh(name, surface.vertices, surface.triangles, surface.normals,
                                             validate=False, progress=progress.scaled(EXTRACTION_SHARE, 1.0),
                                             normals_attribute=None if exact else NORMAL_ATTRIBUTE)
        mesh_seconds = time.perf_counter() - mesh_start
        obj = bpy.data.objects.new(name, mesh)
        # The core's coordinates are world coordinates (origin + index * spacing): no object transform.
        obj[PATH_PROPERTY] = path
        obj[ISO_PROPERTY] = self.iso
        obj[MODEL_PROPERTY] = self.model
        obj[BOUNDARY_PROPERTY] = self.boundary
        if raw is not None:
            obj[RAW_PROPERTY] = raw
        context.collection.objects.link(obj)
        for other in context.selected_objects:
            other.select_set(False)
        obj.select_set(True)
        context.view_layer.objects.active = obj

        dims = "x".join(str(d) for d in built.dims)
        message = (f"surfvol: iso-surface {self.iso:.6g} of {os.path.basename(path)!r} ({dims}, "
                   f"{dict((m[0], m[1]) for m in MODELS)[self.model]}): {len(surface.vertices):,} vertices, "
                   f"{len(surface.triangles):,} triangles in {format_duration(time.perf_counter() - start)}"
                   f"{REUSED_NOTE if reused else ''}")
        if exact and mesh_seconds > SLOW_NORMALS_SECONDS:
            message += (f"; Blender took {format_duration(mesh_seconds)} of it for the mesh with exact normals "
                        f"(Normals: Blender's Smooth Shading is faster)")
        if len(surface.triangles) == 0:
            where = "outside" if not low <= self.iso <= high else "inside"
            self.report({'WARNING'}, f"{message}: the surface is empty (iso-value {where} the data range "
                        f"{low:.6g} .. {high:.6g})")
        else:
            self.report({'INFO'}, message)
        return {'FINISHED'}


def camera_view(scene, camera_object):
    """(eye, target, up, vertical fov in degrees, width, height, shift) of a perspective camera, as the ray
    caster's camera: Blender's sensor fit, resolution percentage and lens shift applied. Blender's shift is in
    fractions of the fitted side of the image, the ray caster's in fractions of its height."""
    camera = camera_object.data
    scale = scene.render.resolution_percentage / 100
    width = max(1, int(scene.render.resolution_x * scale))
    height = max(1, int(scene.render.resolution_y * scale))
    aspect = (width * scene.render.pixel_aspect_x) / (height * scene.render.pixel_aspect_y)
    fit = camera.sensor_fit
    if fit == 'AUTO':
        fit = 'HORIZONTAL' if aspect >= 1 else 'VERTICAL'
        sensor = camera.sensor_width
    else:
        sensor = camera.sensor_width if fit == 'HORIZONTAL' else camera.sensor_height
    half = sensor / (2 * camera.lens)  # tan of the half angle along the fitted axis
    tan_y = half / aspect if fit == 'HORIZONTAL' else half
    matrix = camera_object.matrix_world.normalized()
    eye = matrix.translation
    forward = matrix.to_3x3() @ Vector((0.0, 0.0, -1.0))
    up = matrix.to_3x3() @ Vector((0.0, 1.0, 0.0))
    target = eye + forward
    side = aspect if fit == 'HORIZONTAL' else 1.0  # the fitted side over the height, in the image plane
    shift = (camera.shift_x * side, camera.shift_y * side)
    return (tuple(eye), tuple(target), tuple(up), math.degrees(2 * math.atan(tan_y)), width, height, shift)


class SURFVOL_OT_volume_raycast(bpy.types.Operator, RawLayoutProperties):
    """Ray cast the iso-surface of a volume exactly from the scene camera into an image (thesis 8.5)"""

    bl_idname = "surfvol.volume_raycast"
    bl_label = "Volume Ray Cast"
    bl_options = {'REGISTER', 'UNDO'}

    source: EnumProperty(name="Volume", items=(
        ('OBJECT', "Active Iso-Surface", "The volume file, iso-value and model the active iso-surface object was "
         "made from (surfvol.volume_isosurface)"),
        ('FILE', "File", "A volume file with the iso-value and model below")), default='OBJECT')
    filepath: StringProperty(name="File", subtype='FILE_PATH', description="Volume file (NRRD, VTK, OpenVDB, raw)")
    iso: FloatProperty(name="Iso-Value", default=0.5, precision=4)
    model: EnumProperty(name="Model", items=[m for m in MODELS if m[0] in RAYCASTERS], default='SUPER_SPLINE')
    boundary: EnumProperty(name="Boundary", items=BOUNDARIES, default='CLAMP')
    colour: FloatVectorProperty(name="Colour", subtype='COLOR', size=3, min=0, max=1, default=(0.9, 0.75, 0.55))
    background: FloatVectorProperty(name="Background", subtype='COLOR', size=3, min=0, max=1,
                                    default=(0.0, 0.0, 0.0))
    image_name: StringProperty(name="Image", description="The image datablock to render into (made or resized "
                               "as needed)", default=IMAGE_NAME)
    png_path: StringProperty(name="PNG File", description="Also write an 8-bit sRGB PNG here (empty: no file)",
                             subtype='FILE_PATH', default="")

    @classmethod
    def poll(cls, context):
        if native.module is None:
            cls.poll_message_set(native.problem)
            return False
        camera = context.scene.camera
        if camera is None or camera.type != 'CAMERA':
            cls.poll_message_set("The scene needs a camera")
            return False
        if camera.data.type != 'PERSP':
            cls.poll_message_set("The scene camera must be a perspective camera")
            return False
        return True

    def invoke(self, context, event):
        obj = context.active_object
        self.source = 'OBJECT' if obj is not None and PATH_PROPERTY in obj else 'FILE'
        return context.window_manager.invoke_props_dialog(self)

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.prop(self, "source")
        if self.source == 'FILE':
            layout.prop(self, "filepath")
            if is_raw(self.filepath):
                _draw_raw_layout(layout, self)
            layout.prop(self, "model")
            if self.model == 'SUPER_SPLINE':
                layout.prop(self, "boundary")
            layout.prop(self, "iso")
        layout.prop(self, "colour")
        layout.prop(self, "background")
        layout.prop(self, "image_name")
        layout.prop(self, "png_path")

    def _volume_settings(self, context):
        """(path, raw layout or None, iso, model, boundary) from the active object or the properties."""
        if self.source == 'FILE':
            path = bpy.path.abspath(self.filepath)
            return path, self.raw_layout_for(path), self.iso, self.model, self.boundary
        obj = context.active_object
        if obj is None or PATH_PROPERTY not in obj:
            raise ValueError("the active object is not an iso-surface made by surfvol Volume Iso-Surface; "
                             "choose Volume: File")
        raw = obj.get(RAW_PROPERTY)
        raw = None if raw is None else raw.to_dict()
        model = obj.get(MODEL_PROPERTY, 'SUPER_SPLINE')
        if model not in RAYCASTERS:
            raise ValueError(f"{obj.name!r} was made with the model {model}; ray casting supports the super spline, "
                             "trilinear, linear type-6 and Freudenthal models only (choose Volume: File)")
        return obj[PATH_PROPERTY], raw, float(obj[ISO_PROPERTY]), model, obj.get(BOUNDARY_PROPERTY, 'CLAMP')

    def execute(self, context):
        surfvol = native.module
        start = time.perf_counter()
        try:
            path, raw, iso, model_name, boundary = self._volume_settings(context)
        except ValueError as error:
            self.report({'ERROR'}, f"surfvol: {error}")
            return {'CANCELLED'}
        eye, target, up, fov, width, height, shift = camera_view(context.scene, context.scene.camera)
        try:
            built, reused = model_cache.get(path, raw, model_name, boundary)
            with ProgressForwarder(context.window_manager) as progress:
                result = built.render(iso, eye=eye, target=target, up=up, fov=fov, width=width, height=height,
                                       shift=shift, colour=tuple(self.colour), background=tuple(self.background),
                                       progress=progress)
            if self.png_path:
                result.save_png(bpy.path.abspath(self.png_path))
        except surfvol.Error as error:
            self.report({'ERROR'}, f"surfvol: ray casting {os.path.basename(path)!r} failed: {error}")
            return {'CANCELLED'}

        image = bpy.data.images.get(self.image_name)
        if image is not None and (tuple(image.size) != (width, height) or not image.is_float):
            bpy.data.images.remove(image)
            image = None
        if image is None:
            image = bpy.data.images.new(self.image_name, width, height, alpha=True, float_buffer=True)
        rgba = np.ones((height, width, 4), dtype=np.float32)
        rgba[:, :, :3] = result.rgb[::-1]  # the ray caster's row 0 is the top, Blender's the bottom
        image.pixels.foreach_set(rgba.ravel())
        image.update()

        message = (f"surfvol: ray cast iso {iso:.6g} of {os.path.basename(path)!r} into image {image.name!r} "
                   f"({width}x{height}, {result.hits:,} pixels hit) in {format_duration(time.perf_counter() - start)}"
                   f"{REUSED_NOTE if reused else ''}")
        if self.png_path:
            message += f"; written to {bpy.path.abspath(self.png_path)}"
        self.report({'INFO'} if result.hits else {'WARNING'},
                    message if result.hits else message + ": the surface is not in view")
        return {'FINISHED'}


def vdb_target(path):
    """Where surfvol.volume_object writes the OpenVDB file of `path` by default: beside it, same stem."""
    return os.path.splitext(path)[0] + ".vdb"


class SURFVOL_OT_volume_object(bpy.types.Operator, VolumeFileImport):
    """Add a volume file (NRRD, VTK, raw) as a Blender Volume object, for Blender's volume shaders and renderers:
    its samples are written to an OpenVDB file, which the object reads"""

    bl_idname = "surfvol.volume_object"
    bl_label = "Volume as Volume Object"
    # No redo panel: a redo would run it again over the OpenVDB file it has just written, which Overwrite
    # guards. The options are in the file browser's side panel; Ctrl+Z still removes the object.
    bl_options = {'UNDO'}

    filepath: StringProperty(name="File", description="Volume file: NRRD (.nrrd, .nhdr), VTK legacy structured "
                             "points (.vtk) or headerless raw (.raw)", subtype='FILE_PATH')
    filter_glob: StringProperty(default="*.nrrd;*.nhdr;*.vtk;*.raw", options={'HIDDEN'})
    vdb_path: StringProperty(name="OpenVDB File", description="Where the samples are written (empty: beside the "
                             "volume file, with the extension .vdb)", subtype='FILE_PATH', default="")
    overwrite: BoolProperty(name="Overwrite", description="Replace an existing OpenVDB file", default=False)

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        self.draw_file(context, layout)
        layout.prop(self, "vdb_path")
        layout.prop(self, "overwrite")

    def execute(self, context):
        surfvol = native.module
        path = bpy.path.abspath(self.filepath)
        if not self.filepath:
            self.report({'ERROR'}, "surfvol: choose a volume file (NRRD, VTK or raw)")
            return {'CANCELLED'}
        if path.lower().endswith(".vdb"):
            self.report({'ERROR'}, "surfvol: the file is OpenVDB already: File > Import > OpenVDB adds it as it is")
            return {'CANCELLED'}
        start = time.perf_counter()
        target = bpy.path.abspath(self.vdb_path) if self.vdb_path else vdb_target(path)
        try:
            if os.path.exists(target) and not self.overwrite:
                raise surfvol.InvalidInput(f"{target} exists; choose another OpenVDB File or tick Overwrite")
            volume = read_volume(path, self.raw_layout_for(path))
            surfvol.write_vdb(target, volume)
            high = float(np.abs(volume.values).max())
        except surfvol.Error as error:
            self.report({'ERROR'}, f"surfvol: Volume object of {os.path.basename(path)!r} failed: {error}")
            return {'CANCELLED'}
        name = bpy.path.display_name_from_filepath(path)
        data = bpy.data.volumes.new(name)
        data.filepath = target
        if not data.grids.load():
            bpy.data.volumes.remove(data)
            self.report({'ERROR'}, f"surfvol: Blender cannot load {target}: {data.grids.error_message}")
            return {'CANCELLED'}
        # Blender's volume shader multiplies the samples by its Density (1 by default): data in 0..255 would
        # render opaque, so the material's Density brings the largest sample to 1.
        scale = 1.0 / high if high > 0 else 1.0
        material = bpy.data.materials.new(f"{name} volume")
        material.use_nodes = True
        nodes = material.node_tree.nodes
        nodes.clear()
        shader = nodes.new('ShaderNodeVolumePrincipled')
        shader.inputs["Density"].default_value = scale
        output = nodes.new('ShaderNodeOutputMaterial')
        material.node_tree.links.new(shader.outputs["Volume"], output.inputs["Volume"])
        data.materials.append(material)
        data.display.density = scale
        obj = bpy.data.objects.new(name, data)
        # OpenVDB's index-to-world transform puts voxel (i, j, k) at the sample's position: no object transform.
        context.collection.objects.link(obj)
        for other in context.selected_objects:
            other.select_set(False)
        obj.select_set(True)
        context.view_layer.objects.active = obj
        grid = data.grids[data.grids.active_index]
        self.report({'INFO'}, f"surfvol: Volume object {obj.name!r} from {os.path.basename(path)!r}, samples "
                    f"written to {target}; grid {grid.name!r}, density scale {scale:.4g}, in "
                    f"{format_duration(time.perf_counter() - start)}")
        return {'FINISHED'}


def import_menu_entry(self, context):
    self.layout.operator(SURFVOL_OT_volume_isosurface.bl_idname,
                         text="surfvol Volume Iso-Surface (.nrrd/.vtk/.vdb/.raw)")
    self.layout.operator(SURFVOL_OT_volume_object.bl_idname, text="surfvol Volume as Volume Object (.nrrd/.vtk/.raw)")


def render_menu_entry(self, context):
    self.layout.operator(SURFVOL_OT_volume_raycast.bl_idname, text="surfvol Volume Ray Cast", icon='RENDER_STILL')


def draw_panel(layout, context):
    layout.operator(SURFVOL_OT_volume_isosurface.bl_idname, icon='META_BALL')
    layout.operator(SURFVOL_OT_volume_raycast.bl_idname, icon='RENDER_STILL')
    layout.operator(SURFVOL_OT_volume_object.bl_idname, icon='VOLUME_DATA')
    obj = context.active_object
    if obj is not None and PATH_PROPERTY in obj:
        layout.label(text=f"{os.path.basename(obj[PATH_PROPERTY])}, iso {obj[ISO_PROPERTY]:.4g}", icon='INFO')


# Registration (see registry.py).
CLASSES = (SURFVOL_OT_volume_isosurface, SURFVOL_OT_volume_raycast, SURFVOL_OT_volume_object)
MENU_ENTRIES = (("TOPBAR_MT_file_import", import_menu_entry), ("TOPBAR_MT_render", render_menu_entry))
