"""Feature lines on fandisk, as in thesis Figure 3.15: strength, feature region, feature lines and patches.

    blender --background --factory-startup --python-exit-code 1 \\
        --python blend_examples/feature_lines_demo.py -- --addon dist/surfvol_blender.zip --out build/demo

--addon is an add-on zip made by tools/package_addon.py (legacy or extension
layout) or an add-on folder that carries its native module; it is enabled from
a temporary copy, as in curvature_demo.py.

Three copies of fandisk (../shared/data/meshes/fandisk.off, or --mesh):
a) the crease strength max |k| times the 1-ring width that the crease pipeline
thresholds (white 0, red sin 45 degrees: a 90 degree crease), b) the feature
region it marks (creases sharper than 30 degrees, after closing), c) the
result of the operator surfvol.feature_lines: the patches (feature_patch,
one colour each) and the feature lines as its curve object. Panels a) and b)
show what the core computed on the way (surfvol.feature_lines_from_curvature
returns strength and region per input vertex). Writes
<out>/feature_lines_demo.png and .blend (Cycles on the CPU).
"""
import colorsys
import math
import sys
import tempfile
import time
from pathlib import Path

import bpy
import numpy as np
from mathutils import Vector

sys.path.insert(0, str(Path(__file__).resolve().parent))
import demo_support  # noqa: E402 (next to this script)

DEFAULT_MESH = Path(__file__).resolve().parents[2] / "shared" / "data" / "meshes" / "fandisk.off"
SPACING = 1.15  # panel pitch along x (fandisk is 0.92 wide)
ROTATION = (math.radians(-35), 0.0, math.radians(-30))  # a view that shows the fan and the steps
GREY = (0.8, 0.8, 0.8)
RED = (0.85, 0.08, 0.05)


def parse_arguments():
    parser = demo_support.argument_parser(__file__, __doc__, samples=16, resolution=(900, 420))
    parser.add_argument("--mesh", type=Path, default=DEFAULT_MESH, help="mesh file (OFF, OBJ, PLY, STL)")
    return demo_support.parse_arguments(parser)


def mesh_object(name, vertices, triangles, x):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(vertices.tolist(), [], triangles.tolist())
    mesh.update()
    obj = bpy.data.objects.new(name, mesh)
    obj.location = (x, 0.0, 0.0)
    obj.rotation_euler = ROTATION
    bpy.context.collection.objects.link(obj)
    return obj


def set_colours(obj, name, domain, rgb):
    attribute = obj.data.attributes.new(name, 'FLOAT_VECTOR', domain)
    attribute.data.foreach_set("vector", np.ascontiguousarray(rgb, np.float32).ravel())
    obj.data.materials.append(demo_support.attribute_material(obj.name, name, roughness=0.5))


def patch_colours(count):
    """Well separated hues (golden-ratio steps), light enough for the dark lines to show."""
    hues = (np.arange(count) * 0.618034) % 1.0
    return np.array([colorsys.hsv_to_rgb(h, 0.45, 0.95) for h in hues]).reshape(-1, 3)


def look_at(obj, target):
    obj.rotation_euler = (Vector(target) - obj.location).to_track_quat('-Z', 'Y').to_euler()


def stage(scene, resolution, samples):
    bpy.ops.object.camera_add(location=(SPACING, -6.0, 3.0))
    camera = bpy.context.active_object
    camera.data.type = 'ORTHO'
    camera.data.ortho_scale = 3 * SPACING + 0.1
    look_at(camera, (SPACING, 0.0, 0.0))
    scene.camera = camera
    bpy.ops.object.light_add(type='SUN', location=(2, -3, 4))
    sun = bpy.context.active_object
    sun.data.energy = 3.5
    sun.data.angle = math.radians(15)
    look_at(sun, (SPACING, 0, 0))
    demo_support.studio_world(scene)
    demo_support.cycles_settings(scene, samples, resolution)


def main():
    args = parse_arguments()
    if not args.mesh.is_file():
        sys.exit(f"feature_lines_demo: mesh not found: {args.mesh}")
    args.out.mkdir(parents=True, exist_ok=True)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    with tempfile.TemporaryDirectory(prefix="surfvol-demo-") as directory:
        addon = demo_support.enable_addon(args.addon, Path(directory), "feature_lines_demo")
        surfvol = addon.native.module
        vertices, triangles = surfvol.read_mesh(str(args.mesh))
        steps = surfvol.feature_lines_from_curvature(vertices, triangles)

        strength_obj = mesh_object("a) strength", vertices, triangles, 0.0)
        t = np.clip(np.nan_to_num(steps["strength"]) / math.sin(math.radians(45)), 0.0, 1.0)[:, None]
        set_colours(strength_obj, "strength_rgb", 'POINT', (1 - t) * np.ones(3) + t * np.array(RED))
        region_obj = mesh_object("b) region", vertices, triangles, SPACING)
        set_colours(region_obj, "region_rgb", 'POINT', np.where(steps["region"][:, None], RED, GREY))

        lines_obj = mesh_object("c) feature lines", vertices, triangles, 2 * SPACING)
        bpy.context.view_layer.objects.active = lines_obj
        start = time.perf_counter()
        result = bpy.ops.surfvol.feature_lines(pipeline='CREASE', mark_freestyle=True, curve_radius=0.009)
        if result != {'FINISHED'}:
            sys.exit(f"feature_lines_demo: surfvol.feature_lines returned {result}")
        print(f"feature_lines_demo: surfvol.feature_lines on {len(triangles):,} triangles in "
              f"{time.perf_counter() - start:.2f} s")
        patch = np.empty(len(lines_obj.data.polygons), np.int32)
        lines_obj.data.attributes["feature_patch"].data.foreach_get("value", patch)
        colours = np.vstack([patch_colours(patch.max() + 1), [(0.3, 0.3, 0.3)]])  # -1 (inside a node): grey
        set_colours(lines_obj, "patch_rgb", 'FACE', colours[patch])
        for obj in (strength_obj, region_obj, lines_obj):
            obj.select_set(True)
            bpy.context.view_layer.objects.active = obj
            bpy.ops.object.shade_flat()

        scene = bpy.context.scene
        stage(scene, tuple(args.resolution), args.samples)
        demo_support.render_and_save(scene, args.out, "feature_lines_demo")


main()
