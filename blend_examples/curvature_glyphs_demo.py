"""Focal surfaces of Gaussian curvature on the noisy torus 2: thesis Figure 3.7.

    blender --background --factory-startup --python-exit-code 1 \\
        --python blend_examples/curvature_glyphs_demo.py -- --addon dist/surfvol_blender.zip --out build/demo

--addon is an add-on zip made by tools/package_addon.py (legacy or extension
layout) or an add-on folder that carries its native module; it is enabled from
a temporary copy, as in curvature_demo.py.

Eight copies of the torus of the evaluation (perturbed Delaunay triangulation,
noise s = 1/2 along the normal, made by surfvol.curvature_test_mesh) carry the
boundary curves of the focal surface x_K = x + s_K |K| n, green where K > 0 and
red where K < 0: a) exact, b) CF, c) QF, d) QT, e) NP for independent
triangles, f) NP averaged at the vertices, g) NE for independent triangles,
h) NE averaged at the vertices. All use the s_K of the exact panel. The torus
has 3,000 triangles rather than the protocol's 20,000 so that single
triangles stay visible. Writes <out>/curvature_glyphs_demo.png and .blend
(Cycles on the CPU: no GPU or X server needed).
"""
import sys
import tempfile
from pathlib import Path

import bpy
from mathutils import Vector

sys.path.insert(0, str(Path(__file__).resolve().parent))
import demo_support  # noqa: E402 (next to this script)

TRIANGLES = 3000
NOISE = 0.5  # the protocol's s
PANELS = [  # label, how the curvature is obtained
    ("a) exact", "exact"), ("b) CF", "CF"), ("c) QF", "QF"), ("d) QT", "QT"),
    ("e) NP, triangles", "NP triangles"), ("f) NP, vertices", "NP vertices"),
    ("g) NE, triangles", "NE triangles"), ("h) NE, vertices", "NE vertices"),
]
SPACING = (3.3, 4.3)  # panel pitch in x and y


def parse_arguments():
    return demo_support.parse_arguments(demo_support.argument_parser(__file__, __doc__, samples=16, resolution=(1200, 675)))


def mesh_object(name, test_mesh, location):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(test_mesh.vertices.tolist(), [], test_mesh.triangles.tolist())
    mesh.update()
    obj = bpy.data.objects.new(name, mesh)
    obj.location = location
    bpy.context.collection.objects.link(obj)
    return obj


def glyphs_for(surfvol, how, m, scale):
    """The K glyphs of one panel (scale: s_K; 0 = automatic)."""
    V, F = m.vertices, m.triangles
    options = dict(scale_gauss=scale, mean=False, directions=False, subdivisions=4)
    estimators = {"CF": surfvol.cubic_fit_curvature, "QF": surfvol.quadratic_fit_curvature,
                  "QT": surfvol.quadratic_taylor_curvature}
    if how == "exact":
        return surfvol.vertex_curvature_glyphs(V, F, m.exact, **options)
    if how in estimators:
        return surfvol.vertex_curvature_glyphs(V, F, estimators[how](V, F), **options)
    estimator, setting = how.split()
    normals = m.normals if estimator == "NP" else None
    if setting == "triangles":
        return surfvol.triangle_curvature_glyphs(V, F, normals, **options)
    return surfvol.vertex_curvature_glyphs(V, F, surfvol.curvature(V, F, normals), **options)


def surface_material():
    material = bpy.data.materials.new("Torus")
    material.use_nodes = True
    material.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (0.75, 0.75, 0.72, 1.0)
    return material


def label(text, location):
    curve = bpy.data.curves.new(text, 'FONT')
    curve.body = text
    curve.size = 0.38
    curve.align_x = 'CENTER'
    obj = bpy.data.objects.new(text, curve)
    obj.location = location
    obj.rotation_euler = (0.75, 0, 0)  # facing the camera
    bpy.context.collection.objects.link(obj)
    material = bpy.data.materials.get("Label") or bpy.data.materials.new("Label")
    material.diffuse_color = (1, 1, 1, 1)
    material.use_nodes = True
    material.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (0.95, 0.95, 0.95, 1.0)
    curve.materials.append(material)


def stage(scene, samples, resolution):
    bpy.ops.object.camera_add(location=(0.0, -13.0, 14.0))
    camera = bpy.context.active_object
    camera.data.type = 'ORTHO'
    camera.data.ortho_scale = 14.2
    camera.rotation_euler = (Vector((0, -0.3, 0)) - camera.location).to_track_quat('-Z', 'Y').to_euler()
    scene.camera = camera
    bpy.ops.object.light_add(type='SUN', location=(3, -4, 8))
    sun = bpy.context.active_object
    sun.data.energy = 3.5
    sun.rotation_euler = (Vector((0, 0, 0)) - sun.location).to_track_quat('-Z', 'Y').to_euler()
    demo_support.studio_world(scene)
    demo_support.cycles_settings(scene, samples, resolution)
    scene.render.image_settings.color_mode = 'RGB'  # no alpha: smaller file for docs/
    scene.render.image_settings.compression = 100


def main():
    args = parse_arguments()
    args.out.mkdir(parents=True, exist_ok=True)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    with tempfile.TemporaryDirectory(prefix="surfvol-demo-") as directory:
        addon = demo_support.enable_addon(args.addon, Path(directory), "curvature_glyphs_demo")
        surfvol = addon.native.module
        m = surfvol.curvature_test_mesh("torus", "delaunay", triangles=TRIANGLES, noise=NOISE)
        material = surface_material()
        scale = 0.0
        for index, (text, how) in enumerate(PANELS):
            column, row = index % 4, index // 4
            location = ((column - 1.5) * SPACING[0], (0.5 - row) * SPACING[1], 0.0)
            torus = mesh_object(f"Torus {text}", m, location)
            torus.data.materials.append(material)
            glyphs = glyphs_for(surfvol, how, m, scale)
            scale = scale or glyphs.scale_gauss  # the exact panel's s_K for all
            for kind in ("gauss_positive", "gauss_negative"):
                lines = getattr(glyphs, kind)
                if len(lines):
                    curves = addon.curve_io.polyline_object(f"{torus.name} {kind}", lines.points, lines.offsets,
                                                            0.012, addon.glyphs.glyph_material(kind))
                    bpy.context.collection.objects.link(curves)
                    curves.parent = torus
            label(text, (location[0], location[1] - 2.05, -0.3))
        print(f"curvature_glyphs_demo: s_K = {scale:.4g}, {len(m.triangles)} triangles, noise s = {NOISE}")
        scene = bpy.context.scene
        stage(scene, args.samples, args.resolution)
        demo_support.render_and_save(scene, args.out, "curvature_glyphs_demo")


main()
