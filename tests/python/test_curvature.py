import numpy as np
import pytest

import surfvol
from surfaces import sphere, torus


def test_sphere_exact_normals():
    r = 3.0
    V, F, N = sphere(r, 40, 20)
    res = surfvol.curvature(V, F, N)
    np.testing.assert_allclose(res.gauss, 1 / r**2, rtol=1e-9)
    np.testing.assert_allclose(res.mean, 1 / r, rtol=1e-9)
    assert res.valid.all() and res.invalid_vertices == 0
    assert res.k1.shape == (len(V),) and res.dir1.shape == (len(V), 3)


def test_torus_estimated_normals_close_and_directions_orthonormal():
    V, F, _, K, H = torus(1.0, 0.4, 160, 80)
    res = surfvol.curvature(V, F)
    assert np.abs(res.mean - H).mean() < 5e-3
    assert np.abs(res.gauss - K).mean() < 5e-2
    assert (res.k1 >= res.k2).all()
    np.testing.assert_allclose(np.einsum("ij,ij->i", res.dir1, res.dir2), 0, atol=1e-12)
    np.testing.assert_allclose(np.einsum("ij,ij->i", res.dir1, res.normals), 0, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(res.dir1, axis=1), 1, atol=1e-12)


def test_options_change_the_result_and_are_checked():
    V, F, _, _, _ = torus(1.0, 0.4, 40, 20)
    base = surfvol.curvature(V, F)
    angle = surfvol.curvature(V, F, normal_weighting="angle", vertex_weighting="area", threads=1)
    assert not np.array_equal(base.mean, angle.mean)
    with pytest.raises(ValueError, match="normal_weighting"):
        surfvol.curvature(V, F, normal_weighting="cotan")
    with pytest.raises(ValueError, match="vertex_weighting"):
        surfvol.curvature(V, F, vertex_weighting="x")
    with pytest.raises(ValueError, match="threads"):
        surfvol.curvature(V, F, threads=-1)


def test_length_of_normals_matters():
    # Theorem 3.1 (ii): scaling one normal changes the estimate.
    V = np.array([[0, 0, 0], [1, 0, 0.1], [0.2, 1, -0.1]], float)
    F = np.array([[0, 1, 2]])
    N = np.array([[0.1, -0.2, 1], [0.5, 0.1, 0.9], [-0.3, 0.6, 1.1]])
    a = surfvol.triangle_curvature(V, F, [0], [[1 / 3, 1 / 3, 1 / 3]], N)
    N2 = N.copy()
    N2[0] *= 2
    b = surfvol.triangle_curvature(V, F, [0], [[1 / 3, 1 / 3, 1 / 3]], N2)
    assert abs(a.mean[0] - b.mean[0]) > 1e-3


def test_triangle_curvature_matches_vertex_average_of_one_triangle():
    V = np.array([[0, 0, 0], [1, 0, 0.1], [0.2, 1, -0.1]], float)
    F = np.array([[0, 1, 2]], np.int64)
    N = np.array([[0.1, -0.2, 1], [0.5, 0.1, 0.9], [-0.3, 0.6, 1.1]])
    per_vertex = surfvol.curvature(V, F, N)
    corners = surfvol.triangle_curvature(V, F, [0, 0, 0], np.eye(3), N)
    np.testing.assert_allclose(corners.mean, per_vertex.mean, rtol=1e-12)
    np.testing.assert_allclose(corners.gauss, per_vertex.gauss, rtol=1e-12)
    assert corners.valid.all()


