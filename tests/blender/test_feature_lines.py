"""The operators surfvol.feature_lines and surfvol.feature_edit: attributes, marks, curves, editing, bad input."""
import bpy
import numpy as np
import pytest

import support
from conftest import REPO

CURVE_TYPE = 'CURVES' if "add_curves" in bpy.types.Curves.bl_rna.functions else 'CURVE'

FANDISK = REPO.parent / "shared" / "data" / "meshes" / "fandisk.off"
KEYS = {'BOOLEAN': np.bool_, 'INT': np.int32}


def attribute(mesh, name, data_type, domain):
    """Asserts the attribute's type and domain; its values."""
    a = mesh.attributes[name]
    assert (a.data_type, a.domain) == (data_type, domain), (name, a.data_type, a.domain)
    values = np.empty(len(a.data), KEYS[data_type])
    a.data.foreach_get("value", values)
    return values


def edge_flags(mesh, flag):
    values = np.empty(len(mesh.edges), np.bool_)
    mesh.edges.foreach_get(flag, values)
    return values


def feature_lines(**properties):
    result = bpy.ops.surfvol.feature_lines(**properties)
    assert result == {'FINISHED'}, result
    return bpy.context.active_object.data


def curve_child(obj):
    children = [c for c in obj.children if "surfvol_feature_lines" in c]
    assert len(children) <= 1
    return children[0] if children else None


def cyclic_flags(curve):
    if curve.type == 'CURVES':
        a = curve.data.attributes.get("cyclic")
        values = np.zeros(len(curve.data.curves), np.bool_)
        if a is not None:
            a.data.foreach_get("value", values)
        return values
    return np.array([s.use_cyclic_u for s in curve.data.splines])


def subdivided_cube(cuts):
    bpy.ops.mesh.primitive_cube_add(size=2.0)
    bpy.ops.object.mode_set(mode='EDIT')
    bpy.ops.mesh.select_all(action='SELECT')
    bpy.ops.mesh.subdivide(number_cuts=cuts)
    bpy.ops.object.mode_set(mode='OBJECT')
    return bpy.context.active_object


def on_cube_edge(mesh):
    """Per mesh edge: does it lie on one of the cube's 12 edges (two coordinates at +-1)?"""
    co = support.positions(mesh)
    e = np.empty(len(mesh.edges) * 2, np.int32)
    mesh.edges.foreach_get("vertices", e)
    e = e.reshape(-1, 2)
    on_box_edge = (np.isclose(np.abs(co), 1.0).sum(axis=1) >= 2)
    same = np.isclose(co[e[:, 0]], co[e[:, 1]]) & np.isclose(np.abs(co[e[:, 0]]), 1.0)
    return on_box_edge[e].all(axis=1) & (same.sum(axis=1) == 2)


def test_cube_has_twelve_feature_edges_eight_nodes_six_patches(addon, capfd):
    bpy.ops.mesh.primitive_cube_add()
    obj = bpy.context.active_object
    before = support.topology(obj.data)
    mesh = feature_lines()
    assert attribute(mesh, "feature_edge", 'BOOLEAN', 'EDGE').all()  # the cube's 12 edges
    assert (attribute(mesh, "feature_class", 'INT', 'POINT') == 2).all()  # every corner is a node
    patches = attribute(mesh, "feature_patch", 'INT', 'FACE')
    assert sorted(patches) == list(range(6))  # each face its own patch
    assert support.topology(mesh) == before
    curve = curve_child(obj)
    assert curve.type == CURVE_TYPE and curve.parent is obj and curve.name == "Cube feature lines"
    assert support.curve_count(curve) == 12 and not cyclic_flags(curve).any()
    assert curve.data.materials[0].name == "surfvol feature lines"
    out = capfd.readouterr().out
    assert ("surfvol: feature lines of 'Cube': 12 feature edges; 8 nodes, 12 arcs, 0 branches, 0 isolated lines, "
            "0 loops; 6 patches, found on 386 vertices after 3 refinements in ") in out


