"""surfvol.volume_isosurface, surfvol.volume_raycast and surfvol.volume_object: meshes, images and Blender Volume
objects of volume files."""
import json
import math
import os
import platform
import shutil
import subprocess
from pathlib import Path

import bpy
import numpy as np
import pytest
from mathutils import Vector

from conftest import REPO

CENTRE = np.array([0.1, -0.05, 0.2])
RADIUS = 0.6
SPACING = (0.05, 0.06, 0.04)
ORIGIN = (-0.9, -1.1, -0.7)
DIMS = (41, 37, 51)  # x, y, z
SESSION = Path(__file__).with_name("volume_undo_session.py")


def distance_values():
    """(nz, ny, nx) distances to CENTRE at the samples origin + index * spacing."""
    axes = [ORIGIN[a] + SPACING[a] * np.arange(DIMS[a]) for a in range(3)]
    z, y, x = np.meshgrid(axes[2], axes[1], axes[0], indexing="ij")
    return np.sqrt((x - CENTRE[0]) ** 2 + (y - CENTRE[1]) ** 2 + (z - CENTRE[2]) ** 2)


@pytest.fixture
def sphere_nrrd(surfvol, tmp_path):
    path = tmp_path / "sphere.nrrd"
    surfvol.write_nrrd(str(path), surfvol.Volume(distance_values(), spacing=SPACING, origin=ORIGIN))
    return path


def isosurface(**properties):
    before = set(bpy.data.objects)
    result = bpy.ops.surfvol.volume_isosurface(**properties)
    assert result == {'FINISHED'}, result
    (obj,) = set(bpy.data.objects) - before
    assert bpy.context.active_object == obj
    return obj


def vertices(mesh):
    co = np.empty(len(mesh.vertices) * 3, np.float32)
    mesh.vertices.foreach_get("co", co)
    return co.reshape(-1, 3).astype(np.float64)


def corner_normals(mesh):
    """(loops, 3) the normals Blender shades with (custom split normals here)."""
    count = len(mesh.loops)
    normals = np.empty(count * 3, np.float32)
    if hasattr(mesh, "corner_normals"):  # 4.1+
        mesh.corner_normals.foreach_get("vector", normals)
    else:
        mesh.calc_normals_split()
        mesh.loops.foreach_get("normal", normals)
    return normals.reshape(-1, 3)


def loop_vertices(mesh):
    index = np.empty(len(mesh.loops), np.int32)
    mesh.loops.foreach_get("vertex_index", index)
    return index


def edge_uses(mesh):
    """How many faces use each edge."""
    edges = np.empty(len(mesh.loops), np.int32)
    mesh.loops.foreach_get("edge_index", edges)
    return np.bincount(edges, minlength=len(mesh.edges))


@pytest.mark.parametrize("model, tolerance", [('SUPER_SPLINE', 0.004), ('TRILINEAR', 0.01)])
def test_sphere_isosurface_in_world_space_closed_with_analytic_normals(addon, sphere_nrrd, model, tolerance):
    obj = isosurface(filepath=str(sphere_nrrd), iso=RADIUS, model=model)
    mesh = obj.data
    assert len(mesh.polygons) > 3000
    assert tuple(obj.matrix_world.translation) == (0, 0, 0)
    p = vertices(mesh)
    radius = np.linalg.norm(p - CENTRE, axis=1)
    assert np.abs(radius - RADIUS).max() < tolerance, np.abs(radius - RADIUS).max()
    assert (edge_uses(mesh) == 2).all(), "the surface is not closed"
    assert len(mesh.vertices) - len(mesh.edges) + len(mesh.polygons) == 2
    # Custom normals from the model's gradient: radial. Inside (s >= iso) is |x - c| >= R here, and
    # the normals -grad s / |grad s| point out of it, towards the centre.
    n = corner_normals(mesh).astype(np.float64)
    radial = (p - CENTRE)[loop_vertices(mesh)]
    radial /= np.linalg.norm(radial, axis=1)[:, None]
    cosines = np.abs(np.einsum("ij,ij->i", n, radial))
    assert cosines.min() > math.cos(math.radians(3)), math.degrees(math.acos(cosines.min()))
    assert np.einsum("ij,ij->i", n, radial).max() < 0  # -grad s: towards the centre, out of s >= R
    smooth = np.empty(len(mesh.polygons), bool)
    mesh.polygons.foreach_get("use_smooth", smooth)
    assert smooth.all()
    assert obj["surfvol_volume_path"] == str(sphere_nrrd)
    assert obj["surfvol_volume_iso"] == pytest.approx(RADIUS)
    assert obj["surfvol_volume_model"] == model


