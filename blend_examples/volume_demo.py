"""Volume demo scene: Marschner-Lobb iso-surfaces coloured by their error, as thesis Figures 8.1 and 8.8.

    blender --background --factory-startup --python-exit-code 1 \\
        --python blend_examples/volume_demo.py -- --addon dist/surfvol_blender.zip --out build/demo [--figure 8.8]

41^3 samples of the Marschner-Lobb function (8.9) (surfvol.marschner_lobb_volume,
written to <out>/marschner_lobb_41.nrrd), the iso-surface 1/2 made by
surfvol.volume_isosurface, each vertex coloured by the approximation error
|f(v) - 1/2| of the original function at the surface point v (the model has
the value 1/2 there), from blue = 0 to red >= 0.075 as in the figures. Figure
8.1 (the default): the trilinear model (left) and the quadratic super spline
(right); Figure 8.8: the piecewise linear model on the type-6 partition, the
quadratic C0 model on the Freudenthal partition and the triquadratic B-spline,
from left to right. The errors come from the native module
(surfvol.marschner_lobb, rainbow_colors) and are stored as the point
attributes volume_error and volume_error_color. Writes <out>/volume_demo.png
and .blend (Figure 8.8: volume_models_demo.png and .blend); renders with
Cycles on the CPU.
"""
import sys
import tempfile
import time
from pathlib import Path

import bpy
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import demo_support  # noqa: E402 (next to this script)

SAMPLES_PER_AXIS = 41
ISO = 0.5
ERROR_RED = 0.075  # Figure 8.1: red >= 0.075, blue = 0
ERROR_ATTRIBUTE, COLOR_ATTRIBUTE = "volume_error", "volume_error_color"
# Per figure: the output name, the resolution, the camera's lens (mm: wider for three surfaces), and the
# models as (model, boundary, label, x offset).
# The quasi-interpolants with the thesis' Interior boundary: the clamped border layer of the default
# would add errors up to 0.12 at the domain faces that the figures do not have.
FIGURES = {
    "8.1": ("volume_demo", (800, 400), 42, (("TRILINEAR", "CLAMP", "Trilinear", -1.15),
                                             ("SUPER_SPLINE", "INTERIOR", "Super Spline", 1.15))),
    "8.8": ("volume_models_demo", (1200, 400), 27, (("LINEAR_TYPE6", "CLAMP", "Linear on Type-6", -2.3),
                                                    ("FREUDENTHAL", "CLAMP", "Quadratic C0 (Freudenthal)", 0.0),
                                                    ("TRIQUADRATIC", "INTERIOR", "Triquadratic B-Spline", 2.3))),
}


def parse_arguments():
    parser = demo_support.argument_parser(__file__, __doc__, samples=24)
    parser.add_argument("--figure", choices=sorted(FIGURES), default="8.1", help="the thesis figure to stage")
    parser.add_argument("--resolution", type=int, nargs=2, metavar=("X", "Y"),
                        help="default: 800 400 (Figure 8.1), 1200 400 (Figure 8.8)")
    args = demo_support.parse_arguments(parser)
    args.name, default_resolution, args.lens, args.models = FIGURES[args.figure]
    args.resolution = args.resolution or default_resolution
    return args


def colour_by_error(addon, obj):
    """Stores |f(v) - ISO| and its colour on the vertices; returns (max, mean) error."""
    surfvol = addon.native.module
    mesh = obj.data
    co = np.empty(len(mesh.vertices) * 3, np.float32)
    mesh.vertices.foreach_get("co", co)
    error = np.abs(surfvol.marschner_lobb(co.reshape(-1, 3).astype(np.float64)) - ISO)
    colors = surfvol.rainbow_colors(error, 0.0, ERROR_RED)
    addon.mesh_io.write_point_attributes(mesh, {ERROR_ATTRIBUTE: ('FLOAT', error),
                                                COLOR_ATTRIBUTE: ('FLOAT_COLOR', colors)})
    addon.mesh_io.show_color_attribute(mesh, COLOR_ATTRIBUTE)
    return float(error.max()), float(error.mean())


def stage(scene, resolution, samples, lens):
    demo_support.camera_and_sun(scene, (0.0, -5.2, 3.3), lens, (0.0, 0.0, -0.05), (2, -3, 5), 8)
    demo_support.studio_world(scene)
    demo_support.cycles_settings(scene, samples, resolution)


def main():
    args = parse_arguments()
    args.out.mkdir(parents=True, exist_ok=True)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    with tempfile.TemporaryDirectory(prefix="surfvol-demo-") as directory:
        addon = demo_support.enable_addon(args.addon, Path(directory), "volume_demo")
        surfvol = addon.native.module
        volume_path = (args.out / f"marschner_lobb_{SAMPLES_PER_AXIS}.nrrd").resolve()
        surfvol.write_nrrd(str(volume_path), surfvol.marschner_lobb_volume(SAMPLES_PER_AXIS))
        material = demo_support.attribute_material("Volume error", COLOR_ATTRIBUTE, roughness=0.5)
        for model, boundary, label, offset in args.models:
            result = bpy.ops.surfvol.volume_isosurface(filepath=str(volume_path), iso=ISO, mid_range=False,
                                                       model=model, boundary=boundary)
            if result != {'FINISHED'}:
                sys.exit(f"volume_demo: surfvol.volume_isosurface ({model}) returned {result}")
            obj = bpy.context.active_object
            obj.name = f"Marschner-Lobb {label}"
            obj.location.x = offset
            obj.data.materials.append(material)
            worst, mean = colour_by_error(addon, obj)
            print(f"volume_demo: {label}: {len(obj.data.vertices):,} vertices, {len(obj.data.polygons):,} "
                  f"triangles, error |f - {ISO}| max {worst:.4f} mean {mean:.4f}")
        scene = bpy.context.scene
        stage(scene, tuple(args.resolution), args.samples, args.lens)
        image = args.out / f"{args.name}.png"
        scene.render.filepath = str(image)
        scene.render.image_settings.compression = 100
        start = time.perf_counter()
        bpy.ops.render.render(write_still=True)
        print(f"volume_demo: rendered {image} with Cycles ({args.samples} samples, "
              f"{args.resolution[0]}x{args.resolution[1]}) in {time.perf_counter() - start:.1f} s")
        blend = args.out / f"{args.name}.blend"
        bpy.context.preferences.filepaths.save_version = 0
        bpy.ops.wm.save_as_mainfile(filepath=str(blend.resolve()), compress=True)
        print(f"volume_demo: saved {blend}")


main()
