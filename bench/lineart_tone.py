"""Tone fidelity of line-art approach 1 (docs/lineart.md, "Tone"): the blurred ink of the rendered PDF against the
target darkness 1 - grey of the frame buffer, for line densities 1, 2, 3 on a torus, with the tone-calibrated stroke
width (the default, stroke_width 0) and with the fixed width 1 pixel.

    SURFVOL_BUILD=build/host /usr/bin/python3 bench/lineart_tone.py      (needs pdftoppm, poppler-utils)
"""
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(os.environ.get("SURFVOL_BUILD", ROOT / "build" / "host")) / "python"))
sys.path.insert(0, str(ROOT / "tests" / "python"))
import surfvol  # noqa: E402
from surfaces import torus  # noqa: E402
from rendered_ink import box_blur, rendered_ink  # noqa: E402

W, H, BLUR, LIGHT = 640, 480, 8, (1, -0.5, 1.5)


def main():
    pts, tris, _, _, _ = torus(1.0, 0.4, 240, 96)
    c = surfvol.curvature(pts, tris)
    fb = surfvol.frame_buffer(pts, tris, c, width=W, height=H, light=LIGHT)
    interior = box_blur((fb.triangle >= 0).astype(float), BLUR) > 0.999
    target = (1 - fb.grey)[interior]
    diagonal = float(np.linalg.norm(pts.max(0) - pts.min(0)))
    print(f"torus 240x96, {W}x{H}, box blur radius {BLUR}, {interior.sum()} interior pixels, mean target {target.mean():.3f}")
    print("| density | lines | stroke width | mean ink | MAE | correlation |")
    print("|---:|---:|---|---:|---:|---:|")
    with tempfile.TemporaryDirectory() as directory:
        for density in (1, 2, 3):
            lines = surfvol.curvature_lines(pts, tris, c, separation=0.02 * diagonal / density)
            for stroke_width in (0.0, 1.0):
                drawing = surfvol.hatch(pts, tris, lines, width=W, height=H, light=LIGHT, silhouettes=False,
                                        silhouette_band=0, highlight=0.0, cross_threshold=0.5,
                                        stroke_width=stroke_width)
                ink = box_blur(rendered_ink(drawing, Path(directory)), BLUR)[interior]
                label = "calibrated" if stroke_width == 0 else f"{stroke_width:g} px"
                print(f"| {density} | {len(lines)} | {label} | {ink.mean():.3f} | {np.abs(ink - target).mean():.3f} | "
                      f"{np.corrcoef(ink, target)[0, 1]:.3f} |")


main()