def test_smooth_normals_keep_the_exact_ones_in_an_attribute(addon, sphere_nrrd):
    exact = isosurface(filepath=str(sphere_nrrd), iso=RADIUS).data
    smooth = isosurface(filepath=str(sphere_nrrd), iso=RADIUS, normals='SMOOTH').data
    assert np.array_equal(vertices(smooth), vertices(exact))
    assert np.array_equal(loop_vertices(smooth), loop_vertices(exact))
    assert exact.has_custom_normals and not smooth.has_custom_normals
    faces = np.empty(len(smooth.polygons), bool)
    smooth.polygons.foreach_get("use_smooth", faces)
    assert faces.all()
    # The attribute holds the normals the exact mesh shades with (one per vertex there).
    attribute = np.empty(len(smooth.vertices) * 3, np.float32)
    smooth.attributes["surfvol_normal"].data.foreach_get("vector", attribute)
    per_corner = attribute.reshape(-1, 3)[loop_vertices(smooth)]
    assert np.abs(per_corner - corner_normals(exact)).max() < 1e-3
    assert "surfvol_normal" not in exact.attributes
    # Blender's own smooth normals follow them on the whole, but not at every vertex (11 degrees
    # at the worst one on this sphere, where the marching tetrahedra leave slivers).
    deviation = np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", corner_normals(smooth), per_corner), -1, 1)))
    assert np.median(deviation) < 2 and deviation.max() > 2, (np.median(deviation), deviation.max())


def test_the_kuhn_mesh_is_coarser_on_the_same_surface(addon, sphere_nrrd):
    fine = isosurface(filepath=str(sphere_nrrd), iso=RADIUS).data
    coarse = isosurface(filepath=str(sphere_nrrd), iso=RADIUS, tetrahedra='KUHN').data
    assert len(coarse.polygons) < 0.5 * len(fine.polygons)
    radius = np.linalg.norm(vertices(coarse) - CENTRE, axis=1)
    assert np.abs(radius - RADIUS).max() < 0.004  # as the type-6 mesh: the spline's own surface
    assert (edge_uses(coarse) == 2).all(), "the surface is not closed"
    # Only the super spline has the choice: another model ignores it.
    trilinear = isosurface(filepath=str(sphere_nrrd), iso=RADIUS, model='TRILINEAR', tetrahedra='KUHN').data
    assert len(trilinear.polygons) == len(isosurface(filepath=str(sphere_nrrd), iso=RADIUS,
                                                     model='TRILINEAR').data.polygons)


def test_a_mesh_without_validation_drops_repeated_corners_and_rejects_bad_indices(addon):
    mesh_io = addon.package.mesh_io
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
    mesh = mesh_io.new_triangle_mesh("t", vertices, [[0, 1, 2], [0, 0, 3], [1, 3, 2]], validate=False)
    assert len(mesh.polygons) == 2 and len(mesh.vertices) == 4
    with pytest.raises(ValueError, match="not all vertices"):
        mesh_io.new_triangle_mesh("t", vertices, [[0, 1, 4]], validate=False)
    with pytest.raises(ValueError, match="not all vertices"):
        mesh_io.new_triangle_mesh("t", vertices, [[0, 1, -1]])
    # Progress after each of Blender's steps, rising to 1.
    seen = []
    mesh_io.new_triangle_mesh("t", vertices, [[0, 1, 2]], np.tile([0.0, 0.0, 1.0], (4, 1)), validate=False,
                              progress=seen.append)
    assert len(seen) >= 3 and seen == sorted(seen) and seen[-1] == 1.0, seen


def test_default_iso_is_the_mid_range_and_other_models_run(addon, sphere_nrrd):
    values = distance_values().astype(np.float32)
    obj = isosurface(filepath=str(sphere_nrrd))
    assert obj["surfvol_volume_iso"] == pytest.approx((values.min() + values.max()) / 2, rel=1e-6)
    for model in ('TRIQUADRATIC', 'LINEAR_TYPE6', 'FREUDENTHAL'):
        obj = isosurface(filepath=str(sphere_nrrd), iso=RADIUS, model=model)
        radius = np.linalg.norm(vertices(obj.data) - CENTRE, axis=1)
        assert np.abs(radius - RADIUS).max() < 0.02, (model, np.abs(radius - RADIUS).max())
        assert (edge_uses(obj.data) == 2).all(), model


