"""The operator surfvol.hatching: line art of a mesh as a Grease Pencil object (GPv2 on 3.4, GPv3 on 4.3)."""
import bpy
import numpy as np
import pytest

import support

LAYERS = ["silhouettes", "hatches", "cross hatches", "feature lines"]


def scene_camera(location=(3.0, -4.0, 2.5)):
    """A scene camera at `location` looking at the origin."""
    data = bpy.data.cameras.new("Camera")
    camera = bpy.data.objects.new("Camera", data)
    bpy.context.collection.objects.link(camera)
    camera.location = location
    direction = -camera.location
    camera.rotation_euler = direction.to_track_quat('-Z', 'Y').to_euler()
    bpy.context.scene.camera = camera
    bpy.context.view_layer.update()
    return camera


def hatch(obj, **properties):
    bpy.context.view_layer.objects.active = obj
    result = bpy.ops.surfvol.hatching(**properties)
    assert result == {'FINISHED'}, result
    return addon_module().hatching.hatching_object(obj)


_ADDON = {}


def addon_module():
    return _ADDON["package"]


@pytest.fixture(autouse=True)
def _keep_addon(addon):
    _ADDON["package"] = addon.package


def strokes(gp_object, layer):
    adapter = addon_module().grease_pencil
    return adapter.read_strokes(gp_object.data.layers[layer])


def test_torus_hatching_makes_the_layers_and_strokes(addon):
    torus = support.torus(1.0, 0.4, major_segments=96, minor_segments=32)
    scene_camera()
    gp = hatch(torus, tone_width=False)
    adapter = addon.package.grease_pencil
    assert gp.type == adapter.OBJECT_TYPE
    assert gp.name == f"{torus.name} Hatching"
    assert [adapter.layer_name(layer) for layer in gp.data.layers] == LAYERS
    points, offsets, radii = strokes(gp, "hatches")
    assert len(offsets) - 1 > 30
    # Strokes lie on the torus (world space, the torus at the origin).
    rho = np.hypot(points[:, 0], points[:, 1])
    assert np.abs(np.hypot(rho - 1.0, points[:, 2]) - 0.4).max() < 0.01
    # Widths: w = 1.5 px at ~5.5 units with Blender's default 50 mm lens at 1920x1080: a few thousandths.
    assert np.all(radii > 1e-4) and np.all(radii < 0.02), (radii.min(), radii.max())
    _, s_offsets, s_radii = strokes(gp, "silhouettes")
    assert len(s_offsets) > 1 and s_radii.max() > radii.max()
    assert len(strokes(gp, "feature lines")[1]) == 1  # off by default


def test_tone_width_follows_the_line_spacing(addon):
    """Width from Spacing (the default): a hatch at full darkness is as wide as the lines' spacing on screen, so
    doubling the density halves the widths; Stroke Width then does not matter for hatches."""
    torus = support.torus(1.0, 0.4, major_segments=96, minor_segments=32)
    scene_camera()
    median = {}
    for density, w in ((3.0, 1.5), (6.0, 1.5), (6.0, 4.0)):
        _, _, radii = strokes(hatch(torus, density=density, w=w), "hatches")
        assert len(radii) > 100
        median[density, w] = np.median(radii)
    assert median[6.0, 1.5] / median[3.0, 1.5] == pytest.approx(0.5, abs=0.1)
    assert median[6.0, 4.0] == pytest.approx(median[6.0, 1.5], rel=1e-6)


def test_fishbone_regions_end_at_drawn_grease_pencil_boundaries(addon):
    """Boundaries: the strokes of a Grease Pencil object, seen from the camera, cut the fishbone regions; a cross
    over the torus seen from above cuts its one ring region into four."""
    torus = support.torus(1.0, 0.4, major_segments=96, minor_segments=32)
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = 300, 300, 100
    scene_camera(location=(0.0, 0.0, 6.0))
    hatching = addon.package.hatching
    gp = hatch(torus, approach='FISHBONE', cross_hatching=False)
    assert gp[hatching.REGIONS_PROPERTY] == 1
    adapter = addon.package.grease_pencil
    data = adapter.new_data("Cuts")
    cuts = bpy.data.objects.new("Cuts", data)
    bpy.context.collection.objects.link(cuts)
    cuts.location.z = 0.5  # above the torus: only the view matters
    cross = np.array([[-2, 0, 0], [2, 0, 0], [0, -2, 0], [0, 2, 0]], np.float32)
    adapter.write_strokes(adapter.ensure_layer(data, "cuts"), scene.frame_current, cross, [0, 2, 4], np.full(4, 0.01))
    gp = hatch(torus, approach='FISHBONE', cross_hatching=False, boundary_object="Cuts")
    assert gp[hatching.REGIONS_PROPERTY] == 4
    assert hatching._grease_pencil_objects(None, bpy.context, "cu") == ["Cuts"]  # hatchings are not offered
    with pytest.raises(RuntimeError, match="not a Grease Pencil object"):
        hatch(torus, approach='FISHBONE', boundary_object=torus.name)
    gp = hatch(torus)  # approach 1 has no regions
    assert hatching.REGIONS_PROPERTY not in gp


