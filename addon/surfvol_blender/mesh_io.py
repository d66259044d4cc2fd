"""Blender meshes to flat numpy arrays and results back: foreach_get/foreach_set only.

Everything here moves whole arrays; there are no per-vertex Python loops.
Works with Blender 3.4 to 4.x: the API differences (corner normals, the colour
attribute that the viewport and renderer use) are handled where they occur.
"""
from dataclasses import dataclass

import bpy
import numpy as np

# foreach_set key per attribute data type, the value shape per element, and its dtype.
_ATTRIBUTE_KEYS = {"FLOAT": ("value", (), np.float32), "FLOAT_VECTOR": ("vector", (3,), np.float32),
                   "FLOAT_COLOR": ("color", (4,), np.float32), "INT": ("value", (), np.int32),
                   "BOOLEAN": ("value", (), np.bool_)}
_DOMAINS = {'POINT': "vertices", 'EDGE': "edges", 'FACE': "polygons", 'CORNER': "loops"}


class TopologyChanged(Exception):
    """The evaluated mesh has other vertices than the object's mesh data."""

    def __init__(self, evaluated, original):
        super().__init__(f"the modifiers change the vertex count ({original:,} -> {evaluated:,})")
        self.evaluated = evaluated
        self.original = original


@dataclass
class TriangleMesh:
    """A mesh as flat arrays, in object space."""

    vertices: np.ndarray  # (n, 3) float64
    triangles: np.ndarray  # (m, 3) int32, Blender's loop triangles
    corner_normals: np.ndarray | None  # (3m, 3) float64, the normals of the triangles' corners, or None
    polygons: np.ndarray  # (m,) int32: the polygon (face) each triangle belongs to
    non_triangles: int = 0  # faces with more than 3 corners (quads, n-gons), split into several triangles


def _read(collection, key, count, components, dtype):
    flat = np.empty(count * components, dtype=dtype)
    collection.foreach_get(key, flat)
    return flat.reshape(count, components) if components > 1 else flat


def _loop_normals(mesh):
    """(loops, 3) float32: Blender's face-corner normals (smooth, flat, sharp edges, custom)."""
    count = len(mesh.loops)
    if hasattr(mesh, "corner_normals"):  # Blender 4.1+: always up to date
        return _read(mesh.corner_normals, "vector", count, 3, np.float32)
    mesh.calc_normals_split()  # Blender < 4.1: computed on demand into loops[].normal
    return _read(mesh.loops, "normal", count, 3, np.float32)


def read_triangles(obj, depsgraph, *, use_modifiers, corner_normals, same_vertices=True):
    """The object's mesh as a TriangleMesh, its topology untouched.

    With `use_modifiers` the mesh is evaluated (modifiers, shape keys); with
    `same_vertices` the result must then have the vertices of ``obj.data`` in
    the same order, else TopologyChanged is raised (results are stored on
    them); without it any modifier is fine (exporters). N-gons are
    triangulated the way Blender draws them (loop triangles of a temporary
    copy). `corner_normals` also reads the
    normals of the triangles' corners.
    """
    source = obj.evaluated_get(depsgraph) if use_modifiers else obj
    mesh = source.to_mesh()
    try:
        count = len(mesh.vertices)
        if same_vertices and count != len(obj.data.vertices):
            raise TopologyChanged(count, len(obj.data.vertices))
        mesh.calc_loop_triangles()
        triangle_count = len(mesh.loop_triangles)
        vertices = _read(mesh.vertices, "co", count, 3, np.float32).astype(np.float64)
        # Indices are unsigned in RNA: a uint32 buffer matches, which spares
        # foreach_get a per-item conversion (3-10x faster on 1M triangles).
        triangles = _read(mesh.loop_triangles, "vertices", triangle_count, 3, np.uint32).view(np.int32)
        polygons = _read(mesh.loop_triangles, "polygon_index", triangle_count, 1, np.uint32).view(np.int32)
        normals = None
        if corner_normals:
            loops = _read(mesh.loop_triangles, "loops", triangle_count * 3, 1, np.uint32)
            normals = _loop_normals(mesh)[loops].astype(np.float64)
        sizes = _read(mesh.polygons, "loop_total", len(mesh.polygons), 1, np.int32)
        return TriangleMesh(vertices, triangles, normals, polygons, int(np.count_nonzero(sizes > 3)))
    finally:
        source.to_mesh_clear()


