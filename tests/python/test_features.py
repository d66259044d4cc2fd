"""surfvol.feature_lines and feature_lines_from_region: shapes, dtypes, results, bad input."""
import numpy as np
import pytest

import surfvol

PATH_KEYS = ("nodes", "arcs", "branches", "loops", "isolated_lines")


def grid(w, h):
    x, y = np.meshgrid(np.arange(w, dtype=float), np.arange(h, dtype=float), indexing="xy")
    V = np.stack([x.ravel(), y.ravel(), np.zeros(w * h)], -1)
    i, j = np.meshgrid(np.arange(w - 1), np.arange(h - 1), indexing="xy")
    a = (j * w + i).ravel()
    F = np.concatenate([np.stack([a, a + 1, a + w + 1], -1), np.stack([a, a + w + 1, a + w], -1)])
    return V, F.astype(np.int32)


def ridge(w=50, h=21):
    V, F = grid(w, h)
    values = np.exp(-0.2 * (V[:, 1] - h // 2) ** 2)
    return V, F, values


def check_result(r, n, m):
    assert r["region"].dtype == np.bool_ and r["region"].shape == (n,)
    assert r["lines"].dtype == np.bool_ and r["lines"].shape == (n,)
    for key in ("vertex_class", "vertex_node"):
        assert r[key].dtype == np.int32 and r[key].shape == (n,)
    assert r["face_patch"].dtype == np.int32 and r["face_patch"].shape == (m,)
    assert r["edges"].dtype == np.int32 and r["edges"].ndim == 2 and r["edges"].shape[1] == 2
    for key in PATH_KEYS:
        assert isinstance(r[key], list)
        for p in r[key]:
            assert p.dtype == np.int32 and p.ndim == 1
            assert ((p >= 0) & (p < n)).all()
    assert isinstance(r["num_patches"], int) and isinstance(r["skeleton_steps"], int)
    assert set(np.unique(r["vertex_class"])) <= {0, 1, 2, 3}
    assert (r["lines"] <= r["region"]).all()
    assert (r["face_patch"] < r["num_patches"]).all() and (r["face_patch"] >= -1).all()
    # Line vertices have a class; a classified vertex off the lines can only be
    # a node vertex enclosed by its node (3.4.4: e.g. a center pre-pruning removed).
    assert (r["vertex_class"][r["lines"]] != 0).all()
    assert (r["vertex_class"][~r["lines"]] != 1).all() and (r["vertex_class"][~r["lines"]] != 3).all()


def test_feature_lines_finds_the_ridge():
    V, F, values = ridge()
    r = surfvol.feature_lines(V, F, values, threshold=0.3, threshold_mode="absolute")
    check_result(r, len(V), len(F))
    assert r["region"].sum() == 5 * 50
    rows = np.nonzero(r["lines"])[0] // 50
    cols = np.nonzero(r["lines"])[0] % 50
    assert (rows[(cols >= 2) & (cols < 48)] == 10).all()
    assert r["num_patches"] == 2
    assert r["skeleton_steps"] == 2
    # Edges are pairs of line vertices on mesh edges.
    e = r["edges"]
    assert (e[:, 0] < e[:, 1]).all() and r["lines"][e].all()


def test_percentile_threshold_and_defaults():
    V, F, values = ridge()
    default = surfvol.feature_lines(V, F, values)
    explicit = surfvol.feature_lines(V, F, values, threshold=85.0, threshold_mode="percentile", closing=1, opening=0,
                                     prune_length=4, boundary_complex=False)
    for key in ("region", "lines", "vertex_class", "face_patch", "edges"):
        np.testing.assert_array_equal(default[key], explicit[key])
    high = surfvol.feature_lines(V, F, values, threshold=99.0)
    assert high["region"].sum() < default["region"].sum()


def test_inputs_of_other_dtypes_are_accepted():
    V, F, values = ridge()
    a = surfvol.feature_lines(V, F, values, threshold=0.3, threshold_mode="absolute")
    b = surfvol.feature_lines(V.astype(np.float32), F.astype(np.int64), values.astype(np.float32).tolist(),
                              threshold=0.3, threshold_mode="absolute")
    np.testing.assert_array_equal(a["lines"], b["lines"])


def test_non_finite_values_are_never_marked():
    V, F, values = ridge()
    values[10 * 50 + 20] = np.nan
    values[10 * 50 + 21] = np.inf
    r = surfvol.feature_lines(V, F, values, threshold=0.3, threshold_mode="absolute", closing=0)
    assert not r["region"][10 * 50 + 20] and not r["region"][10 * 50 + 21]


def test_from_region_annulus_is_one_loop():
    V, F = grid(31, 31)
    d = np.hypot(V[:, 0] - 15, V[:, 1] - 15)
    region = (d >= 7) & (d <= 11)
    r = surfvol.feature_lines_from_region(V, F, region)
    check_result(r, len(V), len(F))
    assert len(r["loops"]) == 1 and len(r["nodes"]) == 0
    assert r["num_patches"] == 2
    assert len(r["loops"][0]) > 40
    np.testing.assert_array_equal(r["region"], region)
    # 0/1 integers work as a region too, and the result is the same.
    r2 = surfvol.feature_lines_from_region(V, F, region.astype(np.uint8))
    np.testing.assert_array_equal(r["lines"], r2["lines"])


def test_from_region_y_junction_graph():
    V, F = grid(41, 41)
    region = np.zeros(len(V), bool)
    for k in range(13):
        region[20 * 41 + 20 + k] = True  # +x
        region[(20 + k) * 41 + 20] = True  # +y
        region[(20 - k) * 41 + 20 - k] = True  # -x-y
    r = surfvol.feature_lines_from_region(V, F, region, prune_length=4)
    assert [list(n) for n in r["nodes"]] == [[20 * 41 + 20]]
    assert len(r["branches"]) == 3 and all(len(b) == 13 for b in r["branches"])
    assert r["vertex_class"][20 * 41 + 20] == 2
    assert sorted(r["vertex_class"][[b[-1] for b in r["branches"]]]) == [3, 3, 3]
    # With m = 12 every branch (12 vertices after the node) is short, but the
    # longest line through the node (25 vertices) is not: it stays, as one
    # isolated line, and the third branch goes (smallest indices first).
    r12 = surfvol.feature_lines_from_region(V, F, region, prune_length=12)
    assert r12["lines"].sum() == 25 and len(r12["isolated_lines"]) == 1 and len(r12["nodes"]) == 0
    assert len(r12["isolated_lines"][0]) == 25
    assert surfvol.feature_lines_from_region(V, F, region, prune_length=24)["lines"].sum() == 25
    assert not surfvol.feature_lines_from_region(V, F, region, prune_length=25)["lines"].any()


def test_empty_selection_gives_empty_lines_and_one_patch():
    V, F = grid(10, 10)
    r = surfvol.feature_lines_from_region(V, F, np.zeros(len(V), bool))
    check_result(r, len(V), len(F))
    assert not r["lines"].any() and r["edges"].shape == (0, 2)
    assert r["num_patches"] == 1 and (r["face_patch"] == 0).all()
    assert all(len(r[k]) == 0 for k in PATH_KEYS)


def test_on_a_real_mesh(meshes):
    V, F = surfvol.read_mesh(str(meshes / "fandisk.off"))
    c = surfvol.curvature(V, F)
    r = surfvol.feature_lines(V, F, np.maximum(np.abs(c.k1), np.abs(c.k2)))
    check_result(r, len(V), len(F))
    assert r["num_patches"] > 5 and len(r["arcs"]) > 10


def test_progress_and_cancel():
    V, F, values = ridge()
    seen = []
    surfvol.feature_lines(V, F, values, progress=lambda f: seen.append(f) or True)
    assert seen and seen == sorted(seen) and seen[-1] == 1.0
    with pytest.raises(surfvol.Cancelled):
        surfvol.feature_lines(V, F, values, progress=lambda f: f < 0.5)
    with pytest.raises(surfvol.Cancelled):
        surfvol.feature_lines_from_region(V, F, values > 0.3, progress=lambda f: False)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"threshold_mode": "median"}, "threshold_mode"),
        ({"threshold": 101.0}, "percentile"),
        ({"threshold": -1.0}, "percentile"),
        ({"threshold": np.nan, "threshold_mode": "absolute"}, "finite"),
        ({"closing": -1}, "iterations"),
        ({"opening": -2}, "iterations"),
        ({"prune_length": -1}, "prune"),
    ],
)
def test_bad_options(kwargs, match):
    V, F, values = ridge(10, 10)
    with pytest.raises(surfvol.InvalidInput, match=match):
        surfvol.feature_lines(V, F, values, **kwargs)


