"""Pictures of docs/lineart.md, approach 2: the fandisk's fishbone regions without and with crease patches and
the drawing (PDF rendered by pdftoppm), and the drawing with synthetic (Coons-patch) fields on its flat faces.

    SURFVOL_BUILD=build/host /usr/bin/python3 bench/fishbone_figures.py docs/images
"""
import os
import pathlib
import subprocess
import sys
import tempfile

import numpy as np
from PIL import Image

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(pathlib.Path(os.environ.get("SURFVOL_BUILD", ROOT / "build" / "host")) / "python"))
import surfvol  # noqa: E402

W, H = 640, 480


def labels_image(labels):
    """Regions in distinct colours, background white, unlabelled foreground grey."""
    rng = np.random.default_rng(3)
    colours = rng.integers(60, 230, size=(max(labels.max() + 1, 1), 3), dtype=np.uint8)
    out = np.full(labels.shape + (3,), 255, np.uint8)
    out[labels >= 0] = colours[labels[labels >= 0]]
    return Image.fromarray(out)


def drawing_image(drawing):
    with tempfile.TemporaryDirectory() as tmp:
        pdf = pathlib.Path(tmp) / "d.pdf"
        pdf.write_bytes(drawing.pdf())
        subprocess.run(["pdftoppm", "-png", "-r", "72", str(pdf), str(pathlib.Path(tmp) / "d")], check=True)
        return Image.open(pathlib.Path(tmp) / "d-1.png").convert("RGB")


def row(images, path):
    strip = Image.new("RGB", (W * len(images), H), "white")
    for k, image in enumerate(images):
        strip.paste(image.resize((W, H)), (k * W, 0))
    strip.save(path, optimize=True)
    print(path, os.path.getsize(path), "bytes")


def main(out):
    out = pathlib.Path(out)
    v, t = surfvol.read_mesh(str(ROOT.parent / "shared" / "data" / "meshes" / "fandisk.off"))
    c = surfvol.curvature(v, t)
    _, plain = surfvol.fishbone_hatching(v, t, c, width=W, height=H, crease_degrees=None)
    drawing, split = surfvol.fishbone_hatching(v, t, c, width=W, height=H, light=(1, -1, 2))
    print("fandisk regions", plain["regions"], "->", split["regions"])
    row([labels_image(plain["labels"]), labels_image(split["labels"]), drawing_image(drawing)],
        out / "fishbone_fandisk_creases.png")
    # Flat faces are umbilic (k1 = k2 = 0): their directions are arbitrary; synthetic fields hatch them
    # along Coons-patch fields.
    synthetic, info = surfvol.fishbone_hatching(v, t, c, width=W, height=H, light=(1, -1, 2), synthetic_fields=True)
    print("fandisk synthetic", info["regions"], "regions,", int(info["synthetic"].sum()), "with a Coons field")
    row([drawing_image(drawing), drawing_image(synthetic)], out / "fishbone_fandisk_coons.png")

if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "docs/images")
