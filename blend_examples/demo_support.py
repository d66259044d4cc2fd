"""What the example scripts share: enabling the add-on from a zip or folder
without installing it, and the studio world and Cycles settings they render with."""
import argparse
import math
import sys
import time
import zipfile
from pathlib import Path

import addon_utils
import bpy
from mathutils import Vector


def argument_parser(script, doc, *, samples=None, resolution=None):
    """The command line every scene takes: --addon and --out, and --samples
    (Cycles samples per pixel) and --resolution X Y with the scene's defaults
    where it has them. Scenes add their own options to it."""
    parser = argparse.ArgumentParser(prog=Path(script).name, description=doc.split("\n\n")[0])
    parser.add_argument("--addon", required=True, type=Path, help="add-on zip or folder")
    parser.add_argument("--out", required=True, type=Path, help="output directory")
    if samples is not None:
        parser.add_argument("--samples", type=int, default=samples, help="Cycles samples per pixel")
    if resolution is not None:
        parser.add_argument("--resolution", type=int, nargs=2, default=resolution, metavar=("X", "Y"))
    return parser


def parse_arguments(parser):
    """The scene's arguments: those after Blender's own, behind "--"."""
    return parser.parse_args(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])


def unpack_addon(path, directory):
    """The add-on `path` (zip or folder) as an importable package in `directory`;
    returns its module name."""
    if path.is_dir():
        sys.path.insert(0, str(path.resolve().parent))
        return path.resolve().name
    with zipfile.ZipFile(path) as archive:
        names = archive.namelist()
        if "__init__.py" in names:  # extension layout: files at the zip root
            archive.extractall(directory / "surfvol_blender")
            module = "surfvol_blender"
        else:  # legacy layout: one top folder
            archive.extractall(directory)
            module = names[0].split("/")[0]
    sys.path.insert(0, str(directory))
    return module


def enable_addon(path, directory, program):
    """Enables the add-on at `path` from a copy in `directory`; exits naming `program` if it cannot."""
    module_name = unpack_addon(path, directory)
    module = addon_utils.enable(module_name, default_set=True)
    if module is None:
        sys.exit(f"{program}: could not enable the add-on {module_name} from {path}")
    if module.native.problem:
        sys.exit(f"{program}: {module.native.problem}")
    return module


def studio_world(scene):
    world = bpy.data.worlds.new("Studio") if scene.world is None else scene.world
    scene.world = world
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.25, 0.25, 0.27, 1.0)
    world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.6


def cycles_settings(scene, samples, resolution):
    scene.render.engine = 'CYCLES'
    scene.cycles.device = 'CPU'
    scene.cycles.samples = samples
    scene.cycles.use_denoising = False  # Debian's Cycles is built without OpenImageDenoise
    scene.cycles.max_bounces = 3  # matte objects: more bounces cost time and add nothing
    scene.render.resolution_x, scene.render.resolution_y = resolution
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = 'PNG'
    scene.view_settings.view_transform = 'Standard'  # show the colours as they are (not Filmic/AgX)


def look_at(obj, target):
    obj.rotation_euler = (Vector(target) - obj.location).to_track_quat('-Z', 'Y').to_euler()


def attribute_material(name, attribute_name, roughness):
    """A material whose base colour is the colour attribute `attribute_name` (Attribute node, Geometry type)."""
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    nodes = material.node_tree.nodes
    attribute = nodes.new("ShaderNodeAttribute")
    attribute.attribute_type = 'GEOMETRY'
    attribute.attribute_name = attribute_name
    attribute.location = (-300, 300)
    shader = nodes["Principled BSDF"]
    shader.inputs["Roughness"].default_value = roughness
    material.node_tree.links.new(attribute.outputs["Color"], shader.inputs["Base Color"])
    return material


def camera_and_sun(scene, camera_location, lens, target, sun_location, sun_angle_degrees):
    """The scene camera at `camera_location` looking at `target`, and a sun (energy 3) aimed at the origin."""
    bpy.ops.object.camera_add(location=camera_location)
    camera = bpy.context.active_object
    camera.data.lens = lens
    look_at(camera, target)
    scene.camera = camera
    bpy.ops.object.light_add(type='SUN', location=sun_location)
    sun = bpy.context.active_object
    sun.data.energy = 3.0
    sun.data.angle = math.radians(sun_angle_degrees)
    look_at(sun, (0, 0, 0))
    return camera, sun


def render_and_save(scene, out, name):
    """Renders the scene to <out>/<name>.png and saves <out>/<name>.blend (no .blend1 backup)."""
    image = out / f"{name}.png"
    scene.render.filepath = str(image)
    start = time.perf_counter()
    bpy.ops.render.render(write_still=True)
    print(f"{name}: rendered {image} in {time.perf_counter() - start:.1f} s")
    blend = out / f"{name}.blend"
    bpy.context.preferences.filepaths.save_version = 0
    bpy.ops.wm.save_as_mainfile(filepath=str(blend.resolve()), compress=True)
    print(f"{name}: saved {blend}")