def test_bad_inputs():
    V, F, values = ridge(10, 10)
    with pytest.raises(ValueError, match="one value per vertex"):
        surfvol.feature_lines(V, F, values[:-1])
    with pytest.raises(ValueError, match="1-d"):
        surfvol.feature_lines(V, F, np.stack([values, values], 1))
    with pytest.raises(ValueError, match="no finite entry"):
        surfvol.feature_lines(V, F, np.full(len(V), np.nan))
    with pytest.raises(ValueError, match="shape"):
        surfvol.feature_lines(V[:, :2], F, values)
    bad_V = V.copy()
    bad_V[3, 1] = np.nan
    with pytest.raises(ValueError, match="vertex 3"):
        surfvol.feature_lines(bad_V, F, values)
    bad_F = F.copy()
    bad_F[5, 2] = len(V)
    with pytest.raises(ValueError, match="triangle 5"):
        surfvol.feature_lines(V, bad_F, values)
    with pytest.raises(ValueError):
        surfvol.feature_lines(np.zeros((0, 3)), np.zeros((0, 3), np.int32), np.zeros(0))
    with pytest.raises(ValueError, match="region"):
        surfvol.feature_lines_from_region(V, F, np.zeros(len(V) + 1, bool))
    with pytest.raises(ValueError, match="region"):
        surfvol.feature_lines_from_region(V, F, np.zeros((len(V), 2), bool))
    with pytest.raises(TypeError):
        surfvol.feature_lines(V, F, values, 0.3)  # options are keyword-only


