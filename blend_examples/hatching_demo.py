"""Pen-and-ink line art with surfvol.hatching (thesis 3.5.1): a technical part and an organic model.

    xvfb-run -a blender --background --factory-startup --python-exit-code 1 \\
        --python blend_examples/hatching_demo.py -- --addon dist/surfvol_blender.zip --out build/demo

--addon is an add-on zip made by tools/package_addon.py or an add-on folder
that carries its native module (as in curvature_demo.py). The fandisk (the
technical part of thesis Figure 3.25) and the bunny (an organic model, as the elk of
Figure 3.26) from ../shared/data/meshes get Grease Pencil drawings for the scene
camera, lit by a sun: lines of curvature drawn to a length matching the tone,
cross hatches where it is darkest, silhouettes, and the fandisk's feature
lines (thesis 3.4); the meshes themselves are not
rendered (the strokes are already hidden-line removed). For comparison the
same scene is rendered a second time with Blender's own Line Art modifier
(contours and creases; the meshes flat white) instead of the hatching.
Workbench renders the Grease Pencil, which needs an OpenGL context: run under
xvfb-run. Writes <out>/hatching_demo.png, hatching_demo_lineart.png and
hatching_demo_lineart.blend (both drawings, the hatching hidden from render);
with --approach FISHBONE (thesis 3.5.2) only <out>/hatching_demo_fishbone.png.
With --no-cross the drawings have no cross hatches and the image names end in
_no_cross (no Line Art comparison).
"""
import sys
import tempfile
import time
from math import radians
from pathlib import Path

import bpy
from mathutils import Vector

sys.path.insert(0, str(Path(__file__).resolve().parent))
import demo_support  # noqa: E402 (next to this script)

MESHES = Path(__file__).resolve().parents[2] / "shared" / "data" / "meshes"
MODELS = [  # file, location, rotation (degrees about x and z), target size (bounding box diagonal), feature lines
    ("fandisk.off", (-1.3, 0.0, 0.0), (0.0, -32.0), 2.6, True),
    ("bunny00.off", (1.35, 0.0, 0.0), (90.0, 20.0), 2.4, False),  # the file is y-up
]


def parse_arguments():
    parser = demo_support.argument_parser(__file__, __doc__, resolution=(800, 450))
    parser.add_argument("--approach", choices=("CURVATURE_LINES", "FISHBONE"), default="CURVATURE_LINES",
                        help="surfvol.hatching's approach (FISHBONE: thesis 3.5.2, writes hatching_demo_fishbone.png "
                        "and no Line Art comparison)")
    parser.add_argument("--no-cross", dest="cross", action="store_false",
                        help="no cross hatches (writes hatching_demo[_fishbone]_no_cross.png, no Line Art comparison)")
    return demo_support.parse_arguments(parser)


def load(surfvol, name, location, rotation, size):
    vertices, triangles = surfvol.read_mesh(str(MESHES / name))
    vertices = vertices - 0.5 * (vertices.min(axis=0) + vertices.max(axis=0))
    vertices *= size / ((vertices.max(axis=0) - vertices.min(axis=0)) ** 2).sum() ** 0.5
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(vertices.tolist(), [], triangles.tolist())
    mesh.update()
    obj = bpy.data.objects.new(Path(name).stem, mesh)
    obj.location = location
    obj.rotation_euler = (radians(rotation[0]), 0.0, radians(rotation[1]))
    bpy.context.collection.objects.link(obj)
    return obj


def stage(scene, resolution):
    bpy.ops.object.camera_add(location=(0.0, -6.5, 3.2))
    camera = bpy.context.active_object
    camera.data.lens = 42
    camera.rotation_euler = (Vector((0, 0, -0.1)) - camera.location).to_track_quat('-Z', 'Y').to_euler()
    scene.camera = camera
    bpy.ops.object.light_add(type='SUN', location=(0, 0, 5))
    sun = bpy.context.active_object
    sun.rotation_euler = (Vector((0, 0, 0)) - Vector((-3.0, -2.0, 4.0))).to_track_quat('-Z', 'Y').to_euler()
    scene.render.engine = 'BLENDER_WORKBENCH'
    scene.render.resolution_x, scene.render.resolution_y = resolution
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = False
    world = bpy.data.worlds.new("Paper") if scene.world is None else scene.world
    scene.world = world
    world.color = (1.0, 1.0, 1.0)
    scene.view_settings.view_transform = 'Standard'
    scene.render.image_settings.file_format = 'PNG'
    scene.render.image_settings.color_mode = 'BW'
    scene.render.image_settings.compression = 100
    bpy.context.view_layer.update()


def blender_line_art(scene, meshes):
    """Swaps the hatching for Blender's Line Art modifier on the scene (GPv2 or GPv3), meshes flat white."""
    for obj in scene.objects:
        if obj.get("surfvol_hatching_source"):
            obj.hide_render = True
    for mesh in meshes:
        mesh.hide_render = False
    shading = scene.display.shading
    shading.light, shading.color_type, shading.single_color = 'FLAT', 'SINGLE', (1.0, 1.0, 1.0)
    if bpy.app.version >= (4, 3, 0):
        bpy.ops.object.grease_pencil_add(type='LINEART_SCENE')
    else:
        bpy.ops.object.gpencil_add(type='LRT_SCENE')
    bpy.context.view_layer.update()


def main():
    args = parse_arguments()
    args.out.mkdir(parents=True, exist_ok=True)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    with tempfile.TemporaryDirectory(prefix="surfvol-demo-") as directory:
        addon = demo_support.enable_addon(args.addon, Path(directory), "hatching_demo")
        surfvol = addon.native.module
        scene = bpy.context.scene
        stage(scene, args.resolution)
        for name, location, rotation, size, features in MODELS:
            obj = load(surfvol, name, location, rotation, size)
            bpy.context.view_layer.update()
            bpy.context.view_layer.objects.active = obj
            start = time.perf_counter()
            # Fishbone ribs are w apart: 3 pixels resolve them at this size.
            w = 3.0 if args.approach == 'FISHBONE' else 1.2
            result = bpy.ops.surfvol.hatching(light='SUN', density=3, w=w, c_min=0.35, c_max=0.9,
                                              feature_lines=features, approach=args.approach,
                                              cross_hatching=args.cross)
            if result != {'FINISHED'}:
                sys.exit(f"hatching_demo: surfvol.hatching failed on {name}: {result}")
            print(f"hatching_demo: {name}: {len(obj.data.polygons)} triangles hatched in "
                  f"{time.perf_counter() - start:.2f} s")
            obj.hide_render = True  # the strokes are hidden-line removed already
        fishbone = args.approach == "FISHBONE"
        image = args.out / ("hatching_demo" + ("_fishbone" if fishbone else "") + ("" if args.cross else "_no_cross")
                            + ".png")
        scene.render.filepath = str(image)
        bpy.ops.render.render(write_still=True)
        print(f"hatching_demo: rendered {image}")
        if fishbone or not args.cross:
            return
        blender_line_art(scene, [obj for obj in scene.objects if obj.type == 'MESH'])
        demo_support.render_and_save(scene, args.out, "hatching_demo_lineart")


main()
