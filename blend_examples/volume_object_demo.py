"""Volume object demo scene: a volume file as a Blender Volume object beside its super spline iso-surface.

    blender --background --factory-startup --python-exit-code 1 \\
        --python blend_examples/volume_object_demo.py -- --addon dist/surfvol_blender.zip --out build/demo

The neghip volume of ../shared/data/volumes (66^3 uint8, a simulated
electron density) is added twice: on the left by surfvol.volume_object, which
writes its samples to <out>/neghip.vdb and renders them with Blender's
Principled Volume shader; on the right by surfvol.volume_isosurface as the
iso-surface 64.5 of the quadratic super spline. Both objects get the same
scale, so the surface sits where the dense part of the volume is. Writes
<out>/volume_object_demo.png and .blend; renders with Cycles on the CPU.
"""
import sys
import tempfile
from pathlib import Path

import bpy

sys.path.insert(0, str(Path(__file__).resolve().parent))
import demo_support  # noqa: E402 (next to this script)

REPO = Path(__file__).resolve().parent.parent
ISO = 64.5
SIZE = 2.0  # Blender units across each object
OFFSET = 1.3  # of each object's centre from x = 0


def parse_arguments():
    parser = demo_support.argument_parser(__file__, __doc__, samples=32, resolution=(800, 400))
    parser.add_argument("--volume", type=Path, default=REPO.parent / "shared" / "data" / "volumes" / "neghip.nrrd",
                        help="the volume file (default: the shared neghip.nrrd)")
    return demo_support.parse_arguments(parser)


def place(obj, volume, x):
    """Scales obj (in the volume's coordinates) to SIZE across and centres the volume's box at (x, 0, 0)."""
    extent = [(d - 1) * h for d, h in zip(volume.dims, volume.spacing)]
    centre = [o + e / 2 for o, e in zip(volume.origin, extent)]
    scale = SIZE / max(extent)
    obj.scale = (scale, scale, scale)
    obj.location = (x - scale * centre[0], -scale * centre[1], -scale * centre[2])


def main():
    args = parse_arguments()
    args.out.mkdir(parents=True, exist_ok=True)
    if not args.volume.is_file():
        sys.exit(f"volume_object_demo: {args.volume} not found (see ../shared/data/README.md)")
    bpy.ops.wm.read_factory_settings(use_empty=True)
    with tempfile.TemporaryDirectory(prefix="surfvol-demo-") as directory:
        addon = demo_support.enable_addon(args.addon, Path(directory), "volume_object_demo")
        volume = addon.native.module.read_volume(str(args.volume))
        vdb = (args.out / f"{args.volume.stem}.vdb").resolve()
        result = bpy.ops.surfvol.volume_object(filepath=str(args.volume.resolve()), vdb_path=str(vdb),
                                               overwrite=True)
        if result != {'FINISHED'}:
            sys.exit(f"volume_object_demo: surfvol.volume_object returned {result}")
        place(bpy.context.active_object, volume, -OFFSET)
        result = bpy.ops.surfvol.volume_isosurface(filepath=str(args.volume.resolve()), iso=ISO, mid_range=False)
        if result != {'FINISHED'}:
            sys.exit(f"volume_object_demo: surfvol.volume_isosurface returned {result}")
        surface = bpy.context.active_object
        place(surface, volume, OFFSET)
        material = bpy.data.materials.new("Iso-surface")
        material.diffuse_color = (0.9, 0.75, 0.55, 1.0)
        material.use_nodes = True
        material.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (0.9, 0.75, 0.55, 1.0)
        surface.data.materials.append(material)
        scene = bpy.context.scene
        demo_support.camera_and_sun(scene, (0.0, -5.6, 2.4), 40, (0.0, 0.0, 0.0), (2, -3, 5), 8)
        demo_support.studio_world(scene)
        demo_support.cycles_settings(scene, args.samples, tuple(args.resolution))
        scene.cycles.volume_bounces = 0
        demo_support.render_and_save(scene, args.out, "volume_object_demo")


main()
