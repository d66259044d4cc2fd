"""The curvature estimators and the evaluation protocol through the module."""
import json
import subprocess

import numpy as np
import pytest

import surfvol
from surfaces import sphere, torus

ESTIMATORS = [
    surfvol.cubic_fit_curvature,
    surfvol.quadratic_fit_curvature,
    surfvol.quadratic_taylor_curvature,
    surfvol.rusinkiewicz_curvature,
    surfvol.jet_fit_curvature,
]


@pytest.mark.parametrize("estimate", ESTIMATORS, ids=lambda f: f.__name__)
def test_sphere_with_its_normals_and_conventions(estimate):
    r = 2.0
    V, F, N = sphere(r, 60, 30)
    res = estimate(V, F, N)
    inner = np.zeros(len(V), bool)
    inner[60 * 2 : -60 * 2] = True  # two rings away from the open caps
    np.testing.assert_allclose(res.gauss[inner], 1 / r**2, rtol=2e-2)
    np.testing.assert_allclose(res.mean[inner], 1 / r, rtol=2e-2)
    assert res.valid.all() and res.invalid_vertices == 0
    assert (res.k1 >= res.k2).all()
    np.testing.assert_allclose(np.einsum("ij,ij->i", res.dir1, res.dir2), 0, atol=1e-9)
    np.testing.assert_allclose(np.einsum("ij,ij->i", res.dir1, res.normals), 0, atol=1e-9)
    np.testing.assert_allclose(np.cross(res.normals, res.dir1), res.dir2, atol=1e-9)
    # Inward normals flip the sign of H, not of K.
    flipped = estimate(V, F[:, ::-1].copy())
    assert (flipped.mean[inner] < 0).all() and (flipped.gauss[inner] > 0).all()


def test_options_are_used_and_checked():
    V, F, _, K, H = torus(1.0, 0.4, 80, 40)
    cubic_jet = surfvol.jet_fit_curvature(V, F, degree=3, rings=2)
    quadratic_jet = surfvol.jet_fit_curvature(V, F)
    assert not np.array_equal(cubic_jet.gauss, quadratic_jet.gauss)
    assert np.abs(cubic_jet.mean - H).mean() < 0.06  # coarse: 40 vertices around the tube
    qt = surfvol.quadratic_taylor_curvature(V, F, min_reciprocal_condition=0.5)
    assert qt.reduced_fits > 0
    with pytest.raises(surfvol.InvalidInput, match="degree"):
        surfvol.jet_fit_curvature(V, F, degree=7)
    with pytest.raises(ValueError, match="min_reciprocal_condition"):
        surfvol.cubic_fit_curvature(V, F, min_reciprocal_condition=0)
    with pytest.raises(ValueError, match="normal_weighting"):
        surfvol.rusinkiewicz_curvature(V, F, normal_weighting="cotan")
    with pytest.raises(ValueError, match="threads"):
        surfvol.quadratic_fit_curvature(V, F, threads=-2)
    with pytest.raises(ValueError, match=r"shape \(n, 3\)"):
        surfvol.cubic_fit_curvature(V, F, np.ones((len(V), 2)))
    bad = V.copy()
    bad[3, 0] = np.inf
    with pytest.raises(surfvol.InvalidInput, match="vertex 3"):
        surfvol.jet_fit_curvature(bad, F)


def test_progress_cancels():
    V, F, _, _, _ = torus(1.0, 0.4, 80, 40)
    seen = []
    surfvol.cubic_fit_curvature(V, F, progress=lambda f: seen.append(f))
    assert seen[-1] == 1.0
    with pytest.raises(surfvol.Cancelled):
        surfvol.jet_fit_curvature(V, F, progress=lambda f: f < 0.5)