def test_subdivided_cube_lines_classes_and_patches(addon):
    obj = subdivided_cube(2)  # 3 x 3 quads per face
    mesh = feature_lines()
    feature = attribute(mesh, "feature_edge", 'BOOLEAN', 'EDGE')
    np.testing.assert_array_equal(feature, on_cube_edge(mesh))
    assert feature.sum() == 36
    classes = attribute(mesh, "feature_class", 'INT', 'POINT')
    on_edges = np.isclose(np.abs(support.positions(mesh)), 1.0).sum(axis=1)
    np.testing.assert_array_equal(classes, np.select([on_edges == 3, on_edges == 2], [2, 1], 0))
    patches = attribute(mesh, "feature_patch", 'INT', 'FACE')
    assert sorted(np.bincount(patches)) == [9] * 6
    # Each face of the cube (its normal's axis and sign) is one patch.
    normals = np.empty(len(mesh.polygons) * 3, np.float32)
    mesh.polygons.foreach_get("normal", normals)
    side = np.round(normals.reshape(-1, 3)) @ np.array([1, 2, 3])
    for p in range(6):
        assert len(np.unique(side[patches == p])) == 1
    curve = curve_child(obj)
    assert support.curve_count(curve) == 12
    # The arcs run along the mesh edges: 4 points each, 48 in all.
    assert len(support.curve_points(curve)) == 48


def test_marks_follow_the_feature_edges_and_keep_other_marks(addon):
    obj = subdivided_cube(2)
    mesh = obj.data
    cube_edge = on_cube_edge(mesh)
    own = int(np.flatnonzero(~cube_edge)[0])
    only_own = np.zeros(len(mesh.edges), np.bool_)
    only_own[own] = True
    # The user's own marks, on a flat edge (foreach_set: in Blender 3.4 setting one
    # edge's use_freestyle_mark does nothing while the mesh has no Freestyle layer).
    mesh.edges.foreach_set("use_edge_sharp", only_own)
    mesh.edges.foreach_set("use_freestyle_mark", only_own)
    feature_lines(mark_freestyle=True, mark_sharp=True)
    expected = cube_edge.copy()
    expected[own] = True
    np.testing.assert_array_equal(edge_flags(mesh, "use_edge_sharp"), expected)
    np.testing.assert_array_equal(edge_flags(mesh, "use_freestyle_mark"), expected)
    if bpy.app.version >= (4, 0, 0):  # sharp edges are the attribute Line Art and the renderers read
        np.testing.assert_array_equal(attribute(mesh, "sharp_edge", 'BOOLEAN', 'EDGE'), expected)
    # A second run without the marks removes the ones the first run made, not the user's.
    feature_lines(mark_freestyle=False, mark_sharp=False)
    np.testing.assert_array_equal(edge_flags(mesh, "use_edge_sharp"), only_own)
    np.testing.assert_array_equal(edge_flags(mesh, "use_freestyle_mark"), only_own)
    # Default: Freestyle marks only.
    feature_lines()
    np.testing.assert_array_equal(edge_flags(mesh, "use_freestyle_mark"), expected)
    np.testing.assert_array_equal(edge_flags(mesh, "use_edge_sharp"), only_own)


def test_cylinder_rims_are_two_cyclic_loops(addon):
    bpy.ops.mesh.primitive_cylinder_add(vertices=32)  # caps are 32-gons
    obj = bpy.context.active_object
    mesh = feature_lines()
    assert attribute(mesh, "feature_edge", 'BOOLEAN', 'EDGE').sum() == 64
    assert len(np.unique(attribute(mesh, "feature_patch", 'INT', 'FACE'))) == 3
    assert (attribute(mesh, "feature_class", 'INT', 'POINT') == 1).all()
    curve = curve_child(obj)
    assert support.curve_count(curve) == 2 and cyclic_flags(curve).all()


def test_curves_are_the_arcs_branches_loops_and_isolated_lines_of_fandisk(addon, surfvol):
    assert FANDISK.is_file(), f"test data missing: {FANDISK}"
    V, F = surfvol.read_mesh(str(FANDISK))
    obj = support.mesh_object("fandisk", V.tolist(), F.tolist())
    mesh = feature_lines(mark_sharp=True)
    expected = surfvol.feature_lines_from_curvature(V, F)
    splines = sum(len(expected[k]) for k in ("arcs", "branches", "loops", "isolated_lines"))
    curve = curve_child(obj)
    assert support.curve_count(curve) == splines > 20
    assert attribute(mesh, "feature_edge", 'BOOLEAN', 'EDGE').sum() == len(expected["edges"])
    np.testing.assert_array_equal(attribute(mesh, "feature_class", 'INT', 'POINT'), expected["vertex_class"])
    np.testing.assert_array_equal(attribute(mesh, "feature_patch", 'INT', 'FACE'), expected["face_patch"])
    # The detected edges are the creases (dihedral angle above 30 degrees; P/R 1.000 in the core's CAD test).
    feature = attribute(mesh, "feature_edge", 'BOOLEAN', 'EDGE')
    bpy.ops.object.mode_set(mode='EDIT')
    bpy.ops.mesh.select_all(action='DESELECT')
    bpy.ops.mesh.select_mode(type='EDGE')
    bpy.ops.mesh.edges_select_sharp(sharpness=np.radians(30))
    bpy.ops.object.mode_set(mode='OBJECT')
    sharp = np.empty(len(mesh.edges), np.bool_)
    mesh.edges.foreach_get("select", sharp)
    agree = (feature & sharp).sum()
    assert agree / feature.sum() > 0.97 and agree / sharp.sum() > 0.97, (agree, feature.sum(), sharp.sum())