def test_fishbone_start_points_key_ribs_and_filter_from_the_operator(addon):
    """Start Points and Key Ribs are picked with Grease Pencil dots: the picks become the core's start_points and
    key_points (pixel centres of the strokes), and change the drawing; Filter reaches the frame buffer."""
    torus = support.torus(1.0, 0.4, major_segments=96, minor_segments=32)
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = 300, 300, 100
    scene_camera(location=(0.0, 0.0, 6.0))
    adapter, hatching = addon.package.grease_pencil, addon.package.hatching

    def dots(name, centres):
        data = adapter.new_data(name)
        obj = bpy.data.objects.new(name, data)
        bpy.context.collection.objects.link(obj)
        points = np.repeat(np.asarray(centres, np.float32), 2, axis=0) + [0.005, 0, 0.4]  # a short dash each
        points[1::2, 0] -= 0.01
        adapter.write_strokes(adapter.ensure_layer(data, "picks"), scene.frame_current, points,
                              np.arange(0, len(points) + 1, 2), np.full(len(points), 0.01))
        return obj

    def hatch_points(**properties):
        points, _, _ = strokes(hatch(torus, approach='FISHBONE', cross_hatching=False, **properties), "hatches")
        return points

    dots("East", [(1.0, 0.0, 0.0)])
    dots("West", [(-1.0, 0.0, 0.0)])
    dots("Keys", [(0.0, 1.0, 0.0), (0.0, -1.0, 0.0)])
    camera, _ = hatching._scene_camera(scene, np.zeros((1, 3)), addon.package.native.module)
    east = hatching._picked_points(scene, "East", "Start Points", addon.package.native.module, camera)
    west = hatching._picked_points(scene, "West", "Start Points", addon.package.native.module, camera)
    # Seen from above, the two picks lie on the ring, opposite each other about the image centre.
    assert east.shape == (1, 2) and np.allclose(east + west, [300, 300], atol=1) and np.linalg.norm(east - 150) > 50
    automatic = hatch_points()
    from_east, from_west = hatch_points(start_object="East"), hatch_points(start_object="West")
    assert not np.array_equal(from_east, from_west)
    assert not np.array_equal(hatch_points(key_object="Keys"), automatic)
    assert not np.array_equal(hatch_points(filter='NONE'), automatic)
    assert len(hatch_points(filter='MEDIAN')) > 0
    with pytest.raises(RuntimeError, match="Key Ribs .* is not a Grease Pencil object"):
        hatch(torus, approach='FISHBONE', key_object=torus.name)


def test_fishbone_hatching_of_a_torus(addon):
    """Approach 2: the same layers; ribs on the torus with black widths (1 - c) w, c in [c_min, c_max]."""
    torus = support.torus(1.0, 0.4, major_segments=96, minor_segments=32)
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = 640, 480, 100
    scene_camera()
    gp = hatch(torus, approach='FISHBONE', w=3.0, c_min=0.3, c_max=0.9)
    adapter = addon.package.grease_pencil
    assert [adapter.layer_name(layer) for layer in gp.data.layers] == LAYERS
    points, offsets, radii = strokes(gp, "hatches")
    assert len(offsets) - 1 > 30
    rho = np.hypot(points[:, 0], points[:, 1])
    # Pixels straddling an occlusion with a depth jump under depth_break (2 %) mix two surfaces: a few points.
    assert np.percentile(np.abs(np.hypot(rho - 1.0, points[:, 2]) - 0.4), 99) < 0.02
    assert np.all(radii > 0)
    # White bands: every rib is a paper stroke of radius w/2 (in world units) followed by its black portion
    # ((1 - c) w, c >= c_min = 0.3: at most 0.7 of the band) on the same points.
    layer = gp.data.layers["hatches"]
    slots = adapter.stroke_materials(layer)
    names = [m.name for m in gp.data.materials]
    paper, ink = names.index(addon.package.hatching.PAPER_MATERIAL_NAME), names.index("surfvol ink")
    assert len(slots) == len(offsets) - 1 and len(slots) % 2 == 0
    assert np.all(slots[0::2] == paper) and np.all(slots[1::2] == ink)
    for k in range(0, len(slots), 2):
        band, black = slice(offsets[k], offsets[k + 1]), slice(offsets[k + 1], offsets[k + 2])
        assert np.allclose(points[band], points[black])
        assert np.all(radii[black] <= 0.7 * radii[band] * (1 + 1e-3))
    cross = adapter.stroke_materials(gp.data.layers["cross hatches"])
    assert len(cross) > 0 and np.all(cross == ink)  # cross hatches: black portion only
    assert len(strokes(gp, "silhouettes")[1]) > 1 and len(strokes(gp, "cross hatches")[1]) > 1
    assert gp[addon.package.hatching.SETTINGS_PROPERTY]["approach"] == 'FISHBONE'
    # The fishbone options of the operator: no crease patches, synthetic fields, key ribs every 4.
    gp = hatch(torus, approach='FISHBONE', w=3.0, crease_angle=0.0, synthetic_fields=True, key_rib_every=4)
    assert len(strokes(gp, "hatches")[1]) - 1 > 30
    assert gp[addon.package.hatching.SETTINGS_PROPERTY]["key_rib_every"] == 4
    # Without cross hatching and silhouettes those layers are empty (updated in place).
    gp = hatch(torus, approach='FISHBONE', cross_hatching=False, silhouettes=False)
    assert len(strokes(gp, "cross hatches")[1]) == 1 and len(strokes(gp, "silhouettes")[1]) == 1


