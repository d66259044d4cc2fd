"""Renders the images of docs/volume.md with the surfvol module.

Usage: SURFVOL_BUILD=build/host /usr/bin/python3 tools/volume_doc_images.py [../shared/data]
Writes docs/images/volume_*.png (zlib-compressed PNGs; the module's own PNG
writer stores its data uncompressed), and with matplotlib the wireframes of
the two meshes of one iso-surface (volume_meshes.png).
"""
import os
import pathlib
import struct
import sys
import zlib

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(pathlib.Path(os.environ.get("SURFVOL_BUILD", ROOT / "build" / "host")).resolve() / "python"))
import surfvol  # noqa: E402

DATA = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ROOT.parent / "shared" / "data")
OUT = ROOT / "docs" / "images"


def save_png(path, linear_rgb):
    """8-bit sRGB PNG, deflate level 9."""
    c = np.clip(linear_rgb, 0, 1)
    srgb = np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1 / 2.4) - 0.055)
    img = np.round(255 * srgb).astype(np.uint8)
    h, w, _ = img.shape
    raw = b"".join(b"\x00" + img[y].tobytes() for y in range(h))

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    png += chunk(b"sRGB", b"\x00") + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    path.write_bytes(png)


def default_view(s):
    lo, hi = np.array(s.domain_min), np.array(s.domain_max)
    centre = (lo + hi) / 2
    k = 1.4 * np.linalg.norm(hi - lo) / np.sqrt(4.25)
    return tuple(centre + k * np.array([1.0, -1.5, 1.0])), tuple(centre)


def marschner_lobb(n):
    h = 2.0 / n
    x = -1 + h / 2 + h * np.arange(n)  # n samples, cube-centred, covering [-1, 1]
    Z, Y, X = np.meshgrid(x, x, x, indexing="ij")
    r = np.sqrt(X * X + Y * Y)
    f = (1 - np.sin(np.pi * Z / 2) + 0.25 * (1 + np.cos(2 * np.pi * 6 * np.cos(np.pi * r / 2)))) / 2.5
    return surfvol.Volume(f, spacing=(h, h, h), origin=(x[0],) * 3)


def draw_mesh(axes, mesh, view, title):
    """A mesh with flat grey faces and thin edges, orthographic along `view`, back to front."""
    from matplotlib.collections import PolyCollection
    view = np.asarray(view, float) / np.linalg.norm(view)
    right = np.cross(view, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, view)
    corners = mesh.vertices[mesh.triangles]  # (m, 3, 3)
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    normals /= np.linalg.norm(normals, axis=1)[:, None] + 1e-300
    order = np.argsort(corners.mean(axis=1) @ view)[::-1]  # farthest first
    flat = corners[order] @ np.stack([right, up], axis=1)
    tone = np.clip(0.25 + 0.75 * np.abs(normals[order] @ view), 0, 1)
    axes.add_collection(PolyCollection(flat, facecolors=np.repeat(tone[:, None], 3, axis=1), edgecolors="k",
                                       linewidths=0.15))
    axes.autoscale()
    axes.set_aspect("equal")
    axes.set_axis_off()
    axes.set_title(f"{title}: {len(mesh.triangles):,} triangles", fontsize=9)


def mesh_figure(path):
    """Part of the Marschner-Lobb iso-surface from 41^3 samples, meshed on the type-6 partition and on the
    Kuhn split of the cubes (volume.md, "A coarser mesh of the super spline")."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    s = surfvol.super_spline(marschner_lobb(41), boundary="clamp")
    figure, panels = plt.subplots(1, 2, figsize=(8, 4.2), dpi=120)
    for axes, kuhn, title in zip(panels, (False, True), ("type-6 partition", "Kuhn split")):
        mesh = surfvol.isosurface(s, 0.5, kuhn=kuhn)
        # The central dome: triangles in the box |x|, |y| < 0.22, |z - 0.25| < 0.3.
        keep = np.all(np.abs(mesh.vertices[mesh.triangles] - [0.0, 0.0, 0.25]) < [0.22, 0.22, 0.3], axis=(1, 2))
        part = type("Part", (), {"vertices": mesh.vertices, "triangles": mesh.triangles[keep]})
        draw_mesh(axes, part, (1.0, -1.5, 1.0), title)
    figure.tight_layout()
    figure.savefig(path)
    print(f"{path.name}: the two meshes of Marschner-Lobb 41^3, iso 0.5")


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    jobs = [("volume_marschner_lobb_41.png", marschner_lobb(41), 0.5),
            ("volume_neghip.png", surfvol.read_volume(str(DATA / "volumes" / "neghip.nrrd")), 64.5),
            ("volume_ironprot.png", surfvol.read_volume(str(DATA / "volumes" / "ironProt.nrrd")), 128.5),
            ("volume_hydrogen.png", surfvol.read_volume(str(DATA / "volumes" / "hydrogen.nrrd")), 0.05)]
    for name, volume, iso in jobs:
        s = surfvol.super_spline(volume, boundary="clamp")
        eye, target = default_view(s)
        img = surfvol.Raycaster(s).render(iso, eye=eye, target=target, up=(0, 0, 1), fov=35, width=384, height=384)
        save_png(OUT / name, img.rgb)
        print(f"{name}: iso {iso}, {img.hits} pixels hit")
    mesh_figure(OUT / "volume_meshes.png")


if __name__ == "__main__":
    main()