def test_percentile_pipeline_and_parameters(addon, capfd):
    obj = subdivided_cube(6)
    mesh = feature_lines(pipeline='PERCENTILE', percentile=80.0, closing=1, opening=0, prune_length=2)
    feature = attribute(mesh, "feature_edge", 'BOOLEAN', 'EDGE')
    cube_edge = on_cube_edge(mesh)
    assert feature.any() and (feature & cube_edge).sum() > 0.8 * feature.sum()
    assert curve_child(obj) is not None
    # Parameters reach the core: a crease angle above 90 degrees finds nothing on a cube.
    mesh = feature_lines(crease_angle=np.radians(100))
    assert not attribute(mesh, "feature_edge", 'BOOLEAN', 'EDGE').any()
    assert (attribute(mesh, "feature_patch", 'INT', 'FACE') == 0).all()
    assert curve_child(obj) is None  # no lines, no curve object
    capfd.readouterr()
    mesh = feature_lines(refine_levels=0, curves=False)
    feature = attribute(mesh, "feature_edge", 'BOOLEAN', 'EDGE')
    assert feature.any()  # unrefined, the lines also wander off the cube's edges (why the core refines)
    assert "found on 296 vertices after 0 refinements" in capfd.readouterr().out
    assert curve_child(obj) is None


def test_running_again_replaces_the_curve_object(addon):
    bpy.ops.mesh.primitive_cube_add()
    obj = bpy.context.active_object
    feature_lines()
    feature_lines(curve_radius=0.05)
    assert len([o for o in bpy.data.objects if "surfvol_feature_lines" in o]) == 1
    assert curve_child(obj).name == "Cube feature lines"


def select_vertices(obj, mask):
    """Selects the vertices of `mask` only (edges and faces deselected, so that Edit Mode does not
    flush their selection to the vertices)."""
    obj.data.edges.foreach_set("select", np.zeros(len(obj.data.edges), np.bool_))
    obj.data.polygons.foreach_set("select", np.zeros(len(obj.data.polygons), np.bool_))
    obj.data.vertices.foreach_set("select", mask)


def test_edit_adds_and_removes_selected_vertices(addon, capfd):
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=20, y_subdivisions=20, size=2.0)  # flat: no features
    obj = bpy.context.active_object
    mesh = feature_lines(mark_sharp=True)
    assert not attribute(mesh, "feature_class", 'INT', 'POINT').any()
    co = support.positions(mesh)
    row = np.isclose(co[:, 1], 0.0) & (np.abs(co[:, 0]) < 0.75)  # 15 vertices along y = 0
    assert row.sum() == 15
    select_vertices(obj, row)
    bpy.ops.object.mode_set(mode='EDIT')
    # Invoked (as from the UI), it marks as the last run did: sharp and Freestyle.
    assert bpy.ops.surfvol.feature_edit('INVOKE_DEFAULT', action='ADD') == {'FINISHED'}
    assert bpy.context.mode == 'EDIT_MESH'
    bpy.ops.object.mode_set(mode='OBJECT')
    classes = attribute(mesh, "feature_class", 'INT', 'POINT')
    np.testing.assert_array_equal(classes > 0, row)
    feature = attribute(mesh, "feature_edge", 'BOOLEAN', 'EDGE')
    assert feature.sum() == 14
    np.testing.assert_array_equal(edge_flags(mesh, "use_edge_sharp"), feature)
    np.testing.assert_array_equal(edge_flags(mesh, "use_freestyle_mark"), feature)
    assert support.curve_count(curve_child(obj)) == 1
    assert "surfvol: 15 vertices added, feature lines of 'Grid': 14 feature edges; " in capfd.readouterr().out
    # Removing the middle vertex splits the line in two.
    middle = row & np.isclose(co[:, 0], 0.0)
    select_vertices(obj, middle)
    bpy.ops.object.mode_set(mode='EDIT')
    assert bpy.ops.surfvol.feature_edit(action='REMOVE') == {'FINISHED'}
    bpy.ops.object.mode_set(mode='OBJECT')
    np.testing.assert_array_equal(attribute(mesh, "feature_class", 'INT', 'POINT') > 0, row & ~middle)
    assert attribute(mesh, "feature_edge", 'BOOLEAN', 'EDGE').sum() == 12
    assert support.curve_count(curve_child(obj)) == 2