@pytest.mark.parametrize("model", ['SUPER_SPLINE', 'TRILINEAR', 'FREUDENTHAL'])
def test_close_at_domain_faces_for_every_model(addon, sphere_nrrd, model):
    # Inside (s >= R) is the domain box outside the ball: capped, the box's faces and the
    # sphere are two closed surfaces (Euler characteristic 2 + 2).
    open_obj = isosurface(filepath=str(sphere_nrrd), iso=RADIUS, model=model)
    closed = isosurface(filepath=str(sphere_nrrd), iso=RADIUS, model=model, close_boundary=True)
    mesh = closed.data
    assert len(mesh.polygons) > len(open_obj.data.polygons)
    assert (edge_uses(mesh) == 2).all(), "the capped surface is not closed"
    assert len(mesh.vertices) - len(mesh.edges) + len(mesh.polygons) == 4


def test_raw_file_with_its_layout(addon, sphere_nrrd, tmp_path):
    raw = tmp_path / "sphere.raw"
    (distance_values() * 1000).astype(">u2").tofile(raw)  # big-endian uint16, millimetres
    obj = isosurface(filepath=str(raw), iso=RADIUS * 1000, raw_dims=DIMS, raw_type='uint16', raw_byte_order='BIG',
                     raw_spacing=SPACING, raw_origin=ORIGIN)
    radius = np.linalg.norm(vertices(obj.data) - CENTRE, axis=1)
    assert np.abs(radius - RADIUS).max() < 0.004
    assert obj["surfvol_volume_raw"].to_dict()["dtype"] == "uint16"


def test_an_openvdb_file_gives_the_mesh_of_its_nrrd(addon, surfvol, sphere_nrrd, tmp_path):
    vdb = tmp_path / "sphere.vdb"
    surfvol.write_vdb(str(vdb), surfvol.read_volume(str(sphere_nrrd)))
    from_nrrd = vertices(isosurface(filepath=str(sphere_nrrd), iso=RADIUS).data)
    from_vdb = vertices(isosurface(filepath=str(vdb), iso=RADIUS).data)
    np.testing.assert_array_equal(from_vdb, from_nrrd)


def test_volume_object_puts_blenders_voxels_on_the_samples(addon, sphere_nrrd, tmp_path):
    before = set(bpy.data.objects)
    assert bpy.ops.surfvol.volume_object(filepath=str(sphere_nrrd)) == {'FINISHED'}
    (obj,) = set(bpy.data.objects) - before
    assert obj.type == 'VOLUME' and bpy.context.active_object == obj
    assert obj.data.filepath == str(tmp_path / "sphere.vdb") and (tmp_path / "sphere.vdb").is_file()
    assert obj.data.grids.load()
    grid = obj.data.grids[0]
    assert (grid.name, grid.data_type) == ("density", 'FLOAT')
    assert grid.load()
    # Blender maps voxel (i, j, k) to the sample's position origin + index * spacing.
    m = np.array(grid.matrix_object)
    np.testing.assert_allclose(m[:3, :3], np.diag(SPACING), atol=1e-12)
    np.testing.assert_allclose(m[:3, 3], ORIGIN, atol=1e-12)
    assert tuple(obj.matrix_world.translation) == (0, 0, 0)
    # The shader's density brings the largest sample to 1.
    shader = next(n for n in obj.data.materials[0].node_tree.nodes if n.bl_idname == 'ShaderNodeVolumePrincipled')
    assert shader.inputs["Density"].default_value == pytest.approx(1 / distance_values().max(), rel=1e-6)
    # An existing file is kept unless Overwrite is on; an OpenVDB file is Blender's own import.
    objects = len(bpy.data.objects)
    with pytest.raises(RuntimeError, match="sphere.vdb exists; choose another OpenVDB File or tick Overwrite"):
        bpy.ops.surfvol.volume_object(filepath=str(sphere_nrrd))
    with pytest.raises(RuntimeError, match="OpenVDB already"):
        bpy.ops.surfvol.volume_object(filepath=str(tmp_path / "sphere.vdb"))
    assert len(bpy.data.objects) == objects
    assert bpy.ops.surfvol.volume_object(filepath=str(sphere_nrrd), overwrite=True) == {'FINISHED'}
    elsewhere = tmp_path / "out" / "s.vdb"
    elsewhere.parent.mkdir()
    assert bpy.ops.surfvol.volume_object(filepath=str(sphere_nrrd), vdb_path=str(elsewhere)) == {'FINISHED'}
    assert bpy.context.active_object.data.filepath == str(elsewhere) and elsewhere.is_file()


