"""Line art, approach 2: surfvol.fishbone_hatching (thesis 3.5.2), its SVG/PDF and `surfvol hatch --approach fishbone`."""
import json
import subprocess
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import surfvol
from rendered_ink import box_blur, rendered_ink
from surfaces import torus

SVG = "{http://www.w3.org/2000/svg}"


@pytest.fixture(scope="module")
def torus_mesh():
    pts, tris, nrm, _, _ = torus(1.0, 0.4, 160, 64)
    return pts, tris, surfvol.curvature(pts, tris, nrm)


def _mean_radial_cosine(d, strokes, centre=150):
    """Mean |cos| between the edges of the strokes and the direction from the image centre (a torus from above)."""
    cosines = []
    for k in strokes:
        p = d.points[d.offsets[k]:d.offsets[k + 1]]
        e = np.diff(p, axis=0)
        r = 0.5 * (p[1:] + p[:-1]) - centre
        cosines.append(np.abs((e * r).sum(1)) / (np.linalg.norm(e, axis=1) * np.linalg.norm(r, axis=1)))
    return np.mean(np.concatenate(cosines))


def test_fishbone_on_a_torus_from_above(torus_mesh):
    pts, tris, c = torus_mesh
    camera = dict(eye=(0, 0, 5), target=(0, 0, 0), up=(0, 1, 0), orthographic=True, ortho_height=3, width=300,
                  height=300)
    d, info = surfvol.fishbone_hatching(pts, tris, c, **camera)
    assert info["regions"] >= 1 and info["labels"].shape == (300, 300)
    hatches = d.layers == 1
    assert hatches.sum() == info["rib_counts"].sum() > 50
    assert np.all(d.bands[hatches] == 4.0) and np.all(d.bands[~hatches] == 0)
    # Seen from above the max-curvature lines are radial: every rib edge points away from the centre.
    assert _mean_radial_cosine(d, np.flatnonzero(hatches)) > np.cos(np.radians(5))
    # Points3d lie on the torus.
    q = d.points3d
    assert np.abs(np.hypot(np.hypot(q[:, 0], q[:, 1]) - 1, q[:, 2]) - 0.4).max() < 0.01
    root = ET.fromstring(d.svg())
    assert len(root.find(f"{SVG}g[@id='hatches']").findall(f"{SVG}path[@stroke='#ffffff']")) == hatches.sum()


def test_rendered_ink_matches_the_clamped_tone(torus_mesh, tmp_path):
    """The thesis' tone mapping: blurred ink of the rendered PDF against 1 - clamp(c, c_min, c_max)."""
    pts, tris, c = torus_mesh
    w, h, light = 480, 360, (1, -0.5, 1.5)
    c_min, c_max = 0.2, 0.9
    d, info = surfvol.fishbone_hatching(pts, tris, c, width=w, height=h, light=light, c_min=c_min, c_max=c_max,
                                        silhouettes=False, cross_hatching=False)
    ink = rendered_ink(d, tmp_path)
    fb = surfvol.frame_buffer(pts, tris, c, width=w, height=h, light=light)
    interior = box_blur((info["labels"] >= 0).astype(float), 8) > 0.999
    assert interior.sum() > 10000
    blurred, target = box_blur(ink, 8)[interior], 1 - np.clip(fb.grey[interior], c_min, c_max)
    error = np.abs(blurred - target).mean()
    print(f"mean absolute error {error:.3f}")
    assert error < 0.1


def test_bit_reversed_order_and_bad_input(torus_mesh):
    assert list(surfvol.bit_reversed_order(8)) == [0, 4, 2, 6, 1, 5, 3, 7]
    assert sorted(surfvol.bit_reversed_order(100)) == list(range(100))
    pts, tris, c = torus_mesh
    for bad in (dict(w=0), dict(c_min=0.9, c_max=0.5), dict(h=float("nan")), dict(start_points=[[1, 2, 3]])):
        with pytest.raises(surfvol.InvalidInput):
            surfvol.fishbone_hatching(pts, tris, c, width=64, height=48, **bad)
    d, info = surfvol.fishbone_hatching(pts, tris, c, width=300, height=300, start_points=[[150, 150]])
    assert len(d) > 0