def test_bad_input_is_rejected_with_location():
    V, F, _ = sphere(1.0, 8, 4)
    with pytest.raises(ValueError, match=r"shape \(n, 3\)"):
        surfvol.curvature(V[:, :2], F)
    bad = V.copy()
    bad[5, 1] = np.nan
    with pytest.raises(surfvol.InvalidInput, match="vertex 5"):
        surfvol.curvature(bad, F)
    Fbad = F.copy()
    Fbad[3, 2] = len(V)
    with pytest.raises(surfvol.InvalidInput, match="triangle 3 corner 2"):
        surfvol.curvature(V, Fbad)
    with pytest.raises(surfvol.InvalidInput, match="int32"):
        surfvol.curvature(V, np.array([[0, 1, 2**40]]))
    with pytest.raises(surfvol.InvalidInput, match="integers"):
        surfvol.curvature(V, F.astype(float))
    with pytest.raises(surfvol.InvalidInput, match="empty"):
        surfvol.curvature(np.zeros((0, 3)), np.zeros((0, 3), np.int32))
    with pytest.raises(surfvol.InvalidInput, match="normals"):
        surfvol.curvature(V, F, np.zeros((3, 3)))
    with pytest.raises(surfvol.InvalidInput, match="triangle 99"):
        surfvol.triangle_curvature(V, F, [99], [[1, 0, 0]])
    assert issubclass(surfvol.InvalidInput, surfvol.Error) and issubclass(surfvol.InvalidInput, ValueError)
    assert issubclass(surfvol.ParseError, surfvol.Error) and issubclass(surfvol.Cancelled, surfvol.Error)


def test_degenerate_and_isolated_vertices_are_flagged_not_crashing():
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 5, 5], [2, 0, 0]], float)
    F = np.array([[0, 1, 2], [0, 1, 4]])  # vertex 3 isolated, triangle 1 has zero area
    res = surfvol.curvature(V, F)
    assert list(res.valid) == [True, True, True, False, False]
    assert np.isnan(res.mean[3]) and np.isnan(res.k1[4])
    assert res.degenerate_corners == 3


def test_progress_and_cancel():
    V, F, _, _, _ = torus(1.0, 0.4, 200, 100)
    seen = []
    surfvol.curvature(V, F, progress=seen.append)
    assert len(seen) >= 5 and seen[-1] == 1.0 and seen == sorted(seen)
    with pytest.raises(surfvol.Cancelled):
        surfvol.curvature(V, F, progress=lambda f: f < 0.5)

    def boom(f):
        raise KeyError("from callback")

    with pytest.raises(KeyError, match="from callback"):
        surfvol.curvature(V, F, progress=boom)


def test_vertex_normals_and_corner_normals():
    V, F, N = sphere(2.0, 30, 15)
    for w in ("area", "angle"):
        est = surfvol.vertex_normals(V, F, w)
        assert np.einsum("ij,ij->i", est, N).min() > 0.99
    corners = N[F.reshape(-1)]
    np.testing.assert_allclose(surfvol.vertex_normals_from_corners(V, F, corners), N, atol=1e-12)


def test_colors_and_range():
    values = np.array([-2.0, 0.0, 2.0, np.nan])
    r = surfvol.symmetric_range(values, 100)
    assert r == 2.0
    c = surfvol.diverging_colors(values, -r, r)
    assert c.shape == (4, 4) and c.dtype == np.float32
    assert c[0, 2] > c[0, 0] and c[2, 0] > c[2, 2]
    with pytest.raises(ValueError):
        surfvol.symmetric_range(values, 0)


def test_second_order_convergence_on_regular_torus():
    # Documented in docs/curvature.md: halving h divides the mean error by ~4,
    # with the surface's normals and with area-weighted estimated normals.
    errors = {"exact": [], "area": []}
    for n in (16, 32, 64, 128):
        V, F, N, K, H = torus(1.0, 0.4, 2 * n, n)
        for key, normals in (("exact", N), ("area", None)):
            res = surfvol.curvature(V, F, normals)
            errors[key].append((np.abs(res.gauss - K).mean(), np.abs(res.mean - H).mean()))
    for key, errs in errors.items():
        for (k0, h0), (k1, h1) in zip(errs, errs[1:]):
            assert k1 / k0 < 0.3 and h1 / h0 < 0.3, (key, errs)
