"""Line art, approach 1: surfvol.curvature_lines, surfvol.hatch, SVG/PDF, the hatch CLI."""
import json
import re
import subprocess
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import surfvol
from rendered_ink import box_blur, rendered_ink
from surfaces import torus

SVG = "{http://www.w3.org/2000/svg}"


@pytest.fixture(scope="module")
def torus_lines():
    pts, tris, nrm, _, _ = torus(1.0, 0.4, 120, 48)
    c = surfvol.curvature(pts, tris, nrm)
    return pts, tris, surfvol.curvature_lines(pts, tris, c)


def test_lines_of_curvature_on_a_torus_follow_meridians_and_parallels(torus_lines):
    pts, tris, lines = torus_lines
    assert len(lines) > 50
    p, off, fam = lines.points, lines.offsets, lines.family
    assert p.shape == (off[-1], 3) and fam.shape == (len(lines),) and set(np.unique(fam)) == {0, 1}
    u = np.arctan2(p[:, 1], p[:, 0])
    v = np.arctan2(p[:, 2], np.hypot(p[:, 0], p[:, 1]) - 1.0)
    for i in range(len(lines)):
        a = (u if fam[i] == 0 else v)[off[i]:off[i + 1]]
        a = np.unwrap(a)
        assert np.ptp(a) < np.radians(4), (i, fam[i], np.degrees(np.ptp(a)))
    assert np.all(lines.arc[lines.seed_points] == 0)


def test_hatch_svg_and_pdf(torus_lines, tmp_path):
    pts, tris, lines = torus_lines
    d = surfvol.hatch(pts, tris, lines, width=640, height=480)
    assert len(d) > 20 and d.points.shape == (d.offsets[-1], 2) and d.points3d.shape == (d.offsets[-1], 3)
    assert np.all((d.points >= 0) & (d.points < [640, 480]))
    assert set(np.unique(d.layers)) <= {0, 1, 2}
    assert np.all(d.widths > 0)
    d.write_svg(str(tmp_path / "a.svg"))
    root = ET.parse(tmp_path / "a.svg").getroot()
    groups = {g.get("id"): g for g in root.iter(SVG + "g")}
    assert set(groups) == {"silhouettes", "hatches", "cross_hatches", "feature_lines"}
    for layer, name in enumerate(["silhouettes", "hatches", "cross_hatches", "feature_lines"]):
        assert len(groups[name].findall(SVG + "path")) == int(np.sum(d.layers == layer))
    pdf = d.pdf()
    assert pdf.startswith(b"%PDF-1.4")
    xref = int(re.search(rb"startxref\n(\d+)", pdf).group(1))
    assert pdf[xref:xref + 4] == b"xref"
    offsets = [int(x) for x in re.findall(rb"(\d{10}) 00000 n", pdf)]
    assert len(offsets) == 4
    for k, off in enumerate(offsets, 1):
        assert pdf[off:].startswith(f"{k} 0 obj".encode())
    assert pdf.count(b"\nS\n") == len(d)


def test_project_points_is_the_drawing_camera(torus_lines):
    """surfvol.project_points maps the drawing's 3D points onto its pixel positions and depths, and the target
    onto the image centre at the eye distance."""
    pts, tris, lines = torus_lines
    camera = surfvol.frame_camera(pts, tris, width=640, height=480)
    d = surfvol.hatch(pts, tris, lines, **camera)
    projected = surfvol.project_points(d.points3d, **camera)
    assert np.allclose(projected[:, :2], d.points, atol=1e-9) and np.allclose(projected[:, 2], d.depth, atol=1e-9)
    centre = surfvol.project_points(np.array([camera["target"]]), **camera)[0]
    assert np.allclose(centre, [320, 240, np.linalg.norm(np.subtract(camera["eye"], camera["target"]))])
    with pytest.raises(surfvol.InvalidInput):
        surfvol.project_points(pts, **{**camera, "eye": camera["target"]})


def test_darker_light_draws_more(torus_lines):
    pts, tris, lines = torus_lines
    lengths = []
    for ambient in (0.0, 0.5, 0.9):
        d = surfvol.hatch(pts, tris, lines, ambient=ambient, silhouette_band=0, silhouettes=False)
        seg = np.diff(d.points, axis=0)
        keep = np.ones(len(seg), bool)
        keep[d.offsets[1:-1] - 1] = False  # no segments between strokes
        lengths.append(np.linalg.norm(seg[keep], axis=1).sum())
    assert lengths[0] > lengths[1] > lengths[2]


def test_bad_input(torus_lines):
    pts, tris, lines = torus_lines
    with pytest.raises(surfvol.InvalidInput):
        surfvol.curvature_lines(pts, tris, separation=-1)
    with pytest.raises(surfvol.InvalidInput):
        surfvol.hatch(pts, tris, lines, eye=(0, 0, 0), target=(0, 0, 0))
    with pytest.raises(surfvol.InvalidInput):
        surfvol.hatch(pts, tris, lines, highlight=1.5)
    with pytest.raises(surfvol.Cancelled):
        surfvol.curvature_lines(pts, tris, progress=lambda f: False)
    cam = surfvol.frame_camera(pts, tris, orthographic=True)
    assert cam["orthographic"] and cam["ortho_height"] > 0


