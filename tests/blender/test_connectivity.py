""".svc export/import and surfvol.stripify (addon/surfvol_blender/connectivity.py)."""
import re
import zlib

import bpy
import numpy as np
import pytest

import support
from conftest import REPO

MESHES = REPO.parent / "shared" / "data" / "meshes"
STRIP_ATTRIBUTES = {"strip_id": ('FACE', 'INT'), "strip_index": ('FACE', 'INT'),
                    "strip_color": ('CORNER', 'FLOAT_COLOR')}


def shared_mesh(addon, surfvol, name):
    """A mesh object from ../shared/data/meshes/<name>.off (fails if the file is missing)."""
    path = MESHES / f"{name}.off"
    assert path.is_file(), f"test data missing: {path}"
    vertices, triangles = surfvol.read_mesh(str(path))
    mesh = addon.package.mesh_io.new_triangle_mesh(name, vertices, triangles)
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    return obj


def loop_triangles(mesh):
    """(m, 3) int: Blender's loop triangles of `mesh` (what the exporter codes)."""
    mesh.calc_loop_triangles()
    corners = np.empty(len(mesh.loop_triangles) * 3, np.int32)
    mesh.loop_triangles.foreach_get("vertices", corners)
    return corners.reshape(-1, 3)


def grid_keys(positions, low, high, bits):
    """The cell of every position on the .svc quantization grid, as one int per vertex."""
    steps = (1 << bits) - 1
    extent = np.where(high > low, high - low, 1.0)
    cells = np.rint((positions - low) / extent * steps).astype(np.int64)
    return (cells[:, 0] << (2 * bits)) | (cells[:, 1] << bits) | cells[:, 2]


def canonical(triangles):
    """Triangles rotated to start at their smallest vertex (orientation kept), rows sorted."""
    triangles = np.asarray(triangles)
    shift = np.argmin(triangles, axis=1)
    rows = np.arange(len(triangles))[:, None]
    rotated = triangles[rows, (shift[:, None] + np.arange(3)) % 3]
    return rotated[np.lexsort(rotated.T[::-1])]


def original_vertices(original, imported, bits):
    """For every vertex of mesh `imported`, the vertex of mesh `original` in its grid cell."""
    positions = support.positions(original)
    low, high = positions.min(axis=0), positions.max(axis=0)
    keys = grid_keys(positions, low, high, bits)
    assert len(np.unique(keys)) == len(keys), "two vertices share a grid cell: the match would be ambiguous"
    order = np.argsort(keys)
    imported_keys = grid_keys(support.positions(imported), low, high, bits)
    found = np.minimum(np.searchsorted(keys[order], imported_keys), len(keys) - 1)
    assert (keys[order][found] == imported_keys).all(), "an imported vertex is in no original vertex's cell"
    return order[found]


def export(path, **properties):
    result = bpy.ops.surfvol.export_svc(filepath=str(path), **properties)
    assert result == {'FINISHED'}, result


def import_svc(path):
    before = set(bpy.data.objects)
    result = bpy.ops.surfvol.import_svc(filepath=str(path))
    assert result == {'FINISHED'}, result
    (obj,) = set(bpy.data.objects) - before
    return obj


@pytest.mark.parametrize("name", ["fandisk", "eight", "mech-holes-shark"])  # genus 0, genus 2, holes
@pytest.mark.parametrize("coder", ["ARITHMETIC", "HUFFMAN", "FIXED", "TREE_FIRST", "CONTEXT", "SEPARATE",
                                   "TREE_FIRST_CLEARED"])
