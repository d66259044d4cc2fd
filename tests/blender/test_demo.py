"""The scenes of blend_examples/ render what they show (curvature colours, focal curves, feature lines,
error colours, a volume object, hatching, strip colours)."""
import shutil
import subprocess

import bpy
import numpy as np
import pytest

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
    """Runs a blend_examples script in a fresh Blender; returns its stdout."""
    command = [bpy.app.binary_path, "--background", "--factory-startup", "--python-exit-code", "1",
               "--python", str(script), "--", "--addon", str(addon.zip), "--out", str(out), *options]
    process = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert process.returncode == 0, process.stdout[-3000:] + process.stderr[-3000:]
    return process.stdout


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


VOLUME_DEMO = REPO / "blend_examples" / "volume_demo.py"


def volume_demo_errors(stdout):
    """{label: largest |f - 1/2|} from the report lines of volume_demo.py."""
    errors = {}
    for line in stdout.splitlines():
        if line.startswith("volume_demo: ") and "error |f - 0.5| max" in line:
            label = line.split(":")[1].strip()
            errors[label] = float(line.split("max ")[1].split()[0])
    return errors


def assert_small_and_large_errors_in_each_part(image, height, width, parts):
    """Each of `parts` side-by-side surfaces shows blue (small errors) and green to red (large ones)."""
    rgb = image_pixels(image)[:, :3].reshape(height, width, 3)
    blue = (rgb[:, :, 2] > rgb[:, :, 0] + 0.15) & (rgb[:, :, 2] > rgb[:, :, 1])
    warm = rgb[:, :, 0] > rgb[:, :, 2] + 0.25  # yellow to red: large errors
    green = (rgb[:, :, 1] > rgb[:, :, 0] + 0.15) & (rgb[:, :, 1] > rgb[:, :, 2] + 0.15)
    step = width // parts
    for part in range(parts):
        columns = slice(part * step, (part + 1) * step)
        assert blue[:, columns].mean() > 0.02 and warm[:, columns].mean() + green[:, columns].mean() > 0.01, \
            (part, blue[:, columns].mean(), warm[:, columns].mean(), green[:, columns].mean())


def test_volume_demo_colours_the_marschner_lobb_surface_by_error(addon, tmp_path):
    stdout = run_demo(VOLUME_DEMO, addon, tmp_path, "--samples", "2", "--resolution", "400", "200")
    assert (tmp_path / "volume_demo.blend").is_file()
    # The report lines: both models; the spline's largest error is the thesis' 0.088 (Figure 8.1).
    errors = volume_demo_errors(stdout)
    assert set(errors) == {"Trilinear", "Super Spline"}, stdout
    assert errors["Super Spline"] == pytest.approx(0.088, rel=0.1), errors  # measured 0.0840
    assert 0.06 < errors["Trilinear"] < 0.1, errors  # measured 0.0844
    assert_small_and_large_errors_in_each_part(tmp_path / "volume_demo.png", 200, 400, 2)


def test_volume_demo_figure_8_8_shows_the_other_three_models(addon, tmp_path):
    stdout = run_demo(VOLUME_DEMO, addon, tmp_path, "--figure", "8.8", "--samples", "2", "--resolution", "600", "200")
    assert (tmp_path / "volume_models_demo.blend").is_file()
    # The same maxima as tests/python/test_volume.py's table (float32 vertices here): the Freudenthal model's
    # direction-dependent artefacts are its largest errors.
    assert volume_demo_errors(stdout) == pytest.approx(
        {"Linear on Type-6": 0.0844, "Quadratic C0 (Freudenthal)": 0.1606, "Triquadratic B-Spline": 0.0841},
        rel=0.01), stdout
    assert_small_and_large_errors_in_each_part(tmp_path / "volume_models_demo.png", 200, 600, 3)


VOLUME_OBJECT_DEMO = REPO / "blend_examples" / "volume_object_demo.py"


def test_volume_object_demo_shows_the_volume_beside_its_isosurface(addon, tmp_path):
    run_demo(VOLUME_OBJECT_DEMO, addon, tmp_path, "--samples", "4", "--resolution", "400", "200")
    assert (tmp_path / "volume_object_demo.blend").is_file() and (tmp_path / "neghip.vdb").is_file()
    rgb = image_pixels(tmp_path / "volume_object_demo.png")[:, :3].reshape(200, 400, 3)
    background = rgb[:10, :10].reshape(-1, 3).mean(axis=0)
    # Left: the Volume object absorbs the world's light (grey, darker than the background); right: the
    # iso-surface's warm material. Neither shows on the other side.
    dark = (rgb.sum(axis=2) < background.sum() - 0.15) & (np.abs(rgb[:, :, 0] - rgb[:, :, 2]) < 0.05)
    warm = rgb[:, :, 0] > rgb[:, :, 2] + 0.1
    assert dark[:, :200].mean() > 0.05 and dark[:, 200:].mean() < 0.01, (dark[:, :200].mean(), dark[:, 200:].mean())
    assert warm[:, 200:].mean() > 0.05 and warm[:, :200].mean() < 0.01, (warm[:, 200:].mean(), warm[:, :200].mean())


HATCHING_DEMO = REPO / "blend_examples" / "hatching_demo.py"


def run_hatching_demo(addon, out, *options):
    # Workbench renders Grease Pencil through OpenGL: a window system is needed (Xvfb).
    xvfb = shutil.which("xvfb-run")
    assert xvfb, "xvfb-run not found: the hatching demo renders with OpenGL (apt-get install xvfb)"
    command = [xvfb, "-a", bpy.app.binary_path, "--background", "--factory-startup", "--python-exit-code", "1",
               "--python", str(HATCHING_DEMO), "--", "--addon", str(addon.zip), "--out", str(out),
               "--resolution", "400", "225", *options]
    process = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert process.returncode == 0, process.stdout[-3000:] + process.stderr[-3000:]


def test_hatching_demo_draws_ink_on_white(addon, tmp_path):
    run_hatching_demo(addon, tmp_path)
    assert (tmp_path / "hatching_demo_lineart.blend").is_file()
    # Blender's Line Art modifier on the same scene: contours only, less ink than the hatching.
    line_art = np.mean(image_pixels(tmp_path / "hatching_demo_lineart.png")[:, 0] < 0.5)
    grey = image_pixels(tmp_path / "hatching_demo.png")[:, 0]
    ink, paper = np.mean(grey < 0.5), np.mean(grey > 0.9)
    assert 0.01 < ink < 0.3 and paper > 0.6, (ink, paper)
    assert 0.002 < line_art < ink, (line_art, ink)
    # Both models are drawn: ink in the left and in the right half of the picture.
    image = grey.reshape(225, 400)  # Blender's images start at the bottom row
    assert np.mean(image[:, :200] < 0.5) > 0.005 and np.mean(image[:, 200:] < 0.5) > 0.005


def test_hatching_demo_without_cross_hatches(addon, tmp_path):
    """--no-cross: the same tone from the hatches alone (the tone-calibrated lines carry all of it), no comparison."""
    run_hatching_demo(addon, tmp_path, "--no-cross")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["hatching_demo_no_cross.png"]
    grey = image_pixels(tmp_path / "hatching_demo_no_cross.png")[:, 0]
    assert 0.01 < np.mean(grey < 0.5) < 0.3 and np.mean(grey > 0.9) > 0.6


FEATURES_DEMO = REPO / "blend_examples" / "feature_lines_demo.py"


def test_feature_lines_demo_renders_patches_and_lines(addon, tmp_path):
    run_demo(FEATURES_DEMO, addon, tmp_path, "--samples", "2", "--resolution", "450", "210")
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