def test_non_manifold_mesh_is_an_error_naming_the_vertex():
    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [-1, 0, 0], [-1, -1, 0]], float)
    F = np.array([[0, 1, 2], [0, 3, 4]], np.int32)
    with pytest.raises(surfvol.InvalidInput, match="vertex 0"):
        surfvol.feature_lines(V, F, np.ones(5))
    with pytest.raises(surfvol.InvalidInput, match="vertex 0"):
        surfvol.feature_lines_from_region(V, F, np.ones(5, bool))


# --- feature_lines_from_curvature -------------------------------------------

def box(a=1.0, b=1.0, c=1.0):
    """8 corners (vertex i at bit 0: x, bit 1: y, bit 2: z), two triangles per face."""
    i = np.arange(8)
    V = np.stack([(i & 1) * a, (i >> 1 & 1) * b, (i >> 2 & 1) * c], -1).astype(float)
    F = np.array([[0, 2, 3], [0, 3, 1], [4, 5, 7], [4, 7, 6], [0, 1, 5], [0, 5, 4],
                  [2, 6, 7], [2, 7, 3], [0, 4, 6], [0, 6, 2], [1, 3, 7], [1, 7, 5]], np.int32)
    return V, F


def check_curvature_result(r, n, m):
    check_result(r, n, m)
    assert r["strength"].dtype == np.float64 and r["strength"].shape == (n,)
    assert isinstance(r["refinement_levels"], int) and isinstance(r["refined_vertices"], int)


@pytest.mark.parametrize("size", [(1.0, 1.0, 1.0), (4.0, 1.0, 0.25), (100.0, 300.0, 200.0)])
def test_from_curvature_cube_has_twelve_edges_and_six_patches(size):
    V, F = box(*size)
    r = surfvol.feature_lines_from_curvature(V, F)
    check_curvature_result(r, 8, 12)
    assert r["refinement_levels"] == 3
    # 3 rounds of 1-to-4 subdivision: V + E per round (8 -> 26 -> 98 -> 386).
    assert r["refined_vertices"] == 386
    assert len(r["nodes"]) == 8 and len(r["arcs"]) == 12 and r["num_patches"] == 6
    assert len(r["branches"]) == len(r["loops"]) == len(r["isolated_lines"]) == 0
    # The feature edges are the box edges (corner indices differing in one bit), not the diagonals.
    e = r["edges"]
    assert len(e) == 12 and all(bin(int(a ^ b)).count("1") == 1 for a, b in e)
    assert (r["vertex_class"] == 2).all()
    # Every face is one patch.
    assert sorted(np.bincount(r["face_patch"])) == [2] * 6
    # The corners are creases of 90 degrees: strength well above sin(15 deg).
    assert (r["strength"] > np.sin(np.pi / 12)).all()


def test_from_curvature_defaults_are_the_crease_options():
    V, F = box()
    default = surfvol.feature_lines_from_curvature(V, F)
    explicit = surfvol.feature_lines_from_curvature(
        V, F, threshold=30.0, threshold_mode="angle", closing=1, opening=0, prune_length=4, boundary_complex=False,
        strength_scale="principal_width", ridge_valley=False, refine_levels=3, refine_max_vertices=1_000_000,
        neighbourhood="ring", neighbourhood_radius=2.0, normal_weighting="area", threads=0)
    for key in ("region", "lines", "vertex_class", "face_patch", "edges", "strength"):
        np.testing.assert_array_equal(default[key], explicit[key])


def folded_plane(n=20, angle_deg=50.0):
    """An n x n grid folded along the row y = n // 2 - 1 by `angle_deg`."""
    V, F = grid(n, n)
    fold = n // 2 - 1
    t = np.radians(angle_deg)
    above = V[:, 1] > fold
    d = V[above, 1] - fold
    V[above, 1] = fold + d * np.cos(t)
    V[above, 2] = d * np.sin(t)
    return V, F


