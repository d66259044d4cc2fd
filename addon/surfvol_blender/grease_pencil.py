"""Grease Pencil objects from polylines, on both data models (DESIGN.md: one adapter).

- GPv2, Blender < 4.3 (``bpy.data.grease_pencils``): layers > frames > strokes >
  points with ``co`` and ``pressure``; the stroke's ``line_width`` is in
  thousandths of a world unit when the data's ``stroke_thickness_space`` is
  'WORLDSPACE', so a point's width is ``line_width * pressure / 1000``.
- GPv3, Blender >= 4.3 (``bpy.data.grease_pencils_v3``, in 4.4+ ``grease_pencils``): layers > frames >
  ``drawing``, strokes added in bulk with ``add_strokes(sizes)`` and filled
  through the drawing's attributes (``position``, ``radius``, ``material_index``).
Point arrays move with foreach_set; the only Python loop is over strokes (GPv2).
"""
import bpy
import numpy as np

# By version, not by hasattr(bpy.data, ...): while an add-on registers, bpy.data is restricted.
IS_V3 = bpy.app.version >= (4, 3, 0)
OBJECT_TYPE = 'GREASEPENCIL' if IS_V3 else 'GPENCIL'
_GPV2_WIDTH_UNITS = 1000.0  # GPv2 world-space thickness: line_width * pressure / 1000 world units


def _collection():
    # Blender 4.3 names the GPv3 data grease_pencils_v3 (grease_pencils again from 4.4 on).
    return getattr(bpy.data, "grease_pencils_v3", bpy.data.grease_pencils) if IS_V3 else bpy.data.grease_pencils


def new_data(name):
    """New Grease Pencil data (world-space stroke thickness on GPv2)."""
    data = _collection().new(name)
    if IS_V3:
        return data
    data.stroke_thickness_space = 'WORLDSPACE'
    data.pixel_factor = 1.0
    return data


def ensure_layer(data, name):
    layer = data.layers.get(name)
    if layer is None:
        layer = data.layers.new(name) if IS_V3 else data.layers.new(name, set_active=False)
    return layer


def layer_name(layer):
    return layer.name if IS_V3 else layer.info  # GPv2 layers are named by `info`


def clear_layer(layer):
    """Removes all frames of a layer."""
    for frame in list(layer.frames):
        layer.frames.remove(frame.frame_number if IS_V3 else frame)


def ensure_material(data, name, color):
    """A Grease Pencil stroke material shared by name; returns its slot index in `data`."""
    material = bpy.data.materials.get(name)
    if material is None or not material.is_grease_pencil:
        material = bpy.data.materials.new(name)
        bpy.data.materials.create_gpencil_data(material)
        material.grease_pencil.color = color
    for index, slot in enumerate(data.materials):
        if slot == material:
            return index
    data.materials.append(material)
    return len(data.materials) - 1


def write_strokes(layer, frame_number, points, offsets, radii, material_index=0):
    """One new frame on `layer` with strokes points[offsets[i]:offsets[i+1]] (world units,
    (p, 3)) and per-point radii (p,); material_index: one slot for all strokes or one per stroke.
    Strokes are drawn in the given order (later ones over earlier ones)."""
    points = np.ascontiguousarray(points, dtype=np.float32).reshape(-1, 3)
    radii = np.ascontiguousarray(radii, dtype=np.float32).ravel()
    offsets = np.asarray(offsets, dtype=np.int64)
    sizes = np.diff(offsets)
    materials = np.broadcast_to(np.asarray(material_index, dtype=np.int32), sizes.shape)
    frame = layer.frames.new(frame_number)
    if len(sizes) == 0:
        return frame
    if IS_V3:
        drawing = frame.drawing
        drawing.add_strokes(sizes.tolist())
        drawing.attributes["position"].data.foreach_set("vector", points.ravel())
        radius = drawing.attributes.get("radius") or drawing.attributes.new("radius", 'FLOAT', 'POINT')
        radius.data.foreach_set("value", radii)
        if materials.any():
            material = (drawing.attributes.get("material_index")
                        or drawing.attributes.new("material_index", 'INT', 'CURVE'))
            material.data.foreach_set("value", np.ascontiguousarray(materials))
        drawing.tag_positions_changed()
        return frame
    widths = 2 * _GPV2_WIDTH_UNITS * radii  # diameters in thousandths of a unit
    for k, size in enumerate(sizes):
        a, b = offsets[k], offsets[k + 1]
        stroke = frame.strokes.new()
        stroke.display_mode = '3DSPACE'
        stroke.material_index = int(materials[k])
        line_width = max(1, int(np.ceil(widths[a:b].max())))
        stroke.line_width = line_width
        stroke.points.add(int(size))
        stroke.points.foreach_set("co", points[a:b].ravel())
        stroke.points.foreach_set("pressure", widths[a:b] / line_width)
    return frame


def stroke_materials(layer):
    """The material slot of every stroke of the layer's frames, in drawing order (for tests and docs)."""
    slots = []
    for frame in layer.frames:
        if IS_V3:
            drawing = frame.drawing
            count = len(drawing.strokes)
            values = np.zeros(count, np.int32)
            if "material_index" in drawing.attributes and count:
                drawing.attributes["material_index"].data.foreach_get("value", values)
            slots.append(values)
        else:
            slots.append(np.array([stroke.material_index for stroke in frame.strokes], np.int32))
    return np.concatenate(slots) if slots else np.zeros(0, np.int32)


def read_strokes(layer):
    """All strokes of the layer's frames as (points (p, 3) in object space, offsets, radii (p,))."""
    points, radii, sizes = [], [], []
    for frame in layer.frames:
        if IS_V3:
            drawing = frame.drawing
            count = len(drawing.attributes["position"].data)
            p = np.empty(count * 3, np.float32)
            drawing.attributes["position"].data.foreach_get("vector", p)
            r = np.empty(count, np.float32)
            if "radius" in drawing.attributes:
                drawing.attributes["radius"].data.foreach_get("value", r)
            else:
                r[:] = 0.01  # Blender's default radius
            points.append(p.reshape(-1, 3))
            radii.append(r)
            sizes.extend(len(s.points) for s in drawing.strokes)
        else:
            for stroke in frame.strokes:
                n = len(stroke.points)
                p = np.empty(n * 3, np.float32)
                stroke.points.foreach_get("co", p)
                pressure = np.empty(n, np.float32)
                stroke.points.foreach_get("pressure", pressure)
                points.append(p.reshape(-1, 3))
                radii.append(stroke.line_width * pressure / (2 * _GPV2_WIDTH_UNITS))
                sizes.append(n)
    offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
    if not points:
        return np.zeros((0, 3), np.float32), offsets, np.zeros(0, np.float32)
    return np.concatenate(points), offsets, np.concatenate(radii)
