"""The operator ``surfvol.hatching``: pen-and-ink line art of a mesh as a Grease Pencil object (thesis 3.5).

Approach 1 (lines of curvature, Section 3.5.1): the native module traces the
lines once per mesh (surfvol.curvature_lines, cached here per mesh state and
options) and tone-maps them for the scene camera (surfvol.hatch). This file
reads the mesh and the camera, and writes the strokes into the layers of a
Grease Pencil object through the grease_pencil adapter (GPv2 and GPv3).

Approach 2 (fishbone hatching, Section 3.5.2): surfvol.fishbone_hatching per
view from the enhanced frame buffer. As in the SVG/PDF output every rib is a
white band of width w (material PAPER_MATERIAL_NAME) with its black portion
drawn over it, rib after rib in the core's bit-reversed order, so that later
ribs overpaint crowded earlier ones in Grease Pencil too.
"""
import time

import bpy
import numpy as np
from bpy.app.handlers import persistent
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty, StringProperty

from . import grease_pencil, mesh_io, native
from .operator_support import ActiveMeshOperator, format_duration

# Public API (docs/blender.md): the Grease Pencil object "<mesh object> Hatching"
# carries SOURCE_PROPERTY = the mesh object's name and SETTINGS_PROPERTY = the
# operator settings (used by the frame-change handler); its layers are LAYERS,
# in the order of surfvol.Drawing.layers (0 silhouettes ... 3 feature lines).
SOURCE_PROPERTY = "surfvol_hatching_source"
SETTINGS_PROPERTY = "surfvol_hatching"
REGIONS_PROPERTY = "surfvol_hatching_regions"  # fishbone only: the number of image regions hatched
LAYERS = ("silhouettes", "hatches", "cross hatches", "feature lines")
MATERIAL_NAME = "surfvol ink"
PAPER_MATERIAL_NAME = "surfvol paper"  # the white bands under the fishbone ribs
_SETTINGS = ("density", "w", "tone_width", "h", "c_min", "c_max", "cross_hatching", "silhouettes", "feature_lines",
             "light", "use_modifiers", "animate", "approach", "crease_angle", "synthetic_fields", "key_rib_every",
             "boundary_object", "start_object", "key_object", "filter")
# Settings added later: hatchings saved before them redraw with these (the core's defaults).
_ADDED_DEFAULTS = {"tone_width": True, "crease_angle": 30.0, "synthetic_fields": False, "key_rib_every": 0,
                   "boundary_object": "", "start_object": "", "key_object": "", "filter": 'GAUSSIAN'}
_CACHE = {}  # (object name, mesh state, density, h) -> (surfvol.CurvatureLines, feature edges (k, 2))
_CACHE_SIZE = 4
_AUTO_SEPARATION = 0.02  # of the bounding box diagonal at density 1 (the core's default)


class HatchingError(Exception):
    pass


def _scene_camera(scene, world_vertices, surfvol):
    """surfvol.hatch camera keywords for the scene camera (or the default framing without one)."""
    resolution = scene.render.resolution_percentage / 100
    width = max(16, int(scene.render.resolution_x * resolution))
    height = max(16, int(scene.render.resolution_y * resolution))
    camera = scene.camera
    if camera is None or camera.type != 'CAMERA':
        triangles = np.zeros((1, 3), np.int32)
        framed = surfvol.frame_camera(world_vertices, triangles, width=width, height=height)
        return dict(eye=framed["eye"], target=framed["target"], up=framed["up"], fov=framed["fov"],
                    width=width, height=height), "the default view (no scene camera)"
    m = np.array(camera.matrix_world, dtype=np.float64)
    eye = m[:3, 3]
    forward = -m[:3, 2] / np.linalg.norm(m[:3, 2])
    up = m[:3, 1]
    data = camera.data
    aspect = width / height
    fit = data.sensor_fit
    horizontal = fit == 'HORIZONTAL' or (fit == 'AUTO' and width >= height)
    keywords = dict(eye=eye, target=eye + forward, up=up, width=width, height=height)
    if data.type == 'ORTHO':
        keywords.update(orthographic=True, ortho_height=data.ortho_scale / aspect if horizontal else data.ortho_scale)
    else:
        # The camera's angle spans the fitted dimension; surfvol wants the vertical one.
        half = 0.5 * data.angle
        fov = 2 * np.arctan(np.tan(half) / aspect) if horizontal else data.angle
        keywords.update(fov=float(np.degrees(fov)))
    return keywords, f"camera {camera.name!r}"