def test_test_mesh_exact_values_and_noise():
    m = surfvol.curvature_test_mesh("cubic", "delaunay", triangles=2000)
    assert m.vertices.shape == (len(m.k1), 3) and m.triangles.shape[1] == 3
    x, y = m.parameters.T
    np.testing.assert_allclose(m.vertices[:, 2], x**2 / 2 + y**2 / 4 + x * y**2 / 2)
    # K of z = f(x, y): (f_xx f_yy - f_xy^2) / (1 + |grad f|^2)^2
    fx, fy = x + y**2 / 2, y / 2 + x * y
    np.testing.assert_allclose(m.gauss, ((0.5 + x) - y**2) / (1 + fx**2 + fy**2) ** 2, atol=1e-12)
    assert m.evaluated.dtype == bool and 0 < m.evaluated.sum() < len(m.k1)
    noisy = surfvol.curvature_test_mesh("cubic", "delaunay", triangles=2000, noise=1.0)
    shift = np.einsum("ij,ij->i", noisy.vertices - m.vertices, m.normals)
    assert shift.min() >= 0 and shift.max() <= m.bbox_diagonal / 100 + 1e-15
    np.testing.assert_allclose(np.linalg.norm(noisy.vertices - m.vertices, axis=1), shift, atol=1e-15)
    with pytest.raises(ValueError, match="test surface"):
        surfvol.curvature_test_mesh("klein")


def test_errors_of_estimators_on_a_test_mesh():
    m = surfvol.curvature_test_mesh("torus", "grid", triangles=4000)
    names = [name for name, _ in surfvol.evaluation_estimators()]
    assert {"NP", "NE", "CF", "QF", "QT", "RU", "JET2-1", "JET3-2"} <= set(names)
    errors = {name: surfvol.curvature_errors(surfvol.run_evaluation_estimator(name, m), m) for name in names}
    assert errors["NP"]["distH"] < errors["QF"]["distH"]
    assert all(e["invalid"] == 0 and e["vertices"] == len(m.k1) for e in errors.values())
    est = surfvol.run_evaluation_estimator("CF", m)
    same = surfvol.curvature_distance(est, est)
    assert same["distK"] == same["distH"] == same["distP"] == 0
    assert surfvol.curvature_distance(est, surfvol.run_evaluation_estimator("NE", m), m.evaluated)["distK"] > 0
    with pytest.raises(ValueError, match="unknown estimator"):
        surfvol.run_evaluation_estimator("XX", m)


def test_cli_eval_prints_the_table(cli):
    out = subprocess.run(
        [cli, "eval", "curvature", "--json", "--surfaces", "torus", "--triangulations", "delaunay",
         "--noise", "0,2", "--estimators", "NP,QF", "--trials", "2", "--triangles", "1000"],
        capture_output=True, text=True, check=True)
    table = json.loads(out.stdout)
    assert table["command"] == "eval curvature"
    assert [(r["noise"], r["estimator"]) for r in table["results"]] == [(0, "NP"), (0, "QF"), (2, "NP"), (2, "QF")]
    assert all(len(r["trials"]) == 2 and r["invalid"] == 0 for r in table["results"])
    assert len(table["meshes"]) == 2 and table["meshes"][0]["triangles"] == 2 * table["meshes"][0]["vertices"]
    bad = subprocess.run([cli, "eval", "curvature", "--surfaces", "klein"], capture_output=True, text=True)
    assert bad.returncode == 2 and "test surface" in bad.stderr
    bad = subprocess.run([cli, "eval", "curvature", "--estimators", "NP,XX"], capture_output=True, text=True)
    assert bad.returncode == 2 and "unknown estimator 'XX'" in bad.stderr


def test_glyph_arrays():
    m = surfvol.curvature_test_mesh("sphere", "grid", triangles=500)
    g = surfvol.vertex_curvature_glyphs(m.vertices, m.triangles, m.exact, scale_gauss=0.1, subdivisions=2)
    assert g.scale_gauss == 0.1 and len(g.gauss_negative) == 0
    lines = g.gauss_positive
    assert lines.points.shape[1] == 3 and lines.offsets[0] == 0 and lines.offsets[-1] == len(lines.points)
    assert lines.segments.shape == (len(lines.points) - len(lines), 2)
    # Each edge curve starts at a vertex lifted by s_K * K = 0.1 along its normal (K = 1).
    starts = lines.points[lines.offsets[:-1]]
    lifted = m.vertices + 0.1 * m.normals
    nearest = np.min(np.linalg.norm(starts[:, None, :] - lifted[None, :, :], axis=2), axis=1)
    np.testing.assert_allclose(nearest, 0, atol=1e-12)
    t = surfvol.triangle_curvature_glyphs(m.vertices, m.triangles, direction_subdivisions=4, gauss=False, mean=False)
    assert len(t.gauss_positive) == 0 and len(t.dir1) == 3 * len(m.triangles)
    with pytest.raises(ValueError, match="subdivisions"):
        surfvol.triangle_curvature_glyphs(m.vertices, m.triangles, subdivisions=0)
