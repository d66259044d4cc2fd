import gzip
import json
import subprocess

import numpy as np
import pytest

import surfvol


@pytest.fixture
def volumes(meshes):
    d = meshes.parent / "volumes"
    assert d.is_dir(), f"test data missing: {d} (see ../shared/data/README.md)"
    return d


def sampled(f, n=24, h=0.0625):
    """f sampled at origin + i*h on an n^3 grid around 0 (exact floats for low-degree polynomials)."""
    x = -(n // 2) * h + h * np.arange(n)
    Z, Y, X = np.meshgrid(x, x, x, indexing="ij")
    return surfvol.Volume(f(X, Y, Z), spacing=(h, h, h), origin=(x[0], x[0], x[0]))


def closed_manifold(F):
    e = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    directed = {tuple(x) for x in e}
    assert len(directed) == len(e), "an edge is traversed twice in the same direction"
    return all((b, a) in directed for a, b in directed)


def test_shared_volumes(volumes):
    for name, n, dtype_max in [("ironProt.nrrd", 68, 255), ("neghip.nrrd", 66, 255), ("hydrogen.nrrd", 64, 1)]:
        v = surfvol.read_volume(str(volumes / name))
        assert v.dims == (n, n, n) and v.spacing == (1, 1, 1) and v.origin == (0, 0, 0)
        assert v.values.shape == (n, n, n) and v.values.dtype == np.float32
        assert v.values.max() == dtype_max


def test_volume_arrays_and_files(tmp_path):
    a = np.random.default_rng(1).random((3, 4, 5)).astype(np.float32)
    v = surfvol.Volume(a, spacing=(0.5, 1, 2), origin=(1, 2, 3))
    assert v.dims == (5, 4, 3)
    np.testing.assert_array_equal(v.values, a)
    surfvol.write_nrrd(str(tmp_path / "v.nrrd"), v)
    w = surfvol.read_volume(str(tmp_path / "v.nrrd"))
    np.testing.assert_array_equal(w.values, a)
    surfvol.write_nrrd(str(tmp_path / "z.nrrd"), v, gzip=True)
    packed = (tmp_path / "z.nrrd").read_bytes()
    at = packed.index(b"\n\n") + 2
    assert b"encoding: gzip" in packed[:at]
    np.testing.assert_array_equal(np.frombuffer(gzip.decompress(packed[at:]), "<f4").reshape(a.shape), a)
    np.testing.assert_array_equal(surfvol.read_volume(str(tmp_path / "z.nrrd")).values, a)
    assert w.spacing == (0.5, 1, 2) and w.origin == (1, 2, 3)
    a.astype(">i2").tofile(tmp_path / "v.raw")
    r = surfvol.read_raw(str(tmp_path / "v.raw"), (5, 4, 3), "int16", byte_order="big", spacing=(1, 1, 4))
    np.testing.assert_array_equal(r.values, a.astype(np.int16))
    with pytest.raises(surfvol.ParseError, match="truncated"):
        surfvol.read_raw(str(tmp_path / "v.raw"), (5, 4, 4), "int16")
    (tmp_path / "cut.nrrd").write_bytes((tmp_path / "v.nrrd").read_bytes()[:-7])
    with pytest.raises(surfvol.ParseError, match="truncated.*ends at byte"):
        surfvol.read_volume(str(tmp_path / "cut.nrrd"))
    with pytest.raises(surfvol.InvalidInput, match="3-d"):
        surfvol.Volume(np.zeros((3, 4)))
    with pytest.raises(ValueError, match="spacing"):
        surfvol.Volume(a, spacing=(1, 0, 1))


def test_gzip_nrrd_as_python_writes_it(tmp_path, volumes):
    raw = (volumes / "neghip.nrrd").read_bytes()
    at = raw.index(b"\n\n") + 2
    header = raw[:at].replace(b"encoding: raw", b"encoding: gzip")
    (tmp_path / "neghip.nrrd").write_bytes(header + gzip.compress(raw[at:]))
    np.testing.assert_array_equal(surfvol.read_volume(str(tmp_path / "neghip.nrrd")).values,
                                  surfvol.read_volume(str(volumes / "neghip.nrrd")).values)


def test_vdb_files_round_trip_and_feed_the_cli(cli, volumes, tmp_path):
    a = np.random.default_rng(3).random((3, 4, 5)).astype(np.float32)
    v = surfvol.Volume(a, spacing=(0.5, 1, 2), origin=(1, 2, 3))
    surfvol.write_vdb(str(tmp_path / "v.vdb"), v)
    w = surfvol.read_volume(str(tmp_path / "v.vdb"))
    np.testing.assert_array_equal(w.values, a)
    assert w.spacing == (0.5, 1, 2) and w.origin == (1, 2, 3)
    surfvol.write_vdb(str(tmp_path / "t.vdb"), v, grid="temperature")
    np.testing.assert_array_equal(surfvol.read_vdb(str(tmp_path / "t.vdb"), grid="temperature").values, a)
    with pytest.raises(surfvol.ParseError, match="no grid named 'density'; the file holds temperature \\(float\\)"):
        surfvol.read_vdb(str(tmp_path / "t.vdb"), grid="density")
    # A shared volume as VDB gives the CLI the same iso-surface as the NRRD file.
    surfvol.write_vdb(str(tmp_path / "neghip.vdb"), surfvol.read_volume(str(volumes / "neghip.nrrd")))
    reports = []
    for name in (str(volumes / "neghip.nrrd"), str(tmp_path / "neghip.vdb")):
        p = subprocess.run([cli, "volume", "iso", name, "--iso", "64.5", "-o", str(tmp_path / "n.ply"), "--json"],
                           capture_output=True, text=True, check=True)
        reports.append(json.loads(p.stdout))
    for key in ("dims", "vertices", "triangles"):
        assert reports[0][key] == reports[1][key]
    # --grid picks a grid of an OpenVDB file, and only of one.
    p = subprocess.run([cli, "volume", "render", str(tmp_path / "t.vdb"), "--iso", "0.5", "--grid", "temperature",
                        "--size", "32x24", "--json"], capture_output=True, text=True, check=True)
    assert json.loads(p.stdout)["dims"] == [5, 4, 3]
    for name, message in ((str(tmp_path / "t.vdb"), "no grid named 'density'"),
                          (str(volumes / "neghip.nrrd"), "--grid applies to OpenVDB")):
        p = subprocess.run([cli, "volume", "iso", name, "--iso", "0.5", "--grid", "density"], capture_output=True,
                           text=True)
        assert p.returncode != 0 and message in p.stderr, p.stderr


def test_super_spline_reproduces_bilinear_and_shifts_squares():
    rng = np.random.default_rng(2)
    P = rng.uniform(-0.6, 0.6, (500, 3))
    s = surfvol.super_spline(sampled(lambda x, y, z: x * y - 2 * z + y * z), boundary="interior")
    vals, grads = s.evaluate(P)
    x, y, z = P.T
    np.testing.assert_allclose(vals, x * y - 2 * z + y * z, atol=1e-13)
    np.testing.assert_allclose(grads, np.stack([y, x + z, y - 2], axis=1), atol=1e-12)
    s = surfvol.super_spline(sampled(lambda x, y, z: x * x), boundary="interior")
    np.testing.assert_allclose(s.evaluate(P)[0], x * x + 0.0625**2 / 4, atol=1e-13)
    np.testing.assert_allclose(s.hessian(P)[:, 0], 2, atol=1e-9)
    assert s.cube_coefficients(0, 0, 0).shape == (65,)
    lo, hi = s.coefficient_ranges()
    assert lo.shape == (22, 22, 22) and (lo <= hi).all()
    assert np.isnan(s.evaluate([[5.0, 0, 0]])[0][0])
    with pytest.raises(ValueError, match="boundary"):
        surfvol.super_spline(sampled(lambda x, y, z: x), boundary="mirror")


def test_isosurface_sphere_exact_and_closed():
    h, R = 0.0625, 0.5
    s = surfvol.super_spline(sampled(lambda x, y, z: -(x * x + y * y + z * z), n=24), boundary="interior")
    res = surfvol.isosurface(s, -(R * R + 0.75 * h * h))
    V, F, N = res.vertices, res.triangles, res.normals
    assert F.dtype == np.int32 and len(F) > 1000
    np.testing.assert_allclose(np.linalg.norm(V, axis=1), R, atol=1e-12)
    np.testing.assert_allclose(N, V / R, atol=1e-9)
    assert closed_manifold(F)
    assert len(V) - len(F) * 3 // 2 + len(F) == 2  # Euler characteristic of a sphere


def test_kuhn_mesh_of_the_spline_has_fewer_triangles_on_the_same_surface(cli, volumes, tmp_path):
    h, R = 0.0625, 0.5
    s = surfvol.super_spline(sampled(lambda x, y, z: -(x * x + y * y + z * z), n=24), boundary="interior")
    iso = -(R * R + 0.75 * h * h)
    delta, kuhn = surfvol.isosurface(s, iso), surfvol.isosurface(s, iso, kuhn=True)
    assert len(kuhn.triangles) < 0.5 * len(delta.triangles)
    np.testing.assert_allclose(np.linalg.norm(kuhn.vertices, axis=1), R, atol=1e-10)
    np.testing.assert_allclose(kuhn.normals, kuhn.vertices / R, atol=1e-8)
    assert closed_manifold(kuhn.triangles)
    with pytest.raises(ValueError, match="kuhn=True applies to a SuperSpline"):
        surfvol.isosurface(surfvol.Trilinear(sampled(lambda x, y, z: x)), 0.1, kuhn=True)
    # The CLI's --kuhn makes the same mesh, and says which tetrahedra it marched.
    path = volumes / "neghip.nrrd"
    out = tmp_path / "kuhn.ply"
    report = json.loads(subprocess.run([cli, "volume", "iso", str(path), "--iso", "64.5", "--kuhn", "-o", str(out),
                                        "--json"], capture_output=True, text=True, check=True).stdout)
    res = surfvol.isosurface(surfvol.super_spline(surfvol.read_volume(str(path))), 64.5, kuhn=True)
    V, F = surfvol.read_mesh(str(out))
    assert report["tetrahedra"] == "kuhn" and report["triangles"] == len(res.triangles) == len(F)
    np.testing.assert_array_equal(F, res.triangles)
    p = subprocess.run([cli, "volume", "iso", str(path), "--iso", "64.5", "--kuhn", "--model", "trilinear"],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "--kuhn applies to --model super_spline" in p.stderr


def test_isosurface_from_volume_caps_and_cancel(volumes):
    v = surfvol.read_volume(str(volumes / "hydrogen.nrrd"))
    res = surfvol.isosurface(v, 0.05, close_boundary=True, threads=2)
    assert closed_manifold(res.triangles)
    with pytest.raises(surfvol.Cancelled):
        surfvol.isosurface(v, 0.05, progress=lambda f: f < 0.3)
    with pytest.raises(ValueError, match="isosurface needs a SuperSpline, Trilinear"):
        surfvol.isosurface(np.zeros((3, 3, 3)), 0.5)


def test_cli_volume_iso(cli, volumes, tmp_path):
    out = tmp_path / "iron.ply"
    p = subprocess.run([cli, "volume", "iso", str(volumes / "ironProt.nrrd"), "--iso", "128.5", "-o", str(out),
                        "--json", "--close", "--threads", "2"], capture_output=True, text=True, check=True)
    report = json.loads(p.stdout)
    assert report["dims"] == [68, 68, 68] and report["boundary"] == "clamp" and report["closed"]
    assert report["triangles"] > 1000 and report["active_cubes"] > 0
    V, F = surfvol.read_mesh(str(out))
    assert len(V) == report["vertices"] and len(F) == report["triangles"]
    assert closed_manifold(F)
    header = out.read_bytes().split(b"end_header")[0].decode()
    assert "property float nx" in header and "property float nz" in header
    # The same mesh as the module makes.
    res = surfvol.isosurface(surfvol.read_volume(str(volumes / "ironProt.nrrd")), 128.5, close_boundary=True)
    np.testing.assert_array_equal(F, res.triangles)
    np.testing.assert_allclose(V, res.vertices, atol=1e-4)  # PLY stores float32


def test_cli_volume_iso_comparison_models(cli, volumes, tmp_path):
    path = volumes / "neghip.nrrd"
    v = surfvol.read_volume(str(path))
    for name, boundary, model in (("trilinear", None, surfvol.Trilinear(v)),
                                  ("triquadratic", "interior", surfvol.TriquadraticBSpline(v, "interior")),
                                  ("linear_type6", None, surfvol.LinearType6(v)),
                                  ("freudenthal", None, surfvol.FreudenthalQuadratic(v))):
        out = tmp_path / f"{name}.ply"
        command = [cli, "volume", "iso", str(path), "--iso", "64.5", "--model", name, "-o", str(out), "--json"]
        p = subprocess.run(command + (["--boundary", boundary] if boundary else []), capture_output=True, text=True,
                           check=True)
        report = json.loads(p.stdout)
        assert report["model"] == name and report["boundary"] == boundary and "cubes" not in report
        # The module's mesh of the same model.
        res = surfvol.isosurface(model, 64.5)
        V, F = surfvol.read_mesh(str(out))
        assert report["triangles"] == len(res.triangles) == len(F) > 1000, name
        np.testing.assert_array_equal(F, res.triangles)
        np.testing.assert_allclose(V, res.vertices, atol=1e-4)
    p = subprocess.run([cli, "volume", "iso", str(path), "--iso", "64.5", "--model", "trilinear", "--boundary", "clamp"],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "--boundary applies to" in p.stderr
    p = subprocess.run([cli, "volume", "iso", str(path), "--iso", "64.5", "--model", "cubic"], capture_output=True,
                       text=True)
    assert p.returncode == 2 and "--model must be one of" in p.stderr


def test_cli_volume_errors(cli, tmp_path):
    p = subprocess.run([cli, "volume", "iso", "x.nrrd"], capture_output=True, text=True)
    assert p.returncode == 2 and "--iso" in p.stderr
    p = subprocess.run([cli, "volume", "slice"], capture_output=True, text=True)
    assert p.returncode == 2 and "subcommand" in p.stderr
    (tmp_path / "bad.nrrd").write_text("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 4 4\nencoding: raw\n\n123")
    p = subprocess.run([cli, "volume", "iso", str(tmp_path / "bad.nrrd"), "--iso", "1"], capture_output=True, text=True)
    assert p.returncode == 1 and "truncated" in p.stderr


def test_trilinear_model():
    v = sampled(lambda x, y, z: x * y * z + x)
    t = surfvol.Trilinear(v, gradient="analytic")
    P = np.random.default_rng(3).uniform(-0.7, 0.6, (200, 3))
    vals, grads = t.evaluate(P)
    x, y, z = P.T
    np.testing.assert_allclose(vals, x * y * z + x, atol=1e-12)
    np.testing.assert_allclose(grads[:, 0], y * z + 1, atol=1e-11)
    assert np.isnan(t.evaluate([[9.0, 0, 0]])[0][0])
    with pytest.raises(ValueError, match="gradient"):
        surfvol.Trilinear(v, gradient="sobel")


def test_quadratic_comparison_models():
    P = np.random.default_rng(4).uniform(-0.6, 0.6, (300, 3))
    x, y, z = P.T
    q = surfvol.FreudenthalQuadratic(sampled(lambda x, y, z: x * x - y * z + z))
    np.testing.assert_allclose(q.evaluate(P)[0], x * x - y * z + z, atol=1e-12)  # quadratics exactly
    b = surfvol.TriquadraticBSpline(sampled(lambda x, y, z: x * y * z), boundary="interior")
    np.testing.assert_allclose(b.evaluate(P)[0], x * y * z, atol=1e-13)
    assert b.domain_min == surfvol.super_spline(sampled(lambda x, y, z: x), boundary="interior").domain_min
    lin = surfvol.LinearType6(sampled(lambda x, y, z: 2 * x - z))
    vals, grads = lin.evaluate(P)
    np.testing.assert_allclose(vals, 2 * x - z, atol=1e-12)
    np.testing.assert_allclose(grads, np.tile([2.0, 0, -1], (len(P), 1)), atol=1e-11)


def read_png(path):
    """A minimal PNG reader (8-bit RGB, filter 0) with the standard library's zlib."""
    import struct
    import zlib
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, chunks = 8, b"", []
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        (crc,) = struct.unpack(">I", data[pos + 8 + n:pos + 12 + n])
        assert zlib.crc32(kind + body) == crc, kind
        chunks.append(kind)
        if kind == b"IHDR":
            w, h, depth, colour = struct.unpack(">IIBB", body[:10])
        if kind == b"IDAT":
            idat += body
        pos += 12 + n
    assert chunks[0] == b"IHDR" and chunks[-1] == b"IEND" and (depth, colour) == (8, 2)
    raw = np.frombuffer(zlib.decompress(idat), np.uint8).reshape(h, 1 + 3 * w)
    assert (raw[:, 0] == 0).all()
    return raw[:, 1:].reshape(h, w, 3)


def test_raycaster_sphere_and_png(tmp_path):
    h, R = 0.0625, 0.5
    s = surfvol.super_spline(sampled(lambda x, y, z: -(x * x + y * y + z * z), n=24), boundary="interior")
    rc = surfvol.Raycaster(s)
    iso = -(R * R + 0.75 * h * h)
    hit, t, P, N = rc.cast([[0, 0, 3.0], [0.1, 0.2, 3.0], [0, 5, 3]], [[0, 0, -1.0], [0, 0, -1.0], [0, 0, -1]], iso)
    assert list(hit) == [True, True, False]
    np.testing.assert_allclose(t[:2], [3 - R, 3 - np.sqrt(R * R - 0.05)], atol=1e-11)
    np.testing.assert_allclose(N[0], [0, 0, 1], atol=1e-9)
    img = rc.render(iso, eye=(0, 0, 3.0), target=(0, 0, 0), up=(0, 1, 0), fov=30, width=40, height=30)
    assert img.rgb.shape == (30, 40, 3) and img.depth.shape == (30, 40)
    assert img.hits == np.isfinite(img.depth).sum() > 100
    assert np.isfinite(img.depth[15, 20]) and not np.isfinite(img.depth[0, 0])
    img.save_png(str(tmp_path / "sphere.png"))
    png = read_png(tmp_path / "sphere.png")
    assert png.shape == (30, 40, 3)
    assert png[0, 0].tolist() == [0, 0, 0] and png[15, 20, 0] > 200
    with pytest.raises(ValueError, match="width"):
        rc.render(iso, eye=(0, 0, 3.0), target=(0, 0, 0), width=0)
    # Rendering into a previous image of the same size: the same pixels as a fresh render, in the same
    # arrays (views of them see the new image); another size is refused and changes nothing.
    depth_view = img.depth
    camera = dict(target=(0, 0, 0), up=(0, 1, 0), fov=30, width=40, height=30)
    fresh = rc.render(iso, eye=(0.3, 0, 3.0), **camera)
    assert rc.render(iso, eye=(0.3, 0, 3.0), out=img, **camera) is img
    np.testing.assert_array_equal(img.rgb, fresh.rgb)
    np.testing.assert_array_equal(depth_view, fresh.depth)
    assert img.hits == fresh.hits
    with pytest.raises(ValueError, match="out is a 40 x 30 image; this render is 41 x 30"):
        rc.render(iso, eye=(0, 0, 3.0), out=img, **{**camera, "width": 41})
    np.testing.assert_array_equal(img.depth, fresh.depth)
    # The trilinear caster on the same samples sees the same sphere, up to the model's error.
    tri = surfvol.TrilinearRaycaster(surfvol.Trilinear(sampled(lambda x, y, z: -(x * x + y * y + z * z), n=24)))
    hit, t, _, N = tri.cast([[0, 0, 3.0]], [[0, 0, -1.0]], -R * R)
    assert hit[0] and abs(t[0] - (3 - R)) < 1e-3 and N[0, 2] > 0.999
    # So does the linear caster on the type-6 partition, and its hits lie on its model's iso-surface.
    linear = surfvol.LinearType6(sampled(lambda x, y, z: -(x * x + y * y + z * z), n=24))
    lin = surfvol.LinearType6Raycaster(linear)
    hit, t, P, N = lin.cast([[0, 0, 3.0], [0.1, 0.2, 3.0]], [[0, 0, -1.0], [0, 0, -1.0]], -R * R)
    assert hit.all() and abs(t[0] - (3 - R)) < 2e-3 and N[0, 2] > 0.99
    np.testing.assert_allclose(linear.evaluate(P)[0], -R * R, atol=1e-12)
    img = lin.render(-R * R, eye=(0, 0, 3.0), target=(0, 0, 0), up=(0, 1, 0), fov=30, width=40, height=30)
    assert img.hits == np.isfinite(img.depth).sum() > 100
    # Every caster builds its min-max structure with the threads asked for, to the same image.
    trilinear = surfvol.Trilinear(sampled(lambda x, y, z: -(x * x + y * y + z * z), n=24))
    for make, model, value in ((surfvol.Raycaster, s, iso), (surfvol.TrilinearRaycaster, trilinear, -R * R),
                               (surfvol.LinearType6Raycaster, linear, -R * R)):
        one, two = (make(model, threads=k).render(value, eye=(0, 0, 3.0), target=(0, 0, 0), up=(0, 1, 0), fov=30,
                                                  width=40, height=30) for k in (1, 2))
        assert one.hits > 100
        np.testing.assert_array_equal(one.depth, two.depth)


def test_cli_volume_render(cli, volumes, tmp_path):
    out = tmp_path / "h.png"
    p = subprocess.run([cli, "volume", "render", str(volumes / "hydrogen.nrrd"), "--iso", "0.05", "--size", "64x48",
                        "-o", str(out), "--json", "--fov", "30"], capture_output=True, text=True, check=True)
    report = json.loads(p.stdout)
    assert report["camera"]["width"] == 64 and report["camera"]["height"] == 48 and report["hits"] > 100
    png = read_png(out)
    assert png.shape == (48, 64, 3) and png.max() > 150
    # The same image as the module renders with that camera.
    c = report["camera"]
    rc = surfvol.Raycaster(surfvol.super_spline(surfvol.read_volume(str(volumes / "hydrogen.nrrd"))))
    img = rc.render(0.05, eye=c["eye"], target=c["target"], up=c["up"], fov=30, width=64, height=48)
    assert img.hits == report["hits"]
    assert report["model"] == "super_spline" and report["boundary"] == "clamp"
    # The comparison models' casters: the module's images with the same camera.
    volume = surfvol.read_volume(str(volumes / "hydrogen.nrrd"))
    for name, caster in (("trilinear", surfvol.TrilinearRaycaster(surfvol.Trilinear(volume))),
                         ("linear_type6", surfvol.LinearType6Raycaster(surfvol.LinearType6(volume))),
                         ("freudenthal", surfvol.FreudenthalRaycaster(surfvol.FreudenthalQuadratic(volume)))):
        p = subprocess.run([cli, "volume", "render", str(volumes / "hydrogen.nrrd"), "--iso", "0.05", "--size",
                            "64x48", "-o", str(out), "--json", "--fov", "30", "--model", name], capture_output=True,
                           text=True, check=True)
        report = json.loads(p.stdout)
        assert report["model"] == name and report["boundary"] is None
        c = report["camera"]
        img = caster.render(0.05, eye=c["eye"], target=c["target"], up=c["up"], fov=30, width=64, height=48)
        assert img.hits == report["hits"] > 100, name
        img.save_png(str(tmp_path / "module.png"))
        np.testing.assert_array_equal(read_png(out), read_png(tmp_path / "module.png"))
    p = subprocess.run([cli, "volume", "render", str(volumes / "hydrogen.nrrd"), "--iso", "0.05", "--model",
                        "triquadratic"], capture_output=True, text=True)
    assert p.returncode == 2 and "no ray caster" in p.stderr
    # A lens shift: the same image as the module's with that shift, and a different one from no shift.
    p = subprocess.run([cli, "volume", "render", str(volumes / "hydrogen.nrrd"), "--iso", "0.05", "--size", "64x48",
                        "-o", str(out), "--json", "--fov", "30", "--shift", "0.2,-0.1"], capture_output=True,
                       text=True, check=True)
    report = json.loads(p.stdout)
    assert report["camera"]["shift"] == [0.2, -0.1]
    c = report["camera"]
    shifted = rc.render(0.05, eye=c["eye"], target=c["target"], up=c["up"], fov=30, width=64, height=48,
                        shift=(0.2, -0.1))
    shifted.save_png(str(tmp_path / "shifted.png"))
    np.testing.assert_array_equal(read_png(out), read_png(tmp_path / "shifted.png"))
    plain = rc.render(0.05, eye=c["eye"], target=c["target"], up=c["up"], fov=30, width=64, height=48)
    assert not np.array_equal(shifted.depth, plain.depth)
    p = subprocess.run([cli, "volume", "render", str(volumes / "hydrogen.nrrd"), "--iso", "0.05", "--shift", "0.2"],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "--shift must be two numbers x,y" in p.stderr
    with pytest.raises(ValueError, match="shift must be"):
        rc.render(0.05, eye=c["eye"], target=c["target"], shift=(1, 2, 3))
    p = subprocess.run([cli, "volume", "render", str(volumes / "hydrogen.nrrd"), "--iso", "0.05", "--size", "64"],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "WxH" in p.stderr
    p = subprocess.run([cli, "volume", "render", str(volumes / "hydrogen.nrrd"), "--iso", "1", "--eye", "1,2"],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "x,y,z" in p.stderr


def test_isosurface_of_comparison_models():
    v = sampled(lambda x, y, z: -(x * x + y * y + z * z), n=33)
    R = 0.6
    for model in (surfvol.Trilinear(v), surfvol.TriquadraticBSpline(v), surfvol.LinearType6(v),
                  surfvol.FreudenthalQuadratic(v)):
        iso = -R * R
        m = surfvol.isosurface(model, iso)
        assert len(m.triangles) > 2000 and closed_manifold(m.triangles), model
        values, _ = model.evaluate(m.vertices)
        assert np.abs(values - iso).max() < 1e-11  # vertices on the model's own iso-surface
        r = np.linalg.norm(m.vertices, axis=1)
        assert np.abs(r - R).max() < 0.02
        assert np.einsum("ij,ij->i", m.normals, m.vertices / r[:, None]).min() > 0.99
        capped = surfvol.isosurface(model, -1.1, close_boundary=True)  # |x| <= 1.05 leaves the domain [-1, 1]^3
        assert capped.cap_triangles > 0 and closed_manifold(capped.triangles), model
    with pytest.raises(surfvol.InvalidInput, match="isosurface needs"):
        surfvol.isosurface("not a model", 0.5)


def test_marschner_lobb_signal_and_error_colours():
    v = surfvol.marschner_lobb_volume(41)
    h = 2 / 41
    assert v.dims == (41, 41, 41) and v.spacing == pytest.approx((h, h, h))
    assert v.origin == pytest.approx((-1 + h / 2,) * 3)
    x = -1 + h / 2 + h * np.arange(41)
    Z, Y, X = np.meshgrid(x, x, x, indexing="ij")
    r = np.sqrt(X * X + Y * Y)
    expected = (1 - np.sin(np.pi * Z / 2) + 0.25 * (1 + np.cos(12 * np.pi * np.cos(np.pi * r / 2)))) / 2.5
    assert np.abs(v.values - expected).max() < 1e-6  # float32 samples
    points = np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])[:500]
    assert np.abs(surfvol.marschner_lobb(points) - expected.ravel()[:500]).max() < 1e-14
    with pytest.raises(surfvol.InvalidInput):
        surfvol.marschner_lobb_volume(1)
    colours = surfvol.rainbow_colors(np.array([0.0, 0.075, 1.0, 0.0375, np.nan]), 0.0, 0.075)
    assert colours.shape == (5, 4)
    assert colours[0, :3] == pytest.approx((0, 0, 1)) and colours[1, :3] == pytest.approx((1, 0, 0))
    assert colours[2, :3] == pytest.approx((1, 0, 0)) and colours[3, :3] == pytest.approx((0, 1, 0))
    assert colours[4, :3] == pytest.approx((0.25, 0.25, 0.25))


def test_nodal_super_spline_memory_option():
    rng = np.random.default_rng(3)
    v = surfvol.Volume(rng.random((10, 9, 8)), spacing=(0.5, 1.0, 0.25))
    s = surfvol.SuperSpline(v)
    nodal = surfvol.NodalSuperSpline(s)
    assert nodal.memory_bytes == 8 * nodal.stored_coefficients
    assert nodal.stored_coefficients == 9 * 10 * 11 + 8 * 10 * 11 + 9 * 9 * 11 + 9 * 10 * 10
    assert (nodal.cube_coefficients(3, 4, 5) == s.cube_coefficients(3, 4, 5)).all()
    lo, hi = np.array(s.domain_min), np.array(s.domain_max)
    points = lo + (hi - lo) * rng.random((1000, 3))
    a, ga = s.evaluate(points)
    b, gb = nodal.evaluate(points)
    assert np.abs(a - b).max() <= 1e-12 and np.abs(ga - gb).max() <= 1e-12


# |f(v) - 1/2| on each model's iso-surface 1/2 of the Marschner-Lobb samples (Figures 8.1, 8.8, 8.9):
# (samples per axis, model) -> (max, mean) as measured and tabulated in docs/volume.md.
MARSCHNER_LOBB_ISO_ERRORS = {
    (41, "trilinear"): (0.0844, 0.0150), (41, "linear on type-6"): (0.0844, 0.0154),
    (41, "quadratic C0 on Freudenthal"): (0.1606, 0.0192), (41, "triquadratic B-spline"): (0.0841, 0.0285),
    (41, "super spline"): (0.0840, 0.0291),
    (164, "trilinear"): (0.00629, 0.00131), (164, "linear on type-6"): (0.00714, 0.00138),
    (164, "quadratic C0 on Freudenthal"): (0.00640, 0.00072), (164, "triquadratic B-spline"): (0.00644, 0.00261),
    (164, "super spline"): (0.00644, 0.00262),
}


def test_marschner_lobb_iso_surface_errors_of_the_five_models():
    measured = {}
    for n in (41, 164):
        v = surfvol.marschner_lobb_volume(n)
        # The quasi-interpolants on their interior cubes, as in the thesis (the clamped border layer has its own errors).
        for name, model in (("trilinear", surfvol.Trilinear(v)), ("linear on type-6", surfvol.LinearType6(v)),
                            ("quadratic C0 on Freudenthal", surfvol.FreudenthalQuadratic(v)),
                            ("triquadratic B-spline", surfvol.TriquadraticBSpline(v, "interior")),
                            ("super spline", surfvol.super_spline(v, boundary="interior"))):
            error = np.abs(surfvol.marschner_lobb(surfvol.isosurface(model, 0.5).vertices) - 0.5)
            measured[n, name] = (error.max(), error.mean())
    for key, (worst, mean) in MARSCHNER_LOBB_ISO_ERRORS.items():
        assert measured[key] == pytest.approx((worst, mean), rel=0.01), (key, measured[key])
    # Figure 8.1's caption: the spline's maximum is 0.088 from 41^3 samples and 0.0065 from (4 x 41)^3.
    assert measured[41, "super spline"][0] == pytest.approx(0.088, rel=0.1)
    assert measured[164, "super spline"][0] == pytest.approx(0.0065, rel=0.1)
    # Second order for every model: 4 times the samples, at least 10 times smaller errors at the worst point.
    for name in {name for _, name in measured}:
        assert measured[41, name][0] > 10 * measured[164, name][0], name