def test_regions_end_at_creases_of_the_fandisk(meshes):
    """Crease-aware segmentation: crease patches (default 30 degrees) or the feature graph's patches."""
    v, t = surfvol.read_mesh(str(meshes / "fandisk.off"))
    c = surfvol.curvature(v, t)
    _, plain = surfvol.fishbone_hatching(v, t, c, crease_degrees=None)
    assert plain["regions"] == 1
    d, split = surfvol.fishbone_hatching(v, t, c)
    assert split["regions"] >= 5 and len(split["rib_counts"]) == split["regions"]
    patches = surfvol.crease_patches(v, t, 30)
    assert patches.shape == (len(t),) and patches.min() == 0
    # Every region lies on one crease patch (pixels of a region show triangles of one patch).
    fb = surfvol.frame_buffer(v, t, c)
    labels = split["labels"]
    for r in range(split["regions"]):
        assert len(np.unique(patches[fb.triangle[labels == r]])) == 1, r
    # The feature lines of thesis 3.4 (their graph's patches) split it as well.
    features = surfvol.feature_lines_from_curvature(v, t)
    _, by_features = surfvol.fishbone_hatching(v, t, c, face_patches=features["face_patch"])
    assert by_features["regions"] >= 5
    with pytest.raises(surfvol.InvalidInput):
        surfvol.fishbone_hatching(v, t, c, face_patches=np.zeros(5, int))
    with pytest.raises(surfvol.InvalidInput):
        surfvol.crease_patches(v, t, -1)


def test_cli_hatch_fishbone(cli, meshes, tmp_path):
    out = tmp_path / "fandisk.svg"
    p = subprocess.run([cli, "hatch", str(meshes / "fandisk.off"), "-o", str(out), "--approach", "fishbone",
                        "--c-min", "0.4", "--json"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    r = json.loads(p.stdout)
    assert r["approach"] == "fishbone" and r["regions"] >= 1 and "lines" not in r
    s = r["strokes"]
    assert s["hatches"] > 50 and s["silhouettes"] > 0 and s["cross_hatches"] > 0
    white = ET.parse(out).getroot().findall(f".//{SVG}path[@stroke='#ffffff']")
    assert len(white) == s["hatches"]
    assert r["regions"] >= 5  # crease patches at 30 degrees by default
    p = subprocess.run([cli, "hatch", str(meshes / "fandisk.off"), "-o", str(out), "--approach", "fishbone",
                        "--crease-degrees", "0", "--filter", "median", "--json"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["regions"] == 1
    for bad in (["--approach", "lic"], ["--approach", "fishbone", "--features"],
                ["--approach", "fishbone", "--filter", "box"]):
        p = subprocess.run([cli, "hatch", str(meshes / "fandisk.off"), "-o", str(out), *bad], capture_output=True,
                           text=True)
        assert p.returncode == 2, (bad, p.stderr)
    p = subprocess.run([cli, "hatch", str(meshes / "fandisk.off"), "-o", str(out), "--approach", "fishbone",
                        "--c-min", "0.95"], capture_output=True, text=True)
    assert p.returncode == 1 and "c_min" in p.stderr


def test_frame_buffer_filter_options(torus_mesh):
    pts, tris, c = torus_mesh
    kw = dict(eye=(0, 0, 5), target=(0, 0, 0), up=(0, 1, 0), orthographic=True, ortho_height=3, width=200, height=200)
    raw = surfvol.frame_buffer(pts, tris, c, filter="none", **kw)
    default = surfvol.frame_buffer(pts, tris, c, **kw)
    median = surfvol.frame_buffer(pts, tris, c, filter="median", **kw)
    fg = raw.triangle >= 0
    assert np.array_equal(fg, default.triangle >= 0) and np.all(default.grey[~fg] == 1)
    # Mild on a clean field: directions within 2 degrees, grey within 0.02 (mean).
    for f in (default, median):
        cos = np.abs((f.dir1[fg] * raw.dir1[fg]).sum(-1))
        assert np.degrees(np.arccos(np.minimum(cos, 1))).mean() < 2
        assert np.abs(f.grey[fg] - raw.grey[fg]).mean() < 0.02
    assert not np.array_equal(default.grey, raw.grey)
    assert raw.anisotropy.shape == (200, 200) and raw.anisotropy[fg].min() > 0.2  # a torus has no umbilics
    with pytest.raises(surfvol.InvalidInput):
        surfvol.frame_buffer(pts, tris, c, filter="box", **kw)
    with pytest.raises(surfvol.InvalidInput):
        surfvol.fishbone_hatching(pts, tris, c, filter_radius=0, **kw)


def test_synthetic_fields_on_a_plane():
    """A flat square (umbilic: k1 = k2 = 0) gets hatched only with synthetic (Coons) fields."""
    n = 40
    x, y = np.meshgrid(np.linspace(-1, 1, n + 1), np.linspace(-0.6, 0.6, n + 1))
    pts = np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)])
    idx = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
    a, b, c_, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, :-1].ravel(), idx[1:, 1:].ravel()
    tris = np.concatenate([np.column_stack([a, b, d]), np.column_stack([a, d, c_])]).astype(np.int32)
    kw = dict(eye=(0, 0, 5), target=(0, 0, 0), up=(0, 1, 0), orthographic=True, ortho_height=1.6, width=300,
              height=200, light=(0.3, 0.2, 1), c_max=0.95, crease_degrees=None)
    d, info = surfvol.fishbone_hatching(pts, tris, synthetic_fields=True, **kw)
    assert info["regions"] == 1 and info["synthetic"].tolist() == [True]
    ribs = d.layers == 1
    assert ribs.sum() > 20
    # The plane is wider than high: ribs run along x, straight.
    for k in np.flatnonzero(ribs):
        e = np.diff(d.points[d.offsets[k]:d.offsets[k + 1]], axis=0)
        assert np.all(np.abs(e[:, 1]) < 0.05 * np.abs(e[:, 0])), k


