"""Curvature demo scene: a torus coloured by its Gaussian curvature.

    blender --background --factory-startup --python-exit-code 1 \\
        --python blend_examples/curvature_demo.py -- --addon dist/surfvol_blender.zip --out build/demo

--addon is an add-on zip made by tools/package_addon.py (legacy or extension
layout) or an add-on folder that carries its native module. It is enabled from
a temporary copy, so nothing is installed into the user's Blender setup.

Builds a torus (both signs of Gaussian curvature: convex outside, saddle-shaped
inside), runs surfvol.curvature on it, shows curv_color through a material
Attribute node, and writes <out>/curvature_demo.png and .blend. Renders with
Cycles on the CPU: it needs neither a GPU nor an X server, unlike Eevee and
Workbench, which need an OpenGL context (xvfb-run) even in background mode.
"""
import sys
import tempfile
from pathlib import Path

import bpy

sys.path.insert(0, str(Path(__file__).resolve().parent))
import demo_support  # noqa: E402 (next to this script)

MAJOR_RADIUS, MINOR_RADIUS = 1.0, 0.3
# K is 1/(r (R + r)) = 2.6 at the outer equator and -1/(r (R - r)) = -4.8 at the
# inner one; the colour range is the 75th percentile of |K|, so the outside is
# nearly full red and only the innermost band saturates blue.
COLOR_PERCENTILE = 75.0
RESOLUTION = (800, 450)
SAMPLES = 32


def parse_arguments():
    return demo_support.parse_arguments(demo_support.argument_parser(__file__, __doc__))


def build_torus():
    bpy.ops.mesh.primitive_torus_add(major_radius=MAJOR_RADIUS, minor_radius=MINOR_RADIUS, major_segments=96,
                                     minor_segments=48)
    torus = bpy.context.active_object
    bpy.ops.object.shade_smooth()
    return torus


def stage(scene):
    """Camera, lights, world and render settings."""
    demo_support.camera_and_sun(scene, (0.0, -3.6, 2.9), 40, (0.0, 0.0, -0.05), (2, -2, 4), 10)
    demo_support.studio_world(scene)
    demo_support.cycles_settings(scene, SAMPLES, RESOLUTION)


def main():
    args = parse_arguments()
    args.out.mkdir(parents=True, exist_ok=True)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    with tempfile.TemporaryDirectory(prefix="surfvol-demo-") as directory:
        demo_support.enable_addon(args.addon, Path(directory), "curvature_demo")
        torus = build_torus()
        result = bpy.ops.surfvol.curvature(normals='AREA', color_by='GAUSS', color_percentile=COLOR_PERCENTILE)
        if result != {'FINISHED'}:
            sys.exit(f"curvature_demo: surfvol.curvature returned {result}")
        torus.data.materials.append(demo_support.attribute_material("Curvature", "curv_color", roughness=0.45))
        scene = bpy.context.scene
        stage(scene)
        demo_support.render_and_save(scene, args.out, "curvature_demo")


main()