def test_edit_needs_edit_mode_a_selection_and_a_first_run(addon):
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=5, y_subdivisions=5)
    obj = bpy.context.active_object
    assert not bpy.ops.surfvol.feature_edit.poll()  # Object Mode
    bpy.ops.object.mode_set(mode='EDIT')
    assert not bpy.ops.surfvol.feature_edit.poll()  # no feature_class yet
    assert not bpy.ops.surfvol.feature_lines.poll()  # Edit Mode
    bpy.ops.object.mode_set(mode='OBJECT')
    feature_lines()
    select_vertices(obj, np.zeros(len(obj.data.vertices), np.bool_))
    bpy.ops.object.mode_set(mode='EDIT')
    assert bpy.ops.surfvol.feature_edit.poll()
    with pytest.raises(RuntimeError, match="no vertices of 'Grid' are selected"):
        bpy.ops.surfvol.feature_edit(action='ADD')
    assert bpy.context.mode == 'EDIT_MESH'


def test_bad_meshes_are_errors_and_stay_untouched(addon):
    # Two triangles sharing only a vertex: not manifold there.
    obj = support.mesh_object("Bowtie", [(0, 0, 0), (1, 0, 0), (1, 1, 0), (-1, 0, 0), (-1, -1, 0)],
                              [(0, 1, 2), (0, 3, 4)])
    before = support.topology(obj.data)
    with pytest.raises(RuntimeError, match="feature lines of 'Bowtie' failed: .*vertex 0"):
        bpy.ops.surfvol.feature_lines()
    assert support.topology(obj.data) == before
    assert not any(a.name.startswith("feature_") for a in obj.data.attributes)
    assert curve_child(obj) is None
    obj = support.mesh_object("Points", [(0, 0, 0), (1, 0, 0)], [])
    with pytest.raises(RuntimeError, match="'Points' has no faces"):
        bpy.ops.surfvol.feature_lines()
    empty = support.mesh_object("Empty", [], [])
    with pytest.raises(RuntimeError, match="'Empty' has no faces"):
        bpy.ops.surfvol.feature_lines()
    assert not empty.data.attributes.get("feature_edge")
    bpy.ops.object.camera_add()
    assert not bpy.ops.surfvol.feature_lines.poll()


def test_operators_registered_with_undo(addon):
    for operator in (bpy.types.SURFVOL_OT_feature_lines, bpy.types.SURFVOL_OT_feature_edit):
        assert {'REGISTER', 'UNDO'} <= operator.bl_options
    properties = set(bpy.ops.surfvol.feature_lines.get_rna_type().properties.keys())
    assert {"pipeline", "crease_angle", "percentile", "refine_levels", "closing", "opening", "prune_length",
            "mark_freestyle", "mark_sharp", "curves"} <= properties


def test_undo_and_redo_in_a_window_session(addon, tmp_path):
    steps = support.undo_session(addon, tmp_path, "feature_lines", "cube")
    # The curve object (the new cube's child) comes and goes with the attributes; the
    # factory startup scene has a "Cube" already.
    added_objects = steps["operator"][0] - steps["before"][0]
    added_attributes = steps["operator"][1] - steps["before"][1]
    assert added_objects == {"Cube.001 feature lines"}
    assert {"feature_class", "feature_edge", "feature_patch"} <= added_attributes


def test_replacing_the_curve_object_again_and_again_is_stable(addon):
    # Regression: curve_io's Curves (4.1+) once set the "curve_type" attribute, which left
    # Blender 4.3's cached type counts stale; replacing the child then crashed Blender in
    # most runs within a few replacements.
    obj = subdivided_cube(2)
    for radius in np.linspace(0.01, 0.05, 8):
        feature_lines(curve_radius=radius)
        bpy.context.view_layer.update()
    assert support.curve_count(curve_child(obj)) == 12