def test_key_ribs_and_blended_ribs(torus_mesh):
    """Seen from above the torus's ribs are radial; blended between key ribs every 8 samples they stay radial."""
    pts, tris, c = torus_mesh
    camera = dict(eye=(0, 0, 5), target=(0, 0, 0), up=(0, 1, 0), orthographic=True, ortho_height=3, width=300,
                  height=300, cross_hatching=False)
    traced, _ = surfvol.fishbone_hatching(pts, tris, c, **camera)
    d, info = surfvol.fishbone_hatching(pts, tris, c, key_rib_every=8, **camera)
    ribs = np.flatnonzero(d.layers == 1)
    assert abs(len(ribs) - (traced.layers == 1).sum()) <= 0.05 * len(ribs) + 2
    assert _mean_radial_cosine(d, ribs) > np.cos(np.radians(5))
    with pytest.raises(surfvol.InvalidInput):
        surfvol.fishbone_hatching(pts, tris, c, key_points=[[np.nan, 1]], width=64, height=48)


def test_drawn_boundaries_split_regions(torus_mesh):
    """A user-drawn boundary (pixels) across the torus seen from above cuts its ring region in two."""
    pts, tris, c = torus_mesh
    camera = dict(eye=(0, 0, 5), target=(0, 0, 0), up=(0, 1, 0), orthographic=True, ortho_height=3, width=300,
                  height=300, cross_hatching=False)
    _, one = surfvol.fishbone_hatching(pts, tris, c, **camera)
    assert one["regions"] == 1
    cut = [np.array([[150, 0], [150, 300]]), np.array([[0, 150.5], [300, 150.5]])]
    _, four = surfvol.fishbone_hatching(pts, tris, c, boundaries=cut, **camera)
    assert four["regions"] == 4
    assert np.all(four["labels"][:, 150] == -1) and np.all(four["labels"][150, :] == -1)
    with pytest.raises(surfvol.InvalidInput):
        surfvol.fishbone_hatching(pts, tris, c, boundaries=[np.array([[0, np.inf], [1, 1]])], **camera)