def _light(scene, setting):
    if setting == 'HEAD':
        return None
    for obj in scene.objects:
        if obj.type == 'LIGHT' and obj.data.type == 'SUN':
            return np.array(obj.matrix_world, dtype=np.float64)[:3, 2]  # towards the sun: +z of the lamp
    raise HatchingError("Light 'Sun' needs a sun lamp in the scene")


def _grease_pencil_objects(self, context, edit_text):
    """Names for the Boundaries, Start Points and Key Ribs fields: the scene's Grease Pencil objects other than
    hatchings."""
    return [obj.name for obj in context.scene.objects
            if obj.type == grease_pencil.OBJECT_TYPE and SOURCE_PROPERTY not in obj and edit_text.lower() in obj.name.lower()]


def _drawn_strokes(scene, name, field, surfvol, camera):
    """The strokes of the Grease Pencil object `name` (all layers and frames) as pixel polylines (k, 2) for the
    camera; None for no name. `field` names the option in errors."""
    if not name:
        return None
    obj = scene.objects.get(name)
    if obj is None or obj.type != grease_pencil.OBJECT_TYPE:
        raise HatchingError(f"{field} {name!r} is not a Grease Pencil object in the scene")
    m = np.array(obj.matrix_world, dtype=np.float64)
    lines = []
    for layer in obj.data.layers:
        points, offsets, _ = grease_pencil.read_strokes(layer)
        pixels = surfvol.project_points(points.astype(np.float64) @ m[:3, :3].T + m[:3, 3], **camera)[:, :2]
        lines.extend(pixels[a:b] for a, b in zip(offsets[:-1], offsets[1:]) if b > a)
    if not lines:
        raise HatchingError(f"{field} {name!r} has no strokes")
    return lines


def _picked_points(scene, name, field, surfvol, camera):
    """Picks drawn as Grease Pencil strokes (a dot or a short scribble each): the pixel centre of every stroke."""
    strokes = _drawn_strokes(scene, name, field, surfvol, camera)
    return None if strokes is None else np.array([stroke.mean(axis=0) for stroke in strokes])


def _precomputed(surfvol, key, vertices, triangles, settings):
    """The view-independent part, once per mesh state: lines of curvature and feature edges."""
    cached = _CACHE.get(key)
    if cached is None:
        diagonal = float(np.linalg.norm(vertices.max(axis=0) - vertices.min(axis=0)))
        curvature = surfvol.curvature(vertices, triangles)
        lines = surfvol.curvature_lines(vertices, triangles, curvature,
                                        separation=_AUTO_SEPARATION * diagonal / settings["density"],
                                        step=settings["h"] / 100 * diagonal)
        # Feature lines (thesis 3.4) of max |k| with surfvol.feature_lines' defaults, as `surfvol hatch --features`.
        strength = np.maximum(np.abs(curvature.k1), np.abs(curvature.k2))
        edges = surfvol.feature_lines(vertices, triangles, strength)["edges"]
        while len(_CACHE) >= _CACHE_SIZE:
            _CACHE.pop(next(iter(_CACHE)))
        cached = _CACHE[key] = (lines, edges)
    return cached


def hatching_object(source):
    """The Grease Pencil object made for `source` earlier, or None."""
    for obj in bpy.data.objects:
        if obj.get(SOURCE_PROPERTY) == source.name and obj.type == grease_pencil.OBJECT_TYPE:
            return obj
    return None