def test_round_trip_gives_the_same_triangles(addon, surfvol, tmp_path, name, coder):
    original = shared_mesh(addon, surfvol, name)
    path = tmp_path / f"{name}.svc"
    export(path, coder=coder, traversal='PREORDER' if coder == 'HUFFMAN' else 'POSTORDER', position_bits=16)
    imported = import_svc(path)
    assert imported.name == name + ".001" and imported.data.name == name + ".001"
    assert bpy.context.active_object == imported and imported.select_get() and not original.select_get()
    assert len(imported.data.vertices) == len(original.data.vertices)
    source = original_vertices(original.data, imported.data, 16)
    assert len(np.unique(source)) == len(source)
    assert np.array_equal(canonical(source[loop_triangles(imported.data)]), canonical(loop_triangles(original.data)))
    # Quantization error at most extent / (2 (2^16 - 1)) per axis (plus float32 rounding).
    positions = support.positions(original.data)
    extent = positions.max(axis=0) - positions.min(axis=0)
    moved = np.abs(support.positions(imported.data) - positions[source])
    assert (moved <= extent / (2 * 65535) + 1e-6 * extent.max()).all()


def test_quads_are_exported_as_their_loop_triangles(addon, surfvol, tmp_path, capfd):
    original = support.torus(1.0, 0.25, 24, 8)  # 192 quads
    path = tmp_path / "torus.svc"
    export(path)
    out = capfd.readouterr().out
    assert ("surfvol: exported 'Torus' to torus.svc: 192 vertices, 384 triangles (192 quads/n-gons triangulated); "
            "connectivity ") in out
    assert " bits per vertex (arithmetic, payload " in out and " strips, 2 splits; file " in out  # genus 1: 2 splits
    assert f"file {path.stat().st_size:,} bytes (positions 16 bits) in " in out
    assert len(original.data.polygons) == 192  # the mesh itself is not triangulated
    imported = import_svc(path)
    assert len(imported.data.polygons) == 384
    source = original_vertices(original.data, imported.data, 16)
    assert np.array_equal(canonical(source[loop_triangles(imported.data)]), canonical(loop_triangles(original.data)))


def test_modifiers_are_applied_on_export_if_asked(addon, tmp_path):
    obj = support.uv_sphere(1.0, 16, 8)
    obj.modifiers.new("Subdivision", 'SUBSURF').levels = 1
    export(tmp_path / "with.svc", position_bits=0)
    export(tmp_path / "without.svc", position_bits=0, use_modifiers=False)
    with_modifiers = len(import_svc(tmp_path / "with.svc").data.polygons)
    without = len(import_svc(tmp_path / "without.svc").data.polygons)
    # 16 x 8 sphere: 96 quads and 32 triangles = 224 triangles; subdivided once, every quad becomes 4 quads
    # and every triangle 3: 480 quads = 960 triangles.
    assert (without, with_modifiers) == (224, 960)


def test_file_without_positions_puts_the_vertices_at_the_origin(addon, surfvol, tmp_path, capfd):
    original = shared_mesh(addon, surfvol, "eight")
    path = tmp_path / "eight.svc"
    export(path, position_bits=0)
    assert "(no positions)" in capfd.readouterr().out
    imported = import_svc(path)
    assert "the file has no positions, all vertices are at the origin" in capfd.readouterr().out
    assert not support.positions(imported.data).any()
    assert (len(imported.data.vertices), len(imported.data.polygons)) == (len(original.data.vertices),
                                                                         len(original.data.polygons))
    # The same connectivity: the file's own decoder agrees with the imported faces.
    _, triangles, _ = surfvol.read_svc(str(path))
    assert np.array_equal(loop_triangles(imported.data), triangles)
    assert len(imported.data.edges) == 3 * len(triangles) // 2  # closed manifold: every edge twice


def nothing_created(before):
    return set(bpy.data.objects) == before[0] and set(bpy.data.meshes) == before[1]


