"""The operator's results on surfaces with known curvature.

Tolerances were measured on Blender 3.4 with the meshes below and then given
a margin of about 1.5x (docs/blender.md has the measured values). Sign
convention: convex is positive with outward normals.
"""
import bpy
import numpy as np
import pytest

import support

# (normals, max |H r - 1|, median |H r - 1|, max |K r^2 - 1|, median |K r^2 - 1|) on a 32x16 UV sphere.
# Area-weighted normals are worst next to the poles, where the triangles are long and thin.
SPHERE_TOLERANCES = [
    ('AREA', 0.25, 0.006, 0.50, 0.012),
    ('ANGLE', 0.05, 0.005, 0.10, 0.010),
    ('BLENDER', 0.05, 0.005, 0.10, 0.010),  # smooth shading: Blender's normals are angle weighted
]


@pytest.mark.parametrize("radius", [0.5, 2.0])
@pytest.mark.parametrize("normals, h_max, h_median, k_max, k_median", SPHERE_TOLERANCES)
def test_sphere(addon, radius, normals, h_max, h_median, k_max, k_median):
    support.uv_sphere(radius)
    bpy.ops.object.shade_smooth()
    mesh = support.curvature(normals=normals)
    h_error = np.abs(support.point_attribute(mesh, "curv_mean") * radius - 1)
    k_error = np.abs(support.point_attribute(mesh, "curv_gauss") * radius ** 2 - 1)
    assert h_error.max() < h_max and np.median(h_error) < h_median, (h_error.max(), np.median(h_error))
    assert k_error.max() < k_max and np.median(k_error) < k_median, (k_error.max(), np.median(k_error))
    k1, k2 = support.point_attribute(mesh, "curv_k1"), support.point_attribute(mesh, "curv_k2")
    assert np.all(k1 >= k2)
    assert np.abs(k2 * radius - 1).max() < k_max


def test_sphere_with_area_vertex_weighting(addon):
    support.uv_sphere(1.0)
    mesh = support.curvature(normals='ANGLE', vertex_weighting='AREA')
    assert np.abs(support.point_attribute(mesh, "curv_mean") - 1).max() < 0.05


def test_writes_the_public_attributes(addon):
    obj = support.uv_sphere(1.0)
    mesh = support.curvature()
    assert mesh is obj.data
    for name, data_type in support.ATTRIBUTES.items():
        attribute = mesh.attributes[name]
        assert (attribute.data_type, attribute.domain) == (data_type, 'POINT'), name
    assert mesh.color_attributes.active_color_name == "curv_color"
    assert mesh.color_attributes.default_color_name == "curv_color"


def test_torus_against_the_analytic_curvature(addon):
    major, minor = 1.0, 0.25
    obj = support.torus(major, minor)
    mesh = support.curvature(normals='AREA', color_by='GAUSS')
    p = support.positions(mesh)
    cos = (np.hypot(p[:, 0], p[:, 1]) - major) / minor  # cos of the angle around the tube
    gauss = cos / (minor * (major + minor * cos))
    mean = (major + 2 * minor * cos) / (2 * minor * (major + minor * cos))
    # Measured: max errors 0.063 (H), 0.25 (K, range -5.3..3.2), 0.049 (k1 = 1/minor).
    assert np.abs(support.point_attribute(mesh, "curv_mean") - mean).max() < 0.1
    assert np.abs(support.point_attribute(mesh, "curv_gauss") - gauss).max() < 0.4
    assert np.abs(support.point_attribute(mesh, "curv_k1") - 1 / minor).max() < 0.08
    # Colour by K: red (convex) outside, blue (saddle) inside.
    color = support.point_attribute(mesh, "curv_color")
    outside, inside = cos > 0.9, cos < -0.9
    assert outside.sum() == inside.sum() == 48
    assert np.all(color[outside, 0] > color[outside, 2] + 0.2)
    assert np.all(color[inside, 2] > color[inside, 0] + 0.2)
    assert obj.data is mesh