def draw_hatching(context, source, settings):
    """Creates or updates the Grease Pencil object of `source`; returns (object, surfvol.Drawing, camera label)."""
    surfvol = native.module
    mesh = mesh_io.read_triangles(source, context.evaluated_depsgraph_get(), use_modifiers=settings["use_modifiers"],
                                  corner_normals=False)
    # World space: the camera is in world space, and so are the strokes.
    m = np.array(source.matrix_world, dtype=np.float64)
    vertices = mesh.vertices @ m[:3, :3].T + m[:3, 3]
    scene = context.scene
    camera, camera_label = _scene_camera(scene, vertices, surfvol)
    settings = {**_ADDED_DEFAULTS, **settings}
    regions = None
    if settings["approach"] == 'FISHBONE':
        drawing, info = surfvol.fishbone_hatching(vertices, mesh.triangles, light=_light(scene, settings["light"]),
                                               w=settings["w"], c_min=settings["c_min"], c_max=settings["c_max"],
                                               cross_hatching=settings["cross_hatching"],
                                               silhouettes=settings["silhouettes"], silhouette_width=1.5 * settings["w"],
                                               crease_degrees=settings["crease_angle"] or None,
                                               synthetic_fields=bool(settings["synthetic_fields"]),
                                               key_rib_every=int(settings["key_rib_every"]),
                                               boundaries=_drawn_strokes(scene, settings["boundary_object"],
                                                                         "Boundaries", surfvol, camera),
                                               start_points=_picked_points(scene, settings["start_object"],
                                                                           "Start Points", surfvol, camera),
                                               key_points=_picked_points(scene, settings["key_object"], "Key Ribs",
                                                                         surfvol, camera),
                                               filter=settings["filter"].lower(), **camera)
        regions = info["regions"]
    else:
        key = (source.name, hash(vertices.tobytes()), hash(mesh.triangles.tobytes()), settings["density"], settings["h"])
        drawing = _curvature_line_drawing(surfvol, key, vertices, mesh.triangles, settings, scene, camera)
    obj = _write_drawing(scene, source, settings, drawing)
    if regions is None:
        obj.pop(REGIONS_PROPERTY, None)
    else:
        obj[REGIONS_PROPERTY] = regions
    return obj, drawing, camera_label


def _curvature_line_drawing(surfvol, key, vertices, triangles, settings, scene, camera):
    lines, feature_edges = _precomputed(surfvol, key, vertices, triangles, settings)
    return surfvol.hatch(vertices, triangles, lines, light=_light(scene, settings["light"]),
                         highlight=1 - settings["c_max"], cross_threshold=1 - settings["c_min"],
                         cross_hatching=settings["cross_hatching"], silhouettes=settings["silhouettes"],
                         stroke_width=0.0 if settings["tone_width"] else settings["w"],
                         silhouette_width=1.5 * settings["w"],
                         feature_edges=feature_edges if settings["feature_lines"] else None, **camera)


def _write_drawing(scene, source, settings, drawing):
    """Creates or updates the Grease Pencil object of `source` with the strokes of `drawing`."""
    obj = hatching_object(source)
    if obj is None:
        data = grease_pencil.new_data(f"{source.name} Hatching")
        obj = bpy.data.objects.new(f"{source.name} Hatching", data)
        for collection in source.users_collection:
            collection.objects.link(obj)
        obj[SOURCE_PROPERTY] = source.name
    obj[SETTINGS_PROPERTY] = dict(settings)
    data = obj.data
    ink = grease_pencil.ensure_material(data, MATERIAL_NAME, (0.0, 0.0, 0.0, 1.0))
    frame = min(scene.frame_start, scene.frame_current)
    layers, offsets, points = drawing.layers, drawing.offsets, drawing.points3d
    radii = 0.5 * drawing.world_widths
    band_radii = _band_radii(drawing)
    paper = None
    for index, name in enumerate(LAYERS):
        layer = grease_pencil.ensure_layer(data, name)
        grease_pencil.clear_layer(layer)
        # Per stroke of this layer its white band first (where it has one), then its black portion;
        # the points are gathered without a loop over strokes.
        chosen = np.flatnonzero(layers == index)
        banded = drawing.bands[chosen] > 0
        if banded.any() and paper is None:
            paper = grease_pencil.ensure_material(data, PAPER_MATERIAL_NAME, (1.0, 1.0, 1.0, 1.0))
        source = np.repeat(chosen, 1 + banded)
        is_band = np.zeros(len(source), bool)
        is_band[np.cumsum(1 + banded) - 1 - banded] = banded  # the first of each pair
        starts = offsets[source].astype(np.int64)
        sizes = offsets[source + 1].astype(np.int64) - starts
        layer_offsets = np.zeros(len(sizes) + 1, np.int64)
        np.cumsum(sizes, out=layer_offsets[1:])
        take = np.repeat(starts - layer_offsets[:-1], sizes) + np.arange(layer_offsets[-1], dtype=np.int64)
        point_is_band = np.repeat(is_band, sizes)
        grease_pencil.write_strokes(layer, frame, points[take], layer_offsets,
                                    np.where(point_is_band, band_radii[take], radii[take]),
                                    np.where(is_band, paper or 0, ink))
    return obj