def test_iso_outside_the_range_is_an_empty_surface_with_a_warning(addon, sphere_nrrd, capfd):
    obj = isosurface(filepath=str(sphere_nrrd), iso=50.0)
    assert len(obj.data.vertices) == 0
    out = capfd.readouterr().out
    assert "the surface is empty (iso-value outside the data range" in out


def test_bad_files_are_errors_and_change_nothing(addon, sphere_nrrd, tmp_path):
    objects = len(bpy.data.objects)
    with pytest.raises(RuntimeError, match="no such file"):
        bpy.ops.surfvol.volume_isosurface(filepath=str(tmp_path / "missing.nrrd"), iso=0.5)
    truncated = tmp_path / "truncated.nrrd"
    data = sphere_nrrd.read_bytes()
    truncated.write_bytes(data[:len(data) - 1000])
    with pytest.raises(RuntimeError, match="truncated"):
        bpy.ops.surfvol.volume_isosurface(filepath=str(truncated), iso=0.5)
    with pytest.raises(RuntimeError, match="raw"):  # 2 bytes too many for the layout
        raw = tmp_path / "short.raw"
        raw.write_bytes(b"\0" * 10)
        bpy.ops.surfvol.volume_isosurface(filepath=str(raw), iso=0.5, raw_dims=(2, 2, 2), raw_type='uint8')
    assert len(bpy.data.objects) == objects


def add_camera(location=(2.2, -3.0, 1.6), lens=40.0):
    """A perspective scene camera aimed at CENTRE."""
    data = bpy.data.cameras.new("Camera")
    data.lens = lens
    camera = bpy.data.objects.new("Camera", data)
    bpy.context.collection.objects.link(camera)
    camera.location = location
    direction = CENTRE - np.array(location)
    camera.rotation_euler = Vector(direction.tolist()).to_track_quat('-Z', 'Y').to_euler()
    bpy.context.scene.camera = camera
    return camera


def image_pixels(image):
    pixels = np.empty(image.size[0] * image.size[1] * 4, np.float32)
    image.pixels.foreach_get(pixels)
    return pixels.reshape(image.size[1], image.size[0], 4)


def test_raycast_of_the_active_isosurface_into_an_image(addon, sphere_nrrd):
    isosurface(filepath=str(sphere_nrrd), iso=RADIUS)
    add_camera()
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = 160, 120, 50
    assert bpy.ops.surfvol.volume_raycast(source='OBJECT') == {'FINISHED'}
    image = bpy.data.images["surfvol Ray Cast"]
    assert tuple(image.size) == (80, 60)
    rgb = image_pixels(image)[:, :, :3]
    hit = rgb.sum(axis=2) > 0
    assert 0.1 < hit.mean() < 0.9, hit.mean()  # the sphere, inside the frame
    # The camera looks at the sphere: the hit region is centred (the row order is checked against
    # the CLI's PNG below).
    rows, columns = np.nonzero(hit)
    assert abs(rows.mean() - 30) < 6 and abs(columns.mean() - 40) < 6
    # Rendering again at another size resizes the datablock.
    scene.render.resolution_percentage = 100
    assert bpy.ops.surfvol.volume_raycast(source='OBJECT') == {'FINISHED'}
    assert tuple(bpy.data.images["surfvol Ray Cast"].size) == (160, 120)


@pytest.mark.parametrize("size, fit", [((160, 120), 'AUTO'), ((96, 128), 'AUTO'), ((96, 128), 'HORIZONTAL')])
def test_raycast_follows_the_camera_lens_shift(addon, sphere_nrrd, size, fit):
    """The sphere's centre lands where Blender's own projection (world_to_camera_view) puts it."""
    from bpy_extras.object_utils import world_to_camera_view
    isosurface(filepath=str(sphere_nrrd), iso=RADIUS)
    camera = add_camera(location=(4.4, -6.0, 3.2))  # far: the sphere is small, its centroid near the centre's image
    camera.data.sensor_fit = fit
    camera.data.shift_x, camera.data.shift_y = 0.2, -0.15
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y = size
    scene.render.resolution_percentage = 100
    assert bpy.ops.surfvol.volume_raycast(source='OBJECT') == {'FINISHED'}
    hit = image_pixels(bpy.data.images["surfvol Ray Cast"])[:, :, :3].sum(axis=2) > 0
    rows, columns = np.nonzero(hit)  # rows from the bottom, as Blender stores images
    assert len(rows) > 30
    expected = world_to_camera_view(scene, camera, Vector(CENTRE.tolist()))
    assert abs(columns.mean() + 0.5 - expected.x * size[0]) < 1.5, (columns.mean(), expected.x * size[0])
    assert abs(rows.mean() + 0.5 - expected.y * size[1]) < 1.5, (rows.mean(), expected.y * size[1])
    # Without the shift the sphere is in the middle: the shift moved it.
    assert abs(expected.x - 0.5) > 0.1


