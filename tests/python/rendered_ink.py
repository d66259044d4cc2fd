"""Ink of a surfvol.Drawing as printed: its PDF rendered by poppler's pdftoppm, and a box blur to compare the
ink with a grey tone (tests/python/test_lineart.py, test_fishbone.py, bench/lineart_tone.py)."""
import re
import shutil
import subprocess

import numpy as np


def rendered_ink(drawing, directory):
    """(height, width) ink in [0, 1] (1 black) of the drawing's PDF rendered at 72 dpi, one pixel per unit."""
    pdftoppm = shutil.which("pdftoppm")
    assert pdftoppm, "pdftoppm missing: apt-get install poppler-utils (tools/setup.sh)"
    (directory / "ink.pdf").write_bytes(drawing.pdf())
    p = subprocess.run([pdftoppm, "-gray", "-r", "72", str(directory / "ink.pdf"), str(directory / "ink")],
                       capture_output=True, text=True)
    assert p.returncode == 0 and p.stderr == "", p.stderr
    data = (directory / "ink-1.pgm").read_bytes()
    # Binary PGM: "P5\n<w> <h>\n255\n" then the pixels.
    header = re.match(rb"P5\s+(\d+)\s+(\d+)\s+255\s", data)
    w, h = int(header.group(1)), int(header.group(2))
    assert (w, h) == (drawing.width, drawing.height)
    return 1 - np.frombuffer(data[header.end():], np.uint8).reshape(h, w) / 255.0


def box_blur(image, r):
    """Mean over (2r+1)^2 windows (edges clamped), via cumulative sums."""
    padded = np.pad(image, r + 1, mode="edge").cumsum(0).cumsum(1)
    w = 2 * r + 1
    return (padded[w:, w:] - padded[:-w, w:] - padded[w:, :-w] + padded[:-w, :-w])[:image.shape[0], :image.shape[1]] / w**2
