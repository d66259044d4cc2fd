"""Stripification demo: the triangle strips of thesis Section 4.4 on fandisk.

    blender --background --factory-startup --python-exit-code 1 \\
        --python blend_examples/stripify_demo.py -- --addon dist/surfvol_blender.zip --out build/demo

--addon is an add-on zip made by tools/package_addon.py (legacy or extension
layout) or an add-on folder that carries its native module; it is enabled from
a temporary copy, as in curvature_demo.py.

Reads ../shared/data/meshes/fandisk.off (12,946 triangles), runs
surfvol.stripify (optimal extension), shows strip_color (one hue per strip,
darker towards the strip's end) through a material Attribute node, flat
shaded, and writes <out>/stripify_demo.png and .blend (Cycles on the CPU: no
GPU or X server needed).
"""
import math
import sys
import tempfile
from pathlib import Path

import bpy
from mathutils import Vector

sys.path.insert(0, str(Path(__file__).resolve().parent))
import demo_support  # noqa: E402 (next to this script)

MESH = Path(__file__).resolve().parents[2] / "shared" / "data" / "meshes" / "fandisk.off"
VIEW_DIRECTION = Vector((-1.0, -1.6, 1.0)).normalized()  # from the object's centre towards the camera


def parse_arguments():
    parser = demo_support.argument_parser(__file__, __doc__, samples=32, resolution=(800, 600))
    parser.add_argument("--mesh", type=Path, default=MESH, help="OFF/PLY/OBJ mesh (default: fandisk)")
    return demo_support.parse_arguments(parser)


def stage(scene, obj, samples, resolution):
    """Camera framing the object's bounding sphere, a sun, the studio world."""
    corners = [obj.matrix_world @ Vector(corner) for corner in obj.bound_box]
    centre = sum(corners, Vector()) / 8
    radius = max((corner - centre).length for corner in corners)
    bpy.ops.object.camera_add()
    camera = bpy.context.active_object
    camera.data.lens = 50
    half_angle = math.atan(camera.data.sensor_width / (2 * camera.data.lens)) * min(resolution) / max(resolution)
    # The bounding sphere fits the frame at radius / sin(half angle); the mesh fills
    # only part of its sphere, so come a little closer.
    camera.location = centre + VIEW_DIRECTION * (0.8 * radius / math.sin(half_angle))
    demo_support.look_at(camera, centre)
    scene.camera = camera
    # Light from behind the camera's right shoulder: every face the camera sees is lit.
    bpy.ops.object.light_add(type='SUN', location=centre + VIEW_DIRECTION * radius + Vector((radius, 0, radius)))
    sun = bpy.context.active_object
    sun.data.energy = 2.5
    demo_support.look_at(sun, centre)
    demo_support.studio_world(scene)
    demo_support.cycles_settings(scene, samples, resolution)


def main():
    args = parse_arguments()
    args.out.mkdir(parents=True, exist_ok=True)
    if not args.mesh.is_file():
        sys.exit(f"stripify_demo: mesh not found: {args.mesh}")
    bpy.ops.wm.read_factory_settings(use_empty=True)
    with tempfile.TemporaryDirectory(prefix="surfvol-demo-") as directory:
        addon = demo_support.enable_addon(args.addon, Path(directory), "stripify_demo")
        vertices, triangles = addon.native.module.read_mesh(str(args.mesh))
        obj = bpy.data.objects.new(args.mesh.stem, addon.mesh_io.new_triangle_mesh(args.mesh.stem, vertices,
                                                                                  triangles))
        bpy.context.collection.objects.link(obj)
        bpy.context.view_layer.objects.active = obj
        result = bpy.ops.surfvol.stripify(extension='OPTIMAL')
        if result != {'FINISHED'}:
            sys.exit(f"stripify_demo: surfvol.stripify returned {result}")
        obj.data.materials.append(demo_support.attribute_material("Strips", "strip_color", roughness=0.8))
        scene = bpy.context.scene
        stage(scene, obj, args.samples, tuple(args.resolution))
        demo_support.render_and_save(scene, args.out, "stripify_demo")


main()
