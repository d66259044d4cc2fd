"""The scenes of blend_examples/ render what they show (curvature colours, focal curves, feature lines)."""
import subprocess

import bpy
import numpy as np

from conftest import REPO

DEMO = REPO / "blend_examples" / "curvature_demo.py"


def image_pixels(path):
    image = bpy.data.images.load(str(path))
    try:
        pixels = np.empty(image.size[0] * image.size[1] * 4, np.float32)
        image.pixels.foreach_get(pixels)
        return pixels.reshape(-1, 4)
    finally:
        bpy.data.images.remove(image)


def run_scene(script, addon, out, *options):
    """Runs a blend_examples script headless with the packaged add-on; asserts that it succeeded."""
    command = [bpy.app.binary_path, "--background", "--factory-startup", "--python-exit-code", "1",
               "--python", str(script), "--", "--addon", str(addon.zip), "--out", str(out), *options]
    process = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert process.returncode == 0, process.stdout[-3000:] + process.stderr[-3000:]


def test_demo_renders_both_signs(addon, tmp_path):
    run_scene(DEMO, addon, tmp_path)
    assert (tmp_path / "curvature_demo.blend").is_file()
    assert not (tmp_path / "curvature_demo.blend1").exists()
    rgb = image_pixels(tmp_path / "curvature_demo.png")[:, :3]
    red = np.mean(rgb[:, 0] > rgb[:, 2] + 0.2)
    blue = np.mean(rgb[:, 2] > rgb[:, 0] + 0.2)
    assert red > 0.05 and blue > 0.04, (red, blue)  # measured 0.084-0.090 and 0.077-0.080


GLYPHS_DEMO = REPO / "blend_examples" / "curvature_glyphs_demo.py"


def test_glyphs_demo_renders_green_and_red_focal_curves(addon, tmp_path):
    run_scene(GLYPHS_DEMO, addon, tmp_path, "--samples", "2", "--resolution", "400", "225")
    assert (tmp_path / "curvature_glyphs_demo.blend").is_file()
    rgb = image_pixels(tmp_path / "curvature_glyphs_demo.png")[:, :3]
    green = np.mean((rgb[:, 1] > rgb[:, 0] + 0.15) & (rgb[:, 1] > rgb[:, 2] + 0.15))
    red = np.mean((rgb[:, 0] > rgb[:, 1] + 0.15) & (rgb[:, 0] > rgb[:, 2] + 0.15))
    assert green > 0.03 and red > 0.02, (green, red)


FEATURES_DEMO = REPO / "blend_examples" / "feature_lines_demo.py"


def test_feature_lines_demo_renders_patches_and_lines(addon, tmp_path):
    run_scene(FEATURES_DEMO, addon, tmp_path, "--samples", "2", "--resolution", "450", "210")
    assert (tmp_path / "feature_lines_demo.blend").is_file()
    rgb = image_pixels(tmp_path / "feature_lines_demo.png")[:, :3]
    # Image rows run bottom to top; the panels are the thirds along x.
    panels = rgb.reshape(210, 450, 3)
    left, middle, right = (panels[:, 150 * k:150 * (k + 1)].reshape(-1, 3) for k in range(3))
    red_left = np.mean((left[:, 0] > left[:, 1] + 0.25) & (left[:, 0] > left[:, 2] + 0.25))
    # The feature-line tubes: dark pixels that the same mesh without curves (middle) lacks.
    dark_middle, dark_right = (np.mean(p.max(axis=1) < 0.16) for p in (middle, right))
    hues_right = len(np.unique(np.round(right[right.max(axis=1) > 0.3] * 4), axis=0))  # patch colours
    # measured: red 0.023-0.024, dark 0.012 (3.4: bevelled Curve) / 0.0058 (4.3: Curves strands) against 0.0
    assert red_left > 0.01 and dark_right > 0.002 > dark_middle and hues_right > 8, \
        (red_left, dark_right, dark_middle, hues_right)