def test_from_curvature_folded_plane_threshold_and_refinement():
    V, F = folded_plane()
    for levels in (0, 1, 3):
        r = surfvol.feature_lines_from_curvature(V, F, refine_levels=levels)
        check_curvature_result(r, len(V), len(F))
        assert r["refinement_levels"] == levels
        rows = np.nonzero(r["lines"])[0] // 20
        cols = np.nonzero(r["lines"])[0] % 20
        assert (rows[(cols >= 2) & (cols < 18)] == 9).all() and ((cols >= 2) & (cols < 18)).sum() == 16
        assert r["num_patches"] == 2
    # A 50 degree fold is not sharper than 60 degrees; the strength at the
    # crease is sin(25 deg) (docs/features.md), so an absolute threshold just
    # above it finds nothing either.
    assert not surfvol.feature_lines_from_curvature(V, F, threshold=60.0)["lines"].any()
    r = surfvol.feature_lines_from_curvature(V, F)
    crease = r["strength"][9 * 20 + 2:9 * 20 + 18]
    np.testing.assert_allclose(crease, np.sin(np.radians(25)), rtol=1e-6)
    assert not surfvol.feature_lines_from_curvature(V, F, threshold=np.sin(np.radians(25)) + 1e-3,
                                                    threshold_mode="absolute")["lines"].any()
    # The refinement is capped by refine_max_vertices.
    capped = surfvol.feature_lines_from_curvature(V, F, refine_max_vertices=2000)
    assert capped["refinement_levels"] == 1 and capped["refined_vertices"] <= 2000


def test_from_curvature_on_fandisk(meshes):
    V, F = surfvol.read_mesh(str(meshes / "fandisk.off"))
    r = surfvol.feature_lines_from_curvature(V, F)
    check_curvature_result(r, len(V), len(F))
    # Reference creases: dihedral angle above 30 degrees (issue 4); the core's
    # CAD test measures precision and recall 1.000 on the edges of fandisk.
    reference = crease_edges(V, F, 30.0)
    detected = {tuple(e) for e in r["edges"].tolist()}
    precision = len(detected & reference) / len(detected)
    recall = len(detected & reference) / len(reference)
    assert precision > 0.97 and recall > 0.97, (precision, recall)
    assert r["num_patches"] > 8 and len(r["arcs"]) > 20  # measured: 12 patches, 32 arcs


def crease_edges(V, F, angle_deg):
    """{(a, b)}, a < b: interior edges whose faces' normals differ by more than angle_deg."""
    n = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    e = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    face = np.tile(np.arange(len(F)), 3)
    key = np.sort(e, axis=1)
    order = np.lexsort((key[:, 1], key[:, 0]))
    key, face = key[order], face[order]
    same = (key[1:] == key[:-1]).all(axis=1)
    a, b = face[:-1][same], face[1:][same]
    sharp = np.einsum("ij,ij->i", n[a], n[b]) < np.cos(np.radians(angle_deg))
    return {tuple(k) for k in key[:-1][same][sharp].tolist()}


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"threshold_mode": "median"}, "threshold_mode"),
        ({"strength_scale": "huge"}, "strength_scale"),
        ({"neighbourhood": "cube"}, "neighbourhood"),
        ({"normal_weighting": "volume"}, "normal_weighting"),
        ({"refine_levels": -1}, "refine_levels"),
        ({"threads": -1}, "threads"),
        ({"prune_length": -1}, "prune"),
        ({"closing": -1}, "iterations"),
    ],
)
def test_from_curvature_bad_options(kwargs, match):
    V, F = box()
    with pytest.raises(surfvol.InvalidInput, match=match):
        surfvol.feature_lines_from_curvature(V, F, **kwargs)


def test_from_curvature_bad_meshes_and_cancel():
    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [-1, 0, 0], [-1, -1, 0]], float)
    F = np.array([[0, 1, 2], [0, 3, 4]], np.int32)
    with pytest.raises(surfvol.InvalidInput, match="vertex 0"):
        surfvol.feature_lines_from_curvature(V, F)
    with pytest.raises(ValueError):
        surfvol.feature_lines_from_curvature(np.zeros((0, 3)), np.zeros((0, 3), np.int32))
    V, F = box()
    with pytest.raises(surfvol.Cancelled):
        surfvol.feature_lines_from_curvature(V, F, progress=lambda f: False)
    with pytest.raises(TypeError):
        surfvol.feature_lines_from_curvature(V, F, 30.0)  # options are keyword-only