@pytest.mark.parametrize("damage, message", [
    (lambda data: data[:len(data) // 2], r"checksum mismatch \(truncated or damaged\)"),
    (lambda data: data[:20] + bytes([data[20] ^ 0x10]) + data[21:], "checksum mismatch"),
    (lambda data: b"PLY " + data[4:], "not a .svc file"),
    (lambda data: b"", "not a .svc file"),
])
def test_corrupt_file_is_refused_and_nothing_created(addon, surfvol, tmp_path, damage, message):
    support.torus(1.0, 0.25, 24, 8)
    good = tmp_path / "good.svc"
    export(good)
    bad = tmp_path / "bad.svc"
    bad.write_bytes(damage(good.read_bytes()))
    before = (set(bpy.data.objects), set(bpy.data.meshes))
    with pytest.raises(RuntimeError, match=r"surfvol: cannot import bad\.svc: .*") as error:
        bpy.ops.surfvol.import_svc(filepath=str(bad))
    assert re.search(message, str(error.value), re.IGNORECASE), str(error.value)
    assert nothing_created(before)


@pytest.mark.parametrize("byte, flip, message", [
    (45, 0x01, r"invalid connectivity code at node \d+ \(postorder\)"),  # inside the arithmetic-coded payload
    (13, 0x08, r"connectivity stream, byte 1 \(coder\): unknown coder 10"),  # coder 2 (F&AC) -> 10
    (13, 0x01, r"invalid connectivity code at node \d+ \(postorder\)"),  # F&AC payload read as tree first (3)
])
def test_damage_behind_a_valid_checksum_is_found_by_the_decoder(addon, surfvol, tmp_path, byte, flip, message):
    shared_mesh(addon, surfvol, "eight")
    good = tmp_path / "good.svc"
    export(good)
    body = bytearray(good.read_bytes()[:-4])
    body[byte] ^= flip
    bad = tmp_path / "bad.svc"
    bad.write_bytes(bytes(body) + zlib.crc32(body).to_bytes(4, "little"))
    before = (set(bpy.data.objects), set(bpy.data.meshes))
    with pytest.raises(RuntimeError, match=r"surfvol: cannot import bad\.svc: " + message):
        bpy.ops.surfvol.import_svc(filepath=str(bad))
    assert nothing_created(before)


def test_missing_file_is_refused(addon, tmp_path):
    before = (set(bpy.data.objects), set(bpy.data.meshes))
    with pytest.raises(RuntimeError, match=r"surfvol: cannot import nothing\.svc: "):
        bpy.ops.surfvol.import_svc(filepath=str(tmp_path / "nothing.svc"))
    assert nothing_created(before)


@pytest.mark.parametrize("coder, name", [('CONTEXT', "context-modelled"), ('TREE_FIRST_CLEARED', "valence-3 cleared tree-first")])
def test_tree_coders_need_postorder(addon, tmp_path, coder, name):
    support.torus(1.0, 0.25, 24, 8)
    path = tmp_path / "torus.svc"
    with pytest.raises(RuntimeError, match=f"the {name} coder needs the postorder traversal"):
        bpy.ops.surfvol.export_svc(filepath=str(path), coder=coder, traversal='PREORDER')
    assert not path.exists()


def test_separate_streams_options_reach_the_file(addon, surfvol, tmp_path):
    support.torus(1.0, 0.25, 24, 8)
    zaks = tmp_path / "zaks.svc"
    assert bpy.ops.surfvol.export_svc(filepath=str(zaks), coder='SEPARATE', traversal='PREORDER', tree_code='ZAKS',
                                      length_order='INORDER', position_bits=0) == {'FINISHED'}
    letters = tmp_path / "letters.svc"
    bpy.ops.surfvol.export_svc(filepath=str(letters), coder='SEPARATE', traversal='PREORDER', position_bits=0)
    assert zaks.read_bytes() != letters.read_bytes()
    for path in (zaks, letters):
        _, triangles, info = surfvol.read_svc(str(path))
        assert info["coder"] == "separate" and len(triangles) == 2 * 24 * 8
    with pytest.raises(RuntimeError, match="a Zaks tree code needs the preorder traversal"):
        bpy.ops.surfvol.export_svc(filepath=str(tmp_path / "bad.svc"), coder='SEPARATE', traversal='POSTORDER',
                                   tree_code='ZAKS')
    assert not (tmp_path / "bad.svc").exists()


def test_non_manifold_mesh_is_not_exported(addon, tmp_path):
    # Three triangles on one edge.
    support.mesh_object("Fin", [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1)],
                        [(0, 1, 2), (1, 0, 3), (0, 1, 4)])
    path = tmp_path / "fin.svc"
    with pytest.raises(RuntimeError, match=r"surfvol: export of 'Fin' failed: .*edge"):
        bpy.ops.surfvol.export_svc(filepath=str(path))
    assert not path.exists()


def strip_attribute(mesh, name):
    domain, data_type = STRIP_ATTRIBUTES[name]
    attribute = mesh.attributes[name]
    assert (attribute.domain, attribute.data_type) == (domain, data_type), name
    count = len(mesh.polygons) if domain == 'FACE' else len(mesh.loops)
    if data_type == 'INT':
        values = np.empty(count, np.int32)
        attribute.data.foreach_get("value", values)
        return values
    values = np.empty(count * 4, np.float32)
    attribute.data.foreach_get("color", values)
    return values.reshape(-1, 4)


def check_strips(mesh):
    """Attribute domains, types, ranges, and that each strip's faces follow each other across edges."""
    strip_id, strip_index = strip_attribute(mesh, "strip_id"), strip_attribute(mesh, "strip_index")
    strips = strip_id.max() + 1
    assert strip_id.min() == 0 and len(np.unique(strip_id)) == strips
    order = np.lexsort((strip_index, strip_id))
    lengths = np.bincount(strip_id)
    starts = np.cumsum(lengths) - lengths
    # Within each strip the indices are 0 .. length - 1.
    assert np.array_equal(strip_index[order], np.arange(len(order)) - np.repeat(starts, lengths))
    triangles = np.sort(loop_triangles(mesh)[order], axis=1)
    same_strip = strip_id[order][1:] == strip_id[order][:-1]
    a, b = triangles[:-1][same_strip], triangles[1:][same_strip]
    shared = (a[:, :, None] == b[:, None, :]).sum(axis=(1, 2))
    assert (shared == 2).all(), f"{np.count_nonzero(shared != 2)} consecutive triangles of a strip share no edge"
    colors = strip_attribute(mesh, "strip_color")
    faces = np.repeat(np.arange(len(mesh.polygons)), 3)  # triangles only: 3 corners each, in face order
    assert np.array_equal(colors, colors[np.arange(len(mesh.polygons)) * 3][faces])  # one colour per face
    assert (colors >= 0).all() and (colors <= 1).all() and (colors[:, 3] == 1).all()
    assert mesh.color_attributes.active_color.name == "strip_color"
    assert mesh.color_attributes.render_color_index == mesh.color_attributes.find("strip_color")
    return strips, lengths


@pytest.mark.parametrize("extension", ["OPTIMAL", "GREEDY"])
def test_stripify_attributes_and_report(addon, surfvol, capfd, extension, name="bunny00"):
    obj = shared_mesh(addon, surfvol, name)
    before = support.topology(obj.data)
    assert bpy.ops.surfvol.stripify(extension=extension) == {'FINISHED'}
    assert support.topology(obj.data) == before  # a triangle mesh keeps its faces
    strips, _ = check_strips(obj.data)
    vertices, triangles = surfvol.read_mesh(str(MESHES / f"{name}.off"))
    expected = surfvol.stripify(vertices, triangles, extension=extension.lower())
    assert strips == expected.strips
    assert np.array_equal(strip_attribute(obj.data, "strip_id"), expected.face_strip)
    out = capfd.readouterr().out
    assert (f"surfvol: stripify '{name}': {len(triangles):,} triangles in {expected.strips:,} strips "
            f"({expected.swaps:,} swaps); {expected.cost:,} vertices sent, {100 * expected.saving:.1f}% fewer than "
            "3 per triangle; in ") in out
    assert expected.saving > 0.55


def test_stripify_triangulates_quads_first(addon, capfd):
    obj = support.torus(1.0, 0.25, 24, 8)
    assert bpy.ops.surfvol.stripify() == {'FINISHED'}
    assert len(obj.data.polygons) == 384 and len(obj.data.vertices) == 192
    assert "UVMap" in obj.data.uv_layers  # attributes survive the triangulation
    check_strips(obj.data)
    assert ", 192 quads/n-gons triangulated); " in capfd.readouterr().out


def test_stripify_without_triangulate_refuses_quads(addon):
    obj = support.torus(1.0, 0.25, 24, 8)
    before = support.topology(obj.data)
    with pytest.raises(RuntimeError, match=r"'Torus' has 192 quads/n-gons: strips are made of triangles"):
        bpy.ops.surfvol.stripify(triangulate=False)
    assert support.topology(obj.data) == before and "strip_id" not in obj.data.attributes


def test_stripify_error_leaves_the_mesh_untouched(addon):
    # A quad and two triangles on one edge: not a manifold, and the quad would be triangulated.
    obj = support.mesh_object("Fin", [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (0, -1, 0.5)],
                              [(0, 1, 2, 3), (1, 0, 4), (0, 1, 5)])
    before = support.topology(obj.data)
    meshes = set(bpy.data.meshes)
    with pytest.raises(RuntimeError, match=r"surfvol: stripify of 'Fin' failed: .*edge"):
        bpy.ops.surfvol.stripify()
    assert support.topology(obj.data) == before and set(bpy.data.meshes) == meshes
    assert not [a for a in obj.data.attributes if a.name.startswith("strip_")]


def test_stripify_runs_again(addon):
    obj = support.uv_sphere(1.0, 16, 8)
    assert bpy.ops.surfvol.stripify(extension='GREEDY') == {'FINISHED'}
    assert bpy.ops.surfvol.stripify() == {'FINISHED'}
    check_strips(obj.data)
    assert len([a for a in obj.data.attributes if a.name.startswith("strip_")]) == 3


def test_operators_declare_undo_and_sit_in_the_menus(addon):
    for name in ("export_svc", "import_svc", "stripify"):
        assert {'REGISTER', 'UNDO'} <= getattr(bpy.types, f"SURFVOL_OT_{name}").bl_options
    module = addon.package.connectivity
    assert module.export_menu_entry in bpy.types.TOPBAR_MT_file_export._dyn_ui_initialize()
    assert module.import_menu_entry in bpy.types.TOPBAR_MT_file_import._dyn_ui_initialize()
    assert module.object_menu_entry in bpy.types.VIEW3D_MT_object._dyn_ui_initialize()


def test_undo_and_redo_of_stripify(addon, tmp_path):
    steps = support.undo_session(addon, tmp_path, "stripify", "uv_sphere")
    # The UV sphere's quads are triangulated (480 faces -> 960 triangles), and undo restores them.
    assert steps["before"][2] == 512 and steps["operator"][2] == 960
    assert steps["operator"][1] - steps["before"][1] == {"strip_color", "strip_id", "strip_index"}


def test_undo_and_redo_of_import(addon, tmp_path):
    support.torus(1.0, 0.25, 24, 8)
    path = tmp_path / "ring.svc"
    export(path)
    steps = support.undo_session(addon, tmp_path, "import_svc", "none", filepath=str(path))
    assert steps["operator"][0] - steps["before"][0] == {"ring"} and steps["operator"][2] == 24 * 8 * 2


def test_strip_colors_are_distinct_for_neighbouring_strips(addon):
    colors = addon.package.connectivity.strip_colors(np.array([0, 1, 2, 3, 3, 3]), np.array([0, 0, 0, 0, 1, 2]))
    assert colors.shape == (6, 4) and colors.dtype == np.float32
    assert (np.abs(np.diff(colors[:4, :3], axis=0)).max(axis=1) > 0.2).all()  # consecutive strips differ
    value = colors[3:, :3].max(axis=1)
    assert value[0] == pytest.approx(1.0) and value[2] == pytest.approx(0.55) and value[1] < value[0]