def test_cylinder_principal_directions(addon):
    radius = 0.5
    obj = support.open_tube(radius, height=2.0, segments=32, rings=11)
    mesh = support.curvature(normals='AREA')
    interior = np.abs(support.positions(mesh)[:, 2]) < 0.99  # not on the boundary rings
    k1, k2 = support.point_attribute(mesh, "curv_k1")[interior], support.point_attribute(mesh, "curv_k2")[interior]
    # Measured: |k1 - 2| < 0.001, |k2| < 1e-4, |dir2 . z| > 0.9997.
    assert np.abs(k1 - 1 / radius).max() < 0.005
    assert np.abs(k2).max() < 0.005
    assert np.abs(support.point_attribute(mesh, "curv_mean")[interior] - 1 / (2 * radius)).max() < 0.005
    assert np.abs(support.point_attribute(mesh, "curv_gauss")[interior]).max() < 0.005
    dir1, dir2 = support.point_attribute(mesh, "curv_dir1"), support.point_attribute(mesh, "curv_dir2")
    assert np.abs(dir2[interior, 2]).min() > 0.999  # minimal curvature along the axis
    assert np.abs(dir1[interior, 2]).max() < 0.03  # maximal around it
    assert np.allclose(np.linalg.norm(dir1, axis=1), 1, atol=1e-5)
    assert obj.data is mesh


def test_quads_give_values_on_the_original_vertices(addon):
    bpy.ops.mesh.primitive_cube_add(size=2)
    before = support.topology(bpy.context.active_object.data)
    mesh = support.curvature()
    assert support.topology(mesh) == before and len(mesh.polygons) == 6
    mean = support.point_attribute(mesh, "curv_mean")
    # All corners convex and nearly alike (the quads' diagonals make two classes of corners).
    assert mean.shape == (8,) and np.all(mean > 0.6) and np.ptp(mean) < 0.01


def test_ngons_are_triangulated_internally(addon):
    bpy.ops.mesh.primitive_cylinder_add(vertices=16, radius=1, depth=2, end_fill_type='NGON')
    before = support.topology(bpy.context.active_object.data)
    mesh = support.curvature()
    assert support.topology(mesh) == before
    assert sorted(len(polygon.vertices) for polygon in mesh.polygons)[-2:] == [16, 16]
    mean = support.point_attribute(mesh, "curv_mean")
    assert mean.shape == (32,) and np.all(np.isfinite(mean)) and np.all(mean > 0)


def test_deform_modifier_is_honoured(addon):
    obj = support.uv_sphere(1.0)
    modifier = obj.modifiers.new("Grow", 'DISPLACE')  # no texture: every vertex moves by strength along its normal
    modifier.mid_level, modifier.strength = 0.0, 1.0
    original = support.positions(obj.data)
    mean = support.point_attribute(support.curvature(normals='ANGLE'), "curv_mean")
    assert np.abs(mean * 2 - 1).max() < 0.05  # a sphere of radius 2
    assert np.array_equal(support.positions(obj.data), original)
    assert len(obj.modifiers) == 1
    mean = support.point_attribute(support.curvature(normals='ANGLE', use_modifiers=False), "curv_mean")
    assert np.abs(mean - 1).max() < 0.05  # the undeformed sphere


def test_vertices_without_triangles_are_zero_and_reported(addon, capfd):
    support.mesh_object("Loose", [(0, 0, 0), (1, 0, 0), (0, 1, 0), (5, 5, 5)], [(0, 1, 2)])
    mesh = support.curvature()
    for name in ("curv_k1", "curv_k2", "curv_mean", "curv_gauss", "curv_dir1", "curv_dir2"):
        values = support.point_attribute(mesh, name)
        assert np.all(np.isfinite(values)) and not np.any(values[3]), name
    assert "1 vertex without a usable triangle set to 0" in capfd.readouterr().out


def test_rerun_replaces_attributes_of_another_type(addon):
    obj = support.uv_sphere(1.0)
    obj.data.attributes.new("curv_mean", 'INT', 'FACE')
    mesh = support.curvature()
    support.curvature(color_by='K2', color_percentile=90)
    assert [a.name for a in mesh.attributes].count("curv_mean") == 1
    assert (mesh.attributes["curv_mean"].data_type, mesh.attributes["curv_mean"].domain) == ('FLOAT', 'POINT')
    assert len(mesh.color_attributes) == 1


def test_blender_normals_follow_flat_shading(addon):
    """Flat faces: Blender's corner normals are the face normals, averaged per vertex."""
    support.uv_sphere(1.0)
    bpy.ops.object.shade_flat()
    mean = support.point_attribute(support.curvature(normals='BLENDER'), "curv_mean")
    assert np.abs(mean - 1).max() < 0.15  # measured 0.099: close, but not the smooth result
    bpy.ops.object.shade_smooth()
    smooth = support.point_attribute(support.curvature(normals='BLENDER'), "curv_mean")
    assert np.abs(smooth - mean).max() > 0.01