def _band_radii(drawing):
    """Per point the world radius of its stroke's white band (0 without one): the band's pixel width
    times the point's world size of a pixel (world_widths / widths, both per point)."""
    widths = np.asarray(drawing.widths, np.float64)
    per_pixel = np.divide(drawing.world_widths, widths, out=np.zeros_like(widths), where=widths > 0)
    if (widths <= 0).any() and (widths > 0).any():  # black portion 0 (c = 1): a typical pixel size instead
        per_pixel[widths <= 0] = np.median(per_pixel[widths > 0])
    sizes = np.diff(drawing.offsets.astype(np.int64))
    return 0.5 * np.repeat(drawing.bands, sizes) * per_pixel


class SURFVOL_OT_hatching(ActiveMeshOperator, bpy.types.Operator):
    """Pen-and-ink line art of the active mesh for the scene camera as a Grease Pencil object: lines of curvature \
drawn to a length matching the tone, silhouettes, hidden lines removed (thesis 3.5.1), or fishbone hatching \
from an enhanced frame buffer (thesis 3.5.2)"""

    bl_idname = "surfvol.hatching"
    bl_label = "Hatching"
    bl_options = {'REGISTER', 'UNDO'}

    approach: EnumProperty(
        name="Approach",
        description="How strokes are made",
        items=(('CURVATURE_LINES', "Lines of Curvature",
                "Approach 1 (thesis 3.5.1): precomputed lines of curvature, drawn to a tone-dependent length"),
               ('FISHBONE', "Fishbone",
                "Approach 2 (thesis 3.5.2): per image region a backbone along the min and ribs along the max "
                "curvature direction, constant width w with black portion (1 - c) w, c clamped to [c min, c max], "
                "in bit-reversed order (density, point spacing and feature lines are for approach 1)")),
        default='CURVATURE_LINES',
    )
    density: FloatProperty(name="Density", description="Line density: separation of the lines is 2% of the "
                           "bounding box diagonal divided by this", default=3.0, min=0.1, max=10.0)
    w: FloatProperty(name="Stroke Width", description="Width w of a hatch at full darkness, in pixels of the render "
                     "resolution (silhouettes: 1.5 w)", default=1.5, min=0.05, max=50.0)
    tone_width: BoolProperty(name="Width from Spacing", description="Lines of curvature: the width of a hatch at "
                             "full darkness is the spacing of the lines on screen, so that the drawing's ink matches "
                             "the tone (Stroke Width then applies to silhouettes and feature lines only)", default=True)
    h: FloatProperty(name="Point Spacing", description="Spacing h of the stroke points in % of the bounding box "
                     "diagonal; 0: automatic (half the mean edge length)", default=0.0, min=0.0, max=10.0)
    c_min: FloatProperty(name="c min", description="Grey value below which cross hatches are added "
                         "(0 black, 1 white)", default=0.4, min=0.0, max=1.0)
    c_max: FloatProperty(name="c max", description="Grey value above which nothing is drawn (highlights)",
                         default=0.85, min=0.0, max=0.999)
    cross_hatching: BoolProperty(name="Cross Hatching", description="Min-curvature lines where the tone is darker "
                                 "than c min", default=True)
    silhouettes: BoolProperty(name="Silhouettes", description="Visible silhouette and boundary edges", default=True)
    feature_lines: BoolProperty(name="Feature Lines", description="Visible feature lines of max |curvature| "
                                "(surfvol.feature_lines with its defaults, thesis 3.4: the top 15% of max |curvature|, thinned, "
                                "which suits CAD parts more than smooth shapes)", default=False)
    crease_angle: FloatProperty(name="Crease Angle", description="Fishbone: image regions also end at mesh edges "
                                "whose faces meet at more than this angle in degrees (0: off)", default=30.0,
                                min=0.0, max=180.0)
    synthetic_fields: BoolProperty(name="Synthetic Fields", description="Fishbone: umbilic regions (flat or "
                                   "spherical, no natural direction) are hatched along a Coons-patch field",
                                   default=False)
    key_rib_every: IntProperty(name="Key Rib Every", description="Fishbone: trace only every n-th rib (key ribs) "
                               "and blend the ribs between them from their shapes; 0: trace every rib",
                               default=0, min=0, max=64)
    boundary_object: StringProperty(name="Boundaries", description="Fishbone: a Grease Pencil object whose "
                                    "strokes (all layers and frames), seen from the camera, are drawn segment "
                                    "boundaries: image regions end where they cross", default="",
                                    search=_grease_pencil_objects)
    start_object: StringProperty(name="Start Points", description="Fishbone: a Grease Pencil object whose strokes "
                                 "(a dot each, seen from the camera) pick the backbone start of the region they lie "
                                 "in (the first one per region); other regions start automatically", default="",
                                 search=_grease_pencil_objects)
    key_object: StringProperty(name="Key Ribs", description="Fishbone: a Grease Pencil object whose strokes (a dot "
                               "each) pick key ribs: each snaps to the nearest rib of its region's backbone and the "
                               "ribs between are blended; regions without picks use Key Rib Every", default="",
                               search=_grease_pencil_objects)
    filter: EnumProperty(name="Filter", description="Fishbone: smoothing of the frame buffer's normals, directions "
                         "and grey before segmentation (thesis 3.5.2)",
                         items=(('GAUSSIAN', "Gaussian", "Gaussian, sigma 1 pixel (the default)"),
                                ('MEDIAN', "Median", "Median over 3 x 3 pixels"),
                                ('NONE', "None", "The frame buffer as rendered")),
                         default='GAUSSIAN')
    light: EnumProperty(name="Light", items=(('HEAD', "Head Light", "Light from the camera"),
                                             ('SUN', "Sun", "The direction of the first sun lamp in the scene")),
                        default='HEAD')
    use_modifiers: BoolProperty(name="Use Modifiers", description="Draw the mesh as deformed by its modifiers "
                                "(they must keep the vertices)", default=True)
    animate: BoolProperty(name="Update on Frame Change", description="Regenerate the drawing whenever the frame "
                          "changes (for animated cameras, lights or meshes)", default=False)

    def execute(self, context):
        source = context.active_object
        start = time.perf_counter()
        settings = {name: getattr(self, name) for name in _SETTINGS}
        surfvol = native.module
        try:
            obj, drawing, camera_label = draw_hatching(context, source, settings)
        except mesh_io.TopologyChanged as error:
            self.report({'ERROR'}, f"surfvol: {source.name!r}: {error}; apply the modifiers, or turn off Use Modifiers")
            return {'CANCELLED'}
        except (surfvol.Error, HatchingError) as error:
            self.report({'ERROR'}, f"surfvol: hatching of {source.name!r} failed: {error}")
            return {'CANCELLED'}
        if self.animate and _on_frame_change not in bpy.app.handlers.frame_change_post:
            bpy.app.handlers.frame_change_post.append(_on_frame_change)
        counts = np.bincount(drawing.layers, minlength=4)
        self.report({'INFO'}, f"surfvol: hatching of {source.name!r} for {camera_label} into {obj.name!r}: "
                    f"{counts[1]:,} hatches, {counts[2]:,} cross hatches, {counts[0]:,} silhouettes, "
                    f"{counts[3]:,} feature lines "
                    + (f"in {obj[REGIONS_PROPERTY]} image regions " if REGIONS_PROPERTY in obj else "")
                    + f"({len(drawing.points):,} points) in {format_duration(time.perf_counter() - start)}")
        return {'FINISHED'}

    @classmethod
    def unregister(cls):
        if _on_frame_change in bpy.app.handlers.frame_change_post:
            bpy.app.handlers.frame_change_post.remove(_on_frame_change)


@persistent
def _on_frame_change(scene, depsgraph=None):
    """Redraws every hatching whose settings ask for it (off by default)."""
    if native.module is None:
        return
    for obj in list(scene.objects):
        settings = obj.get(SETTINGS_PROPERTY)
        if settings is None or not settings.get("animate"):
            continue
        source = scene.objects.get(obj.get(SOURCE_PROPERTY, ""))
        if source is None or source.type != 'MESH':
            continue
        try:
            draw_hatching(bpy.context, source, settings.to_dict())
        except (native.module.Error, HatchingError, mesh_io.TopologyChanged) as error:
            print(f"surfvol: hatching of {source.name!r} on frame {scene.frame_current} failed: {error}")


def menu_entry(self, context):
    self.layout.operator(SURFVOL_OT_hatching.bl_idname, text="surfvol Hatching", icon='GREASEPENCIL')


def draw_panel(layout, context):
    layout.operator(SURFVOL_OT_hatching.bl_idname, icon='GREASEPENCIL')


# Registration (see registry.py).
CLASSES = (SURFVOL_OT_hatching,)
MENU_ENTRIES = (("VIEW3D_MT_object", menu_entry),)