def test_cli_hatch(cli, meshes, tmp_path):
    out = tmp_path / "fandisk.svg"
    p = subprocess.run([cli, "hatch", str(meshes / "fandisk.off"), "-o", str(out), "--json"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    r = json.loads(p.stdout)
    assert r["command"] == "hatch" and r["format"] == "svg"
    strokes = r["strokes"]
    assert strokes["silhouettes"] > 0 and strokes["hatches"] > 0
    paths = ET.parse(out).getroot().findall(f".//{SVG}path")
    assert len(paths) == strokes["silhouettes"] + strokes["hatches"] + strokes["cross_hatches"]
    assert strokes["feature_lines"] == 0
    pdf = tmp_path / "fandisk.pdf"
    p = subprocess.run([cli, "hatch", str(meshes / "fandisk.off"), "-o", str(pdf), "--ortho", "--view", "0,-1,0.3",
                        "--light", "1,0,1", "--no-cross", "--features", "--json"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    r = json.loads(p.stdout)
    assert r["strokes"]["feature_lines"] > 10 and r["strokes"]["cross_hatches"] == 0
    assert pdf.read_bytes().startswith(b"%PDF-1.4")
    for bad in (["-o", str(tmp_path / "x.png")], ["-o", str(out), "--eye", "1,2"], []):
        p = subprocess.run([cli, "hatch", str(meshes / "fandisk.off"), *bad], capture_output=True, text=True)
        assert p.returncode == 2, (bad, p.stderr)
    p = subprocess.run([cli, "hatch", str(tmp_path / "missing.off"), "-o", str(out)], capture_output=True, text=True)
    assert p.returncode == 1


def test_pdf_renders_with_pdftoppm(torus_lines, tmp_path):
    """The PDF opens in poppler (tools/setup.sh installs poppler-utils) and shows ink where the strokes are."""
    pts, tris, lines = torus_lines
    d = surfvol.hatch(pts, tris, lines, width=320, height=240)
    ink = rendered_ink(d, tmp_path) > 0.5
    assert 0.005 < ink.mean() < 0.3
    # Ink only inside the strokes' bounding box (plus a pixel of width).
    rows, cols = np.nonzero(ink)
    lo, hi = d.points.min(axis=0), d.points.max(axis=0)
    assert cols.min() >= lo[0] - 3 and cols.max() <= hi[0] + 3 and rows.min() >= lo[1] - 3 and rows.max() <= hi[1] + 3


def test_frame_buffer_and_silhouettes_of_a_torus_from_above(torus_lines):
    pts, tris, _ = torus_lines
    fb = surfvol.frame_buffer(pts, tris, eye=(0, 0, 5), target=(0, 0, 0), up=(0, 1, 0), orthographic=True,
                              ortho_height=3, width=300, height=300)
    assert fb.depth.shape == (300, 300) and fb.normal.shape == (300, 300, 3) and fb.dir1.shape == (300, 300, 2)
    inside = fb.triangle >= 0
    assert np.all(np.isinf(fb.depth[~inside])) and np.all(fb.grey[~inside] == 1)
    y, x = np.mgrid[0:300, 0:300] + 0.5
    radius = np.hypot(x - 150, y - 150)
    assert np.all(inside[(radius > 62) & (radius < 138)]) and not inside[(radius < 58) | (radius > 142)].any()
    points, offsets = surfvol.silhouette_contours(fb)
    assert len(offsets) == 3  # outer and inner circle
    r = np.hypot(points[:, 0] - 150, points[:, 1] - 150)
    assert sorted(np.round([r[offsets[0]:offsets[1]].mean(), r[offsets[1]:offsets[2]].mean()])) == [60, 140]


def test_blurred_ink_follows_the_target_tone(tmp_path):
    """Approach 1 maps tone to drawn length with the width calibrated by the lines' screen spacing: the blurred
    ink of the rendered PDF matches the darkness of the frame buffer's shading (the issue: mean absolute error
    at most 0.1) and correlates with it (docs/lineart.md, "Tone")."""
    pts, tris, nrm, _, _ = torus(1.0, 0.4, 160, 64)
    c = surfvol.curvature(pts, tris, nrm)
    light, w, h = (1, -0.5, 1.5), 480, 360
    lines = surfvol.curvature_lines(pts, tris, c, separation=0.02 * 3.55 / 2)
    d = surfvol.hatch(pts, tris, lines, width=w, height=h, light=light, silhouettes=False, silhouette_band=0,
                      highlight=0.0, cross_threshold=0.5)
    ink = rendered_ink(d, tmp_path)
    fb = surfvol.frame_buffer(pts, tris, c, width=w, height=h, light=light)
    interior = box_blur((fb.triangle >= 0).astype(float), 6) > 0.999
    blurred, target = box_blur(ink, 6)[interior], 1 - fb.grey[interior]
    assert interior.sum() > 10000
    correlation = np.corrcoef(blurred, target)[0, 1]
    error = np.abs(blurred - target).mean()
    print(f"correlation {correlation:.3f}, mean absolute error {error:.3f}")
    assert correlation > 0.8
    assert error <= 0.1