def cli_path():
    """The CLI of this system's build: build/host on Debian 12, build/trixie in the Debian 13 chroot."""
    version = platform.freedesktop_os_release().get("VERSION_ID")
    path = REPO / "build" / ("host" if version == "12" else "trixie") / "native" / "surfvol"
    if not path.is_file():
        pytest.fail(f"{path} not found: build it (make build / make build-trixie)", pytrace=False)
    return path


def loaded_pixels(path):
    image = bpy.data.images.load(str(path))
    try:
        return image_pixels(image)
    finally:
        bpy.data.images.remove(image)


def srgb(linear):
    c = np.clip(linear, 0, 1)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1 / 2.4) - 0.055)


@pytest.mark.parametrize("model", ['SUPER_SPLINE', 'LINEAR_TYPE6', 'FREUDENTHAL'])
def test_raycast_matches_the_cli_for_the_same_camera(addon, sphere_nrrd, tmp_path, model):
    camera = add_camera(location=(1.9, -2.4, 1.1), lens=35.0)
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = 96, 128, 100
    png = tmp_path / "operator.png"
    assert bpy.ops.surfvol.volume_raycast(source='FILE', filepath=str(sphere_nrrd), iso=RADIUS, model=model,
                                          png_path=str(png)) == {'FINISHED'}
    eye, target, up, fov, width, height, shift = addon.package.volume.camera_view(scene, camera)
    assert (width, height) == (96, 128) and shift == (0, 0)
    # The vertical field of view agrees with Blender's own camera frame (portrait: sensor fits the height).
    frame = camera.data.view_frame(scene=scene)
    assert fov == pytest.approx(math.degrees(2 * math.atan(max(v.y for v in frame) / -frame[0].z)), rel=1e-6)
    cli_png = tmp_path / "cli.png"
    vector = lambda v: ",".join(repr(float(x)) for x in v)  # noqa: E731
    command = [str(cli_path()), "volume", "render", str(sphere_nrrd), "--iso", repr(RADIUS), "--eye", vector(eye),
               "--target", vector(target), "--up", vector(up), "--fov", repr(fov), "--size", f"{width}x{height}",
               "--model", model.lower(), "-o", str(cli_png), "--json"]
    process = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert process.returncode == 0, process.stderr
    assert json.loads(process.stdout)["hits"] > 0.1 * width * height
    cli = loaded_pixels(cli_png)[:, :, :3]
    mine = loaded_pixels(png)[:, :, :3]
    assert np.abs(cli - mine).max() <= 1.5 / 255  # the same PNG writer: equal up to a rounding step
    datablock = srgb(image_pixels(bpy.data.images["surfvol Ray Cast"])[:, :, :3])
    assert np.mean(np.abs(datablock - cli) <= 1.5 / 255) > 0.999


def test_raycast_of_an_isosurface_follows_its_model(addon, sphere_nrrd):
    add_camera()
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = 80, 60, 100
    isosurface(filepath=str(sphere_nrrd), iso=RADIUS, model='LINEAR_TYPE6')
    assert bpy.ops.surfvol.volume_raycast(source='OBJECT') == {'FINISHED'}
    hit = image_pixels(bpy.data.images["surfvol Ray Cast"])[:, :, :3].sum(axis=2) > 0
    assert 0.1 < hit.mean() < 0.9, hit.mean()  # the sphere, as the super spline's caster shows it
    isosurface(filepath=str(sphere_nrrd), iso=RADIUS, model='FREUDENTHAL')
    assert bpy.ops.surfvol.volume_raycast(source='OBJECT') == {'FINISHED'}
    freudenthal = image_pixels(bpy.data.images["surfvol Ray Cast"])[:, :, :3].sum(axis=2) > 0
    assert 0.9 < freudenthal.sum() / hit.sum() < 1.1, (freudenthal.sum(), hit.sum())  # the same sphere
    isosurface(filepath=str(sphere_nrrd), iso=RADIUS, model='TRIQUADRATIC')
    with pytest.raises(RuntimeError, match="ray casting supports the super spline, trilinear, linear type-6 and "
                       "Freudenthal models only"):
        bpy.ops.surfvol.volume_raycast(source='OBJECT')