def test_feature_lines_of_a_cube(addon):
    bpy.ops.mesh.primitive_cube_add(size=2.0)
    cube = bpy.context.active_object
    bpy.ops.object.modifier_add(type='SUBSURF')  # more vertices, sharp edges kept by the "simple" subdivision
    cube.modifiers[-1].subdivision_type = 'SIMPLE'
    cube.modifiers[-1].levels = 3
    bpy.ops.object.modifier_apply(modifier=cube.modifiers[-1].name)
    scene_camera()
    gp = hatch(cube, feature_lines=True)
    points, offsets, _ = strokes(gp, "feature lines")
    assert len(offsets) > 1
    # Feature strokes run along the cube's edges: two coordinates at +-1.
    on_edge = np.sum(np.abs(np.abs(points) - 1) < 0.1, axis=1) >= 2
    assert on_edge.mean() > 0.8, on_edge.mean()
    assert len(strokes(hatch(cube), "feature lines")[1]) == 1


def test_rerun_updates_instead_of_duplicating(addon):
    torus = support.torus(1.0, 0.4, major_segments=64, minor_segments=24)
    scene_camera()
    first = hatch(torus)
    name = first.name
    hatches = len(strokes(first, "hatches")[1])
    second = hatch(torus, c_max=0.999, c_min=0.9)  # almost everything darker than c_max: more strokes
    assert second.name == name
    assert len([o for o in bpy.data.objects if o.get("surfvol_hatching_source") == torus.name]) == 1
    assert len(strokes(second, "hatches")[1]) > hatches
    assert len(strokes(second, "cross hatches")[1]) > 1
    third = hatch(torus, cross_hatching=False, silhouettes=False)
    assert len(strokes(third, "cross hatches")[1]) == 1 and len(strokes(third, "silhouettes")[1]) == 1
    assert third.get("surfvol_hatching")["cross_hatching"] == 0


def test_works_without_a_scene_camera_and_with_a_sun(addon):
    bpy.context.scene.camera = None
    for obj in [o for o in bpy.data.objects if o.type == 'LIGHT']:
        bpy.data.objects.remove(obj)
    torus = support.torus(1.0, 0.4)
    gp = hatch(torus)
    assert len(strokes(gp, "hatches")[1]) > 1
    with pytest.raises(RuntimeError, match="sun lamp"):
        bpy.ops.surfvol.hatching(light='SUN')
    bpy.ops.object.light_add(type='SUN')
    bpy.context.view_layer.objects.active = torus
    assert bpy.ops.surfvol.hatching(light='SUN') == {'FINISHED'}


def test_frame_change_handler_is_off_by_default_and_redraws_when_on(addon):
    torus = support.torus(1.0, 0.4, major_segments=64, minor_segments=24)
    camera = scene_camera()
    handler = addon.package.hatching._on_frame_change
    gp = hatch(torus)
    assert handler not in bpy.app.handlers.frame_change_post
    gp = hatch(torus, animate=True)
    assert handler in bpy.app.handlers.frame_change_post
    before = strokes(gp, "silhouettes")[0].copy()
    camera.location = (0.0, -5.0, 4.0)
    bpy.context.scene.frame_set(5)
    after = strokes(gp, "silhouettes")[0]
    assert before.shape != after.shape or not np.allclose(before, after)
    bpy.app.handlers.frame_change_post.remove(handler)


def test_refuses_non_meshes_and_declares_undo(addon):
    assert {'REGISTER', 'UNDO'} <= bpy.types.SURFVOL_OT_hatching.bl_options
    assert "not yet implemented" not in bpy.types.SURFVOL_OT_hatching.__doc__.lower()
    bpy.ops.object.empty_add()
    assert not bpy.ops.surfvol.hatching.poll()