def read_triangle_faces(mesh):
    """(n, 3) float64 positions and (m, 3) int32 corners of the faces of `mesh`,
    which must all be triangles (face i is triangle i)."""
    vertices = _read(mesh.vertices, "co", len(mesh.vertices), 3, np.float32).astype(np.float64)
    corners = _read(mesh.loops, "vertex_index", len(mesh.loops), 1, np.uint32).view(np.int32)
    starts = _read(mesh.polygons, "loop_start", len(mesh.polygons), 1, np.uint32).view(np.int32)
    return vertices, corners[starts[:, None] + np.arange(3)]


def write_attribute(mesh, name, data_type, domain, values):
    """Stores `values` (one row per element of `domain`: 'POINT', 'EDGE',
    'FACE' or 'CORNER') as attribute `name` of `data_type` ('FLOAT', 'FLOAT_VECTOR',
    'FLOAT_COLOR', 'INT', 'BOOLEAN'). An existing attribute of that name with
    another type or domain is replaced. Call mesh.update() afterwards."""
    key, shape, dtype = _ATTRIBUTE_KEYS[data_type]
    values = np.ascontiguousarray(values, dtype=dtype)
    count = len(getattr(mesh, _DOMAINS[domain]))
    if values.shape != (count, *shape):
        raise ValueError(f"attribute {name!r}: {values.shape} values for {count} {_DOMAINS[domain]}")
    attribute = mesh.attributes.get(name)
    if attribute is not None and (attribute.data_type != data_type or attribute.domain != domain):
        mesh.attributes.remove(attribute)
        attribute = None
    if attribute is None:
        attribute = mesh.attributes.new(name, data_type, domain)
    attribute.data.foreach_set(key, values.ravel())


def write_attributes(mesh, domain, attributes):
    """Stores {name: (data_type, values)} as attributes on `domain` (see write_attribute), then updates the mesh."""
    for name, (data_type, values) in attributes.items():
        write_attribute(mesh, name, data_type, domain, values)
    mesh.update()


def read_attribute(mesh, name, data_type, domain):
    """The values of attribute `name` if it exists with that type and domain, else None."""
    attribute = mesh.attributes.get(name)
    if attribute is None or attribute.data_type != data_type or attribute.domain != domain:
        return None
    key, shape, dtype = _ATTRIBUTE_KEYS[data_type]
    count = len(getattr(mesh, _DOMAINS[domain]))
    values = np.empty(count * int(np.prod(shape, dtype=int)), dtype)
    attribute.data.foreach_get(key, values)
    return values.reshape(count, *shape)


def write_point_attributes(mesh, attributes):
    """Stores {name: (data_type, values)} as POINT attributes of `mesh` (see write_attribute)."""
    write_attributes(mesh, 'POINT', attributes)


def read_edges(mesh):
    """(e, 2) int32: the vertex pairs of the mesh's edges."""
    return _read(mesh.edges, "vertices", len(mesh.edges), 2, np.uint32).view(np.int32)


def edge_indices(edges, pairs, vertex_count):
    """Index into `edges` ((e, 2) vertex pairs) of every pair in `pairs` ((k, 2)), -1 where
    the pair is not an edge (e.g. a diagonal of the triangulation of an n-gon)."""
    def keys(p):
        p = np.sort(np.asarray(p, np.int64).reshape(-1, 2), axis=1)
        return p[:, 0] * vertex_count + p[:, 1]
    edge_keys, wanted = keys(edges), keys(pairs)
    if len(edge_keys) == 0:
        return np.full(len(wanted), -1, np.int64)
    order = np.argsort(edge_keys)
    sorted_keys = edge_keys[order]
    at = np.minimum(np.searchsorted(sorted_keys, wanted), len(sorted_keys) - 1)
    return np.where(sorted_keys[at] == wanted, order[at], -1)