def test_the_model_is_reused_while_file_and_model_are_unchanged(addon, surfvol, sphere_nrrd, tmp_path, capfd):
    volume = addon.package.volume
    add_camera()
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = 80, 60, 100

    def render(**properties):
        capfd.readouterr()
        assert bpy.ops.surfvol.volume_raycast(source='FILE', filepath=str(sphere_nrrd), iso=RADIUS,
                                              **properties) == {'FINISHED'}
        reused = volume.REUSED_NOTE in capfd.readouterr().out
        return image_pixels(bpy.data.images["surfvol Ray Cast"])[:, :, :3].copy(), reused

    volume.model_cache.clear()
    first, reused = render()
    assert not reused
    again, reused = render()
    assert reused and np.array_equal(again, first)
    # An iso-surface of the same file and model, at another iso-value, reuses it too.
    capfd.readouterr()
    isosurface(filepath=str(sphere_nrrd), iso=0.5)
    assert volume.REUSED_NOTE in capfd.readouterr().out
    # Another model is built anew, and replaces the cached one.
    _, reused = render(model='TRILINEAR')
    assert not reused
    _, reused = render()
    assert not reused
    # A changed file is read again: a smaller sphere (every distance 0.1 larger) hits fewer pixels.
    surfvol.write_nrrd(str(sphere_nrrd), surfvol.Volume(distance_values() + 0.1, spacing=SPACING, origin=ORIGIN))
    stat = sphere_nrrd.stat()
    os.utime(sphere_nrrd, ns=(stat.st_atime_ns, stat.st_mtime_ns + 10**9))  # a new time even on coarse clocks
    smaller, reused = render()
    assert not reused
    assert (smaller.sum(axis=2) > 0).sum() < 0.9 * (first.sum(axis=2) > 0).sum()
    # Loading a .blend file empties the cache.
    assert volume.model_cache.entry is not None
    blend = tmp_path / "cache.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(blend), copy=True)
    bpy.ops.wm.open_mainfile(filepath=str(blend))
    assert volume.model_cache.entry is None


def test_raycast_needs_a_perspective_camera_and_an_isosurface(addon, sphere_nrrd):
    bpy.context.scene.camera = None
    assert not bpy.ops.surfvol.volume_raycast.poll()
    camera = add_camera()
    camera.data.type = 'ORTHO'
    assert not bpy.ops.surfvol.volume_raycast.poll()
    camera.data.type = 'PERSP'
    bpy.ops.mesh.primitive_cube_add()
    with pytest.raises(RuntimeError, match="not an iso-surface"):
        bpy.ops.surfvol.volume_raycast(source='OBJECT')
    with pytest.raises(RuntimeError, match="no such file"):
        bpy.ops.surfvol.volume_raycast(source='FILE', filepath=str(sphere_nrrd) + ".missing", iso=RADIUS)


def test_undo_removes_the_isosurface_and_the_volume_object_in_a_window_session(addon, sphere_nrrd, tmp_path):
    assert {'REGISTER', 'UNDO'} <= bpy.types.SURFVOL_OT_volume_isosurface.bl_options
    assert {'REGISTER', 'UNDO'} <= bpy.types.SURFVOL_OT_volume_raycast.bl_options
    assert bpy.types.SURFVOL_OT_volume_object.bl_options == {'UNDO'}  # no redo over the file it wrote
    xvfb_run = shutil.which("xvfb-run")
    if xvfb_run is None:
        pytest.fail("xvfb-run not found: the undo test needs Blender with a window", pytrace=False)
    result = tmp_path / "undo.json"
    command = [xvfb_run, "-a", "-s", "-screen 0 1280x720x24", bpy.app.binary_path, "--factory-startup",
               "--python-exit-code", "1", "--python", str(SESSION), "--", addon.name, str(sphere_nrrd), str(result)]
    process = subprocess.run(command, capture_output=True, text=True, timeout=180)
    assert result.exists(), f"exit code {process.returncode}\n{process.stdout}\n{process.stderr}"
    outcome = json.loads(result.read_text())
    assert outcome["error"] is None, outcome["error"]
    assert outcome["steps"] == [["operator", True], ["undo", False], ["redo", True], ["volume object", True],
                                ["undo", False]]
