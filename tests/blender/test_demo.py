"""blend_examples/curvature_demo.py renders red (convex) and blue (saddle) curvature colours."""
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


def run_demo(script, addon, out, *options):
    """Runs a blend_examples script headless with the test's add-on zip; fails with its output."""
    command = [bpy.app.binary_path, "--background", "--factory-startup", "--python-exit-code", "1",
               "--python", str(script), "--", "--addon", str(addon.zip), "--out", str(out), *options]
    process = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert process.returncode == 0, process.stdout[-3000:] + process.stderr[-3000:]


def test_demo_renders_both_signs(addon, tmp_path):
    run_demo(DEMO, addon, tmp_path)
    assert (tmp_path / "curvature_demo.blend").is_file()
    assert not (tmp_path / "curvature_demo.blend1").exists()
    rgb = image_pixels(tmp_path / "curvature_demo.png")[:, :3]
    red = np.mean(rgb[:, 0] > rgb[:, 2] + 0.2)
    blue = np.mean(rgb[:, 2] > rgb[:, 0] + 0.2)
    assert red > 0.05 and blue > 0.04, (red, blue)  # measured 0.084-0.090 and 0.077-0.080


GLYPHS_DEMO = REPO / "blend_examples" / "curvature_glyphs_demo.py"


def test_glyphs_demo_renders_green_and_red_focal_curves(addon, tmp_path):
    run_demo(GLYPHS_DEMO, addon, tmp_path, "--samples", "2", "--resolution", "400", "225")
    assert (tmp_path / "curvature_glyphs_demo.blend").is_file()
    rgb = image_pixels(tmp_path / "curvature_glyphs_demo.png")[:, :3]
    green = np.mean((rgb[:, 1] > rgb[:, 0] + 0.15) & (rgb[:, 1] > rgb[:, 2] + 0.15))
    red = np.mean((rgb[:, 0] > rgb[:, 1] + 0.15) & (rgb[:, 0] > rgb[:, 2] + 0.15))
    assert green > 0.03 and red > 0.02, (green, red)


STRIPIFY_DEMO = REPO / "blend_examples" / "stripify_demo.py"


def test_stripify_demo_renders_many_strip_colours(addon, tmp_path):
    run_demo(STRIPIFY_DEMO, addon, tmp_path, "--samples", "4", "--resolution", "400", "300")
    assert (tmp_path / "stripify_demo.blend").is_file()
    rgb = image_pixels(tmp_path / "stripify_demo.png")[:, :3]
    high, low = rgb.max(axis=1), rgb.min(axis=1)
    coloured = (high - low) > 0.25 * np.maximum(high, 1e-6)  # saturated: a strip, not the grey background
    hue = np.arctan2(np.sqrt(3) * (rgb[:, 1] - rgb[:, 2]), 2 * rgb[:, 0] - rgb[:, 1] - rgb[:, 2])[coloured]
    bins = np.bincount(((hue + np.pi) / (2 * np.pi) * 24).astype(int) % 24, minlength=24)
    assert np.mean(coloured) > 0.15, np.mean(coloured)
    assert np.count_nonzero(bins > 0.01 * len(hue)) >= 18, bins  # strips of every hue, not one colour