def corner_faces(mesh):
    """(loops,) int32: the face of every face corner."""
    starts = _read(mesh.polygons, "loop_start", len(mesh.polygons), 1, np.int32)
    sizes = _read(mesh.polygons, "loop_total", len(mesh.polygons), 1, np.int32)
    faces = np.empty(len(mesh.loops), np.int32)
    # Corner starts[f] + k belongs to face f, for k < sizes[f].
    offsets = np.arange(len(mesh.loops)) - np.repeat(np.cumsum(sizes) - sizes, sizes)
    faces[np.repeat(starts, sizes) + offsets] = np.repeat(np.arange(len(sizes), dtype=np.int32), sizes)
    return faces


def show_color_attribute(mesh, name):
    """Makes colour attribute `name` the active one (Solid viewport "Attribute"
    colour, Vertex Paint) and the default one (render, material Attribute nodes
    without a name)."""
    colors = mesh.color_attributes
    colors.active_color = colors[name]
    colors.render_color_index = colors.find(name)


def new_triangle_mesh(name, vertices, triangles, normals=None, validate=True, progress=None,
                      normals_attribute=None):
    """A new mesh datablock of triangles from (n, 3) vertices and (m, 3) indices.

    With `normals` ((n, 3) unit vectors, zero for "no opinion") the faces are
    smooth and the normals are stored as custom split normals, one per vertex;
    Blender < 4.1 shows custom normals only with Auto Smooth on, 4.1+ has no
    Auto Smooth and always does. With `normals_attribute` (a name) they go to
    that point attribute instead, and Blender shades with its own smooth
    normals, which is much faster for millions of triangles.

    Indices outside the vertices are a ValueError. `validate` runs Blender's
    Mesh.validate (which removes degenerate and duplicate faces, among other
    repairs); without it only triangles with a repeated vertex are dropped,
    for meshes that are valid by construction: validate took 7.0 s (Blender
    3.4) and 4.1 s (4.3) for the 7.2 M triangles of a 256^3 iso-surface.

    `progress(fraction)`, if given, is called after each of Blender's steps
    (faces, edges, validation, normals), with 1.0 at the end: for millions of
    triangles each takes seconds.
    """
    report = progress or (lambda fraction: None)
    vertices = np.ascontiguousarray(vertices, dtype=np.float32).reshape(-1, 3)
    triangles = np.ascontiguousarray(triangles, dtype=np.int32).reshape(-1, 3)
    if len(triangles) and (triangles.min() < 0 or triangles.max() >= len(vertices)):
        raise ValueError(f"triangle indices {triangles.min()} .. {triangles.max()} are not all vertices "
                         f"0 .. {len(vertices) - 1}")
    if not validate:
        a, b, c = triangles.T
        proper = (a != b) & (b != c) & (c != a)
        if not proper.all():
            triangles = np.ascontiguousarray(triangles[proper])
    mesh = bpy.data.meshes.new(name)
    mesh.vertices.add(len(vertices))
    mesh.vertices.foreach_set("co", vertices.ravel())
    mesh.loops.add(3 * len(triangles))
    # uint32 like the RNA properties: foreach_set then copies without a per-item conversion.
    mesh.loops.foreach_set("vertex_index", triangles.ravel().view(np.uint32))
    mesh.polygons.add(len(triangles))
    mesh.polygons.foreach_set("loop_start", np.arange(0, 3 * len(triangles), 3, dtype=np.int32))
    if not bpy.types.MeshPolygon.bl_rna.properties["loop_total"].is_readonly:  # Blender < 4.0 needs it set
        mesh.polygons.foreach_set("loop_total", np.full(len(triangles), 3, dtype=np.int32))
    # The steps' shares of the time, roughly as measured on large meshes (docs/blender.md).
    report(0.15)
    mesh.update(calc_edges=True)
    report(0.3)
    if validate:
        mesh.validate(clean_customdata=False)  # before the normals, which it would not keep
    report(0.45)
    if normals is not None and len(triangles):
        mesh.polygons.foreach_set("use_smooth", np.ones(len(triangles), dtype=bool))
        normals = np.ascontiguousarray(normals, dtype=np.float32).reshape(-1, 3)
        if normals_attribute:
            write_attributes(mesh, 'POINT', {normals_attribute: ('FLOAT_VECTOR', normals)})
        else:
            if hasattr(mesh, "use_auto_smooth"):  # Blender < 4.1
                mesh.use_auto_smooth = True
            mesh.normals_split_custom_set_from_vertices(normals)
    report(1.0)
    return mesh
